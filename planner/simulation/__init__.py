"""Fast-time closed-loop simulation of arrivals flying their 4-D references.

Erzberger & Pecsvaradi (1972) "Perturbation Equations and Control Law": a reference trajectory
(an Erzberger command table or a 4-D plan's samples) is tracked by the linear feedback law of
eqs. 45-50 through the autopilot/autothrottle response of eqs. 47-48; the aircraft is Ma's
point-mass model (eqs. 9-14) on WGS-84 with openap forces; the truth wind may differ from the
forecast the plan (and the guidance) believe. The step loop over many aircraft is compiled
with numba (``kernel``); the winds come from any WindProvider between its calls.

Modules: ``aircraft`` (limits, forces), ``autopilot`` (eqs. 47-48), ``guidance`` (eqs. 45-50),
``reference`` (what is tracked), ``flyable`` (a plan's reference), ``winds`` (truth = forecast
+ error), ``runner`` (the run), ``kernel`` (its compiled steps).
"""

from __future__ import annotations

from planner.simulation.aircraft import AircraftModel, from_types, stol
from planner.simulation.autopilot import E72_AUTOPILOT, Autopilot, SecondOrderLag
from planner.simulation.flyable import from_trajectory
from planner.simulation.guidance import E72_GAINS, Gains, control_law
from planner.simulation.reference import (
    Reference,
    Violation,
    check_flyable,
    circle,
    from_states,
    from_synthesis,
    stack,
    violations,
)
from planner.simulation.runner import InitialOffset, SimulationConfig, SimulationResult, simulate
from planner.simulation.winds import CorrelatedWindError, UniformWindError, WindErrorSpec

__all__ = [
    "E72_AUTOPILOT",
    "E72_GAINS",
    "AircraftModel",
    "Autopilot",
    "CorrelatedWindError",
    "Gains",
    "InitialOffset",
    "Reference",
    "SecondOrderLag",
    "SimulationConfig",
    "SimulationResult",
    "UniformWindError",
    "Violation",
    "WindErrorSpec",
    "check_flyable",
    "circle",
    "control_law",
    "from_states",
    "from_synthesis",
    "from_trajectory",
    "from_types",
    "simulate",
    "stack",
    "stol",
    "violations",
]
