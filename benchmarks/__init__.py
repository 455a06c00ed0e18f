"""Benchmarks: ``python -m benchmarks NAME`` runs ``benchmarks/NAME.py``'s ``main()``.

Every script prints its figures as ``name: value unit`` lines. ``python -m benchmarks`` alone
lists them; ``python -m benchmarks all`` runs every one in turn.
"""
