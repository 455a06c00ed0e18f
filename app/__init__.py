"""AMAN web service: the HTTP layer that wires the planner, weather and radar-analysis libraries."""
