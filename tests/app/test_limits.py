"""Every request list and integer is bounded, every JSON body too; an oversized request is
refused at once while the server keeps answering others (issue 11, acceptance 2)."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import orjson
import pytest
from fastapi.routing import APIRoute
from fastapi.testclient import TestClient
from pydantic import BaseModel

from app.main import create_app
from app.routes import ROUTER_MODULES
from app.routing import AmanRoute, json_path_at, too_deep
from app.schemas.limits import MAX_JSON_DEPTH, MAX_PATHS, PATH_LIBRARY_BODY_BYTES
from tests.app.server import Server

PLANNER = {"Authorization": "Bearer planner-key"}


def _request_schemas() -> tuple[dict[str, Any], set[str]]:
    """The OpenAPI components and the names reachable from a request body or parameter."""
    doc = create_app().openapi()
    comps: dict[str, Any] = doc["components"]["schemas"]
    todo: list[Any] = []
    for item in doc["paths"].values():
        for op in item.values():
            for content in (op.get("requestBody") or {}).get("content", {}).values():
                todo.append(content["schema"])
    seen: set[str] = set()
    while todo:
        node = todo.pop()
        if isinstance(node, dict):
            ref = node.get("$ref")
            if ref:
                name = ref.rsplit("/", 1)[-1]
                if name not in seen:
                    seen.add(name)
                    todo.append(comps[name])
            todo.extend(node.values())
        elif isinstance(node, list):
            todo.extend(node)
    return comps, seen


def _walk(node: Any, path: str) -> Iterator[tuple[str, dict[str, Any]]]:
    if isinstance(node, dict):
        yield path, node
        for k, v in node.items():
            yield from _walk(v, f"{path}.{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _walk(v, f"{path}[{i}]")


def test_every_list_and_integer_of_every_request_schema_is_bounded() -> None:
    comps, names = _request_schemas()
    assert {"PathLibraryIn", "FlightPut", "SurveillanceIn", "WindQuery", "SolveIn"} <= names
    unbounded = []
    for name in sorted(names):
        for where, node in _walk(comps[name], name):
            if node.get("type") == "array" and "maxItems" not in node and "prefixItems" not in node:
                unbounded.append(where)
            if node.get("type") == "integer" and "maximum" not in node:
                unbounded.append(where)
            if node.get("type") == "string" and not (
                "maxLength" in node
                or "pattern" in node
                or "enum" in node
                or "format" in node
                or "const" in node
            ):
                unbounded.append(where)
    assert unbounded == []


def test_every_json_operation_is_an_aman_route_with_a_model_body_and_a_byte_limit() -> None:
    import importlib

    checked = 0
    for name in ROUTER_MODULES:
        module: Any = importlib.import_module(f"app.routes.{name}")
        for route in module.router.routes:
            if not isinstance(route, APIRoute):
                continue
            assert isinstance(route, AmanRoute), route.path
            field = route.body_field
            if field is None or field.field_info.__class__.__name__ == "File":
                continue
            if route.body_field and "multipart" in str(route.openapi_extra or ""):
                continue
            annotation = field.field_info.annotation
            if isinstance(annotation, type) and issubclass(annotation, BaseModel):
                assert route.max_body_bytes is not None, route.path
                checked += 1
    assert checked >= 15


def _path(k: int, n: int = 2) -> dict[str, Any]:
    return {
        "id": f"P{k}",
        "waypoints": [
            {
                "lat_deg": 57.0 + i / 10,
                "lon_deg": 12.0,
                "altitude_ft": {"min": 3000, "median": 4000, "max": 5000},
                "groundspeed_kt": {"min": 200, "median": 220, "max": 250},
            }
            for i in range(n)
        ],
    }


def test_a_library_over_the_path_limit_is_a_422_naming_paths(client: TestClient) -> None:
    body = {"airport_icao": "ESGG", "paths": [_path(k) for k in range(MAX_PATHS + 1)]}
    r = client.put("/v1/path-libraries/big", json=body, headers=PLANNER)
    assert r.status_code == 422, r.text
    err = r.json()["errors"][0]
    assert err["loc"] == ["paths"]
    assert err["msg"] == f"too many paths: at most {MAX_PATHS} are allowed, got {MAX_PATHS + 1}"
    ok = {"airport_icao": "ESGG", "paths": [_path(k) for k in range(MAX_PATHS)]}
    assert client.put("/v1/path-libraries/big", json=ok, headers=PLANNER).status_code == 201


def test_a_body_over_the_operation_s_byte_limit_is_a_413_naming_it(client: TestClient) -> None:
    r = client.post(
        "/v1/schedule/solve",
        content=b" " * (16 * 1024 * 1024 + 1),
        headers={**PLANNER, "Content-Type": "application/json"},
    )
    assert r.status_code == 413
    assert r.headers["content-type"].startswith("application/problem+json")
    assert str(16 * 1024 * 1024) in r.json()["detail"]
    # a chunked body (no Content-Length) is cut off once it passes the limit
    chunks = iter([b"[" + b" " * (8 * 1024 * 1024)] * 3)
    r = client.post(
        "/v1/weather/wind", content=chunks, headers={**PLANNER, "Content-Type": "application/json"}
    )
    assert r.status_code == 413 and "12582912 bytes" in r.json()["detail"]


def test_the_json_path_of_a_byte_position() -> None:
    doc = b'{"a": [1, {"b": "x,]", "c": [0, 0, NaN'
    assert json_path_at(doc, doc.index(b"NaN")) == ["a", 1, "c", 2]
    assert json_path_at(b'{"k\\"q": 1', 9) == ['k"q']
    nested: Any = 1
    for _ in range(MAX_JSON_DEPTH):
        nested = [nested]
    assert too_deep({"x": nested}) == ["x", *([0] * (MAX_JSON_DEPTH - 1))]
    assert too_deep(nested) is None


def _raw_put(url: str, path: str, body: bytes) -> tuple[int, float]:
    """PUT ``body`` over a plain socket (a client may still be sending when the server has
    answered); the status and the seconds until the answer's status line arrived."""
    host, port = url.removeprefix("http://").split(":")
    head = (
        f"PUT {path} HTTP/1.1\r\nHost: {host}\r\nAuthorization: Bearer planner-key\r\n"
        f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n"
    ).encode()
    t0 = time.monotonic()
    with socket.create_connection((host, int(port)), timeout=30) as s:
        s.sendall(head)
        got = b""
        view = memoryview(body)
        s.setblocking(False)
        sent = 0
        while b"\r\n" not in got:
            if sent < len(body):
                try:
                    sent += s.send(view[sent : sent + 1 << 20])
                except (BlockingIOError, InterruptedError):
                    pass
                except (BrokenPipeError, ConnectionResetError):
                    sent = len(body)
            try:
                chunk = s.recv(65536)
                if not chunk:
                    break
                got += chunk
            except (BlockingIOError, InterruptedError):
                time.sleep(0.001)
        elapsed = time.monotonic() - t0
    return int(got.split(b" ", 2)[1]), elapsed


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    data_dir: Path = tmp_path_factory.mktemp("limits")
    s = Server(f"sqlite:///{data_dir / 'aman.db'}", data_dir)
    s.start()
    try:
        yield s
    finally:
        s.stop()


def _during(url: str, work: Any) -> tuple[Any, list[float]]:
    """Run ``work()`` while polling /healthz; its result and the health answers' latencies."""
    out: dict[str, Any] = {}
    t = threading.Thread(target=lambda: out.setdefault("r", work()))
    latencies = []
    with httpx.Client(timeout=5) as c:
        t.start()
        while t.is_alive() or not latencies:
            t0 = time.monotonic()
            assert c.get(f"{url}/healthz").status_code == 200
            latencies.append(time.monotonic() - t0)
            time.sleep(0.02)
    t.join()
    return out["r"], latencies


@pytest.mark.parametrize(("n_paths", "waypoints"), [(100_000, 4), (2_000, 2)])
def test_100000_paths_are_refused_within_a_second_while_healthz_answers(
    server: Server, n_paths: int, waypoints: int
) -> None:
    # 100,000 paths of 4 waypoints: 54 MB, over the operation's limit (a 413 from
    # Content-Length, nothing read); 2,000 of 2: 0.5 MB, under it: read, decoded in a worker
    # thread and refused by the path limit (a 422) before any path is validated
    body = orjson.dumps(
        {"airport_icao": "ESGG", "paths": [_path(k, waypoints) for k in range(n_paths)]}
    )
    over = len(body) > PATH_LIBRARY_BODY_BYTES
    assert over == (n_paths == 100_000)
    (status, elapsed), latencies = _during(
        server.url, lambda: _raw_put(server.url, "/v1/path-libraries/huge", body)
    )
    assert status == (413 if over else 422)
    assert elapsed < 1.0, elapsed
    assert max(latencies) < 1.0, latencies
    assert httpx.get(f"{server.url}/v1/path-libraries/huge").status_code == 404
