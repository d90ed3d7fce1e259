"""``olpsim place --engine ray`` on a real local Ray (2 CPUs, started once for this module): the
same ranking as the local worker processes, and a placed cell that ``olpsim verify`` passes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from olpsim import pipeline
from olpsim.place import parse_region, place
from olpsim.place.page import to_json
from tests._cells import EPOCH, run

ray = pytest.importorskip("ray")

ROOT = Path(__file__).resolve().parents[1]
CELL = ROOT / "examples" / "place_cell"
REGION = "x=0..150,y=-100..100"


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray for the module (its start costs seconds); place() uses it and leaves it running."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_ray_gives_the_local_ranking_and_a_cell_that_verifies(local_ray, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    on_local = place(pipeline.read(CELL), parse_region(REGION), top=2, engine="local", workers=2)
    out = tmp_path / "placed"
    rc, stdout, err = run(["place", str(CELL), "--region", REGION, "--top", "2", "-j", "2", "--engine", "ray",
                           "--json", "--out", str(out)], capsys)
    assert rc == 0, err
    j = json.loads(stdout)
    assert on_local.ok and j["ok"] and j["written"] == str(out) and j["checked"] == 2
    assert j["candidates"] == to_json(on_local)["candidates"]  # the same ranking, the same numbers
    assert ray.is_initialized()  # a Ray the caller started is left running
    assert run(["verify", str(out), "--no-replay"], capsys)[0] == 0


def test_regress_on_ray_gives_the_local_results(local_ray, tmp_path, capsys):
    """``olpsim regress --engine ray``: the same cells, the same verdicts as the local processes."""
    import shutil

    cells = tmp_path / "cells"
    shutil.copytree(ROOT / "examples" / "faults" / "unreachable", cells / "unreachable")
    shutil.copytree(CELL, cells / "place_cell")
    got = {}
    for engine in ("ray", "local"):
        rc, stdout, err = run(["regress", str(cells), "-j", "2", "--json", "--no-replay", "--engine", engine], capsys)
        assert rc == 0, err
        doc = json.loads(stdout)
        assert doc["cells"] == 2 and doc["met"] == 2
        got[engine] = [{k: v for k, v in r.items() if k != "seconds"} for r in doc["results"]]
    assert got["ray"] == got["local"]
    assert [r["rel"] for r in got["ray"]] == ["place_cell", "unreachable"]
