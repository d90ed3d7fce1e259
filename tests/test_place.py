"""``olpsim place`` on local worker processes (docs/place.md): the batch-IK stage against the
one-pose solver, a study that finds where examples/place_cell's robot must stand and writes it
as a cell that ``olpsim verify`` passes (byte-identical on a second run), no placement where none
reaches, and bad input. The same study on Ray: tests/test_place_ray.py."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from olpsim import pipeline
from olpsim.ik.solve import solve
from olpsim.ik.types import T_R_F_from_T_M_F
from olpsim.place import candidates, parse_region
from olpsim.place.reach import reach, study_targets
from olpsim.place.task import moved_cell
from olpsim.robot import robot_for
from tests._cells import EPOCH, check_error, run, write_cell

ROOT = Path(__file__).resolve().parents[1]
CELL = ROOT / "examples" / "place_cell"
REGION = "x=0..150,y=-100..100"


@pytest.fixture(scope="module")
def cell():
    return pipeline.read(CELL)


def test_region_grid_in_a_fixed_order():
    r = parse_region("y=-10..10, x=0..100,yaw=0..30")
    assert r.text() == "x=0..100,y=-10..10,yaw=0..30"
    cs = candidates(r, np.eye(4), 50.0, 15.0)
    assert len(cs) == 3 * 1 * 3 and [c.index for c in cs] == list(range(9))
    assert [(c.x_mm, c.y_mm, c.yaw_deg) for c in cs[:4]] == [(0, -10, 0), (0, -10, 15), (0, -10, 30), (50, -10, 0)]
    T = cs[1].T_U_M(np.eye(4))
    np.testing.assert_allclose(T[:3, 3], [0.0, -0.01, 0.0])
    np.testing.assert_allclose(T[:2, 0], [np.cos(np.radians(15)), np.sin(np.radians(15))])


def test_stage1_agrees_with_the_one_pose_solver(cell):
    """Batch IK over every candidate and target = the scalar solver on each pose, with the same margins."""
    spec = robot_for(cell.config)
    cs = candidates(parse_region(REGION), cell.T_U_M, 50.0, 15.0)
    tg = study_targets(cell, spec)
    st = reach(cell, spec, cs, tg)
    v = cell.config.verify
    lim, wr, el, sh = (np.radians(v.limit_margin_deg), np.radians(v.wrist_deg), np.radians(v.elbow_deg),
                       v.shoulder_mm / 1000)
    for i, c in enumerate(cs):
        T_M_U = np.linalg.inv(c.T_U_M(cell.T_U_M))
        ok = []
        for T_U_F in tg.T_U_F:
            sols = solve(spec, T_R_F_from_T_M_F(spec, T_M_U @ T_U_F))
            ok.append(any(s.margins.limit >= lim - 1e-12 and s.margins.wrist >= wr and s.margins.elbow >= el
                          and s.margins.shoulder >= sh for s in sols))
        assert st.reach[i] == pytest.approx(np.mean(ok)), c
    by = {(c.x_mm, c.y_mm): i for i, c in enumerate(cs)}
    # as drawn (0, 0), the last place is out of reach; 100 mm forward and to the left, every target is reachable
    assert st.missing[by[(0.0, 0.0)]] == "step_4B" and st.reach[by[(0.0, 0.0)]] < 1
    assert st.full[by[(100.0, 100.0)]] and st.margin_deg[by[(100.0, 100.0)]] > 5
    assert 0 < st.full.sum() < len(cs)


def test_moved_cell_moves_the_robot_and_its_pedestal_only(cell):
    T = np.eye(4)
    T[:3, 3] = [0.1, 0.05, 0.0]
    moved = moved_cell(cell, T)
    np.testing.assert_allclose(moved.T_U_M, T)
    np.testing.assert_allclose(moved.robot_base.pedestal[0].mesh.vertices,
                               cell.robot_base.pedestal[0].mesh.vertices + [0.1, 0.05, 0.0])
    assert moved.steps is cell.steps and moved.obstacles is cell.obstacles


def test_place_finds_verifies_and_writes_a_cell(tmp_path, capsys, monkeypatch, cell):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    out = tmp_path / "a"
    argv = ["place", str(CELL), "--region", REGION, "--top", "2", "-j", "2", "--json"]
    rc, stdout, err = run([*argv, "--out", str(out)], capsys)
    assert rc == 0, err
    j = json.loads(stdout)
    assert j["ok"] and j["written"] == str(out) and j["count"] == 20 and j["checked"] == 2 and j["verified"] == 2
    best = j["best"]
    assert best["verified"] and best["reach"] == 1.0 and best["findings"] == [] and best["cycle_time_s"] > 0
    ranked = [c for c in j["candidates"] if c["verified"]]
    assert [c["cycle_time_s"] for c in ranked] == sorted(c["cycle_time_s"] for c in ranked)  # objective: cycle
    assert j["candidates"][0] == best
    assert not any(c["checked"] for c in j["candidates"] if c["reach"] < 1)  # stage 1 filters
    # the written cell: the robot where the study put it, the targets where they were, and it verifies
    assert sorted(p.name for p in out.iterdir()) == ["cell.step", "cell.toml", "place.json", "report.html"]
    assert (out / "cell.toml").read_bytes() == (CELL / "cell.toml").read_bytes()
    placed = pipeline.read(out)
    p = best["pose"]
    np.testing.assert_allclose(placed.T_U_M[:3, 3] * 1000, [p["x_mm"], p["y_mm"], p["z_mm"]], atol=1e-9)
    for a, b in zip(placed.steps, cell.steps, strict=True):
        np.testing.assert_allclose(a.T_U_F, b.T_U_F, atol=1e-12)
    assert [o.name for o in placed.obstacles] == [o.name for o in cell.obstacles]
    assert run(["verify", str(out), "--no-replay"], capsys)[0] == 0
    assert run(["verify", str(CELL), "--no-replay"], capsys)[0] == 1  # the original is untouched
    html = (out / "report.html").read_text(encoding="utf-8")
    assert 'id="place-map"' in html and 'id="place-best"' in html and html.count("<rect ") == 20
    # deterministic: the same study gives the same bytes
    rc, stdout2, err = run([*argv, "--out", str(tmp_path / "b")], capsys)
    assert rc == 0, err
    assert json.loads(stdout2)["candidates"] == j["candidates"]
    for name in ("cell.step", "place.json", "report.html"):
        a, b = (out / name).read_bytes(), (tmp_path / "b" / name).read_bytes()
        assert a.replace(str(out).encode(), b"DIR") == b.replace(str(tmp_path / "b").encode(), b"DIR"), name


def test_no_candidate_reaches_exit_1_with_the_best_tries(tmp_path, capsys):
    out = tmp_path / "none"
    rc, stdout, err = run(["place", str(CELL), "--region", "x=-600..-500,y=-50..50", "--out", str(out)], capsys)
    assert rc == 1, err
    assert stdout.startswith("NO PLACEMENT") and "the best tries" in stdout and "cannot reach step_" in stdout
    assert not out.exists()


def test_no_candidate_verifies_exit_1_with_why_each_failed(tmp_path, capsys):
    """Every candidate reaches every target (stage 1), and none keeps a clearance of 60 mm (stage 2)."""
    import shutil

    d = tmp_path / "tight"
    shutil.copytree(CELL, d)
    toml = (d / "cell.toml").read_text(encoding="utf-8")
    assert "clearance_mm = 5\n" in toml
    (d / "cell.toml").write_text(toml.replace("clearance_mm = 5\n", "clearance_mm = 60\n"), encoding="utf-8")
    out = tmp_path / "none"
    rc, stdout, err = run(["place", str(d), "--region", "x=100..100,y=50..100", "--top", "2", "-j", "2", "--json",
                           "--out", str(out)], capsys)
    assert rc == 1, err
    j = json.loads(stdout)
    assert not j["ok"] and j["best"] is None and j["written"] is None
    assert j["reachable"] == j["checked"] == 2 and j["verified"] == 0
    for c in j["candidates"]:
        assert c["checked"] and not c["verified"] and any("clearance 60.0 mm" in f for f in c["findings"])
    assert not out.exists()
    from olpsim.cli.place_cmd import text

    said = text(j)  # what the command prints without --json
    assert said.startswith("NO PLACEMENT") and "the best tries" in said and "FAIL" in said and "collision:" in said


@pytest.mark.parametrize("argv, says", [
    (["--region", "x=0..100"], ["--region", "y=A..B is required"]),
    (["--region", "x=0..100,y=5..1"], ["--region", "A <= B"]),
    (["--region", "x=0..100,y=0..1,q=0..1"], ["--region", "'q=0..1'"]),
    (["--region", REGION, "--top", "0"], ["--top 0"]),
    (["--region", REGION, "--step", "0"], ["--step"]),
    (["--region", "x=0..100000,y=0..100000", "--step", "0.01"], ["candidates", "coarser"]),
    (["--region", REGION, "--address", "ray://x:1"], ["--address", "--engine ray"]),
])
def test_bad_input_is_exit_2(tmp_path, capsys, argv, says):
    out = tmp_path / "o"
    rc, stdout, err = run(["place", str(CELL), *argv, "--out", str(out)], capsys)
    check_error(rc, stdout, err, says, out)


def test_a_cell_without_robot_base_is_refused(tmp_path, capsys):
    d = write_cell(tmp_path / "bare")  # two steps, no robot_base
    rc, stdout, err = run(["place", str(d), "--region", REGION, "--out", str(tmp_path / "o")], capsys)
    check_error(rc, stdout, err, ["no robot_base"], tmp_path / "o")


def test_the_out_dir_is_not_the_cells_own(capsys):
    rc, stdout, err = run(["place", str(CELL), "--region", REGION, "--out", str(CELL)], capsys)
    check_error(rc, stdout, err, ["is the folder of the cell being studied"])


def test_engine_ray_without_ray_names_the_extra(tmp_path):
    """A Python where Ray cannot be imported: exit 2 naming olpsim[ray], before the cell is read."""
    code = ("import sys, importlib.abc\n"
            "class NoRay(importlib.abc.MetaPathFinder):\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            "        if name == 'ray' or name.startswith('ray.'):\n"
            "            raise ModuleNotFoundError(name)\n"
            "sys.meta_path.insert(0, NoRay())\n"
            "from olpsim.cli import main\n"
            f"sys.exit(main(['place', {str(CELL)!r}, '--region', {REGION!r}, '--engine', 'ray', "
            f"'--out', {str(tmp_path / 'o')!r}]))\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 2, p.stderr
    assert "olpsim[ray]" in p.stderr and p.stdout == "" and "Traceback" not in p.stderr
    assert not (tmp_path / "o").exists()


def test_the_example_is_what_its_tool_script_builds(tmp_path, cell):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    subprocess.run([sys.executable, str(ROOT / "tools" / "make_place_example.py"), "--out", str(tmp_path)],
                   check=True, capture_output=True, env=env, timeout=120)
    built = tmp_path / "place_cell"
    (built / "cell.toml").write_bytes((CELL / "cell.toml").read_bytes())
    again = pipeline.read(built)
    assert [s.name for s in again.steps] == [s.name for s in cell.steps] == ["step_1A", "step_2B", "step_3A",
                                                                             "step_4B"]
    for a, b in zip(again.steps, cell.steps, strict=True):
        np.testing.assert_allclose(a.T_U_F, b.T_U_F, atol=1e-12)
    for a, b in zip(again.obstacles, cell.obstacles, strict=True):
        np.testing.assert_allclose(a.mesh.bounds(), b.mesh.bounds(), atol=1e-9)
