"""The ```python blocks of docs/scenario-files.md and docs/distributed.md are run (those of the
README and docs/vehicles.md have their own tests; the guide's ``pycon`` blocks are doctests in
tests/test_docs.py). distributed.md's blocks are written for a real cluster and 10^4-10^5 runs:
here they run as written except that the run counts are scaled down and the scheduler address
is that of a 2-process LocalCluster started for the test."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BLOCK = re.compile(r"^```python\n(.*?)^```", flags=re.S | re.M)


def _blocks(name: str) -> list[str]:
    blocks = BLOCK.findall((ROOT / "docs" / name).read_text(encoding="utf-8"))
    assert blocks, f"docs/{name} lost its python blocks"
    return blocks


def test_scenario_files_md_blocks_run(monkeypatch):
    monkeypatch.chdir(ROOT)  # the block loads examples/ by a path relative to the checkout
    ns: dict = {"frsmc": pytest.importorskip("frsmc")}
    for block in _blocks("scenario-files.md"):
        exec(compile(block, "docs/scenario-files.md", "exec"), ns)
    assert ns["result"].metrics()["max_abs_error"] > 0.0


def test_distributed_md_blocks_run():
    if os.environ.get("CI"):
        import distributed
    else:
        distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
            scheduler_port=0,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):  # fmt: skip
        ns: dict = {}
        clients = []  # the pages' own clients, closed before the cluster goes
        for block in _blocks("distributed.md"):
            block = re.sub(r"\b(10_000|100_000)\b", "8", block)
            block = block.replace('"tcp://10.0.0.5:8786"', repr(cluster.scheduler_address))
            block = block.replace("local_cluster(4)", "local_cluster(2)")
            exec(compile(block, "docs/distributed.md", "exec"), ns)
            if isinstance(ns.get("client"), distributed.Client):
                clients.append(ns["client"])
        for c in (*clients, client):
            c.close()
    assert ns["same"].metrics.keys() == ns["local"].metrics.keys()
    for name, values in ns["local"].metrics.items():
        assert (values == ns["same"].metrics[name]).all() or (
            (values != values) & (ns["same"].metrics[name] != ns["same"].metrics[name])
        ).all(), name
