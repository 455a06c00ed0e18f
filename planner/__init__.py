"""AMAN planner: 4-D trajectories, path-library types, speed adjustment, descents, scheduling.

Everything inside this package is SI (m, m/s, s, rad, kg, Pa, K); absolute times are POSIX
seconds (UTC) in arrays, or timezone-aware UTC datetimes in scalars. Aviation units appear only
at the HTTP boundary in ``app``.
"""
