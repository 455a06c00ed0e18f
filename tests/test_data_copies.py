"""Files that tests/data/PROVENANCE.md declares byte-for-byte copies of a repository file are."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_COPY = re.compile(r"^- (\S+) \| byte-for-byte copy of (\S+?),", re.M)


def test_declared_copies_are_identical() -> None:
    copies = _COPY.findall((ROOT / "tests" / "data" / "PROVENANCE.md").read_text())
    assert copies, "PROVENANCE.md declares no copy: the pattern no longer matches its lines"
    for copy, original in copies:
        assert (ROOT / "tests" / "data" / copy).read_bytes() == (ROOT / original).read_bytes(), (
            f"tests/data/{copy} is declared a byte-for-byte copy of {original} but differs: "
            f"cp {original} tests/data/{copy}"
        )
