"""Fly-around benchmark (issue 8, acceptance 5): a 200 km x 200 km safety map on a 2 km grid
with 5 no-go areas (convex and concave, static); time to generate (§5.2 tangents and the
visibility-graph safety net), rectify and measure all routes. Prints ``name: value unit``
lines.

The map is given explicitly (``map_bounds``) as the 200 km x 200 km square of Grevtsov's
Fig. 7 setting: the default extent (end points and areas plus a margin beyond the corridor)
would be 244 km x 162 km here, which is not the size the acceptance names."""

from __future__ import annotations

import math
import statistics
import time

import numpy as np
import shapely

from planner.flyaround import Area, FlyAroundParams, plan_local

KM = 1000.0


def _areas() -> list[Area]:
    # Fixed layout (ours): five areas across the 200 km square between origin and destination.
    rng = np.random.default_rng(8)
    out = []
    centres = [(50, 100), (90, 60), (100, 135), (140, 95), (165, 150)]
    for k, (cx, cy) in enumerate(centres):
        n = 7
        if k % 2 == 0:
            a = np.sort(rng.uniform(0, 2 * math.pi, n))
            r = rng.uniform(10, 18)
            g = shapely.MultiPoint(np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]))
            geom = g.convex_hull
        else:
            i = np.arange(2 * n)
            r = np.where(i % 2 == 0, 16.0, 8.0)
            a = i * math.pi / n
            geom = shapely.Polygon(np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]))
        out.append(Area(shapely.affinity.scale(geom, KM, KM, origin=(0, 0)), name=str(k)))
    return out


def main() -> None:
    params = FlyAroundParams(
        safety_distance=10 * KM, corridor_width=6 * KM, grid_step=2 * KM, speed=230.0
    )
    origin = np.array([0.0, 100 * KM])
    dest = np.array([200 * KM, 100 * KM])
    areas = _areas()
    square = (0.0, 0.0, 200 * KM, 200 * KM)
    plan = plan_local(origin, dest, areas, params, map_bounds=square)  # warm-up (imports, caches)
    runs = []
    cpu = []
    for _ in range(7):
        t0, c0 = time.perf_counter(), time.process_time()
        plan = plan_local(origin, dest, areas, params, map_bounds=square)
        runs.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    xmin, ymin, xmax, ymax = plan.bounds
    nodes = (round((xmax - xmin) / params.grid_step) + 1) * (
        round((ymax - ymin) / params.grid_step) + 1
    )
    # The map as finally used: it stays 200 km x 200 km unless a route had to leave it (§5.1).
    print(f"flyaround_map_size: {(xmax - xmin) / KM:.0f} x {(ymax - ymin) / KM:.0f} km")
    print(f"flyaround_map_nodes: {nodes} nodes")
    print(f"flyaround_areas: {len(areas)} areas")
    print(f"flyaround_routes: {len(plan.routes)} routes")
    print(f"flyaround_expansions: {plan.expansions} expansions")
    print(f"flyaround_all_routes_median: {statistics.median(runs) * 1e3:.1f} ms")
    print(f"flyaround_all_routes_max: {max(runs) * 1e3:.1f} ms")
    # CPU time of this process: the wall figures include waiting for a busy machine.
    print(f"flyaround_all_routes_cpu_median: {statistics.median(cpu) * 1e3:.1f} ms")
    methods = ",".join(r.method for r in plan.routes)
    print(f"flyaround_route_methods: {methods}")
    best = plan.routes[plan.chosen_index] if plan.chosen_index is not None else None
    if best is not None:
        print(f"flyaround_best_length: {best.length / KM:.1f} km")
        print(f"flyaround_best_min_clearance: {best.min_clearance / KM:.2f} km")


if __name__ == "__main__":
    main()
