"""Weather benchmark (issue 3, acceptance 5).

- decode ``gfs.grb`` (308 GRIB2 messages, 2.5 deg global, 26 levels) into a WindField
  (target < 2 s);
- 100,000 random 4-D point queries in process (target < 50 ms), on the geopotential-height
  vertical coordinate (the default for this file) and on ISA pressure altitude;
- 10,000 points through HTTP: a real uvicorn server on localhost, ``POST /v1/weather/wind``
  with httpx, JSON both ways (target < 300 ms);
- peak resident memory of the process.

Timings are the median (and best) of several runs; the machine is shared, so they are noisy.
"""

from __future__ import annotations

import resource
import socket
import statistics
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

if __name__ == "__main__":
    # Run as a script, this folder is sys.path[0] and "weather" would be this very file:
    # put the project root there instead so the weather package is imported.
    sys.path[0] = str(Path(__file__).resolve().parents[1])

import weather

GFS = Path(__file__).resolve().parents[1] / "tests" / "data" / "weather" / "gfs.grb"


def _timed(fn: Callable[[], Any], repeat: int) -> tuple[float, float, Any]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out


def _points(field: weather.WindField, n: int, seed: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    lat = rng.uniform(-85.0, 85.0, n)
    lon = rng.uniform(-180.0, 180.0, n)
    alt = rng.uniform(0.0, 12500.0, n)  # [m] up to FL410
    t = field.times[0] + rng.uniform(-3600.0, 3600.0, n)
    return lat, lon, alt, t


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: KiB


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _http(n: int, repeat: int) -> tuple[float, float]:
    import httpx
    import uvicorn

    from app.main import create_app
    from app.settings import Role, Settings

    with tempfile.TemporaryDirectory() as tmp:
        settings = Settings(
            data_dir=Path(tmp), api_keys={"bench-key": Role.planner}, load_demo=False, job_workers=0
        )
        app = create_app(settings)
        port = _free_port()
        server = uvicorn.Server(
            uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", lifespan="on")
        )
        thread = threading.Thread(target=server.run, daemon=True)
        thread.start()
        try:
            while not server.started:
                time.sleep(0.05)
            headers = {"Authorization": "Bearer bench-key"}
            with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=60.0) as c:
                r = c.post(
                    "/v1/weather/grib",
                    files={"file": ("gfs.grb", GFS.read_bytes())},
                    headers=headers,
                )
                r.raise_for_status()
                grib_id = r.json()["id"]
                rng = np.random.default_rng(3)
                points = [
                    {"lat_deg": a, "lon_deg": b, "altitude_ft": z, "time": "2011-10-11T00:30:00Z"}
                    for a, b, z in zip(
                        rng.uniform(-85, 85, n).tolist(),
                        rng.uniform(-180, 180, n).tolist(),
                        rng.uniform(0, 41000, n).tolist(),
                        strict=True,
                    )
                ]
                body = {"grib_id": grib_id, "points": points}

                def call() -> None:
                    resp = c.post("/v1/weather/wind", json=body, headers=headers)
                    resp.raise_for_status()
                    assert len(resp.json()["points"]) == n

                call()  # warm-up (imports, first cache hit)
                median, best, _ = _timed(call, repeat)
        finally:
            server.should_exit = True
            thread.join(timeout=10)
    return median, best


def main() -> None:
    median, best, field = _timed(lambda: weather.load(GFS), 3)
    print(f"weather_decode_gfs_median: {median:.3f} s")
    print(f"weather_decode_gfs_best: {best:.3f} s")
    print(f"weather_field_nbytes: {field.nbytes / 1e6:.1f} MB")
    print(f"weather_peak_rss_after_decode: {_peak_mb():.0f} MB")

    n = 100_000
    pts = _points(field, n, seed=1)
    for label, f in (("geopotential", field), ("pressure", weather.load(GFS, vertical="pressure"))):
        f.wind(*pts)  # warm-up
        median, best, _ = _timed(lambda f=f: f.wind(*pts), 9)  # type: ignore[misc]
        print(f"weather_wind_100k_{label}_median: {median * 1e3:.1f} ms")
        print(f"weather_wind_100k_{label}_best: {best * 1e3:.1f} ms")
    median, best, _ = _timed(lambda: field.sample(*pts), 9)
    print(f"weather_sample_uvT_100k_geopotential_median: {median * 1e3:.1f} ms")

    median, best = _http(10_000, 7)
    print(f"weather_http_wind_10k_median: {median * 1e3:.1f} ms")
    print(f"weather_http_wind_10k_best: {best * 1e3:.1f} ms")
    print(f"weather_peak_rss: {_peak_mb():.0f} MB")


if __name__ == "__main__":
    main()
