"""RAPID post-processor: the bundled pick_place cell (verified once) and synthetic programs
with what the example does not use (MoveC, loops, zones, WaitDI, a work object)."""

from __future__ import annotations

import datetime as dt
import re
from pathlib import Path

import numpy as np
import pytest

from olpsim import conventions as cv
from olpsim import spatial as sp
from olpsim.codegen import CodegenError, Job, ToolLoad, compare, job_from_report, render
from olpsim.codegen.rapid.names import RAPID_RESERVED, RapidNames, rapid_ident_ok
from olpsim.codegen.rapid.reader import read_rapid
from olpsim.ik.program import solve_program
from olpsim.pipeline import check
from olpsim.plan import ir
from olpsim.robot import load_robot
from olpsim.scene import load_cell

ROOT = Path(__file__).resolve().parents[3]
EPOCH = {"SOURCE_DATE_EPOCH": "1767225600"}
DOWN = sp.quat_to_matrix([0.0, 0.0, 1.0, 0.0])
IDENT = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,31}$")


@pytest.fixture(scope="module")
def pick():
    cell = load_cell(ROOT / "examples" / "pick_place")
    report = check(cell, replay=False)
    assert report.ok, report.text()
    job = job_from_report(report, cell, environ=EPOCH)
    files = render(job)
    return cell, report, job, files


def synthetic_job(frame=None, cycles=3, mass=1.2, name="SYNTH"):
    """home, a joint move, a linear move with a 3 mm zone, two arcs, IO and waits (in a loop), home."""
    spec = load_robot("abb_irb120")
    tool = sp.pose(None, [0, 0, 0.1])
    fname, T_R_B = frame or ("base", np.eye(4))
    B = sp.inv(T_R_B)
    c = np.array([0.35, 0.0, 0.30])

    def tgt(dx, dy, dz=0.0):
        return ir.Target(fname, B @ sp.pose(DOWN, c + np.array([dx, dy, dz]) / 1000.0))

    s = ir.Speed(joint_pct=20.0, tcp=0.1)
    body = (
        ir.MoveJ("step_1", tgt(50, 0, 50), s, label="approach"),
        ir.MoveL("step_1", tgt(50, 0), s, ir.Zone(False, 0.003), label="target"),
        ir.MoveC("path_2", tgt(0, 50), tgt(-50, 0), s, label="arc"),
        ir.MoveC("path_2", tgt(0, -50), tgt(50, 0), s, label="arc"),
        ir.SetDO("step_1", 3, True, "A"),
        ir.WaitDI("step_1", 4, True, 2.0),
        ir.Wait("step_1", 0.25),
        ir.Comment("done"),
        ir.SetDO("step_1", 3, False, "B"),
    )
    home = tuple(spec.home)
    mid = (ir.Loop(cycles, body),) if cycles > 1 else body
    prog = ir.Program(name, spec.name, ir.ro(tool), ((fname, ir.ro(T_R_B)),),
                      (ir.MoveJ("home", None, s, joints=home, label="home"), *mid,
                       ir.MoveJ("home", None, s, joints=home, label="home")), home)
    solved = solve_program(prog, spec)
    assert all(m.joints is not None for m in solved.motions)
    durations = {m.number: 1.0 for m in solved.motions}
    durations[1] = 0.0
    return Job(solved, spec, ToolLoad("torch", tool, mass, (0.0, 0.0, 40.0)),
               dt.datetime(2024, 1, 2, 3, 4, tzinfo=dt.timezone.utc), durations, "synthetic", "olpsim test")


def text_of(files) -> str:
    (name, text), = files.items()
    return text


# --- the bundled example -------------------------------------------------------------

DECL = re.compile(r"^\s*LOCAL (?:PERS|CONST) (\w+) (\w+) := (.*);$")


def declared(text: str) -> dict[str, tuple[str, str]]:
    """name -> (type, value) of the module's declarations, read here without the reader."""
    return {m.group(2): (m.group(1), m.group(3)) for ln in text.splitlines() if (m := DECL.match(ln))}


def test_one_module_named_like_the_program(pick):
    _, _, _, files = pick
    assert list(files) == ["PICKPLACE.mod"]
    text = text_of(files)
    assert read_rapid(text).name == "PICKPLACE" and "  PROC main()" in text.splitlines()


def test_round_trip_every_target_and_confdata(pick):
    _, report, job, files = pick
    assert compare(job, files) == []
    # and independently of compare(): every robtarget against the verified plan
    prog = read_rapid(text_of(files))
    moves = [m for m in prog.moves if m.kind in ("MoveJ", "MoveL")]
    cart = [m for m in report.solved.motions if m.instruction.target is not None]
    assert len(moves) == len(cart) == 18  # 6 steps: approach, target, retract
    for st, m in zip(moves, cart, strict=True):
        T, want = st.target.T_B_T, m.instruction.target.T_B_T
        assert np.linalg.norm(T[:3, 3] - want[:3, 3]) * 1000 <= 1e-3
        assert np.degrees(sp.angle_between(T[:3, :3], want[:3, :3])) <= 1e-3
        assert list(st.target.config) == list(cv.abb_confdata(m.joints, m.branch.rear, m.branch.elbow_down))
    text = text_of(files)
    rob = [v for t, v in declared(text).values() if t == "robtarget"]
    assert len(rob) == 18 and all(v.endswith(",[9E9,9E9,9E9,9E9,9E9,9E9]]") for v in rob)
    assert [m.kind for m in prog.moves].count("MoveAbsJ") == 2


def test_round_trip_detects_a_changed_target(pick):
    _, _, job, files = pick
    (name, text), = files.items()
    bad = text.replace("[[80.000,160.000,20.000]", "[[80.002,160.000,20.000]", 1)
    assert bad != text
    assert [(d.code, d.motion, d.at.line) for d in compare(job, {name: bad})] == [("target", 3, 10)]
    bad = text.replace("[-1,0,-1,0]", "[-1,0,-1,1]", 1)
    assert [(d.code, d.want, d.got) for d in compare(job, {name: bad})] == [("config", (-1, 0, -1, 0), (-1, 0, -1, 1))]


def test_tool_and_work_object_from_the_cell(pick):
    cell, report, _, files = pick
    prog = read_rapid(text_of(files))
    (tool,) = prog.tools
    assert tool.name == "gripper" and tool.robhold is True
    np.testing.assert_allclose(tool.T_F_T, sp.pose(None, [0, 0, 0.110]), atol=1e-12)
    assert tool.mass_kg == pytest.approx(0.6) and tool.cog == pytest.approx((0.0, 0.0, 0.05))
    (wobj,) = prog.frames
    assert wobj.name == "frame_table" and (wobj.robot_held, wobj.moving, wobj.unit) == (False, False, "")
    np.testing.assert_allclose(wobj.T_R_B, report.solved.program.frame("frame_table"), atol=1e-9)


def test_format_rules(pick):
    _, _, _, files = pick
    text = text_of(files)
    assert not text.startswith("%%%") and "%%%" not in text
    assert "\r\n" in text and "\n" not in text.replace("\r\n", "") and "\r\r" not in text
    assert re.search(r",\s*\\", text) is None  # no comma before an optional argument
    decl = [ln.strip() for ln in text.splitlines() if re.match(r"^\s*(LOCAL )?(PERS|CONST|VAR) ", ln)]
    assert decl and all(d.startswith(("LOCAL PERS ", "LOCAL CONST ")) for d in decl)
    assert "ConfJ \\On;" in text and "ConfL \\On;" in text
    for q in re.findall(r"\],\[(-?\d\.\d+),(-?\d\.\d+),(-?\d\.\d+),(-?\d\.\d+)\]", text):
        assert abs(sum(float(v) ** 2 for v in q) - 1.0) < 1e-5


def test_identifiers_are_legal_and_unique(pick):
    _, _, _, files = pick
    text = text_of(files)
    names = [read_rapid(text).name, "main", *declared(text)]
    for n in names:
        assert IDENT.match(n) and n.upper() not in RAPID_RESERVED, n
    assert len({n.upper() for n in names}) == len(names)


def test_speed_and_zone_data_exist(pick):
    _, _, _, files = pick
    text = text_of(files)
    data = declared(text)
    mine = {k for k, (t, _) in data.items() if t in ("speeddata", "zonedata")}
    predefined = {"fine", "v100", "v1000"} | {f"z{z}" for z in (0, 1, 5, 10, 15, 20, 30, 40, 50)}
    for st in re.findall(r"Move\w+ [^;]*;", text):
        speed, zone = re.match(r"Move\w+ (?:\w+, )+?(\w+)(?:\\T:=[0-9.]+)?, (\w+), ", st).groups()
        assert speed in mine | predefined and zone in mine | predefined, st
    # 150 mm/s with the verified 180 deg/s reorientation is not the predefined v150 (500 deg/s)
    assert {k: v for k, (t, v) in data.items() if t == "speeddata"} == {"vl150": "[150,180,5000,1000]"}


def test_joint_moves_carry_the_verified_duration(pick):
    _, report, _, files = pick
    prog = read_rapid(text_of(files))
    moves = {m.number: m for m in report.moves}
    joint = [s for s in prog.moves if s.kind in ("MoveJ", "MoveAbsJ")]
    jm = [m for m in report.solved.motions if isinstance(m.instruction, ir.MoveJ)]
    assert joint[0].duration is None and joint[0].tcp == 0.1  # v100, from wherever the robot stands
    for st, m in zip(joint[1:], jm[1:], strict=True):
        assert st.duration == pytest.approx(moves[m.number].t1 - moves[m.number].t0, abs=5e-4)


def test_render_is_deterministic(pick):
    cell, report, _, files = pick
    again = render(job_from_report(report, cell, environ=EPOCH))
    assert again == files
    later = text_of(render(job_from_report(report, cell, environ={"SOURCE_DATE_EPOCH": "1767312000"})))
    diff = [(a, b) for a, b in zip(text_of(files).splitlines(), later.splitlines(), strict=True) if a != b]
    assert len(diff) == 1 and "2026-01-02 00:00" in diff[0][1]


# --- synthetic programs --------------------------------------------------------------

def test_movec_loop_io_and_declared_zone():
    job = synthetic_job(("frame_a", sp.pose(None, [0.25, -0.05, 0.0])))
    files = render(job)
    assert compare(job, files) == []
    text = text_of(files)
    statements = [s.strip() for s in text.splitlines()[text.splitlines().index("  PROC main()") + 1:]]
    assert statements[:3] == ["ConfJ \\On;", "ConfL \\On;", "! home"]
    assert [s for s in statements if s.startswith(("FOR", "ENDFOR"))] == ["FOR cycle FROM 1 TO 3 DO", "ENDFOR"]
    # the verified radius for TCP, orientation and external axes alike (docs/blending.md)
    assert "LOCAL CONST zonedata zr3 := [FALSE,3,3,3,0.45,3,0.45];" in text
    assert "WaitDI di4, 1\\MaxTime:=2;" in text and "SetDO do3, 1;" in text and "WaitTime 0.250;" in text
    prog = read_rapid(text)
    circ = [m for m in prog.moves if m.kind == "MoveC"]
    assert len(circ) == 2 * 3  # unrolled: two arcs a cycle
    solved = [m for m in job.solved.motions if isinstance(m.instruction, ir.MoveC)]
    for st, m in zip(circ, solved * 3, strict=True):
        assert list(st.via.config) == list(cv.abb_confdata(m.via_joints, m.via_branch.rear, m.via_branch.elbow_down))
        assert list(st.target.config) == list(cv.abb_confdata(m.joints, m.branch.rear, m.branch.elbow_down))


@pytest.mark.parametrize(("old", "new", "code"), [
    ("MoveC c0004, p0004", "MoveC p0004, c0004", "target"),
    ("FOR cycle FROM 1 TO 3 DO", "FOR cycle FROM 1 TO 2 DO", "missing"),
    ("FOR cycle FROM 1 TO 3 DO", "FOR cycle FROM 1 TO 4 DO", "extra"),
    ("WaitDI di4, 1\\MaxTime:=2;", "WaitDI di4, 1\\MaxTime:=3;", "timeout"),
    ("WaitDI di4, 1\\MaxTime:=2;", "WaitDI di4, 1;", "timeout"),
    ("WaitDI di4, 1", "WaitDI di5, 1", "signal"),
    ("WaitDI di4, 1", "WaitDI di4, 0", "value"),
])
def test_round_trip_detects_an_edit_of_the_synthetic_module(old, new, code):
    job = synthetic_job()
    files = render(job)
    (name, text), = files.items()
    bad = text.replace(old, new)
    assert bad != text and code in [d.code for d in compare(job, {name: bad})]


def test_tool_without_load_is_refused():
    with pytest.raises(CodegenError, match="mass"):
        render(synthetic_job(mass=0.0))


def test_names_clash_case_insensitively_and_avoid_reserved_words():
    job = synthetic_job(name="MAIN", cycles=1)
    text = text_of(render(job))
    assert "  PROC main()" in text.splitlines() and read_rapid(text).name.upper() != "MAIN"
    names = RapidNames()
    a, b = names.take("Tool"), names.take("TOOL")
    assert a != b and a.upper() != b.upper()
    assert rapid_ident_ok(names.take("MODULE")) and names.take("MODULE").upper() != "MODULE"
    long = names.take("x" * 40)
    assert len(long) <= 32 and rapid_ident_ok(long)
    assert rapid_ident_ok(names.take("3rd-frame"))
    assert not rapid_ident_ok("ENDFOR") and not rapid_ident_ok("_a") and not rapid_ident_ok("a" * 33)


def test_independent_rapid_checker_accepts_the_module(pick, tmp_path):
    """rapidchecker (PyPI, AGPL: a run-time tool, never vendored) as a second opinion, when installed."""
    import os
    import subprocess
    import sys

    py = os.environ.get("RAPIDCHECKER_PYTHON", sys.executable)  # e.g. a separate venv holding it
    if subprocess.run([py, "-c", "import rapidchecker"], capture_output=True).returncode != 0:
        pytest.skip("rapidchecker is not installed (pip install rapidchecker, or set RAPIDCHECKER_PYTHON)")
    for name, files in (("PICKPLACE.mod", pick[3]), ("SYNTH.mod", render(synthetic_job()))):
        (tmp_path / name).write_bytes(text_of(files).encode("ascii"))
        r = subprocess.run([py, "-m", "rapidchecker", str(tmp_path / name)], capture_output=True,
                           text=True, cwd=tmp_path)
        assert r.returncode == 0, r.stdout + r.stderr


def test_read_back_refuses_anything_but_crlf(pick):
    """The RAPID reader takes any line ending; the read-back insists on CRLF throughout."""
    _, _, job, files = pick
    (name, text), = files.items()
    for bad in (text.replace("\r\n", "\n"), text.replace("\r\n", "\r\r\n", 1), text[:-2],
                text.replace("\r\n", "\r", 1)):
        problems = compare(job, {name: bad}, "rapid")
        assert "file" in [d.code for d in problems], problems


def test_a_tool_or_work_object_difference_names_its_declaration(pick):
    _, _, job, files = pick
    (name, text), = files.items()
    bad = text.replace("[0.6,[0,0,50]", "[0.7,[0,0,50]").replace("[[0,0,0],[1,0,0,0]]];", "[[5,0,0],[1,0,0,0]]];")
    found = {d.code: d for d in compare(job, {name: bad})}
    assert found["tool.mass_kg"].at.line == 6 and found["frame.oframe"].at.line == 7
