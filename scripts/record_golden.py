"""Records the golden metrics of every run ``frsmc reproduce`` makes.

Usage (from the repository root, with the package built into the venv)::

    .venv/bin/python scripts/record_golden.py [crates/frsmc-core/tests/data/golden_reproduce.json]

Wraps the native ``simulate`` / ``simulate_batch`` while :func:`frsmc.paper.reproduce.reproduce`
runs, and writes every distinct configuration the core received with the bits of each metric
it returned. The cargo test ``golden`` replays the configurations through the core and asserts
the metrics bit for bit, so a restructuring of the core that changes any number fails it.
Run it only on a tree whose numbers are known good (the fixture is the reference).
"""

from __future__ import annotations

import json
import struct
import sys
import tempfile
from pathlib import Path
from typing import Any

import frsmc.paper.reproduce
import numpy as np
from frsmc import _frsmc


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    raise TypeError(f"not JSON: {type(v)}")


def _bits(x: float) -> str:
    return struct.pack(">d", float(x)).hex()


def main() -> None:
    out = Path(
        sys.argv[1] if len(sys.argv) > 1 else "crates/frsmc-core/tests/data/golden_reproduce.json"
    )
    runs: dict[str, dict[str, Any]] = {}
    simulate, simulate_batch = _frsmc.simulate, _frsmc.simulate_batch

    def keep(config: Any, result: Any) -> None:
        text = json.dumps(config, default=_plain, allow_nan=False, sort_keys=True)
        if isinstance(result, dict) and text not in runs:
            metrics = result["metrics"]
            runs[text] = {
                "config": json.loads(text),
                "metrics": {k: _bits(v) for k, v in metrics.items()},
                "decimal": {k: repr(float(v)) for k, v in metrics.items()},
            }

    def simulate_rec(config: Any) -> Any:
        result = simulate(config)
        keep(config, result)
        return result

    def batch_rec(configs: list[Any], workers: int | None = None) -> Any:
        results = simulate_batch(configs, workers)
        for c, r in zip(configs, results, strict=True):
            keep(c, r)
        return results

    _frsmc.simulate = simulate_rec  # type: ignore[assignment]
    _frsmc.simulate_batch = batch_rec  # type: ignore[assignment]
    with tempfile.TemporaryDirectory() as tmp:
        frsmc.paper.reproduce.reproduce(tmp)
    doc = {
        "about": (
            "metrics of every run `frsmc reproduce` makes; written by scripts/record_golden.py"
        ),
        "runs": [{"name": f"reproduce[{i}]", **r} for i, r in enumerate(runs.values())],
    }
    out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"{len(runs)} runs -> {out}")


if __name__ == "__main__":
    main()
