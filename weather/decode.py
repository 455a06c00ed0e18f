"""Read GRIB1/GRIB2 (cfgrib + ecCodes) and CF NetCDF files into per-variable pieces.

A piece is one variable of one file on isobaric levels, normalised to numpy arrays of shape
(time, level, y, x) in SI: valid times, the run (reference) time of each slice, pressure levels
[hPa], the horizontal grid with increasing axes. ``weather.load`` stitches the pieces of
several files together and builds the ``WindField``.
"""

from __future__ import annotations

import logging
import os
import tempfile
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Literal

import cfgrib
import eccodes
import numpy as np
import xarray as xr
from numpy.typing import NDArray

from planner.units import G0
from weather.errors import GribDecodeError, UnsupportedGridError, WeatherError
from weather.grid import FloatArray, HorizontalGrid, LatLonGrid, ProjectedGrid
from weather.projection import grid_to_earth, lambert_grid

Ensemble = Literal["control", "mean"]
WANTED = ("u", "v", "t", "z")  # CF short names we keep; z is stored as geopotential height [m]
_GRIB_WANTED = ("u", "v", "t", "gh", "z")

_STANDARD_NAMES = {
    "eastward_wind": "u",
    "northward_wind": "v",
    "air_temperature": "t",
    "geopotential": "z",
    "geopotential_height": "gh",
}
_UNITS = {
    "u": {"m s**-1", "m/s", "m s-1"},
    "v": {"m s**-1", "m/s", "m s-1"},
    "t": {"K"},
    "z": {"m**2 s**-2", "m2 s-2", "m^2/s^2"},
    "gh": {"gpm", "m"},
}
_LEVEL_COORDS = {"isobaricInhPa": 1.0, "pressure_level": 1.0, "level": 1.0, "isobaricInPa": 0.01}
_TIME_DIMS = ("time", "step", "valid_time")
_HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"
_NETCDF3_MAGIC = b"CDF"
_SNIFF_BYTES = 4096  # ecCodes skips leading junk (e.g. WMO headers) before "GRIB"


@dataclass(frozen=True)
class Piece:
    """One variable from one file: ``data`` (time, level, y, x) in SI units, float64."""

    name: str
    valid_times: NDArray[np.datetime64]
    run_times: NDArray[np.datetime64]
    levels_hpa: FloatArray
    grid: HorizontalGrid
    data: FloatArray
    source: str


@dataclass(frozen=True)
class FileContents:
    """The wanted variables of one file, plus notes on what was chosen and why."""

    pieces: tuple[Piece, ...]
    found: tuple[str, ...]
    notes: tuple[str, ...]


@contextmanager
def _quiet() -> Iterator[None]:
    # cfgrib warns (xarray merge FutureWarnings) and logs a traceback for every corrupt message;
    # integrity is checked separately and reported as a typed error, so silence both here.
    log = logging.getLogger("cfgrib")
    previous = log.level
    log.setLevel(logging.CRITICAL)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            warnings.simplefilter("ignore", DeprecationWarning)
            yield
    finally:
        log.setLevel(previous)


def sniff(path: str) -> Literal["grib", "netcdf"]:
    """Say whether ``path`` is GRIB or NetCDF from its first bytes; refuse anything else."""
    try:
        with open(path, "rb") as f:
            head = f.read(_SNIFF_BYTES)
    except OSError as exc:
        raise GribDecodeError(f"cannot read {os.path.basename(path)}: {exc.strerror}") from exc
    if not head:
        raise GribDecodeError("empty file", extra={"reason": "empty"})
    if head.startswith(_HDF5_MAGIC) or head.startswith(_NETCDF3_MAGIC):
        return "netcdf"
    if b"GRIB" in head:
        return "grib"
    raise GribDecodeError(
        "not a GRIB or NetCDF file (no GRIB indicator in the first 4 KiB)",
        extra={"reason": "not_grib"},
    )


@dataclass(frozen=True)
class GribScan:
    """One pass over a GRIB file: the wanted messages by short name, and every name found."""

    messages: dict[str, list[bytes]]
    found: tuple[str, ...]
    count: int


def scan_grib(path: str) -> GribScan:
    """Walk every GRIB message of ``path`` with ecCodes, keeping u, v, t, gh, z on isobaric levels.

    This is also the integrity check: cfgrib silently skips a message it cannot read, so a
    truncated download would otherwise load as a smaller forecast. Extracting the wanted
    messages lets cfgrib index only them (it re-reads the keys of every message of a file each
    time it builds a dataset: about 3x the decode time on the 300-message GFS files).
    """
    count = 0
    messages: dict[str, list[bytes]] = {}
    found: set[str] = set()
    with open(path, "rb") as f:
        while True:
            try:
                gid = eccodes.codes_grib_new_from_file(f)
            except eccodes.GribInternalError as exc:
                # ecCodes' own text ("Memory allocation error", "End of resource") says
                # nothing to the user; it is kept as the exception's cause for the log
                raise GribDecodeError(
                    f"truncated or corrupt GRIB: message {count + 1} cannot be read",
                    extra={"reason": "truncated", "messages_read": count},
                ) from exc
            if gid is None:
                break
            try:
                if eccodes.codes_get(gid, "typeOfLevel") == "isobaricInhPa":
                    name = str(eccodes.codes_get(gid, "shortName"))
                    found.add(name)
                    if name in _GRIB_WANTED:
                        messages.setdefault(name, []).append(eccodes.codes_get_message(gid))
            finally:
                eccodes.codes_release(gid)
            count += 1
    if count == 0:
        raise GribDecodeError("no GRIB message in the file", extra={"reason": "not_grib"})
    return GribScan(messages, tuple(sorted(found)), count)


def _open_grib_variable(path: str) -> list[xr.Dataset]:
    # indexpath '' : never write a .idx beside a file (read-only or temporary directories).
    kwargs = {"indexpath": ""}
    try:
        return [xr.open_dataset(path, engine="cfgrib", backend_kwargs=kwargs, cache=False)]
    except cfgrib.dataset.DatasetBuildError:
        # one variable on several level sets or grids: let cfgrib split it
        return list(cfgrib.open_datasets(path, backend_kwargs=kwargs, cache=False))


def _decode_error(kind: str, exc: Exception) -> GribDecodeError:
    return GribDecodeError(f"cannot decode {kind}: {exc}", extra={"reason": "decode_failed"})


def _short_name(da: xr.DataArray, name: str) -> str | None:
    std = da.attrs.get("standard_name")
    if name in ("u", "v", "t", "z", "gh"):
        return str(name)
    if isinstance(std, str) and std in _STANDARD_NAMES:
        return _STANDARD_NAMES[std]
    return None


def _level_coord(da: xr.DataArray) -> tuple[str, float] | None:
    for c, scale in _LEVEL_COORDS.items():
        if c in da.coords:
            units = str(da[c].attrs.get("units", "hPa"))
            return c, (0.01 if units == "Pa" else scale)
    return None


def _latlon_order(lat: FloatArray, lon: FloatArray) -> tuple[bool, NDArray[np.intp], FloatArray]:
    """How to reorder a lat/lon grid: flip latitudes?, longitude permutation, new longitudes.

    Longitudes of any convention become strictly increasing from the grid's west edge (the
    end of the largest gap between columns), in [-180, 180) for that edge; a column repeated
    at +360 deg is dropped.
    """
    if lat.size > 1 and not (np.all(np.diff(lat) > 0) or np.all(np.diff(lat) < 0)):
        raise UnsupportedGridError("latitudes are not monotonic")
    flip = bool(lat.size > 1 and lat[1] < lat[0])
    mod = np.mod(lon, 360.0)
    _, first = np.unique(np.round(mod, 9), return_index=True)
    order = first[np.argsort(mod[first])]
    s = mod[order]
    gaps = np.append(np.diff(s), s[0] + 360.0 - s[-1])
    start = (int(np.argmax(gaps)) + 1) % s.size
    order = np.roll(order, -start)
    new = np.roll(s, -start)
    new = np.where(np.arange(new.size) > 0, np.where(new < new[0], new + 360.0, new), new)
    if new[0] >= 180.0:
        new = new - 360.0
    return flip, order, new


def _piece(
    da: xr.DataArray, name: str, path: str, ensemble: Ensemble, notes: list[str]
) -> Piece | None:
    level = _level_coord(da)
    if level is None:
        return None
    lcoord, lscale = level
    if lcoord not in da.dims:
        da = da.expand_dims(lcoord)
    if "number" in da.dims and da.sizes["number"] > 1:
        members = [int(n) for n in da["number"].values]
        if ensemble == "mean":
            da = da.mean("number", keep_attrs=True)
            notes.append(f"{name}: mean of {len(members)} ensemble members")
        else:
            ctrl = 0 if 0 in members else min(members)
            da = da.sel(number=ctrl)
            notes.append(f"{name}: control member (number={ctrl}) of {len(members)} members")
    grid_type = str(da.attrs.get("GRIB_gridType", "regular_ll"))
    if grid_type not in ("regular_ll", "regular_gg", "lambert"):
        raise UnsupportedGridError(
            f"grid type {grid_type!r} is not supported (regular_ll, regular_gg and lambert are)",
            extra={"grid_type": grid_type},
        )
    hdims = ("y", "x") if grid_type == "lambert" else ("latitude", "longitude")
    if not all(d in da.dims for d in hdims):
        raise UnsupportedGridError(f"{name}: horizontal dimensions {hdims} not found")
    tdims = [d for d in _TIME_DIMS if d in da.dims]
    other = set(da.dims) - set(tdims) - {lcoord, *hdims}
    if other:
        raise GribDecodeError(f"{name}: unexpected dimensions {sorted(map(str, other))}")
    da = da.transpose(*tdims, lcoord, *hdims)
    values = np.asarray(da.values, dtype=np.float64)
    nt = int(np.prod([da.sizes[d] for d in tdims])) if tdims else 1
    values = values.reshape(nt, *values.shape[len(tdims) :])
    # cfgrib (and recent CDS NetCDF) name valid_time; older CF files only have time.
    vcoord = "valid_time" if "valid_time" in da.coords else "time"
    if vcoord not in da.coords:
        raise GribDecodeError(f"{name}: no valid_time or time coordinate")
    valid = _broadcast_time(da, vcoord, tdims)
    run = _broadcast_time(da, "time", tdims) if "time" in da.coords else valid
    keep = ~np.all(np.isnan(values), axis=(1, 2, 3))  # empty (run, step) combinations
    values, valid, run = values[keep], valid[keep], run[keep]

    units = str(da.attrs.get("units", da.attrs.get("GRIB_units", "")))
    if units and units not in _UNITS[name]:
        raise GribDecodeError(f"{name}: unexpected units {units!r}", extra={"units": units})
    if name == "z":
        values = values / G0  # geopotential [m^2/s^2] -> geopotential height [m]
    levels = np.asarray(da[lcoord].values, dtype=np.float64).ravel() * lscale
    grid: HorizontalGrid
    if grid_type == "lambert":
        grid, flip_y, flip_x = lambert_grid(
            dict(da.attrs),
            np.asarray(da["latitude"].values, dtype=np.float64),
            np.asarray(da["longitude"].values, dtype=np.float64),
            path,
        )
        if flip_y:
            values = values[:, :, ::-1, :]
        if flip_x:
            values = values[:, :, :, ::-1]
    else:
        lat = np.asarray(da["latitude"].values, dtype=np.float64)
        lon = np.asarray(da["longitude"].values, dtype=np.float64)
        flip, order, new_lon = _latlon_order(lat, lon)
        if flip:
            lat, values = lat[::-1], values[:, :, ::-1, :]
        values = values[..., order]
        grid = LatLonGrid(lat=lat, lon=new_lon, periodic=False, grid_type=grid_type)
    return Piece(
        name="z" if name == "gh" else name,
        valid_times=valid,
        run_times=run,
        levels_hpa=levels,
        grid=grid,
        data=np.ascontiguousarray(values),
        source=os.path.basename(path),
    )


def _broadcast_time(da: xr.DataArray, coord: str, tdims: list[str]) -> NDArray[np.datetime64]:
    c = da[coord]
    missing = {d: da.sizes[d] for d in tdims if d not in c.dims}
    if missing:
        c = c.expand_dims(missing)
    return np.asarray(c.transpose(*tdims).values, dtype="datetime64[ns]").ravel()


def read_file(path: str, *, ensemble: Ensemble = "control") -> FileContents:
    """Decode the wanted variables (u, v, t, z/gh) on isobaric levels from one file.

    Raises ``GribDecodeError`` for unreadable input and ``UnsupportedGridError`` for grids we
    cannot interpolate; missing variables are left to the caller (they may be in another file).
    """
    try:
        return _read_file(path, ensemble)
    except WeatherError:
        raise
    except (KeyError, ValueError, IndexError, TypeError) as exc:
        # a file that decodes but whose structure we did not foresee: still the file's fault
        raise GribDecodeError(
            f"cannot interpret the file's contents: {exc!r}", extra={"reason": "decode_failed"}
        ) from exc


def _read_file(path: str, ensemble: Ensemble) -> FileContents:
    kind = sniff(path)
    notes: list[str] = []
    best: dict[str, Piece] = {}
    uv_relative = False
    if kind == "netcdf":
        try:
            engine = "h5netcdf" if _is_hdf5(path) else "scipy"
            with _quiet():
                ds = xr.open_dataset(path, engine=engine, cache=False)
        except Exception as exc:  # h5py/scipy raise many unrelated types on bad input
            raise _decode_error(kind, exc) from exc
        with ds:
            found = tuple(sorted(str(v) for v in ds.data_vars))
            _collect(ds, path, ensemble, notes, best)
    else:
        scan = scan_grib(path)
        found = scan.found
        with tempfile.TemporaryDirectory(prefix="aman-grib-") as tmp:
            for name, msgs in scan.messages.items():
                sub = os.path.join(tmp, f"{name}.grib")
                with open(sub, "wb") as f:
                    f.write(b"".join(msgs))
                try:
                    with _quiet():
                        datasets = _open_grib_variable(sub)
                except Exception as exc:  # cfgrib/ecCodes raise many types on bad input
                    raise _decode_error(kind, exc) from exc
                for ds in datasets:
                    with ds:
                        if name in ("u", "v") and name in ds.data_vars:
                            flag = ds[name].attrs.get("GRIB_uvRelativeToGrid", 0)
                            uv_relative = uv_relative or bool(flag)
                        _collect(ds, sub, ensemble, notes, best, source=path)
    # rotate grid-relative winds of projected grids once u and v are both known
    u, v = best.get("u"), best.get("v")
    one = u if v is None else v if u is None else None
    if one is not None and isinstance(one.grid, ProjectedGrid) and uv_relative:
        # the rotation needs both components: refuse rather than serve unrotated winds
        raise UnsupportedGridError(
            "grid-relative winds on a projected grid need u and v in the same file"
        )
    if u is not None and v is not None and isinstance(u.grid, ProjectedGrid) and uv_relative:
        if u.data.shape != v.data.shape:
            raise GribDecodeError("grid-relative u and v on different levels/times")
        ue, ve = grid_to_earth(u.grid, u.data, v.data)
        best["u"] = replace(u, data=np.ascontiguousarray(ue))
        best["v"] = replace(v, data=np.ascontiguousarray(ve))
        notes.append("u, v were relative to the grid axes: rotated to east/north")
    return FileContents(tuple(best[k] for k in WANTED if k in best), found, tuple(notes))


def _is_hdf5(path: str) -> bool:
    with open(path, "rb") as f:
        return f.read(len(_HDF5_MAGIC)) == _HDF5_MAGIC


def _collect(
    ds: xr.Dataset,
    path: str,
    ensemble: Ensemble,
    notes: list[str],
    best: dict[str, Piece],
    source: str | None = None,
) -> None:
    """Add the wanted variables of ``ds`` to ``best`` (the largest level set wins)."""
    with _quiet():
        for var, da in ds.data_vars.items():
            name = _short_name(da, str(var))
            if name is None:
                continue
            piece = _piece(da, name, path, ensemble, notes)
            if piece is None:
                continue
            if source is not None:
                piece = replace(piece, source=os.path.basename(source))
            old = best.get(piece.name)
            if old is None or piece.levels_hpa.size > old.levels_hpa.size:
                best[piece.name] = piece
