"""``aman weather info FILE [FILE ...] [--ensemble control|mean] [--json]``.

Prints what a forecast holds (variables, pressure levels, valid times, grid, bounding box,
vertical coordinate and decoding notes), exactly as ``POST /v1/weather/grib`` would store it.
Several files are read as one forecast (split by step, run or variable). Exit status 2 and the
reason on standard error for a file that is refused.
"""

from __future__ import annotations

import argparse
import json
import sys

import weather
from app.schemas.weather import meta_to_json


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``weather`` subcommand."""
    p = sub.add_parser("weather", help="inspect GRIB/NetCDF forecasts")
    wsub = p.add_subparsers(dest="weather_command", required=True)
    i = wsub.add_parser("info", help="print what a forecast file holds")
    i.add_argument("files", nargs="+", metavar="FILE", help="GRIB1, GRIB2 or NetCDF file(s)")
    i.add_argument("--ensemble", choices=["control", "mean"], default="control")
    i.add_argument("--json", action="store_true", help="print the metadata as JSON")
    i.set_defaults(func=_info)


def _info(args: argparse.Namespace) -> int:
    try:
        field = weather.load(args.files, ensemble=args.ensemble)
    except weather.WeatherError as exc:
        print(f"refused: {exc.message}", file=sys.stderr)
        return 2
    meta = meta_to_json(field.metadata)
    if args.json:
        print(json.dumps(meta, indent=2))
        return 0
    box = meta["bbox"]
    times = meta["valid_times"]
    levels = meta["pressure_levels_hpa"]
    lines = [
        f"files:      {', '.join(meta['sources'])}",
        f"variables:  {', '.join(meta['variables'])}",
        f"levels:     {len(levels)} ({', '.join(f'{x:g}' for x in levels)} hPa)",
        f"times:      {len(times)} ({times[0]} .. {times[-1]})",
        f"grid:       {meta['grid_type']} {meta['grid_shape'][0]} x {meta['grid_shape'][1]}",
        f"bbox:       lat {box['lat_min_deg']:g} .. {box['lat_max_deg']:g} deg, "
        f"lon {box['lon_min_deg']:g} .. {box['lon_max_deg']:g} deg",
        f"vertical:   {meta['vertical_coordinate']}",
        f"memory:     {field.nbytes / 1e6:.1f} MB decoded",
    ]
    lines += [f"note:       {n}" for n in meta["notes"]]
    print("\n".join(lines))
    return 0
