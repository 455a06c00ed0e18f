"""Replaying a real day of radar tracks through the running AMAN and measuring it against reality.

Library modules (pure functions, SI inside, no web stack or database):

- :mod:`replay.feed`: flights from a track file and the radar scans a replay sends;
- :mod:`replay.truth`: what really happened (threshold time, landing runway, TMA transit);
- :mod:`replay.folds`: the cross-fitting cut (each flight predicted by a library without it);
- :mod:`replay.metrics`: ETA error by horizon, STA stability, separation, sequence, delay,
  throughput and compute-time figures;
- :mod:`replay.report`: the self-contained HTML report and its JSON.

:mod:`replay.driver` is the HTTP client that streams the scans into a service (one it reaches
by URL, or one :mod:`replay.server` starts) and records its answers in a
:class:`replay.recording.Recording`; :mod:`replay.evaluate` turns that into the figures and
:mod:`replay.pipeline` runs the three (``aman replay``, ``benchmarks/replay.py``).
"""
