"""Write small synthetic GRIB2 files with ecCodes for the weather tests.

Fields are given as functions of (lat, lon, level index, valid time); values are packed as
64-bit IEEE floats so that what is read back is exactly what was computed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from datetime import datetime, timedelta
from pathlib import Path

import eccodes
import numpy as np
from numpy.typing import NDArray

Field = Callable[[NDArray[np.float64], NDArray[np.float64], int, datetime], NDArray[np.float64]]


def write_grib2(
    path: Path,
    *,
    lats: NDArray[np.float64] | None = None,
    lons: NDArray[np.float64],
    levels_hpa: Sequence[float],
    run: datetime,
    steps_h: Sequence[int],
    fields: dict[str, Field],
    members: Sequence[int] | None = None,
    member_offset: Callable[[int], float] = lambda n: 0.0,
    gaussian_n: int | None = None,
) -> NDArray[np.float64]:
    """Write one message per (member, step, field, level); return the grid latitudes used.

    ``lats`` run in the order they are stored (north-to-south when decreasing); ``lons`` are
    equally spaced and written as given (ecCodes stores them modulo 360). ``gaussian_n``:
    write a regular Gaussian grid with N parallels per hemisphere instead (``lats`` ignored,
    ``lons`` must have 4N points from 0). ``member_offset(n)`` is added to every value of
    ensemble member ``n``.
    """
    sample = "regular_gg_pl_grib2" if gaussian_n else "regular_ll_pl_grib2"
    out_lats: NDArray[np.float64] = np.asarray(lats if lats is not None else [], dtype=float)
    with open(path, "wb") as f:
        for number in members if members is not None else [None]:
            for step in steps_h:
                valid = run + timedelta(hours=step)
                for name, fn in fields.items():
                    for k, level in enumerate(levels_hpa):
                        gid = eccodes.codes_grib_new_from_samples(sample)
                        try:
                            if gaussian_n:
                                _gaussian(gid, gaussian_n, lons)
                                distinct = eccodes.codes_get_array(gid, "distinctLatitudes")
                                out_lats = np.sort(distinct)[::-1]  # stored north to south
                            else:
                                assert lats is not None
                                _regular(gid, lats, lons)
                            eccodes.codes_set(gid, "dataDate", int(run.strftime("%Y%m%d")))
                            eccodes.codes_set(gid, "dataTime", int(run.strftime("%H%M")))
                            eccodes.codes_set(gid, "stepUnits", 1)
                            eccodes.codes_set(gid, "forecastTime", int(step))
                            if number is not None:
                                eccodes.codes_set(gid, "productDefinitionTemplateNumber", 1)
                                eccodes.codes_set(gid, "typeOfEnsembleForecast", 3)
                                eccodes.codes_set(gid, "perturbationNumber", int(number))
                                n_members = len(members or [])
                                eccodes.codes_set(gid, "numberOfForecastsInEnsemble", n_members)
                            eccodes.codes_set(gid, "typeOfLevel", "isobaricInhPa")
                            eccodes.codes_set(gid, "level", int(level))
                            eccodes.codes_set(gid, "shortName", name)
                            lat2d, lon2d = np.meshgrid(out_lats, lons, indexing="ij")
                            values = fn(lat2d, lon2d, k, valid)
                            if number is not None:
                                values = values + member_offset(int(number))
                            eccodes.codes_set(gid, "packingType", "grid_ieee")
                            eccodes.codes_set(gid, "precision", 2)  # 64-bit
                            eccodes.codes_set_values(gid, np.ascontiguousarray(values).ravel())
                            eccodes.codes_write(gid, f)
                        finally:
                            eccodes.codes_release(gid)
    return out_lats


def _regular(gid: int, lats: NDArray[np.float64], lons: NDArray[np.float64]) -> None:
    eccodes.codes_set(gid, "Ni", len(lons))
    eccodes.codes_set(gid, "Nj", len(lats))
    eccodes.codes_set(gid, "jScansPositively", int(lats[1] > lats[0]))
    eccodes.codes_set(gid, "latitudeOfFirstGridPointInDegrees", float(lats[0]))
    eccodes.codes_set(gid, "latitudeOfLastGridPointInDegrees", float(lats[-1]))
    eccodes.codes_set(gid, "longitudeOfFirstGridPointInDegrees", float(lons[0]) % 360.0)
    eccodes.codes_set(gid, "longitudeOfLastGridPointInDegrees", float(lons[-1]) % 360.0)
    eccodes.codes_set(gid, "iDirectionIncrementInDegrees", float(abs(lons[1] - lons[0])))
    eccodes.codes_set(gid, "jDirectionIncrementInDegrees", float(abs(lats[1] - lats[0])))


def _gaussian(gid: int, n: int, lons: NDArray[np.float64]) -> None:
    eccodes.codes_set(gid, "N", n)
    eccodes.codes_set(gid, "Ni", 4 * n)
    eccodes.codes_set(gid, "Nj", 2 * n)
    eccodes.codes_set(gid, "iDirectionIncrementInDegrees", 90.0 / n)
    eccodes.codes_set(gid, "longitudeOfFirstGridPointInDegrees", 0.0)
    eccodes.codes_set(gid, "longitudeOfLastGridPointInDegrees", 360.0 - 90.0 / n)
    # Gaussian latitudes: arcsin of the roots of the Legendre polynomial P_2N.
    lat = np.degrees(np.arcsin(np.polynomial.legendre.leggauss(2 * n)[0]))
    eccodes.codes_set(gid, "latitudeOfFirstGridPointInDegrees", float(lat[-1]))
    eccodes.codes_set(gid, "latitudeOfLastGridPointInDegrees", float(lat[0]))
    eccodes.codes_set_values(gid, np.zeros(8 * n * n))
    assert len(lons) == 4 * n
