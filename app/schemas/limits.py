"""Size limits of the request documents, each chosen from what an airport can have.

Every list in every request schema is bounded (``Annotated[list[X], MaxItems(N, "things")]``):
a request over a limit is a 422 naming the list and the limit, decided from the list's length
before any of its items is validated (pydantic's own ``max_length`` validates every item
first: 100,000 paths took seconds just to be refused). ``MaxItems`` also sets ``maxItems`` in
the OpenAPI document. The JSON body of each operation is bounded in bytes too
(:data:`DEFAULT_BODY_BYTES`, or the body model's ``MAX_BODY_BYTES``), enforced from
``Content-Length`` before the body is read (app/routing.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pydantic import GetCoreSchemaHandler
from pydantic_core import PydanticCustomError, core_schema

MB = 1024 * 1024

# --------------------------------------------------------------------- list lengths
#: Paths of one library: one per arrival flow and landing runway. The learner makes at most
#: 50 flows per run (``n_clusters`` <= 50); the busiest airports land on up to 4 runway
#: directions at once and publish a few dozen STAR transitions per runway.
MAX_PATHS = 200
#: Waypoints of one path: a learnt path is a Ramer-Douglas-Peucker simplification of a track
#: resampled to at most 1,000 points (``resample_points`` <= 1000), so it never has more; a
#: published STAR with its transition has about 30.
MAX_WAYPOINTS = 1000
#: Samples of a path's nominal speed profile: one per resampled track point at most.
MAX_PROFILE_POINTS = 1000
#: Member flights of one path: a year of arrivals at the busiest airport (about 200,000).
MAX_MEMBERS = 200_000
#: Flights of one landing problem: about a day of arrivals at the busiest airport (1,500) is
#: beyond what the exact solver finishes; 1,000 keeps the separation matrix at 1e6 entries.
MAX_SOLVE_AIRCRAFT = 1000
#: Runway ends of one airport: the airports with the most runways (Chicago O'Hare, Dallas-Fort
#: Worth) have 8-9 runways, 18 ends.
MAX_RUNWAYS = 40
#: Runways in use at once (a subset of the runway ends).
MAX_RUNWAYS_IN_USE = 20
#: Gates (merge points / final approach fixes) of one airport: one or two per runway end.
MAX_GATES = 80
#: Feeder (metering) fixes of one airport: the largest terminal areas have about 20 entry
#: points.
MAX_FEEDER_FIXES = 100
#: Position reports of one surveillance batch: a feed adapter sends every few seconds what it
#: saw since the last batch, several reports per aircraft for the few hundred a terminal area
#: holds at most.
MAX_REPORTS = 2000
#: Points of a live track given to ``match``: 5.5 hours of one report a second.
MAX_TRACK_POINTS = 20_000
#: Points of one wind query: a whole day's trajectories of an airport sampled every 10 s
#: (1,500 flights x 60 points); larger batches are several requests.
MAX_WIND_POINTS = 100_000
#: Waypoints of a synthesised trajectory (Erzberger): a route of fixes, not a sampled track.
MAX_SYNTHESIS_WAYPOINTS = 200
#: Levels of a wind profile: the finest forecast models have 137 levels.
MAX_WIND_LEVELS = 200
#: Points of a min-fuel route: a flight plan's fixes.
MAX_ROUTE_POINTS = 200
#: No-go areas of one request: weather cells and restricted areas around one arrival.
MAX_NO_GO_AREAS = 200
#: Vertices of all the no-go areas of one request together (polygon outlines from a weather
#: radar product or the AIP; the safety map's cost grows with them).
MAX_NO_GO_VERTICES = 20_000
#: Rows (and columns) of a separation matrix: one per aircraft of the problem.
MAX_SEPARATION_ROWS = MAX_SOLVE_AIRCRAFT

# --------------------------------------------------------------------- body bytes
#: JSON body of an operation whose model names no limit of its own [bytes]: the largest of
#: these documents within the list limits (a surveillance batch of 2,000 reports is 0.4 MB).
DEFAULT_BODY_BYTES = 4 * MB
#: A path library: 200 paths of a learnt library's size (a few dozen waypoints, a speed profile
#: of a few hundred points, thousands of member ids: 20-80 kB each) plus its learnt ETA
#: model's trees. Decoding holds the interpreter (orjson creates every object with the GIL
#: held, about 20 MB/s for such dense documents), so a larger bound would stall other
#: requests for more than a second; a larger library is split by runway.
PATH_LIBRARY_BODY_BYTES = 16 * MB
#: A wind query of 100,000 points (about 90 bytes each).
WIND_QUERY_BODY_BYTES = 12 * MB
#: A landing problem of 1,000 aircraft with its full separation matrix (1e6 numbers).
SOLVE_BODY_BYTES = 16 * MB
#: Nesting of a JSON body [levels]: the deepest document (a GeoJSON MultiPolygon inside a plan
#: inside a simulation) has 10.
MAX_JSON_DEPTH = 32


@dataclass(frozen=True)
class MaxItems:
    """At most ``n`` items (named ``what`` in the message), checked before the items are.

    Use as ``Annotated[list[X], MaxItems(200, "paths")]``; the OpenAPI schema gets
    ``maxItems: n``.
    """

    n: int
    what: str = "items"

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> core_schema.CoreSchema:
        """The list's schema with ``max_length``, behind a length check of the raw input."""
        inner: dict[str, Any] = dict(handler(source))
        if inner.get("type") in ("list", "tuple", "set"):
            inner["max_length"] = self.n
        return core_schema.no_info_before_validator_function(self._check, inner)

    def _check(self, value: Any) -> Any:
        if isinstance(value, list | tuple) and len(value) > self.n:
            raise PydanticCustomError(
                "too_long",
                "too many {what}: at most {max_length} are allowed, got {actual_length}",
                {"what": self.what, "max_length": self.n, "actual_length": len(value)},
            )
        return value
