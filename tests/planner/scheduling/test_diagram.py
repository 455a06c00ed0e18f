import io
import xml.etree.ElementTree as ET

import matplotlib.image as mpimg
import numpy as np

from planner.scheduling.diagram import diagram_flights, render
from planner.scheduling.live import reschedule
from planner.scheduling.separation import SeparationRules
from tests.planner.scheduling.test_blocking import T0, random_flights


def make_entries(n=7):
    flights = random_flights(np.random.default_rng(5), n)
    sched = reschedule(flights, SeparationRules(), now=T0)
    r = sched.result
    from planner.scheduling.live import to_arrivals

    a = to_arrivals(flights, SeparationRules())
    return diagram_flights(
        [f.callsign for f in flights],
        r.sta_gate,
        r.sta_runway,
        a.eta_feeder,
        r.path_stretch + r.holding,
        np.array([f.feeder_distance for f in flights]),
        np.array([f.gate_distance for f in flights]),
        r.runway,
        a.runway_separation,
        a.gate_separation,
        r.frozen,
    )


def test_svg_is_valid_with_one_line_per_flight():
    entries = make_entries(7)
    svg = render(entries, fmt="svg", t0=T0)
    root = ET.fromstring(svg)  # raises on invalid XML
    ids = [el.get("id") for el in root.iter() if (el.get("id") or "").startswith("flight-")]
    assert sorted(ids) == sorted(f"flight-{e.callsign}" for e in entries)


def test_png_decodes():
    png = render(make_entries(4), fmt="png", t0=T0)
    img = mpimg.imread(io.BytesIO(png), format="png")
    assert img.shape[0] == 600 and img.shape[1] == 1000
