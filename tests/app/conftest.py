"""Fixtures for the app tests live in tests/conftest.py (shared with the area tests)."""
