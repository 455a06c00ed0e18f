"""Projected (Lambert conformal) GRIB grids: the PROJ definition from the GRIB keys, the grid's
x/y axes, and the rotation of grid-relative winds to east/north components.

The Lambert grid is rebuilt from its projection parameters (``LaD``, ``LoV``, ``Latin1/2``,
``Dx``/``Dy``, first grid point, earth shape) with pyproj and checked against the node
coordinates ecCodes computed; a mismatch is refused rather than silently mis-located.
"""

from __future__ import annotations

from typing import Any

import eccodes
import numpy as np
from numpy.typing import NDArray
from pyproj import CRS, Proj, Transformer

from weather.errors import ProjectionError
from weather.grid import FloatArray, ProjectedGrid

MAX_NODE_ERROR_DEG = 0.01  # [deg] allowed gap between our projected nodes and ecCodes' ones

# GRIB2 code table 3.2 (shape of the earth) -> PROJ earth parameters, for the shapes that need
# no extra keys. 6371229 m is the sphere NCEP models use.
_EARTH_SHAPES = {0: "+R=6367470", 4: "+ellps=GRS80", 5: "+ellps=WGS84", 6: "+R=6371229"}


def _earth(path: str) -> str:
    """PROJ earth parameters of the first message of a GRIB file."""
    with open(path, "rb") as f:
        gid = eccodes.codes_grib_new_from_file(f)
        if gid is None:
            raise ProjectionError(f"{path}: no GRIB message to read the earth shape from")
        try:
            if eccodes.codes_get(gid, "edition") == 1:
                # GRIB1 Lambert grids: earth flag bit 7 of the resolution flags (0 = sphere
                # of radius 6367470 m, WMO manual table 7).
                oblate = eccodes.codes_get(gid, "earthIsOblate")
                return "+ellps=WGS84" if oblate else "+R=6367470"
            shape = int(eccodes.codes_get(gid, "shapeOfTheEarth"))
            if shape == 1:
                radius = eccodes.codes_get(gid, "radius")
                return f"+R={float(radius)}"
        finally:
            eccodes.codes_release(gid)
    if shape not in _EARTH_SHAPES:
        raise ProjectionError(f"unsupported GRIB shapeOfTheEarth {shape} for a Lambert grid")
    return _EARTH_SHAPES[shape]


def lambert_grid(
    attrs: dict[str, Any], lat2d: FloatArray, lon2d: FloatArray, path: str
) -> tuple[ProjectedGrid, bool, bool]:
    """Build the projected grid of a cfgrib Lambert-conformal variable.

    ``attrs`` are the variable's cfgrib attributes (``GRIB_*`` keys), ``lat2d``/``lon2d`` the
    node coordinates [deg] ecCodes computed (y, x order as stored). Returns the grid (axes
    increasing) and whether the data must be flipped along y and along x to match it.
    """
    try:
        lat_1 = float(attrs["GRIB_Latin1InDegrees"])
        lat_2 = float(attrs["GRIB_Latin2InDegrees"])
        lat_0 = float(attrs["GRIB_LaDInDegrees"])
        lon_0 = float(attrs["GRIB_LoVInDegrees"])
        dx = float(attrs["GRIB_DxInMetres"])
        dy = float(attrs["GRIB_DyInMetres"])
        lat_first = float(attrs["GRIB_latitudeOfFirstGridPointInDegrees"])
        lon_first = float(attrs["GRIB_longitudeOfFirstGridPointInDegrees"])
        i_negative = bool(attrs.get("GRIB_iScansNegatively", 0))
        j_positive = bool(attrs.get("GRIB_jScansPositively", 1))
    except KeyError as exc:
        raise ProjectionError(f"Lambert grid without its projection key {exc}") from exc
    crs = (
        f"+proj=lcc +lat_1={lat_1} +lat_2={lat_2} +lat_0={lat_0} +lon_0={lon_0} "
        f"{_earth(path)} +units=m +no_defs"
    )
    fwd = Transformer.from_crs(CRS.from_epsg(4326), CRS.from_proj4(crs), always_xy=True)
    x0, y0 = fwd.transform(lon_first, lat_first)
    ny, nx = lat2d.shape
    x = x0 + dx * np.arange(nx) * (-1.0 if i_negative else 1.0)
    y = y0 + dy * np.arange(ny) * (1.0 if j_positive else -1.0)
    # Check the rebuilt nodes against ecCodes' own coordinates before trusting them.
    xx, yy = np.meshgrid(x, y)
    lon_chk, lat_chk = fwd.transform(xx, yy, direction="INVERSE")
    dlon = np.abs((np.asarray(lon_chk) - lon2d + 180.0) % 360.0 - 180.0)
    err = float(max(np.max(np.abs(np.asarray(lat_chk) - lat2d)), np.max(dlon)))
    if not err < MAX_NODE_ERROR_DEG:
        raise ProjectionError(
            f"Lambert projection parameters do not reproduce the grid (max error {err:.3g} deg)",
            extra={"max_error_deg": err},
        )
    flip_x, flip_y = bool(x[-1] < x[0]), bool(y[-1] < y[0])
    lat_s = lat2d[::-1] if flip_y else lat2d
    lon_s = lon2d[::-1] if flip_y else lon2d
    if flip_x:
        lat_s, lon_s = lat_s[:, ::-1], lon_s[:, ::-1]
    grid = ProjectedGrid(
        x=np.sort(x),
        y=np.sort(y),
        crs=crs,
        lat2d=np.ascontiguousarray(lat_s, dtype=np.float64),
        lon2d=np.ascontiguousarray((lon_s + 180.0) % 360.0 - 180.0, dtype=np.float64),
    )
    return grid, flip_y, flip_x


def grid_to_earth(
    grid: ProjectedGrid, u: NDArray[np.float64], v: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rotate grid-relative wind components [m/s] (..., y, x) to east/north components.

    The angle at each node is pyproj's meridian convergence (the angle from true north to the
    grid's +y axis; for a Lambert cone it is n (lon - LoV), n the cone constant):
    u_e = cos(a) u + sin(a) v, v_e = -sin(a) u + cos(a) v.
    """
    factors = Proj(grid.crs).get_factors(grid.lon2d, grid.lat2d)
    a = np.radians(np.asarray(factors.meridian_convergence, dtype=np.float64))
    cos_a, sin_a = np.cos(a), np.sin(a)
    return cos_a * u + sin_a * v, -sin_a * u + cos_a * v
