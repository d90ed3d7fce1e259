"""``olpsim calibrate``: every exit-2 cause, --write's edit of cell.toml, and the loop measure ->
calibrate -> verify -> emit on copies of the bundled examples, where the program's work object (RAPID
wobj), $BASE (KRL) and UFRAME comment (Fanuc LS) must be the measured pose."""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from olpsim import conventions as cv
from olpsim import spatial as sp
from olpsim.ik.opw import ik_branches
from olpsim.ik.types import T_M_F_from_T_R_F
from olpsim.robot import load_robot
from olpsim.scene import examples_dir, load_cell

from _cells import EPOCH, run

HEADER = "name,cad_x,cad_y,cad_z,robot_x,robot_y,robot_z\n"
#: The cell as built: 1.6 mm and about 0.45 deg off the drawing.
ERROR = sp.pose(sp.rot_z(np.radians(0.4)) @ sp.rot_x(np.radians(0.2)), [1.2, -0.9, 0.5])


@pytest.fixture(autouse=True)
def _epoch(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)


def _copy(tmp_path: Path, name: str) -> Path:
    d = tmp_path / name
    shutil.copytree(examples_dir() / name, d)
    return d


def _mm(T):
    return sp.pose(T[:3, :3], T[:3, 3] * 1000.0)


def _T_R_U(cell):
    """The robot base {R} from the drawing: ``inv(T_U_M @ T_M_R)`` (metres)."""
    return sp.inv(cell.T_U_M @ load_robot(cell.config.robot).T_M_R)


def _points(T_U_B_m, E_mm, local, names=None, T_R_U_m=None) -> str:
    """CSV rows: points ``local`` (mm, in the frame) as drawn ({U}) and as the robot reads them (in
    its base {R}, ``T_R_U_m`` from the drawing) when the frame really stands at ``E_mm`` applied in it."""
    T = _mm(T_U_B_m)
    cad = sp.transform_points(T, np.asarray(local, float))
    rob = sp.transform_points(_mm(np.eye(4) if T_R_U_m is None else T_R_U_m) @ T @ E_mm, np.asarray(local, float))
    names = names or [f"p{i + 1}" for i in range(len(local))]
    return HEADER + "".join(f"{n},{','.join(f'{v:.4f}' for v in c)},{','.join(f'{v:.4f}' for v in r)}\n"
                            for n, c, r in zip(names, cad, rob, strict=True))


CORNERS = [(0, 0, 0), (150, 0, 0), (150, 100, 0), (0, 100, 0), (75, 0, -10)]


def _calibrate(argv, capsys):
    rc, out, err = run(["calibrate", *argv], capsys)
    assert rc == 0, err
    return json.loads(out) if "--json" in argv else out


def _check_error(argv, capsys, *words):
    rc, out, err = run(["calibrate", *argv], capsys)
    assert rc == 2, (rc, out, err)
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


# --- exit 2, naming the cause --------------------------------------------------------------------


@pytest.fixture(scope="module")
def fixture_cell(tmp_path_factory) -> Path:
    return _copy(tmp_path_factory.mktemp("calib"), "fixture_calib")


def test_fewer_than_three_points(fixture_cell, tmp_path, capsys):
    f = tmp_path / "p.csv"
    f.write_text(HEADER + "a,260,-300,10,261,-300,10\nb,400,-270,10,401,-270,10\n")
    _check_error(["frame", str(fixture_cell), "--points", str(f)], capsys, "2 point(s)", "at least 3")


def test_collinear_points(fixture_cell, tmp_path, capsys):
    f = tmp_path / "p.csv"
    f.write_text(HEADER + "".join(f"p{i},{300 + 50 * i},-250,10,{301 + 50 * i},-250,10\n" for i in range(4)))
    _check_error(["frame", str(fixture_cell), "--points", str(f)], capsys, "lie on one line")


def test_rms_above_the_cells_bound(fixture_cell, tmp_path, capsys):
    cell = load_cell(fixture_cell)
    text = _points(cell.frame.T_U_B, sp.pose(None, [0, 0, 0]), CORNERS).splitlines()
    # every point 0.8 mm off in its own direction: no rigid motion explains them (RMS > 0.5 mm)
    rows = [HEADER.strip()]
    for i, line in enumerate(text[1:]):
        f = line.split(",")
        f[4 + i % 3] = f"{float(f[4 + i % 3]) + (0.8 if i % 2 else -0.8):.4f}"
        rows.append(",".join(f))
    p = tmp_path / "p.csv"
    p.write_text("\n".join(rows) + "\n")
    before = (fixture_cell / "cell.toml").read_bytes()
    _check_error(["frame", str(fixture_cell), "--points", str(p), "--frame", "frame_fixture", "--write"], capsys,
                 "RMS", "max_rms_mm = 0.5")
    assert (fixture_cell / "cell.toml").read_bytes() == before  # nothing written


@pytest.mark.parametrize("text, words", [
    ("name,x,y,z\n", ("p.csv:1", "header")),
    (HEADER + "a,1,2,3,4,5,6\nb,1,2,three,4,5,6\n", ("p.csv:3", "cad_z", "'three'")),
    (HEADER + "a,1,2,3,4,5\n", ("p.csv:2", "6 field(s)")),
    (HEADER + "a,1,2,3,4,5,6\n# a comment\nA,1,2,3,4,5,6\n", ("p.csv:4", "twice", "line 2")),
    (HEADER + "a,1,2,3,4,5,nan\n", ("p.csv:2", "robot_z", "finite")),
    ("", ("p.csv", "empty")),
])
def test_bad_csv_names_the_line(fixture_cell, tmp_path, capsys, text, words):
    p = tmp_path / "p.csv"
    p.write_text(text)
    _check_error(["frame", str(fixture_cell), "--points", str(p)], capsys, *words)


def test_missing_points_file(fixture_cell, tmp_path, capsys):
    _check_error(["frame", str(fixture_cell), "--points", str(tmp_path / "none.csv")], capsys, "file not found")


def test_unknown_frame(fixture_cell, capsys):
    pts = str(fixture_cell / "points.csv")
    _check_error(["frame", str(fixture_cell), "--points", pts, "--frame", "frame_x"], capsys,
                 "--frame frame_x", "frame_fixture")


def test_unknown_frame_in_cell_toml(tmp_path, capsys):
    d = _copy(tmp_path, "fixture_calib")
    with open(d / "cell.toml", "a") as f:
        f.write("\n[calibration.frame_x]\nxyz_mm = [0, 0, 0]\nquat_wxyz = [1, 0, 0, 0]\n")
    rc, out, err = run(["inspect", str(d)], capsys)
    assert rc == 2 and "calibration.frame_x" in err and "not a frame of the cell" in err


@pytest.mark.parametrize("extra, words", [
    ("[calibration]\nmax_rms_mm = 0\n", ("calibration.max_rms_mm", "greater than 0")),
    ("[calibration.frame_fixture]\nxyz_mm = [0, 0, 0]\n", ("needs xyz_mm and quat_wxyz",)),
    ("[calibration.frame_fixture]\nxyz_mm = [0, 0, 0]\nquat_wxyz = [0, 0, 0, 0]\n", ("quaternion is zero",)),
    ("[calibration]\nmax_rms = 1\n", ("calibration.max_rms", "unknown key")),
])
def test_bad_calibration_keys(tmp_path, capsys, extra, words):
    d = _copy(tmp_path, "fixture_calib")
    text = (d / "cell.toml").read_text().replace("[calibration]\nmax_rms_mm = 0.5            # a fit whose RMS "
                                                  "residual is larger is refused\n", "")
    (d / "cell.toml").write_text(text + extra)
    rc, out, err = run(["inspect", str(d)], capsys)
    assert rc == 2, err
    for w in words:
        assert w in err, (w, err)


def test_tool_errors(tmp_path, capsys):
    f = tmp_path / "j.csv"
    f.write_text("j1,j2,j3,j4,j5,j6\n0,0,0,0,30,0\n10,0,0,0,30,0\n")
    _check_error(["tool", "abb_irb120", "--joints", str(f)], capsys, "2 pose(s)", "at least 4")
    f.write_text("j1,j2,j3,j4,j5,j6\n0,0,0,0,30,0\n0,0,0,0,30,10\n0,0,0,0,30,20\n0,0,0,0,30,30\n")
    _check_error(["tool", "abb_irb120", "--joints", str(f)], capsys, "too similar")  # turned about J6 alone
    f.write_text("j1,j2,j3,j4,j5,j6\n0,0,0,0,30,0\n0,200,0,0,30,0\n")
    _check_error(["tool", "abb_irb120", "--joints", str(f)], capsys, "j.csv:3", "j2", "outside the limits")
    f.write_text("j1,j2,j3\n0,0,0\n")
    _check_error(["tool", "abb_irb120", "--joints", str(f)], capsys, "j.csv:1", "j1,j2,j3,j4,j5,j6")


# --- the loop: measure, calibrate, verify, emit ----------------------------------------------------


def _wobj(text: str, name: str) -> np.ndarray:
    m = re.search(rf"wobjdata {name} := \[\w+,\w+,\"\",\[\[([^\]]+)\],\[([^\]]+)\]\]", text)
    assert m, text[:400]
    xyz = [float(v) for v in m.group(1).split(",")]
    q = [float(v) for v in m.group(2).split(",")]
    return cv.pose_from_abb(xyz, q)


def _m(T_mm):
    return sp.pose(T_mm[:3, :3], T_mm[:3, 3] / 1000.0)


def _same(T1, T2, mm=0.002, deg=0.001):
    """Two poses (metres) within ``mm`` and ``deg``."""
    assert np.linalg.norm(T1[:3, 3] - T2[:3, 3]) * 1000.0 < mm, (T1, T2)
    assert np.degrees(sp.angle_between(T1[:3, :3], T2[:3, :3])) < deg


def test_the_bundled_example_loop(tmp_path, capsys):
    """examples/fixture_calib: calibrate --write, then emit: the work object is the measured frame,
    and what the frame holds moved with it (the pick targets, the plate, the boxes), the rest not."""
    d = _copy(tmp_path, "fixture_calib")
    before = (d / "cell.toml").read_text()
    cad = load_cell(d)
    j = _calibrate(["frame", str(d), "--points", str(d / "points.csv"), "--frame", "frame_fixture", "--write",
                    "--json"], capsys)
    assert list(j) == ["frame", "xyz_mm", "quat_wxyz", "residuals_mm", "rms_mm", "max_mm", "outliers", "shift_mm",
                       "turn_deg", "cad"]
    assert j["frame"] == "frame_fixture" and j["outliers"] == [] and j["rms_mm"] < 0.05
    # the drawn pose beside the measured one: their distance is the shift
    assert math.dist(j["cad"]["xyz_mm"], j["xyz_mm"]) == pytest.approx(j["shift_mm"], abs=1e-6)
    assert 1.5 < j["shift_mm"] < 3.0 and 0.4 < j["turn_deg"] < 0.6
    after = (d / "cell.toml").read_text()
    assert after.startswith(before)  # the user's text (comments too) kept; the pose added below it
    assert '[calibration.frame_fixture]\nxyz_mm = [' in after and 'date = "2026-01-01T00:00Z"' in after
    T_meas = cv.pose_from_interface(j["xyz_mm"], j["quat_wxyz"])

    cell = load_cell(d)
    D = cell.frame.T_U_B @ sp.inv(cad.frame.T_U_B)
    assert np.linalg.norm(D[:3, 3]) > 1e-3
    for a, b in ((cell.steps, cad.steps), (cell.parts, cad.parts), (cell.obstacles, cad.obstacles)):
        for x, y in zip(a, b, strict=True):
            Tx = x.T_U_T if hasattr(x, "T_U_T") else x.T_U_X
            Ty = y.T_U_T if hasattr(y, "T_U_T") else y.T_U_X
            expect = D @ Ty if x.frame == "frame_fixture" else Ty
            assert np.allclose(Tx, expect, atol=1e-12), x.name
            if hasattr(x, "mesh"):
                assert np.allclose(x.mesh.vertices, sp.transform_points(D if x.frame else np.eye(4),
                                                                        y.mesh.vertices), atol=1e-12)
    assert {b.name for b in cell.obstacles if b.frame} == {"fixture_plate"}
    (c,) = cell.calibrated
    assert c.name == "frame_fixture" and c.points == 5 and abs(c.shift_mm - j["shift_mm"]) < 1e-3

    rc, out, err = run(["inspect", str(d)], capsys)
    assert rc == 0 and "calibrated  frame_fixture" in out and "  CAD       xyz_mm 260.000 -300.000" in out

    rc, out, err = run(["emit", str(d), "--out", str(tmp_path / "out"), "--no-replay"], capsys)
    assert rc == 0, err
    _same(_wobj((tmp_path / "out" / "FIXCALIB.mod").read_text(), "frame_fixture"), T_meas)


def test_the_cells_placement_moves_the_robot(tmp_path, capsys):
    """Without --frame the fit is the cell origin in the robot base (where the robot really stands):
    the robot moves in {U}, the frame does not, and the work object is ``T_R_U @ T_U_B``."""
    d = _copy(tmp_path, "pick_place")
    cad = load_cell(d)
    table = sp.pose(None, [0.2, -0.38, 0.0])  # points on the table, drawn in {U}
    p = d / "points.csv"
    E = sp.pose(sp.rot_z(np.radians(-0.3)), [2.0, 1.0, -0.5])  # T_R_U as built, mm
    p.write_text(_points(table, E, [(0, 0, 0), (400, 0, 0), (400, 700, 0), (0, 700, 0), (200, 0, -20)]))
    j = _calibrate(["frame", str(d), "--points", str(p), "--write", "--json"], capsys)
    assert j["frame"] == "cell"
    T_R_U = cv.pose_from_interface(j["xyz_mm"], j["quat_wxyz"])
    T_table = _mm(table)
    _same(T_R_U, _m(T_table @ E @ sp.inv(T_table)), mm=1e-3)  # the error, applied at the table
    cell = load_cell(d)
    assert np.allclose(cell.frame.T_U_B, cad.frame.T_U_B)
    assert np.allclose(cell.T_U_M, sp.inv(T_R_U) @ sp.inv(load_robot("abb_irb120").T_M_R), atol=1e-7)
    ped, ped0 = cell.robot_base.pedestal[0], cad.robot_base.pedestal[0]
    assert np.allclose(ped.T_U_X, cell.T_U_M @ sp.inv(cad.T_U_M) @ ped0.T_U_X, atol=1e-12)
    rc, out, err = run(["emit", str(d), "--out", str(tmp_path / "out"), "--no-replay"], capsys)
    assert rc == 0, err
    _same(_wobj((tmp_path / "out" / "PICKPLACE.mod").read_text(), "frame_table"), T_R_U @ cad.frame.T_U_B)


def test_krl_base_is_the_measured_frame(tmp_path, capsys):
    """The 3-point method (origin, x, xy) on kuka_pick's frame_table; the program's $BASE is the result."""
    d = _copy(tmp_path, "kuka_pick")
    cad = load_cell(d)
    p = d / "points.csv"
    p.write_text(_points(cad.frame.T_U_B, ERROR, [(0, 0, 0), (200, 0, 0), (50, 150, 0)], ["origin", "x", "xy"],
                         _T_R_U(cad)))
    j = _calibrate(["frame", str(d), "--points", str(p), "--frame", "frame_table", "--write", "--json"], capsys)
    T_meas = cv.pose_from_interface(j["xyz_mm"], j["quat_wxyz"])
    _same(T_meas, _T_R_U(cad) @ cad.frame.T_U_B @ _m(ERROR), mm=1e-3)
    rc, out, err = run(["emit", str(d), "--out", str(tmp_path / "out"), "--no-replay"], capsys)
    assert rc == 0, err
    src = (tmp_path / "out" / "KUKAPICK.src").read_text()
    m = re.search(r"\$BASE = \{X ([-\d.]+),Y ([-\d.]+),Z ([-\d.]+),A ([-\d.]+),B ([-\d.]+),C ([-\d.]+)\}", src)
    assert m, src[:600]
    v = [float(x) for x in m.groups()]
    _same(cv.pose_from_kuka(v[:3], v[3:]), T_meas, mm=1e-3, deg=1e-4)


def test_ls_uframe_comment_is_the_measured_frame(tmp_path, capsys):
    d = _copy(tmp_path, "lrmate_cell")
    cad = load_cell(d)
    p = d / "points.csv"
    p.write_text(_points(cad.frame.T_U_B, ERROR, CORNERS, T_R_U_m=_T_R_U(cad)))
    j = _calibrate(["frame", str(d), "--points", str(p), "--frame", "FRAME_TABLE", "--write", "--json"], capsys)
    T_meas = cv.pose_from_interface(j["xyz_mm"], j["quat_wxyz"])
    _same(T_meas, _T_R_U(cad) @ cad.frame.T_U_B @ _m(ERROR), mm=1e-3)  # Fanuc: {R} 330 mm above the foot
    rc, out, err = run(["emit", str(d), "--out", str(tmp_path / "out"), "--no-replay"], capsys)
    assert rc == 0, err
    ls = (tmp_path / "out" / "LRMATE.LS").read_text()
    m = re.search(r"!UF 1 = frame_table \(World\) ;\s+\d+:\s+!XYZ ([-\d. ]+) ;\s+\d+:\s+!WPR ([-\d. ]+) ;", ls)
    assert m, ls[:1200]
    xyz, wpr = ([float(x) for x in g.split()] for g in m.groups())
    _same(cv.pose_from_fanuc(xyz, wpr), T_meas, mm=1e-3, deg=1e-3)


def test_tool_write_keeps_the_comment(tmp_path, capsys):
    """Six IRB 120 joint sets touching one point (from the OPW IK) -> the TCP, stored in [tool] xyz_mm."""
    spec = load_robot("abb_irb120")
    t, c = np.array([5.0, -8.0, 125.0]), np.array([380.0, 40.0, 60.0])
    rows = []
    for rx, ry in ((25, 0), (-25, 0), (0, 25), (0, -25), (18, 18), (-18, -18)):
        R = sp.rot_y(np.pi) @ sp.rot_x(np.radians(rx)) @ sp.rot_y(np.radians(ry))
        T_R_F = sp.pose(R, (c - R @ t) / 1000.0)
        q, ok = ik_branches(spec.opw, T_M_F_from_T_R_F(spec, T_R_F))
        qi = next(x for x in q[ok] if spec.within_limits(x))
        rows.append(",".join(f"{v:.3f}" for v in np.degrees(spec.to_controller(qi))))
    f = tmp_path / "j.csv"
    f.write_text("j1,j2,j3,j4,j5,j6\n" + "\n".join(rows) + "\n")
    d = _copy(tmp_path, "pick_place")
    j = _calibrate(["tool", "abb_irb120", "--joints", str(f), "--json", "--write", str(d)], capsys)
    assert list(j) == ["xyz_mm", "pivot_mm", "residuals_mm", "rms_mm"]
    assert np.linalg.norm(np.array(j["xyz_mm"]) - t) < 0.05 and np.linalg.norm(np.array(j["pivot_mm"]) - c) < 0.05
    text = (d / "cell.toml").read_text()
    line = next(x for x in text.splitlines() if x.startswith("xyz_mm"))
    assert line.startswith(f"xyz_mm = [{round(j['xyz_mm'][0], 4)}") and line.endswith("# finger tips, 110 mm "
                                                                                       "from the flange along its Z")
    assert load_cell(d).config.tool.xyz_mm == pytest.approx(tuple(j["xyz_mm"]), abs=1e-3)


def test_the_example_is_rebuilt_identically(tmp_path):
    """tools/make_examples.py writes examples/fixture_calib/cell.step: rebuilt, it is the same cell."""
    import importlib.util

    from olpsim.cli.inspect_cmd import cell_to_json
    from olpsim.files import clean
    from olpsim.scene import load_config, read_cell

    spec = importlib.util.spec_from_file_location("make_examples", examples_dir().parent / "tools" /
                                                  "make_examples.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    step = mod.build("fixture_calib", tmp_path / "cell.step")
    committed = examples_dir() / "fixture_calib"
    rebuilt = read_cell(step, load_config(committed / "cell.toml"))
    assert clean(cell_to_json(rebuilt), 9) == clean(cell_to_json(load_cell(committed)), 9)
    held = {s.name for s in rebuilt.steps if s.frame} | {b.name for b in rebuilt.parts + rebuilt.obstacles if b.frame}
    assert held == {"step_1A", "step_3A", "part_box1", "part_box2", "fixture_plate"}


def _measured(d: Path, name: str, T_R_B) -> None:
    p = cv.interface_from_pose(T_R_B)
    with open(d / "cell.toml", "a") as f:
        f.write(f"\n[calibration.{name}]\nxyz_mm = {p['xyz_mm']}\nquat_wxyz = {p['quat_wxyz']}\n")


def test_every_post_reads_the_measured_frame_from_the_plan(tmp_path):
    """The plan's frames (what RAPID, INFORM, KRL and LS print) hold the measured T_R_B."""
    from olpsim import pipeline

    d = _copy(tmp_path, "fixture_calib")
    cad = load_cell(d)
    T = cad.frame.T_U_B @ _m(ERROR)  # the robot stands at {U}: T_R_B = T_U_B
    _measured(d, "frame_fixture", T)
    program = pipeline.plan(load_cell(d))
    _same(dict(program.frames)["frame_fixture"], T, mm=1e-6, deg=1e-6)
    assert any(n.code == "calibrated" and n.where == "frame_fixture" for n in program.notes)  # the report says so
    # the held targets are programmed in the frame as drawn: T_B_T did not change
    cad_program = pipeline.plan(cad)
    from olpsim.plan import ir

    pairs = [(a, b) for a, b in zip(ir.motions(program), ir.motions(cad_program), strict=True) if a.target]
    assert len(pairs) == 12
    for a, b in pairs:
        assert a.target.frame == b.target.frame == "frame_fixture"
        same = np.allclose(a.target.T_B_T, b.target.T_B_T, atol=1e-9)
        # the picks (held by the frame) are where the drawing puts them in it; the places on the table are not
        assert same == (a.source in ("step_1A", "step_3A")), a.source


def test_verification_runs_on_the_cell_as_built(tmp_path, capsys):
    """The fixture measured 300 mm farther out: its pick targets are out of the IRB 120's reach, and
    verify fails (exit 1) although the drawing passes."""
    d = _copy(tmp_path, "fixture_calib")
    cad = load_cell(d)
    _measured(d, "frame_fixture", sp.pose(None, [0.3, 0.0, 0.0]) @ cad.frame.T_U_B)
    rc, out, err = run(["verify", str(d), "--no-replay"], capsys)
    assert rc == 1, (out, err)
    assert "unreachable" in out or "reach" in out, out


def test_inform_user_frame_is_the_measured_frame(tmp_path, capsys):
    """A small Motoman MH5 cell with a frame (tests/_cells.py): the job's USER frame comment holds the
    measured pose (the controller's user-frame file must hold it; the job prints it)."""
    from olpsim.scene import step_writer as sw

    from _cells import two_steps, write_cell

    def build(w):
        two_steps(w)
        w.add("frame_t", w.part("marker", sw.box(20, 20, 1)), sp.pose(sp.rot_z(np.radians(20)), (300, -200, 0)))

    toml = 'robot = "motoman_mh5"\n[program]\nframe = "frame_t"\n[operations.C]\ndo = 3\nwait_s = 0.5\n'
    d = write_cell(tmp_path / "mh5", build, toml)
    cad = load_cell(d)
    p = d / "points.csv"
    T_R_U = _T_R_U(cad)  # the MH5's base {R} is 330 mm above its foot
    assert abs(T_R_U[2, 3] + 0.33) < 1e-9
    p.write_text(_points(cad.frame.T_U_B, ERROR, CORNERS, T_R_U_m=T_R_U))
    j = _calibrate(["frame", str(d), "--points", str(p), "--frame", "frame_t", "--write", "--json"], capsys)
    T_meas = cv.pose_from_interface(j["xyz_mm"], j["quat_wxyz"])
    _same(T_meas, T_R_U @ cad.frame.T_U_B @ _m(ERROR), mm=1e-3)
    rc, out, err = run(["emit", str(d), "--out", str(tmp_path / "out"), "--no-replay"], capsys)
    assert rc == 0, err
    (jbi,) = (tmp_path / "out").glob("*.JBI")
    text = jbi.read_text()
    m = re.search(r"'USER 1 = frame_t \(base\):\r?\n'([-\d., ]+)\r?\n'([-\d., ]+)\r?\n", text)
    assert m, text[:1500]
    v = [float(x) for x in (m.group(1) + m.group(2)).split(",") if x.strip()]
    assert len(v) == 6, m.group(1)
    _same(cv.pose_from_motoman(v[:3], v[3:]), T_meas, mm=2e-3, deg=2e-3)


def test_store_edits_the_text_minimally(tmp_path):
    """write_pose/write_tcp: a missing cell.toml is created; a second write of one frame replaces its table
    (matched ignoring case); everything else, comments included, is kept; a refused text is not written."""
    from olpsim._toml import tomllib
    from olpsim.calibrate.store import write_pose, write_tcp
    from olpsim.errors import InputError

    p = tmp_path / "cell.toml"
    write_pose(p, "frame_a", [1, 2, 3], [1, 0, 0, 0], 4, 0.01)
    d = tomllib.loads(p.read_text())
    assert d["calibration"]["frame_a"] == {"xyz_mm": [1.0, 2.0, 3.0], "quat_wxyz": [1.0, 0.0, 0.0, 0.0], "points": 4,
                                           "rms_mm": 0.01, "date": "2026-01-01T00:00Z"}
    text = '# my cell\nrobot = "abb_irb120"   # the arm\n\n[calibration.FRAME_A]\nxyz_mm = [0, 0, 0]\n' \
           'quat_wxyz = [1, 0, 0, 0]\n\n[tool]\nmass_kg = 1.0  # heavy\n'
    p.write_text(text)
    write_pose(p, "frame_a", [4, 5, 6], [0, 0, 0, 1], 5, 0.02)
    write_tcp(p, [0.5, -0.25, 120.125])
    new = p.read_text()
    assert new.startswith('# my cell\nrobot = "abb_irb120"   # the arm\n') and "mass_kg = 1.0  # heavy" in new
    d = tomllib.loads(new)
    assert list(d["calibration"]) == ["FRAME_A"] and d["calibration"]["FRAME_A"]["xyz_mm"] == [4.0, 5.0, 6.0]
    assert d["tool"]["xyz_mm"] == [0.5, -0.25, 120.125]
    before = p.read_bytes()
    with pytest.raises(InputError, match="xyz_mm"):
        write_tcp(p, [1e6, 0, 0])  # beyond the bound of [tool] xyz_mm: refused by the reader, nothing written
    assert p.read_bytes() == before
