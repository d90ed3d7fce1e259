"""Issue 29 item 8: ``olpsim repair`` writes each via beside its step (inside the fixture that holds
it, placed relative to it) and gives vias to colliding approach and retract strokes and to the
return home, not only to a step's or path's first move (docs/repair.md §2, §5)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

import olpsim
from olpsim import spatial as sp
from olpsim.plan.ir import motions
from olpsim.repair.run import MoveRepair, RepairResult, ViaPoint
from olpsim.repair.write import write_repaired
from olpsim.robot import robot_for
from olpsim.scene import step_writer as sw
from tests._cells import EPOCH, run

DOWN = sp.rot_y(np.pi)
FIXTURE_CALIB = Path(__file__).resolve().parents[1] / "examples" / "fixture_calib"


def _tool(w):
    return w.part("tool60", sw.compound(sw.cylinder(20, 60), sw.vertex((0, 0, 0))))


def _block(w, centre, size, parent=None):
    corner = tuple(np.asarray(centre, dtype=float) - np.asarray(size, dtype=float) / 2)
    w.add("block", w.part("block", sw.box(*size, corner)), parent=parent)


def home_cell(d: Path) -> Path:
    """Two targets the IRB 120 reaches by joint moves; a block on the way back home only (the moves
    out from home and between the targets clear it)."""
    d.mkdir(parents=True)
    w = sw.StepWriter("cell")
    t = _tool(w)
    w.add("step_1", t, sp.pose(DOWN, (350, -150, 250)))
    w.add("step_2", t, sp.pose(DOWN, (350, 150, 250)))
    _block(w, (420, 80, 420), (50, 50, 50))
    w.write(d / "cell.step")
    (d / "cell.toml").write_text('robot = "abb_irb120"\n[program]\nname = "HOMEWALL"\n', encoding="utf-8")
    return d


STROKE_TOML = """robot = "abb_irb120"
[program]
name = "STROKE"
[motion]
approach_mm = 350
retract_mm = 350
approach = "joint"
retract = "joint"
[operations.A]
kind = "grasp"
do = 1
"""


def stroke_cell(d: Path) -> Path:
    """A grasp step inside the fixture ``frame_fix``, its 350 mm approach and retract strokes joint
    moves: their joint-space line bows 43 mm off the straight stroke into a block of the fixture,
    which the robot at the target and at the approach point clears."""
    d.mkdir(parents=True)
    w = sw.StepWriter("cell")
    t = _tool(w)
    fix = w.assembly("fixture")
    w.add("fixture_plate", w.part("plate", sw.box(80, 80, 10, (-40, -40, 0))), parent=fix)
    w.add("step_1A", t, sp.pose(DOWN, (0, 0, 150)), parent=fix)
    _block(w, (58, -15, 322), (40, 60, 40), parent=fix)
    w.add("frame_fix", fix, sp.pose(None, (330, -120, 0)))
    w.add("step_2", t, sp.pose(DOWN, (350, 150, 250)))
    w.write(d / "cell.step")
    (d / "cell.toml").write_text(STROKE_TOML, encoding="utf-8")
    return d


def _repaired(src: Path, out: Path):
    from olpsim.repair import repair

    cell = olpsim.read(src)
    spec = robot_for(cell.config)
    result = repair(cell, spec, time_limit=30.0, seed=1)
    assert result.ok, [(m.name, m.note) for m in result.moves]
    report = write_repaired(result, cell, spec, out, replay=False)
    assert report.ok, [f.source for f in report.findings]
    return cell, result, olpsim.read(out)


@pytest.fixture(autouse=True)
def _epoch(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)


def test_a_colliding_return_home_gets_vias_before_home(tmp_path, capsys):
    pytest.importorskip("ompl")
    src = home_cell(tmp_path / "cell")
    before = olpsim.check(olpsim.read(src), replay=False)
    assert {(f.kind.value, f.source) for f in before.findings} == {("collision", "home")}
    cell, result, again = _repaired(src, tmp_path / "a")
    (m,) = result.moves
    assert m.slot == "home" and m.number == 0 and m.vias
    assert [v.name for v in m.vias] == [f"via_home_{k + 1}" for k in range(len(m.vias))]
    assert [(v.name, v.slot, v.instance_path, v.frame) for v in again.vias] == [
        (v.name, "home", f"cell/{v.name}", "") for v in m.vias]  # at the top: no step holds them
    for v, got in zip(m.vias, again.vias, strict=True):
        assert np.allclose(got.T_U_F, v.T_U_F, atol=1e-6)
    ms = motions(olpsim.plan(again))
    assert [x.source for x in ms[-1 - len(m.vias):]] == [v.name for v in m.vias] + ["home"]
    assert olpsim.check(again, replay=False).ok
    rc, out, err = run(["inspect", str(tmp_path / "a"), "--json"], capsys)
    assert rc == 0, err
    assert [(v["name"], v["slot"], v["before"]) for v in json.loads(out)["vias"]] == [
        (v.name, "home", None) for v in m.vias]
    rc, out, err = run(["inspect", str(tmp_path / "a")], capsys)
    assert rc == 0 and f"{m.vias[0].name}  before home, #1" in out, out + err
    write_repaired(result, cell, robot_for(cell.config), tmp_path / "b", replay=False)
    for name in ("cell.step", "cell.toml"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name


def test_colliding_strokes_of_a_step_in_a_fixture_get_vias_written_inside_the_fixture(tmp_path, capsys):
    pytest.importorskip("ompl")
    src = stroke_cell(tmp_path / "cell")
    before = olpsim.check(olpsim.read(src), replay=False)
    assert {f.source for f in before.findings} == {"step_1A"} and not before.ok
    cell, result, again = _repaired(src, tmp_path / "a")
    # the retract's collision shows once the approach passes (one interval ran on from one into the other)
    assert sorted(m.slot for m in result.moves) == ["approach", "retract"]
    step = next(s for s in again.steps if s.name == "step_1A")
    parent = step.instance_path.rsplit("/", 1)[0]
    assert parent == "cell/frame_fix"
    planned = {v.name: v for v in result.vias}
    assert sorted(planned) == sorted(v.name for v in again.vias)
    assert {n.rsplit("_", 1)[0] for n in planned} == {"via_1_approach", "via_1_retract"}
    for v in again.vias:
        assert v.instance_path == f"{parent}/{v.name}" and v.frame == "frame_fix"  # beside its step, in the fixture
        assert np.allclose(v.T_U_F, planned[v.name].T_U_F, atol=1e-6)  # the world pose the repair verified
    ms = motions(olpsim.plan(again))
    labels = [(x.source, x.label) for x in ms]
    a, k, r = (labels.index(("step_1A", x)) for x in ("approach", "target", "retract"))
    approach = sorted(n for n in planned if "approach" in n)
    retract = sorted(n for n in planned if "retract" in n)
    assert labels[a + 1:k] == [(n, "via") for n in approach]  # approach point, vias, target
    assert labels[r - len(retract):r] == [(n, "via") for n in retract]  # target, (grasp), vias, retract point
    rc, out, err = run(["verify", str(tmp_path / "a"), "--no-replay"], capsys)
    assert rc == 0, out + err
    write_repaired(result, cell, robot_for(cell.config), tmp_path / "b", replay=False)  # the same bytes again
    assert (tmp_path / "a" / "cell.step").read_bytes() == (tmp_path / "b" / "cell.step").read_bytes()


@pytest.mark.parametrize("calibrate", [False, True], ids=["as-drawn", "calibrated"])
def test_a_via_of_a_step_in_a_fixture_is_written_inside_it_at_its_world_pose(tmp_path, capsys, calibrate):
    """examples/fixture_calib: step_1A sits in frame_fixture. Its via is written into frame_fixture,
    placed relative to it; read back, it is held by the fixture and stands where the repair put it,
    also when a cell.toml [calibration] moves the fixture (the reader moves the via with it)."""
    d = tmp_path / "cell"
    shutil.copytree(FIXTURE_CALIB, d)
    if calibrate:
        rc, _, err = run(["calibrate", "frame", str(d), "--points", str(d / "points.csv"), "--frame",
                          "frame_fixture", "--write"], capsys)
        assert rc == 0, err
    cell = olpsim.read(d)
    assert bool(cell.calibrated) == calibrate
    step = cell.steps[0]
    assert step.name == "step_1A" and step.frame == "frame_fixture"
    T = np.asarray(step.T_U_F) @ sp.pose(None, [0.0, 0.0, -0.1])  # 100 mm back along the tool from step_1A
    move = MoveRepair(0, "step_1A", 1, (), vias=(ViaPoint("via_1_1", 1, 1, T, ()),))
    result = RepairResult(True, None, None, (move,), 1, 1.0, cell)  # type: ignore[arg-type]
    report = write_repaired(result, cell, robot_for(cell.config), tmp_path / "out", replay=False)
    assert report.ok, [f.source for f in report.findings]
    again = olpsim.read(tmp_path / "out")
    (via,) = again.vias
    parent = step.instance_path.rsplit("/", 1)[0]
    assert parent.endswith("/frame_fixture") and via.instance_path == f"{parent}/via_1_1"
    assert via.frame == "frame_fixture"
    assert np.allclose(via.T_U_F[:3, 3], T[:3, 3], atol=1e-6)
    assert np.degrees(sp.angle_between(via.T_U_F[:3, :3], T[:3, :3])) < 1e-6
    # placed relative to the fixture: its pose in the fixture is the planned one in the fixture
    frame = next(f for f in again.frames if f.name == "frame_fixture")
    assert np.allclose(sp.inv(frame.T_U_B) @ via.T_U_F, sp.inv(cell.frames[0].T_U_B) @ T, atol=1e-6)


def test_the_via_names_of_each_slot_read_back_as_that_slot():
    from olpsim.errors import InputError
    from olpsim.scene.naming import VIA_SLOTS, role_of, via_name

    for slot in VIA_SLOTS:
        name = via_name(slot, 7, 3)
        role = role_of(name.upper(), "cell/x")  # case-insensitive, as every rule name
        assert (role.kind, role.slot, role.index, role.name.lower()) == ("via", slot, 3, name)
        assert role.number == (None if slot == "home" else 7)
    assert [via_name(s, 2, 1) for s in VIA_SLOTS] == ["via_2_1", "via_2_approach_1", "via_2_retract_1", "via_home_1"]
    assert role_of("via_2_retract_1_1", "x").index == 1  # a translator's instance counter
    assert role_of("via_duct", "x").kind == "other" and role_of("via_homestead", "x").kind == "other"
    for bad in ("via_2_approach", "via_2_lift_1", "via_home1", "via_home_x"):
        with pytest.raises(InputError, match="via_<n>_approach_<k>"):
            role_of(bad, "cell/x")


@pytest.mark.parametrize(("first", "via", "says"), [
    ("step_1", "via_2_approach_1", "via_2_approach_1 is a via before the approach stroke of step_2, which has none"),
    ("path_1", "via_1_retract_1", "via_1_retract_1 is a via before the retract stroke of step 1, but 1 is a path"),
], ids=["step-without-strokes", "path"])
def test_a_stroke_via_where_there_is_no_stroke_is_an_error_naming_it(tmp_path, first, via, says):
    from olpsim.errors import InputError
    from tests._cells import write_cell

    def build(w):
        t = _tool(w)
        if first == "path_1":
            w.add("path_1", w.part("line", sw.line((400, -100, 250), (400, 100, 250))))
        else:
            w.add("step_1", t, sp.pose(DOWN, (400, -100, 250)))
        w.add("step_2", t, sp.pose(DOWN, (400, 100, 250)))
        w.add(via, t, sp.pose(DOWN, (400, 0, 350)))

    with pytest.raises(InputError, match=says):
        olpsim.plan(olpsim.read(write_cell(tmp_path / "c", build, 'robot = "abb_irb120"\n')))


def test_a_via_before_home_runs_once_after_a_repeated_loop(tmp_path):
    from olpsim.plan.ir import Loop, MoveJ
    from tests._cells import write_cell

    def build(w):
        t = _tool(w)
        w.add("step_1", t, sp.pose(DOWN, (400, -100, 250)))
        w.add("step_2", t, sp.pose(DOWN, (400, 100, 250)))
        w.add("via_home_1", t, sp.pose(DOWN, (350, 50, 400)))

    cell = olpsim.read(write_cell(tmp_path / "c", build, 'robot = "abb_irb120"\n[program]\ncycles = 2\n'))
    (v,) = cell.vias
    assert (v.slot, v.number, v.index, v.frame) == ("home", 0, 1, "")
    program = olpsim.plan(cell)
    first, loop, via, last = program.instructions
    assert isinstance(loop, Loop) and all(getattr(i, "source", "") != "via_home_1" for i in loop.body)
    assert isinstance(via, MoveJ) and via.source == "via_home_1" and via.label == "via" and via.zone.fine
    assert first.source == last.source == "home"
    assert olpsim.check(cell, replay=False).ok
