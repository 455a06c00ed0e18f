"""The committed openapi.yaml is what the app serves (foundation acceptance 2)."""

from __future__ import annotations

from pathlib import Path

import yaml
from fastapi.testclient import TestClient

from app.main import create_app

ROOT = Path(__file__).resolve().parents[2]


def test_committed_openapi_equals_served() -> None:
    committed = yaml.safe_load((ROOT / "openapi.yaml").read_text(encoding="utf-8"))
    assert committed == create_app().openapi(), "regenerate with: aman openapi"


def test_openapi_json_serves_the_same_document(client: TestClient) -> None:
    committed = yaml.safe_load((ROOT / "openapi.yaml").read_text(encoding="utf-8"))
    assert client.get("/openapi.json").json() == committed


def test_operation_ids_unique_and_errors_documented() -> None:
    doc = create_app().openapi()
    ids = []
    for path, item in doc["paths"].items():
        for method, op in item.items():
            ids.append(op["operationId"])
            assert op.get("tags"), f"{method} {path} has no tag"
            if path.startswith("/v1"):
                codes = set(op["responses"])
                assert "500" in codes, f"{method} {path} does not document 500"
                if method != "get":
                    assert {"401", "403"} <= codes, f"{method} {path} lacks 401/403 docs"
    assert len(ids) == len(set(ids))


def test_docs_page_served(client: TestClient) -> None:
    r = client.get("/docs")
    assert r.status_code == 200 and "swagger" in r.text.lower()
