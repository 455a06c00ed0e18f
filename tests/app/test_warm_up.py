"""The compiled kernels are made before the service answers (app/startup.py): after the
warm-up, wind queries — on the express lane and on the general path, small and large, and a
forecast's point series — compile nothing more.

In a process of its own, where nothing was compiled before: numba's dispatchers list what
they compiled in this process (from its cache or anew), so what a query adds after the
warm-up is what a first query would have compiled on the event loop.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

SCRIPT = r"""
import json, sys
from pathlib import Path
import numpy as np
from fastapi.testclient import TestClient
from app.main import create_app
from app.schemas import wind_json
from tests.conftest import make_settings
from weather import kernel

def compiled():
    found = {}
    for module in (kernel, wind_json):
        for name, f in vars(module).items():
            if hasattr(f, "signatures") and hasattr(f, "py_func"):
                found[f"{module.__name__}.{name}"] = len(f.signatures)
    return found

tmp = Path(sys.argv[1])
nc = Path(sys.argv[2])
with TestClient(create_app(make_settings(tmp))) as c:
    after_warm_up = compiled()
    r = c.post("/v1/weather/grib", files={"file": (nc.name, nc.read_bytes())},
               headers={"Authorization": "Bearer planner-key"})
    gid = r.json()["id"]
    point = {"lat_deg": 57.66, "lon_deg": 12.28, "altitude_ft": 10000,
             "time": "2019-04-10T08:30:00Z"}
    viewer = {"Authorization": "Bearer viewer-key"}
    codes = []
    for doc, headers in [
        ({"grib_id": gid, "points": [point] * 3}, viewer),  # the express lane
        ({"grib_id": gid, "points": [point] * 3}, {}),  # no key: read, then 401
        ({"points": [point] * 3}, viewer),  # no id: the general path, in the thread pool
        ({"grib_id": gid, "points": [point] * 400}, viewer),  # large: decoded off the loop
    ]:
        codes.append(c.post("/v1/weather/wind", json=doc, headers=headers).status_code)
    field = c.app.state.aman.caches["weather.fields"].get(r.json()["sha256"])
    series = field.at_points(np.array([57.66]), np.array([12.28]), np.array([3000.0]))
    series.sample(np.array([1554885000.0]))
    print(json.dumps({"codes": codes, "after_warm_up": after_warm_up,
                      "after_queries": compiled()}))
"""


def test_queries_compile_nothing_after_the_warm_up(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[2]
    nc = root / "tests" / "data" / "weather" / "esgg_weather_190410.nc"
    run = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(tmp_path), str(nc)],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["codes"] == [200, 401, 200, 200]
    warm, after = out["after_warm_up"], out["after_queries"]
    assert warm["weather.kernel.sample_points"] >= 1
    assert warm["app.schemas.wind_json._scan"] >= 1 and warm["app.schemas.wind_json._rows"] >= 1
    assert after == warm
