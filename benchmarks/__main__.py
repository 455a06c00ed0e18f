"""Runner: ``python -m benchmarks NAME [NAME ...] [--option ...]`` or ``all``.

Arguments from the first one starting with ``-`` are passed to every chosen benchmark
(``python -m benchmarks eta --quick``)."""

from __future__ import annotations

import importlib
import pkgutil
import sys
import time
from pathlib import Path


def available() -> list[str]:
    """Names of the benchmark scripts."""
    here = Path(__file__).resolve().parent
    return sorted(m.name for m in pkgutil.iter_modules([str(here)]) if not m.name.startswith("_"))


def main(argv: list[str]) -> int:
    names = available()
    if not argv:
        print("benchmarks:", " ".join(names))
        print("usage: python -m benchmarks NAME [NAME ...] | all  [--option ...]")
        return 0
    cut = next((i for i, a in enumerate(argv) if a.startswith("-")), len(argv))
    wanted, options = argv[:cut], argv[cut:]
    chosen = names if wanted == ["all"] else wanted
    for name in chosen:
        if name not in names:
            print(f"unknown benchmark {name!r}; available: {' '.join(names)}", file=sys.stderr)
            return 2
        print(f"# {name}")
        t0 = time.perf_counter()
        # Scripts with options of their own parse sys.argv (``python benchmarks/NAME.py
        # --help`` lists them): give them only the options passed after the names.
        sys.argv = [f"benchmarks/{name}.py", *options]
        importlib.import_module(f"benchmarks.{name}").main()
        print(f"{name}.wall: {time.perf_counter() - t0:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
