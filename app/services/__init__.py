"""Orchestration behind the routes: the work that needs the database session and app state.

Routes parse, authorise, call one of these functions and serialise; the algorithms stay in the
libraries (``planner``, ``weather``, ``radar_analysis``), which never import ``app``.
"""
