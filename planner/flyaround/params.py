"""Parameters of a fly-around problem (Grevtsov §5.1-§5.2), SI units."""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.flyaround.safety_map import DEFAULT_MAX_NODES
from planner.units import DEG


@dataclass(frozen=True)
class FlyAroundParams:
    """What a fly-around must respect and how hard to search.

    ``safety_distance`` [m]: least distance from every area (Grevtsov §5.2, 15 km in Fig. 5);
    ``corridor_width`` [m]: how far beyond the safety line the pseudo-waypoints lie (10 km in
    Fig. 5); ``grid_step`` Δl [m]; ``speed`` [m/s]: the ground speed V_g of §5.4 (the true
    airspeed when a wind is given); ``max_turn`` [rad]: a branch whose next leg turns more is
    abandoned (120° in §5.2); ``max_detour``: branches longer than this multiple of the direct
    distance are abandoned; ``merge_distance`` [m] (default Δl): waypoints closer than this are
    merged (§5.3); ``max_grid_nodes`` bounds the map's memory; ``altitude`` [m] and
    ``start_time`` [POSIX s, UTC] locate the flight in a wind field.
    """

    safety_distance: float
    corridor_width: float
    grid_step: float
    speed: float
    max_turn: float = 120.0 * DEG
    max_detour: float = 2.5
    max_routes: int = 12
    max_expansions: int = 400
    max_waypoints: int = 40
    merge_distance: float | None = None
    max_grid_nodes: int = DEFAULT_MAX_NODES
    altitude: float = 0.0
    start_time: float = 0.0

    def __post_init__(self) -> None:
        for name in ("safety_distance", "grid_step", "speed"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.corridor_width < 0.0:
            raise ValueError(f"corridor_width must be >= 0, got {self.corridor_width}")
        if self.max_detour <= 1.0:
            raise ValueError(f"max_detour must be > 1, got {self.max_detour}")

    @property
    def safety_level(self) -> int:
        """Level of the safety line: ⌈safety_distance / Δl⌉ (15 km / 5 km = 3 in §5.2)."""
        return max(1, math.ceil(self.safety_distance / self.grid_step - 1e-9))

    @property
    def corridor_level(self) -> int:
        """Level of the corridor's outer boundary, at least one step beyond the safety line
        ((15 km + 10 km) / 5 km = 5 in §5.2)."""
        extra = max(1, math.ceil(self.corridor_width / self.grid_step - 1e-9))
        return self.safety_level + extra

    @property
    def merge(self) -> float:
        """Distance [m] under which neighbouring waypoints are merged (§5.3)."""
        return self.grid_step if self.merge_distance is None else self.merge_distance
