"""Runway and gate scheduling: separation, time-distance blocking, CPS, MILP, live schedule.

Erzberger & Pecsvaradi (1972, last section) for the time-distance blocking, Balakrishnan &
Chandran (2010) for constrained position shifting, Beasley et al. (2000) for the exact MILP.
"""
