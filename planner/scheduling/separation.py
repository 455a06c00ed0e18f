"""Wake-turbulence separation at the runway and spacing at the gate, as time matrices.

Distance minima on final approach (leader row, follower column):

- ICAO PANS-ATM (Doc 4444 §8.7.3.4): categories J (A380), H, M, L; J->H 6, J->M 7, J->L 8,
  H->H 4, H->M 5, H->L 6, M->L 5 NM; every other pair the minimum radar separation (MRS).
- RECAT-EU (EUROCONTROL, "RECAT-EU" 2015, table of arrival distance minima), six categories
  A "super heavy" ... F "light": A->A 3, A->B 4, A->C 5, A->D 5, A->E 6, A->F 8, B->B 3, B->C 4,
  B->D 4, B->E 5, B->F 7, C->D 3, C->E 4, C->F 6, D->F 5, E->F 4, F->F 3 NM; else MRS.

A distance becomes a time with the *follower's* final-approach ground speed (the follower flies
the gap; time-based separation): ``S_ij = max(d_ij / gs_j, ROT_i)``, where the ground speed is
the approach true airspeed minus the headwind component of a wind field along the runway
heading, and ``ROT_i`` is the leader's runway occupancy time. Gate spacing likewise:
``G_ij = d_gate / gs_gate_j``. Separation must hold for every ordered pair, not only for
consecutive aircraft.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from planner.errors import SchedulingError, UnknownAircraftError
from planner.scheduling.problem import FloatArray
from planner.units import KT, NM
from planner.wind import WindProvider

ICAO_CATEGORIES: tuple[str, ...] = ("J", "H", "M", "L")
RECAT_EU_CATEGORIES: tuple[str, ...] = ("A", "B", "C", "D", "E", "F")

_MRS = np.nan  # placeholder replaced by the rules' minimum radar separation

# [NM], leader row, follower column (see module docstring for the sources)
ICAO_DISTANCE_NM = np.array(
    [
        [_MRS, 6.0, 7.0, 8.0],
        [_MRS, 4.0, 5.0, 6.0],
        [_MRS, _MRS, _MRS, 5.0],
        [_MRS, _MRS, _MRS, _MRS],
    ]
)
RECAT_EU_DISTANCE_NM = np.array(
    [
        [3.0, 4.0, 5.0, 5.0, 6.0, 8.0],
        [_MRS, 3.0, 4.0, 4.0, 5.0, 7.0],
        [_MRS, _MRS, _MRS, 3.0, 4.0, 6.0],
        [_MRS, _MRS, _MRS, _MRS, _MRS, 5.0],
        [_MRS, _MRS, _MRS, _MRS, _MRS, 4.0],
        [_MRS, _MRS, _MRS, _MRS, _MRS, 3.0],
    ]
)

# Typical final-approach true airspeeds [kt] and runway occupancy times [s] per category; used
# when the caller gives nothing better (the planner's speed profile is the better source).
_ICAO_APPROACH_KT = {"J": 145.0, "H": 145.0, "M": 135.0, "L": 105.0}
_RECAT_APPROACH_KT = {"A": 145.0, "B": 145.0, "C": 140.0, "D": 135.0, "E": 125.0, "F": 105.0}
_ICAO_ROT_S = {"J": 65.0, "H": 60.0, "M": 55.0, "L": 45.0}
_RECAT_ROT_S = {"A": 65.0, "B": 60.0, "C": 60.0, "D": 55.0, "E": 50.0, "F": 45.0}


@dataclass(frozen=True)
class SeparationRules:
    """Which wake scheme applies and the distances that are not in the wake table.

    Attributes:
        scheme: ``"icao"`` or ``"recat_eu"``.
        mrs: minimum radar separation on final [m] (3 NM by default).
        gate_spacing: minimum spacing at the gate / merge point [m] (5 NM by default).
        use_runway_occupancy: also require the leader's runway occupancy time.
    """

    scheme: str = "icao"
    mrs: float = 3.0 * NM
    gate_spacing: float = 5.0 * NM
    use_runway_occupancy: bool = True

    def __post_init__(self) -> None:
        """Reject unknown schemes early."""
        if self.scheme not in ("icao", "recat_eu"):
            raise SchedulingError(f"unknown separation scheme {self.scheme!r}", loc=("separation",))

    @property
    def categories(self) -> tuple[str, ...]:
        """The scheme's category labels, heaviest first."""
        return ICAO_CATEGORIES if self.scheme == "icao" else RECAT_EU_CATEGORIES

    def distance_table(self) -> FloatArray:
        """Leader x follower distance minima [m] with MRS filled in."""
        table = ICAO_DISTANCE_NM if self.scheme == "icao" else RECAT_EU_DISTANCE_NM
        out = table * NM
        return np.where(np.isnan(out), self.mrs, out)

    def approach_speed(self, category: str) -> float:
        """Default final-approach true airspeed of a category [m/s]."""
        table = _ICAO_APPROACH_KT if self.scheme == "icao" else _RECAT_APPROACH_KT
        return table[category] * KT

    def runway_occupancy(self, category: str) -> float:
        """Default runway occupancy time of a category [s]."""
        table = _ICAO_ROT_S if self.scheme == "icao" else _RECAT_ROT_S
        return table[category]


def category_index(categories: Sequence[str], rules: SeparationRules) -> NDArrayInt:
    """Indices of ``categories`` into the rules' table; unknown labels raise with their index."""
    labels = rules.categories
    out = np.empty(len(categories), dtype=np.int64)
    for i, c in enumerate(categories):
        if c not in labels:
            raise SchedulingError(
                f"wake category {c!r} is not one of {labels} ({rules.scheme})",
                loc=("aircraft", i, "wake_category"),
            )
        out[i] = labels.index(c)
    return out


NDArrayInt = np.ndarray[tuple[int], np.dtype[np.int64]]


def wake_category(aircraft_type: str, scheme: str = "icao") -> str:
    """Wake category of an ICAO aircraft type from its MTOW and wing span (openap data).

    ICAO: J = A380 (span > 72 m), H: MTOW >= 136 t, M: 7 t < MTOW < 136 t, L: <= 7 t.
    RECAT-EU (criteria approximated from MTOW and span): A span > 72 m; B MTOW >= 100 t and
    span > 52 m; C MTOW >= 100 t; D span > 32 m; E MTOW >= 15 t; F lighter.

    Raises:
        UnknownAircraftError: when openap does not know the type.
    """
    found = _mtow_span(aircraft_type.lower())
    if found is None:
        raise UnknownAircraftError(
            f"unknown aircraft type {aircraft_type!r}", loc=("aircraft_type",)
        )
    mtow, span = found
    if scheme == "icao":
        if span > 72.0:
            return "J"
        if mtow >= 136000.0:
            return "H"
        return "M" if mtow > 7000.0 else "L"
    if span > 72.0:
        return "A"
    if mtow >= 100000.0:
        return "B" if span > 52.0 else "C"
    if span > 32.0:
        return "D"
    return "E" if mtow >= 15000.0 else "F"


@functools.lru_cache(maxsize=1024)
def _mtow_span(aircraft_type: str) -> tuple[float, float] | None:
    """(MTOW [kg], wing span [m]) of a lower-case type from openap, None if it has none.

    Cached, unknown types included: openap parses the type's YAML file on every call (about
    25 ms), and a live feed asks for the same few types all the time.
    """
    from openap import prop  # local import: openap loads its tables on import

    try:
        data = prop.aircraft(aircraft_type, use_synonym=True)
    except Exception:  # openap raises bare ValueError/KeyError variants
        return None
    return float(data["mtow"]), float(data.get("wing", {}).get("span", 0.0) or 0.0)


def along_track_wind(
    wind: WindProvider | None,
    lat: ArrayLike,
    lon: ArrayLike,
    altitude: ArrayLike,
    time: ArrayLike,
    heading_deg: float,
) -> FloatArray:
    """Tailwind component [m/s] along a track of true heading ``heading_deg`` [deg].

    ``lat``, ``lon`` [deg], ``altitude`` [m], ``time`` [POSIX s]. Positive is a tailwind;
    without a wind field it is zero.
    """
    shape = np.broadcast(np.asarray(time), np.asarray(lat)).shape
    if wind is None:
        return np.zeros(shape)
    u, v = wind.wind(lat, lon, altitude, time)
    h = np.radians(heading_deg)
    return np.asarray(u * np.sin(h) + v * np.cos(h), dtype=np.float64).reshape(shape)


def runway_separation(
    categories: Sequence[str], rules: SeparationRules, groundspeed: ArrayLike
) -> FloatArray:
    """Wake separation time matrix at the runway [s], every ordered pair.

    Args:
        categories: wake category per aircraft in ``rules.scheme``.
        rules: the separation rules.
        groundspeed: each aircraft's final-approach ground speed [m/s], shape (n,): the
            follower's column uses its own speed (time-based separation when it includes wind).

    Returns:
        ``S`` (n, n), row = leader, column = follower, diagonal 0.
    """
    idx = category_index(categories, rules)
    gs = np.asarray(groundspeed, dtype=np.float64).reshape(-1)
    if gs.shape != idx.shape:
        raise SchedulingError("one ground speed per aircraft is needed", loc=("groundspeed",))
    if np.any(gs <= 0.0):
        raise SchedulingError("final-approach ground speed must be positive", loc=("groundspeed",))
    dist = rules.distance_table()[idx[:, None], idx[None, :]]
    s = dist / gs[None, :]
    if rules.use_runway_occupancy:
        rot = np.array([rules.runway_occupancy(rules.categories[i]) for i in idx])
        s = np.maximum(s, rot[:, None])
    np.fill_diagonal(s, 0.0)
    return np.asarray(s, dtype=np.float64)


def gate_separation(rules: SeparationRules, gate_groundspeed: ArrayLike) -> FloatArray:
    """Minimum spacing at the gate as a time matrix [s]: ``d_gate / gs_gate`` of the follower.

    Args:
        rules: supplies ``gate_spacing`` [m].
        gate_groundspeed: each aircraft's ground speed at the gate [m/s], shape (n,).
    """
    gs = np.asarray(gate_groundspeed, dtype=np.float64).reshape(-1)
    if np.any(gs <= 0.0):
        raise SchedulingError("gate ground speed must be positive", loc=("groundspeed",))
    s = np.broadcast_to(rules.gate_spacing / gs[None, :], (gs.size, gs.size)).copy()
    np.fill_diagonal(s, 0.0)
    return s


def final_groundspeed(
    categories: Sequence[str],
    rules: SeparationRules,
    *,
    approach_speed: ArrayLike | None = None,
    wind: WindProvider | None = None,
    threshold_lat: float = 0.0,
    threshold_lon: float = 0.0,
    heading_deg: float = 0.0,
    time: ArrayLike = 0.0,
    altitude: float = 300.0,
) -> FloatArray:
    """Final-approach ground speed per aircraft [m/s]: approach TAS plus the tailwind.

    Args:
        categories: wake categories.
        rules: the rules (default approach speeds per category).
        approach_speed: final-approach TAS per aircraft [m/s]; default per category.
        wind: wind field; None for calm air.
        threshold_lat: runway threshold latitude [deg].
        threshold_lon: runway threshold longitude [deg].
        heading_deg: runway true heading [deg].
        time: landing time per aircraft [POSIX s].
        altitude: height where the wind is sampled [m] (about 1000 ft on final).
    """
    n = len(categories)
    if approach_speed is None:
        tas = np.array([rules.approach_speed(c) for c in categories], dtype=np.float64)
    else:
        tas = np.broadcast_to(np.asarray(approach_speed, dtype=np.float64), (n,)).copy()
    t = np.broadcast_to(np.asarray(time, dtype=np.float64), (n,))
    tail = along_track_wind(
        wind,
        np.full(n, threshold_lat),
        np.full(n, threshold_lon),
        np.full(n, altitude),
        t,
        heading_deg,
    )
    return np.asarray(tas + tail, dtype=np.float64)
