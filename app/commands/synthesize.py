"""``aman synthesize FILE.json``: print the command table of a synthesis like the paper's
Table 2 (Erzberger & Pecsvaradi 1972). FILE holds a ``POST /v1/trajectories/synthesize`` body;
``aman synthesize --example`` runs the paper's worked example."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from app.schemas.trajectories import EXAMPLE, SynthesisIn, SynthesisOut
from planner.synthesis import synthesize
from planner.units import FT_S, KT

_FT_S_PER_KT = KT / FT_S  # kt -> ft/s


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``synthesize`` subcommand."""
    p = sub.add_parser("synthesize", help="Erzberger 4-D trajectory synthesis (Table 2 output)")
    p.add_argument("file", nargs="?", help="request JSON (as POST /v1/trajectories/synthesize)")
    p.add_argument("--example", action="store_true", help="run the paper's worked example")
    p.add_argument(
        "--speed-unit",
        choices=["kt", "ft/s"],
        default="ft/s",
        help="unit of speeds and accelerations in the table (the paper prints ft/s)",
    )
    p.add_argument("--json", action="store_true", help="print the API response instead")
    p.set_defaults(func=_run)


def table(out: SynthesisOut, speed_unit: str = "ft/s") -> str:
    """The command table as text, columns as in the paper's Table 2."""
    f = _FT_S_PER_KT if speed_unit == "ft/s" else 1.0
    su = speed_unit
    lines = [
        f"{'#':>3} {'t s':>7} {'x ft':>9} {'y ft':>9} {'h ft':>7} {'psi deg':>8} "
        f"{'Vg ' + su:>9} {'Va ' + su:>9} {'dVa/dt':>7} {'R ft':>11} {'gamma':>6}"
    ]
    for i, c in enumerate(out.commands, 1):
        turn = "straight" if c.turn_radius_ft is None else f"{c.turn_radius_ft:.0f} {c.turn[0]}"  # type: ignore[index]
        lines.append(
            f"{i:>3} {c.t_s:7.1f} {c.x_ft:9.1f} {c.y_ft:9.1f} {c.altitude_ft:7.1f} "
            f"{c.heading_deg:8.1f} {c.groundspeed_kt * f:9.1f} {c.airspeed_kt * f:9.1f} "
            f"{c.accel_kt_s * f:7.2f} {turn:>11} {c.fpa_deg:6.1f}"
        )
    for w in out.time_windows:
        lines.append(
            f"Tmin/Tmax to waypoint {w.waypoint_index} = {w.t_min_s:.1f}/{w.t_max_s:.1f} s "
            f"(given the previous times {w.t_min_given_previous_s:.1f}/"
            f"{w.t_max_given_previous_s:.1f} s; assigned {w.t_assigned_s:.1f} s, "
            f"achieved {w.t_achieved_s:.2f} s)"
        )
    lines.append("feasible" if out.feasible else "NOT feasible")
    for d in out.diagnostics:
        lines.append(f"  waypoint {d.waypoint_index}: {d.message}")
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    if args.example:
        body = EXAMPLE
    elif args.file:
        body = json.loads(Path(args.file).read_text(encoding="utf-8"))
    else:
        print("aman synthesize: give FILE.json or --example", file=sys.stderr)
        return 2
    req = SynthesisIn.model_validate(body)
    kwargs = req.to_domain()
    out = SynthesisOut.from_domain(synthesize(**kwargs), kwargs["frame"])
    print(out.model_dump_json(indent=2) if args.json else table(out, args.speed_unit))
    return 0 if out.feasible else 1
