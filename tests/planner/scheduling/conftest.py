from pathlib import Path

import pytest

AIRLAND_DIR = Path(__file__).resolve().parents[2] / "data" / "airland"


@pytest.fixture(scope="session")
def airland_dir() -> Path:
    return AIRLAND_DIR
