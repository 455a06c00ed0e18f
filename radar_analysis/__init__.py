"""Radar analysis: learn approach paths from historical radar/ADS-B tracks (DTW + Ward)."""
