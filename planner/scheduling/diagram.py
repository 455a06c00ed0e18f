"""Time-distance diagram of a schedule (Erzberger & Pecsvaradi 1972, last section; their Ref. 5).

Distance to touchdown against time, one line per flight: feeder fix -> gate -> threshold at
the scheduled times, with holding / path stretching drawn as a horizontal segment at the feeder
fix; each flight's blocked interval (the time the follower must keep clear, from the gate
spacing at the gate to the wake separation at the threshold) is shaded. Intersecting shaded
bands would be a conflict, which the blocking scheduler removes.

Rendered with matplotlib's Agg canvas (no display, thread-safe per figure object).
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from planner.units import NM


@dataclass(frozen=True)
class DiagramFlight:
    """One line of the diagram (SI).

    Attributes:
        callsign: label.
        t_feeder: time leaving the feeder fix after absorbing delay [s] (any time origin).
        absorbed: holding + path-stretch delay taken at the feeder fix [s].
        t_gate: scheduled gate time [s].
        t_runway: scheduled touchdown time [s].
        feeder_distance: feeder fix distance to touchdown [m].
        gate_distance: gate distance to touchdown [m].
        block_gate: blocked interval behind the flight at the gate [s].
        block_runway: blocked interval behind the flight at the threshold [s].
        frozen: drawn solid when frozen, dashed otherwise.
    """

    callsign: str
    t_feeder: float
    absorbed: float
    t_gate: float
    t_runway: float
    feeder_distance: float
    gate_distance: float
    block_gate: float
    block_runway: float
    frozen: bool = False


def render(
    flights: Sequence[DiagramFlight], *, fmt: str = "svg", title: str = "", t0: float = 0.0
) -> bytes:
    """Draw the time-distance diagram and return the encoded image.

    Args:
        flights: one entry per flight.
        fmt: ``"svg"`` or ``"png"``.
        title: figure title.
        t0: time origin subtracted from every time [s]; the axis is in minutes after it.

    Returns:
        The SVG (UTF-8) or PNG bytes. Every flight's line carries the SVG id
        ``flight-<callsign>``.
    """
    if fmt not in ("svg", "png"):
        raise ValueError(f"unsupported format {fmt!r}")
    # imported here: matplotlib is a tenth of the service's start-up imports, and only this
    # drawing needs it
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 6), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for k, f in enumerate(flights):
        colour = f"C{k % 10}"
        t_hold0 = f.t_feeder - f.absorbed
        t = (np.array([t_hold0, f.t_feeder, f.t_gate, f.t_runway]) - t0) / 60.0
        d = np.array([f.feeder_distance, f.feeder_distance, f.gate_distance, 0.0]) / NM
        (line,) = ax.plot(t, d, color=colour, linewidth=1.4, linestyle="-" if f.frozen else "--")
        line.set_gid(f"flight-{f.callsign}")
        # blocked interval on the shared path: linear from the gate spacing to the wake minimum
        tb = (np.array([f.t_gate, f.t_runway]) - t0) / 60.0
        db = np.array([f.gate_distance, 0.0]) / NM
        te = tb + np.array([f.block_gate, f.block_runway]) / 60.0
        ax.fill(
            np.concatenate([tb, te[::-1]]),
            np.concatenate([db, db[::-1]]),
            color=colour,
            alpha=0.25,
            linewidth=0,
        )
        ax.annotate(f.callsign, (t[0], d[0]), fontsize=7, xytext=(2, 3), textcoords="offset points")
    ax.set_xlabel("time [min]" + (" after the first feeder-fix time" if flights else ""))
    ax.set_ylabel("distance to touchdown [NM]")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.set_title(title or "Time-distance diagram")
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt)
    return buf.getvalue()


def diagram_flights(
    callsigns: Sequence[str],
    sta_gate: np.ndarray[tuple[int], np.dtype[np.float64]],
    sta_runway: np.ndarray[tuple[int], np.dtype[np.float64]],
    eta_feeder: np.ndarray[tuple[int], np.dtype[np.float64]],
    absorbed: np.ndarray[tuple[int], np.dtype[np.float64]],
    feeder_distance: np.ndarray[tuple[int], np.dtype[np.float64]],
    gate_distance: np.ndarray[tuple[int], np.dtype[np.float64]],
    runway: np.ndarray[tuple[int], np.dtype[np.int64]],
    runway_separation: np.ndarray[tuple[int, int], np.dtype[np.float64]],
    gate_separation: np.ndarray[tuple[int, int], np.dtype[np.float64]],
    frozen: np.ndarray[tuple[int], np.dtype[np.bool_]] | None = None,
) -> list[DiagramFlight]:
    """Diagram entries from schedule arrays; the blocked interval is the spacing to the follower.

    Times [s], distances [m], separations [s] (row = leader). The last flight on a runway
    blocks the largest spacing it would need to any follower.
    """
    n = len(callsigns)
    out: list[DiagramFlight] = []
    for i in range(n):
        same = np.flatnonzero((runway == runway[i]) & (sta_runway > sta_runway[i]))
        if same.size:
            nxt = int(same[np.argmin(sta_runway[same])])
            bg, br = float(gate_separation[i, nxt]), float(runway_separation[i, nxt])
        else:
            bg = float(np.max(gate_separation[i], initial=0.0))
            br = float(np.max(runway_separation[i], initial=0.0))
        out.append(
            DiagramFlight(
                callsign=str(callsigns[i]),
                t_feeder=float(eta_feeder[i] + absorbed[i]),
                absorbed=float(absorbed[i]),
                t_gate=float(sta_gate[i]),
                t_runway=float(sta_runway[i]),
                feeder_distance=float(feeder_distance[i]),
                gate_distance=float(gate_distance[i]),
                block_gate=bg,
                block_runway=br,
                frozen=bool(frozen[i]) if frozen is not None else False,
            )
        )
    return out
