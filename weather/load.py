"""``load``: one or several forecast files -> a validated ``WindField``."""

from __future__ import annotations

import os
from collections.abc import Sequence
from datetime import UTC, datetime
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from openap import aero

from planner.units import HPA
from weather.decode import Ensemble, FileContents, Piece, read_file
from weather.errors import GribDecodeError, MissingVariableError
from weather.field import WindField
from weather.grid import FloatArray, HorizontalGrid, LatLonGrid, ProjectedGrid
from weather.metadata import BBox, FieldMetadata, GridType, VerticalCoordinate

PathLike = str | os.PathLike[str]
SINGLE_TIME_VALIDITY_S = 3 * 3600.0  # [s] half of the 6-hourly cycle of global models


def load(
    path: PathLike | Sequence[PathLike],
    *,
    ensemble: Ensemble = "control",
    vertical: Literal["auto", "geopotential", "pressure"] = "auto",
    single_time_validity_s: float = SINGLE_TIME_VALIDITY_S,
) -> WindField:
    """Decode GRIB1/GRIB2/NetCDF file(s) into a ``WindField``.

    ``path``: one file or several (a forecast split by step, run or variable); they must share
    one horizontal grid. ``ensemble``: ``"control"`` (member 0) or ``"mean"`` of the members.
    ``vertical``: interpolate on geopotential height (needs z or gh), on ISA pressure altitude,
    or ``"auto"`` (geopotential when present). ``single_time_validity_s`` [s]: a file with one
    valid time answers queries that close to it (persistence), since a single time has no
    range to interpolate in.

    Raises ``GribDecodeError`` (unreadable), ``MissingVariableError`` (no u and v on common
    isobaric levels), ``UnsupportedGridError``/``ProjectionError`` (grid).
    """
    paths = (
        [os.fspath(path)] if isinstance(path, str | os.PathLike) else [os.fspath(p) for p in path]
    )
    if not paths:
        raise GribDecodeError("no file given")
    contents = [read_file(p, ensemble=ensemble) for p in paths]
    notes: list[str] = [n for c in contents for n in c.notes]
    pieces = {
        name: _join([p for c in contents for p in c.pieces if p.name == name], notes)
        for name in ("u", "v", "t", "z")
    }
    u, v = pieces["u"], pieces["v"]
    if u is None or v is None:
        raise _missing(contents, u is not None, v is not None)
    levels, times = _common_axes(u, v, notes)
    u, v = _restrict(u, levels, times), _restrict(v, levels, times)
    t, z = pieces["t"], pieces["z"]
    t = _optional(t, levels, times, u.grid, "temperature", notes)
    z = _optional(z, levels, times, u.grid, "geopotential", notes)
    if vertical == "geopotential" and z is None:
        raise MissingVariableError("vertical='geopotential' needs z or gh on the wind levels")
    if vertical == "pressure":
        z = None
    if t is None:
        notes.append("no temperature: ISA temperature at the query altitude is returned")
    return _build(paths, u, v, t, z, levels, times, notes, single_time_validity_s)


def _missing(contents: list[FileContents], has_u: bool, has_v: bool) -> MissingVariableError:
    found = sorted({f for c in contents for f in c.found})
    if has_u and not has_v:
        msg = "u without v: both wind components are required"
    elif has_v and not has_u:
        msg = "v without u: both wind components are required"
    else:
        msg = "no wind (u, v) on isobaric levels"
    return MissingVariableError(
        f"{msg}; the file holds {', '.join(found) or 'nothing on isobaric levels'}",
        extra={"reason": "missing_variable", "variables_found": found},
    )


def _same_grid(a: HorizontalGrid, b: HorizontalGrid) -> bool:
    if isinstance(a, LatLonGrid) and isinstance(b, LatLonGrid):
        return (
            a.lat.shape == b.lat.shape
            and a.lon.shape == b.lon.shape
            and bool(np.allclose(a.lat, b.lat) and np.allclose(a.lon, b.lon))
        )
    if isinstance(a, ProjectedGrid) and isinstance(b, ProjectedGrid):
        return (
            a.crs == b.crs
            and a.x.shape == b.x.shape
            and a.y.shape == b.y.shape
            and bool(np.allclose(a.x, b.x) and np.allclose(a.y, b.y))
        )
    return False


def _join(pieces: list[Piece], notes: list[str]) -> Piece | None:
    """Concatenate one variable's pieces along time; the newest run wins a repeated time."""
    if not pieces:
        return None
    first = pieces[0]
    for p in pieces[1:]:
        if not _same_grid(first.grid, p.grid):
            raise GribDecodeError(
                f"{first.name}: {first.source} and {p.source} are on different grids",
                extra={"reason": "different_grids"},
            )
    levels = first.levels_hpa
    for p in pieces[1:]:
        levels = np.intersect1d(levels, p.levels_hpa)
    if any(p.levels_hpa.size != levels.size for p in pieces):
        notes.append(f"{first.name}: files on different levels, used the common ones")
    parts = [_restrict(p, levels, None) for p in pieces]
    valid = np.concatenate([p.valid_times for p in parts])
    run = np.concatenate([p.run_times for p in parts])
    data = np.concatenate([p.data for p in parts], axis=0)
    order = np.lexsort((-run.astype(np.int64), valid.astype(np.int64)))
    valid, run, data = valid[order], run[order], data[order]
    keep = np.append(True, valid[1:] != valid[:-1])
    if not np.all(keep):
        notes.append(f"{first.name}: a valid time came from several runs, kept the newest run")
    return Piece(first.name, valid[keep], run[keep], levels, first.grid, data[keep], first.source)


def _common_axes(u: Piece, v: Piece, notes: list[str]) -> tuple[FloatArray, NDArray[np.datetime64]]:
    if not _same_grid(u.grid, v.grid):
        raise GribDecodeError("u and v are on different grids", extra={"reason": "different_grids"})
    levels = np.sort(np.intersect1d(u.levels_hpa, v.levels_hpa))[::-1]  # bottom-up
    if levels.size != u.levels_hpa.size or levels.size != v.levels_hpa.size:
        notes.append(
            "u and v on different levels: used common levels "
            + ", ".join(f"{lv:g}" for lv in levels)
            + " hPa"
        )
    if levels.size < 2:
        raise MissingVariableError(
            f"u and v share {levels.size} isobaric level(s); at least 2 are needed",
            extra={"reason": "missing_variable"},
        )
    times = np.intersect1d(u.valid_times, v.valid_times)
    if times.size != u.valid_times.size or times.size != v.valid_times.size:
        notes.append("u and v at different valid times: used the common ones")
    if times.size == 0:
        raise MissingVariableError("u and v share no valid time")
    return levels, times


def _restrict(p: Piece, levels: FloatArray, times: NDArray[np.datetime64] | None) -> Piece:
    li = np.array([int(np.flatnonzero(np.isclose(p.levels_hpa, lv))[0]) for lv in levels])
    data = p.data[:, li]
    valid, run = p.valid_times, p.run_times
    if times is not None:
        ti = np.searchsorted(valid, times)
        data, valid, run = data[ti], valid[ti], run[ti]
    return Piece(p.name, valid, run, levels, p.grid, data, p.source)


def _optional(
    p: Piece | None,
    levels: FloatArray,
    times: NDArray[np.datetime64],
    grid: HorizontalGrid,
    what: str,
    notes: list[str],
) -> Piece | None:
    if p is None:
        return None
    has_levels = all(np.any(np.isclose(p.levels_hpa, lv)) for lv in levels)
    has_times = bool(np.all(np.isin(times, p.valid_times)))
    if not (has_levels and has_times and _same_grid(p.grid, grid)):
        notes.append(f"{what} not on every wind level/time/grid point: not used")
        return None
    return _restrict(p, levels, times)


def _posix(t: NDArray[np.datetime64]) -> FloatArray:
    return t.astype("datetime64[ns]").astype(np.int64) / 1e9


def _wrap_grid(
    grid: HorizontalGrid, arrays: list[FloatArray]
) -> tuple[HorizontalGrid, list[FloatArray]]:
    """Close a global lat/lon grid: repeat the first column at +360 deg so bilinear wraps."""
    if not isinstance(grid, LatLonGrid) or grid.lon.size < 2:
        return grid, arrays
    spacing = float(np.median(np.diff(grid.lon)))
    gap = grid.lon[0] + 360.0 - grid.lon[-1]
    if not np.isclose(gap, spacing, rtol=1e-6, atol=1e-6):
        return grid, arrays
    lon = np.append(grid.lon, grid.lon[0] + 360.0)
    wrapped = [np.concatenate([a, a[..., :1]], axis=-1) for a in arrays]
    return LatLonGrid(grid.lat, lon, periodic=True, grid_type=grid.grid_type), wrapped


def _bbox(grid: HorizontalGrid) -> BBox:
    if isinstance(grid, LatLonGrid):
        if grid.periodic:
            return BBox(float(grid.lat[0]), float(grid.lat[-1]), -180.0, 180.0)
        w, e = ((float(x) + 180.0) % 360.0 - 180.0 for x in (grid.lon[0], grid.lon[-1]))
        return BBox(float(grid.lat[0]), float(grid.lat[-1]), w, e)
    return BBox(
        float(grid.lat2d.min()),
        float(grid.lat2d.max()),
        float(grid.lon2d.min()),
        float(grid.lon2d.max()),
    )


def _build(
    paths: list[str],
    u: Piece,
    v: Piece,
    t: Piece | None,
    z: Piece | None,
    levels: FloatArray,
    times: NDArray[np.datetime64],
    notes: list[str],
    validity_s: float,
) -> WindField:
    # (time, level, y, x) pieces -> (level, time, y, x): one level block is contiguous, so the
    # vertical bracket is a single offset into the flat array.
    variables = [u.data, v.data] + ([t.data] if t is not None else [])
    arrays = [np.transpose(a, (1, 0, 2, 3)) for a in variables]
    height = np.transpose(z.data, (1, 0, 2, 3)) if z is not None else None
    grid, wrapped = _wrap_grid(u.grid, arrays + ([height] if height is not None else []))
    values = np.ascontiguousarray(np.stack(wrapped[: len(arrays)], axis=0), dtype=np.float64)
    height = np.ascontiguousarray(wrapped[-1], dtype=np.float64) if height is not None else None
    posix = _posix(times)
    tolerance = validity_s if posix.size == 1 else 0.0
    if posix.size == 1:
        notes.append(f"one valid time: held for ±{validity_s / 3600:g} h around it (persistence)")
    level_altitude = np.asarray(aero.h_isa(levels * HPA), dtype=np.float64)
    vertical: VerticalCoordinate = "geopotential" if height is not None else "pressure"
    grid_type: GridType = grid.grid_type  # type: ignore[assignment]
    meta = FieldMetadata(
        variables=tuple(n for n, p in (("u", u), ("v", v), ("t", t), ("z", z)) if p is not None),
        pressure_levels_hpa=tuple(float(x) for x in levels),
        valid_times=tuple(datetime.fromtimestamp(float(s), tz=UTC) for s in posix),
        time_range=(float(posix[0] - tolerance), float(posix[-1] + tolerance)),
        bbox=_bbox(grid),
        grid_type=grid_type,
        grid_shape=(u.data.shape[2], u.data.shape[3]),
        vertical=vertical,
        sources=tuple(os.path.basename(p) for p in paths),
        notes=tuple(dict.fromkeys(notes)),
    )
    return WindField(
        grid=grid,
        times=posix,
        level_altitude=level_altitude,
        values=values,
        height=height,
        has_temperature=t is not None,
        time_tolerance=tolerance,
        metadata=meta,
    )
