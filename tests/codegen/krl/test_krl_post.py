"""KUKA KRL (issue 17): the KR 6 R900 sixx's flange frame, Status and Turn, and the .src/.dat post,
on the bundled kuka_pick cell and on synthetic jobs with what the example does not use (two frames,
nested loops, a wait's time-out, short dwells). Every field's edit: test_krl_fields.py.

Status/Turn definitions and their sources: docs/krl.md §3.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from olpsim import conventions as cv
from olpsim.cli import main
from olpsim.codegen import job_from_report, post_for, render
from olpsim.codegen.krl.reader import read_krl
from olpsim.errors import InputError
from olpsim.ik import elbow_boundary_q3, solve
from olpsim.ik.select import branch_of
from olpsim.pipeline import check
from olpsim.robot import load_robot
from olpsim.robot.pin_model import Kinematics
from olpsim.scene import load_cell

from _robots import OPW_KRL

ROOT = Path(__file__).resolve().parents[3]
EPOCH = {"SOURCE_DATE_EPOCH": "1767225600"}
KUKA = "kuka_kr6_r900"


def test_the_library_has_a_krl_arm():
    assert KUKA in OPW_KRL


def test_flange_at_kuka_home_reads_a0_b90_c0():
    """$TOOL null, $BASE null: A2 -90, A3 +90 is X 525, Z 890, A 0, B 90, C 0 (robots/kuka_kr6_r900/README.md)."""
    spec = load_robot(KUKA)
    T = Kinematics(spec).fk(np.radians([0, -90, 90, 0, 0, 0]))
    xyz, abc = cv.kuka_from_pose(T)
    assert xyz == pytest.approx([525, 0, 890], abs=1e-9)
    assert abc == pytest.approx((0, 90, 0), abs=1e-9)


def test_axis_senses_are_kukas():
    """A1 positive turns the arm towards -y (KUKA: counter-clockwise seen from above is negative)."""
    spec = load_robot(KUKA)
    kin = Kinematics(spec)
    assert kin.fk(np.radians([30, -90, 90, 0, 0, 0]))[1, 3] < 0
    assert spec.opw is not None and spec.opw.signs == (-1, 1, 1, -1, 1, -1)


def _st(spec, q):
    b = branch_of(spec, q)
    return cv.kuka_status(q, b.rear, b.elbow_down), cv.kuka_turn(q)


def test_status_turn_at_home_and_the_stretched_angle():
    spec = load_robot(KUKA)
    assert _st(spec, np.radians([0, -90, 90, 0, 30, 0])) == (2, 2)  # KUKA's 'B010', A2 < 0
    assert _st(spec, np.radians([0, -90, 90, 0, -30, 0])) == (6, 2 + 16)
    phi = np.degrees(elbow_boundary_q3(spec.opw))
    assert phi == pytest.approx(np.degrees(np.arctan2(35, 420)), abs=1e-9)  # 4.764 deg
    below = np.radians([0, -90, phi - 0.0005, 0, 30, 0])
    above = np.radians([0, -90, phi + 0.0005, 0, 30, 0])
    assert _st(spec, below)[0] & 2 == 0 and _st(spec, above)[0] & 2 == 2
    assert cv.kuka_turn(np.zeros(6)) == 0  # 0 deg counts as positive
    assert cv.kuka_turn(np.radians([-1e-4, 0, 0, 0, 0, 0])) == 1
    assert cv.kuka_turn([0, 0, 0, -1e-16, 0, -1e-9]) == 0  # IK round-off of an exact 0: still 0


def _turn_matches(turn: int, q, eps: float = 1e-7) -> bool:
    """Turn bits of ``q`` equal ``turn``, an axis within ``eps`` rad of 0 matching either bit (the IK
    gives back an exact 0 as +-1e-17, and near the stretched elbow to ~1e-9 rad: the same joint
    value, whichever sign the controller reads)."""
    return all(abs(v) <= eps or bool(turn >> i & 1) == (v < 0) for i, v in enumerate(q))


def _resolve(spec, q):
    """Joints re-solved from (pose, S, T): among all in-limit IK solutions the one whose S/T match."""
    T = Kinematics(spec).fk(q)
    s_want, t_want = _st(spec, q)
    return [s.joints for s in solve(spec, T)
            if _st(spec, s.joints)[0] == s_want and _turn_matches(t_want, s.joints)]


_SPEC = load_robot(KUKA)
_BOUNDARY = [(2, np.degrees(elbow_boundary_q3(_SPEC.opw)))] + [(i, 0.0) for i in range(6) if i != 4]


@st.composite
def configurations(draw):
    lo, hi = np.degrees(_SPEC.lower), np.degrees(_SPEC.upper)
    q = [draw(st.floats(float(lo[i]) + 1e-3, float(hi[i]) - 1e-3)) for i in range(6)]
    q[4] = draw(st.sampled_from([-1, 1])) * draw(st.floats(1.0, 119.0))  # off the wrist singularity
    if draw(st.booleans()):  # within 0.001 deg of a bit's boundary
        i, edge = draw(st.sampled_from(_BOUNDARY))
        q[i] = edge + draw(st.floats(-1e-3, 1e-3).filter(lambda d: abs(d) > 1e-5))
    return np.radians(q)


@given(configurations())
def test_status_turn_pick_back_the_same_joints(q):
    sols = _resolve(_SPEC, q)
    assert len(sols) == 1, [np.degrees(s).round(4).tolist() for s in sols]
    assert np.abs(sols[0] - q).max() < 1e-7


# --- the post ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def job():
    cell = load_cell(ROOT / "examples" / "kuka_pick")
    report = check(cell, replay=False)
    assert report.ok
    return job_from_report(report, cell, environ=EPOCH)


def test_emit_writes_src_and_dat_that_compare_clean(job):
    post = post_for("krl")
    files = render(job)
    assert sorted(files) == ["KUKAPICK.dat", "KUKAPICK.src"]
    assert post.compare(job, files) == []
    src, dat = files["KUKAPICK.src"], files["KUKAPICK.dat"]
    assert src.startswith("DEF KUKAPICK( )\r\n") and src.endswith("END\r\n")
    assert dat.startswith("DEFDAT KUKAPICK PUBLIC\r\n") and dat.endswith("ENDDAT\r\n")
    assert post.is_generated(src) and post.is_generated(dat)
    assert "TOOL_DATA" not in src and "BASE_DATA" not in src
    for kw in ("PTP XJ", "LIN XP", "CIRC XC", " C_DIS", "$APO.CDIS = 5", "$VEL.CP = 0.15", "$VEL_AXIS[6] = 30",
               "$OUT[1]=TRUE", "WAIT SEC 0.500", "WAIT FOR $IN[2]", "FOR CYCLE = 1 TO 2", "ENDFOR"):
        assert kw in src, kw
    assert all(",S " in s and ",T " in s for s in dat.splitlines() if "E6POS" in s)


def _tamper(files, name, old, new, count=1):
    out = dict(files)
    assert old in out[name]
    out[name] = out[name].replace(old, new, count)
    return out


def _codes(job, files) -> list[str]:
    return [d.code for d in post_for("krl").compare(job, files)]


def test_compare_finds_wrong_status_turn_pose_and_frames(job):
    files = render(job)
    dat = files["KUKAPICK.dat"]
    line = next(s for s in dat.splitlines() if s.startswith("DECL E6POS XP0002"))
    s_val = line.split(",S ")[1].split(",")[0]
    t_val = line.split(",T ")[1].split(",")[0]
    assert "config" in _codes(job, _tamper(files, "KUKAPICK.dat", line, line.replace(f",S {s_val},",
                                                                                       f",S {int(s_val) ^ 1},")))
    assert "config" in _codes(job, _tamper(files, "KUKAPICK.dat", line, line.replace(f",T {t_val},",
                                                                                       f",T {int(t_val) ^ 32},")))
    assert "target" in _codes(job, _tamper(files, "KUKAPICK.dat", line, line.replace("X ", "X 1", 1)))
    assert "frame.T_R_B" in _codes(job, _tamper(files, "KUKAPICK.src", "$BASE = {X 420", "$BASE = {X 421"))
    assert "tool.T_F_T" in _codes(job, _tamper(files, "KUKAPICK.src", "Z 110.0000", "Z 111.0000"))
    assert "zone" in _codes(job, _tamper(files, "KUKAPICK.src", "$APO.CDIS = 5", "$APO.CDIS = 6"))
    lf = {k: v.replace("\r\n", "\n") for k, v in files.items()}
    assert _codes(job, lf) == ["file", "file"]


def test_reader_names_a_line_outside_the_subset():
    with pytest.raises(InputError, match=r"^X\.src:2: 'SPTP XP1'"):
        read_krl("DEF X( )\r\nSPTP XP1\r\nEND\r\n", None, "X.src", "X.dat")
    with pytest.raises(InputError, match=r"^X\.dat:1: 'DEFDAT X PUBLIC': the data list does not end with ENDDAT"):
        read_krl("DEF X( )\r\nEND\r\n", "DEFDAT X PUBLIC\r\n", "X.src", "X.dat")
    with pytest.raises(InputError, match="declared twice"):
        read_krl("DEF X( )\r\nEND\r\n", "DEFDAT X PUBLIC\r\nDECL E6AXIS A={A1 0}\r\nDECL E6AXIS a={A1 0}\r\nENDDAT\r\n",
                 "X.src", "X.dat")


def test_names_are_krl_identifiers():
    from olpsim.codegen.krl.names import KrlNames, krl_ident_ok

    n = KrlNames()
    a, b = n.take("a very long program name with spaces"), n.take("A VERY LONG PROGRAM NAME WITH SPACES")
    assert krl_ident_ok(a) and krl_ident_ok(b) and a.upper() != b.upper() and len(b) <= 24
    assert n.take("END") != "END"
    assert post_for("krl").file_names("9 lives", load_robot(KUKA)) == ["P_9_lives.src", "P_9_lives.dat"]


def test_cli_emit_writes_src_and_dat(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["emit", str(ROOT / "examples" / "kuka_pick"), "--robot", KUKA, "--lang", "krl",
                 "--out", str(out), "--no-replay"]) == 0
    assert (out / "KUKAPICK.src").is_file() and (out / "KUKAPICK.dat").is_file()


def test_a_non_integer_joint_speed_is_refused(job):
    from olpsim.codegen import CodegenError
    from olpsim.plan import ir

    def slow(ins):
        if isinstance(ins, ir.Loop):
            return dataclasses.replace(ins, body=tuple(slow(i) for i in ins.body))
        if isinstance(ins, ir.MoveJ):
            return dataclasses.replace(ins, speed=dataclasses.replace(ins.speed, joint_pct=12.5))
        return ins

    motions = tuple(dataclasses.replace(m, instruction=slow(m.instruction)) for m in job.solved.motions)
    solved = dataclasses.replace(job.solved, motions=motions)
    with pytest.raises(CodegenError, match="whole percent"):
        post_for("krl").render(dataclasses.replace(job, solved=solved))


def test_a_fault_cell_fails_the_same_way_on_the_kuka(capsys):
    """examples/faults/joint_limit_linear with --robot kuka_kr6_r900: axis 3 past its limit, and nothing else."""
    cell_dir = ROOT / "examples" / "faults" / "joint_limit_linear"
    report = check(load_cell(cell_dir / "cell.step", robot=KUKA), replay=False)
    assert not report.ok
    assert {f.kind.value for f in report.findings} == {"joint_limit"}
    assert main(["verify", str(cell_dir), "--robot", KUKA, "--no-replay"]) != 0
    assert "joint_a3" in capsys.readouterr().out


# --- synthetic jobs: two frames, nested loops, waits -------------------------------------------

DOWN = np.diag([1.0, -1.0, -1.0])


def synthetic_job(waits=(), timeout=None, outer=2, inner=3):
    """home; in ``outer`` cycles: a joint move and a linear one in frame_a, an arc in frame_b, then
    ``inner`` cycles of IO and waits; home."""
    import datetime as dt

    from olpsim import spatial as sp
    from olpsim.codegen import Job, ToolLoad
    from olpsim.ik.program import solve_program
    from olpsim.plan import ir

    spec = load_robot(KUKA)
    tool = sp.pose(None, [0, 0, 0.1])
    Ta, Tb = sp.pose(None, [0.45, -0.1, 0.3]), sp.pose(None, [0.45, 0.1, 0.3])

    def tgt(frame, dx, dy, dz=0.0):
        return ir.Target(frame, sp.pose(DOWN, np.array([dx, dy, dz]) / 1000.0))

    s = ir.Speed(joint_pct=25.0, tcp=0.12)
    io = (ir.SetDO("step_1", 3, True, "A"), ir.WaitDI("step_1", 4, False, timeout),
          *[ir.Wait("step_1", w) for w in waits], ir.SetDO("step_1", 3, False, "B"))
    body = (
        ir.MoveJ("step_1", tgt("frame_a", 0, 0, 50), s, ir.Zone(False, 0.004), label="approach"),
        ir.MoveL("step_1", tgt("frame_a", 0, 0), s, label="target"),
        ir.Loop(inner, io),
        ir.MoveJ("path_2", tgt("frame_b", 40, 0), s, label="entry"),
        ir.MoveC("path_2", tgt("frame_b", 0, 40), tgt("frame_b", -40, 0), s, label="arc"),
    )
    home = tuple(np.radians([0, -90, 90, 0, 30, 0]))
    prog = ir.Program("SYNTH", spec.name, ir.ro(tool), (("frame_a", ir.ro(Ta)), ("frame_b", ir.ro(Tb))),
                      (ir.MoveJ("home", None, s, joints=home, label="home"), ir.Loop(outer, body),
                       ir.MoveJ("home", None, s, joints=home, label="home")), home)
    solved = solve_program(prog, spec)
    assert all(m.joints is not None for m in solved.motions)
    return Job(solved, spec, ToolLoad("torch", tool, 1.5, (0.0, 0.0, 40.0)),
               dt.datetime(2024, 1, 2, 3, 4, tzinfo=dt.timezone.utc), {m.number: 1.0 for m in solved.motions},
               "synthetic", "olpsim test")


def test_two_frames_and_nested_loops_read_back_clean():
    job = synthetic_job(waits=(0.25, 0.0015))
    files = render(job)
    assert post_for("krl").compare(job, files) == []
    src = files["SYNTH.src"]
    assert "DECL INT CYCLE\r\nDECL INT CYCLE2\r\n" in src and "FOR CYCLE2 = 1 TO 3" in src
    assert "WAIT SEC 0.250" in src and "WAIT SEC 0.002" in src  # 1.5 ms: written as the read-back holds it
    prog = post_for("krl").read_program(files)
    assert [f.name for f in prog.frames] == ["$ROBROOT", "$BASE", "$BASE#2"]
    assert len(prog.moves) == 2 + 2 * 4
    assert [m.frame for m in prog.moves[1:5]] == ["$BASE", "$BASE", "$BASE#2", "$BASE#2"]
    assert [m.check_config for m in prog.moves[1:5]] == [True, False, True, False]


@pytest.mark.parametrize(("old", "new", "code"), [
    ("FOR CYCLE2 = 1 TO 3", "FOR CYCLE2 = 1 TO 2", "step"),
    ("FOR CYCLE = 1 TO 2", "FOR CYCLE = 1 TO 1", "missing"),
    ("WAIT FOR NOT $IN[4]", "WAIT FOR $IN[4]", "value"),
    ("WAIT SEC 0.250", "WAIT SEC 0.200", "wait"),
    ("  LIN XP", "  PTP XP", "kind"),
])
def test_an_edit_of_the_synthetic_program_is_a_difference(old, new, code):
    job = synthetic_job(waits=(0.25,))
    files = render(job)
    assert code in _codes(job, _tamper(files, "SYNTH.src", old, new))


def test_the_second_frame_edited_is_named():
    """Both frames are compared: an edit of the second $BASE names the frame's pose."""
    job = synthetic_job()
    files = render(job)
    src = files["SYNTH.src"]
    second = [s.strip() for s in src.splitlines() if s.strip().startswith("$BASE")][1]
    assert "frame.T_R_B" in _codes(job, _tamper(files, "SYNTH.src", second, second.replace("Y 100.0000", "Y 101.0000")))


def test_a_wait_with_a_time_out_and_a_dwell_below_a_millisecond_are_refused():
    """KRL's WAIT FOR has no time-out; WAIT SEC is written with 3 decimals (issue 28: refused, not
    written as something else)."""
    from olpsim.codegen import CodegenError

    with pytest.raises(CodegenError, match=r"time-out"):
        render(synthetic_job(timeout=2.0))
    with pytest.raises(CodegenError, match=r"0\.0004 s would be written as WAIT SEC 0"):
        render(synthetic_job(waits=(0.0004,)))


def _cell_with(tmp_path, old, new):
    import shutil

    d = tmp_path / "cell"
    shutil.copytree(ROOT / "examples" / "kuka_pick", d)
    toml = (d / "cell.toml").read_text()
    assert old in toml
    (d / "cell.toml").write_text(toml.replace(old, new, 1))
    return d


@pytest.mark.parametrize(("old", "new", "key"), [
    ("wait_s = 0.5", "wait_s = 0.0004", "operations.A.wait_s"),
    ("joint_speed_pct = 30", "joint_speed_pct = 12.5", "motion.joint_speed_pct"),
    ('frame = "frame_table"', 'frame = "frame_table"\npl_mm = [0, 5]', "program.pl_mm"),
])
def test_what_krl_cannot_state_is_refused_at_cell_toml(tmp_path, old, new, key):
    from olpsim import pipeline

    with pytest.raises(InputError, match=key.replace(".", r"\.")):
        pipeline.read(_cell_with(tmp_path, old, new))


def test_a_long_program_of_many_cycles_reads_back():
    """The read-back raises the reader's step limit to the plan's length (ReadOptions.max_steps)."""
    from olpsim.codegen.model import MAX_STEPS

    job = synthetic_job(outer=1, inner=MAX_STEPS // 3 + 10)
    files = render(job)
    with pytest.raises(InputError, match="runs too long"):
        post_for("krl").read_program(files)
    assert post_for("krl").compare(job, files) == []
