"""URScript (issue 19): the rotation vector at 180 deg, the ``.script`` post on the bundled UR5e cell
and its read-back, the zone model around movec, what the post refuses (in the job and in cell.toml).
Every field edited: test_urscript_fields.py; the reader's own subset: test_urscript_reader.py."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from olpsim import conventions as cv
from olpsim import spatial as sp
from olpsim.cli import main
from olpsim.codegen import CodegenError, job_from_report, post_for, render
from olpsim.codegen.model import Move
from olpsim.codegen.roundtrip import expected_steps
from olpsim.codegen.urscript.post import program_name
from olpsim.errors import InputError
from olpsim.pipeline import check
from olpsim.plan import ir
from olpsim.plan.blend import apply_zones
from olpsim.scene import load_cell
from olpsim.scene.config import config_from_dict

ROOT = Path(__file__).resolve().parents[3]
CELL = ROOT / "examples" / "ur5e_cell"
GOLDEN = ROOT / "tests" / "golden" / "ur5e_cell.script"
EPOCH = {"SOURCE_DATE_EPOCH": "1767225600"}


def _axis(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def _rot(axis, angle):
    k = _axis(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


# --- the rotation vector -----------------------------------------------------------

@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 1e-3),
       st.sampled_from([0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3, 0.5, 1.0]), st.booleans())
def test_rotation_vector_round_trips_near_a_half_turn(axis, gap, near_pi):
    angle = np.pi - gap if near_pi else gap
    T = sp.pose(_rot(axis, angle), [0.1, -0.2, 0.3])
    p6 = cv.ur_from_pose(T)
    assert np.all(np.isfinite(p6))
    assert np.linalg.norm(p6[3:]) <= np.pi + 1e-12
    back = cv.pose_from_ur(p6)
    assert sp.angle_between(back[:3, :3], T[:3, :3]) < 1e-9
    assert np.abs(back[:3, 3] - T[:3, 3]).max() == 0.0


@pytest.mark.parametrize("axis", [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (-1, 2, 3), (0, -1, 1), (-1, 0, 0)])
def test_a_half_turn_has_one_canonical_vector_and_both_read_back_the_same(axis):
    R = _rot(axis, np.pi)
    rv = cv.ur_from_pose(sp.pose(R))[3:]
    assert np.linalg.norm(rv) == pytest.approx(np.pi, abs=1e-12)
    lead = next(c for c in rv if abs(c) > 1e-9)
    assert lead > 0  # the canonical one of +-v
    for sign in (1, -1):
        assert sp.angle_between(cv.pose_from_ur(np.r_[0, 0, 0, sign * rv])[:3, :3], R) < 1e-12
    # the same rotation from a matrix with round-off either way gives the same text
    noisy = [R @ _rot((0.3, 0.2, 0.9), e) for e in (1e-14, -1e-14)]
    texts = {tuple(np.round(cv.ur_from_pose(sp.pose(M))[3:], 7)) for M in noisy}
    assert len(texts) == 1


def test_tool_down_reads_pi_about_x():
    rv = cv.ur_from_pose(sp.pose(sp.rot_y(np.pi) @ sp.rot_z(np.pi)))[3:]
    assert rv == pytest.approx([np.pi, 0, 0], abs=1e-12)


# --- the post on the bundled cell ---------------------------------------------------

@pytest.fixture(scope="module")
def job():
    cell = load_cell(CELL)
    report = check(cell, replay=False)
    assert report.ok, report.text()
    return job_from_report(report, cell, environ=EPOCH)


def test_emit_matches_the_golden_file_and_compares_clean(job):
    files = render(job)
    assert list(files) == ["ur5e_cell.script"]
    text = files["ur5e_cell.script"]
    assert text.encode("ascii") == GOLDEN.read_bytes()
    post = post_for("urscript")
    assert post.compare(job, files) == []
    assert post.is_generated(text)
    lines = text.splitlines()
    assert lines[0] == "def ur5e_cell():" and lines[-1] == "end"
    assert all(s.startswith("  ") for s in lines[1:-1])  # the body is indented
    assert "movej(p[" not in text  # joint moves are never poses


def _read(job) -> list[Move]:
    (name, text), = render(job).items()
    return post_for("urscript").read_program({name: text}).moves


def test_every_movej_states_the_verified_joints(job):
    got = [m for m in _read(job) if m.kind == "MoveAbsJ"]
    solved = {m.number: m for m in job.solved.motions}
    want = [solved[i.n] for i in expected_steps(job.program.instructions) if isinstance(i, ir.MoveJ)]
    # the loop is unrolled by the reader and by the plan's steps alike: home, 2 cycles of 5, home
    assert len(got) == len(want) == 12
    for a, b in zip(got, want, strict=True):
        assert np.abs(np.asarray(a.joints) - b.joints).max() < 1e-7
        assert a.check_config is False and a.target is None


def test_the_blends_are_the_verified_zones_and_none_touches_a_movec(job):
    moves = _read(job)
    arcs = [k for k, m in enumerate(moves) if m.kind == "MoveC"]
    assert len(arcs) == 2
    for k in arcs:
        assert moves[k].zone is None and moves[k - 1].zone is None  # nothing blends into it or out of it
    assert any(m.zone == pytest.approx(0.005) for m in moves)


def test_the_statement_is_what_the_file_says(job):
    """The post states each motion's a=, v=, r= as written (6 decimals), and the file says them."""
    post = post_for("urscript")
    solved = {m.number: m for m in job.solved.motions}
    plan = [solved[i.n] for i in expected_steps(job.program.instructions) if isinstance(i, ir.MOTIONS)]
    for m, got in zip(plan, _read(job), strict=True):
        stated = post.statement(job, m)
        speed = "joint_speed" if isinstance(m.instruction, ir.MoveJ) else "tcp"
        assert stated[speed] == getattr(got, speed) and stated["acceleration"] == got.acceleration
        assert stated["zone"] == got.zone and round(stated["acceleration"] / stated[speed], 4) == 5.0


def test_the_other_rotation_vector_of_a_half_turn_compares_clean(job):
    files = render(job)
    (name, text), = files.items()
    flipped = text.replace("3.1415927, 0.0000000, 0.0000000]", "-3.1415927, 0.0000000, 0.0000000]")
    assert flipped != text
    assert post_for("urscript").compare(job, {name: flipped}) == []


def _with_program(job, instructions):
    """The job with the plan's instructions replaced (a job from elsewhere than the plan stage)."""
    prog = dataclasses.replace(job.program, instructions=tuple(instructions))
    return dataclasses.replace(job, solved=dataclasses.replace(job.solved, program=prog))


def _edited(job, kind, **changes):
    """The job with every instruction of ``kind``, inside loops too, changed."""
    def edit(ins):
        if isinstance(ins, ir.Loop):
            return dataclasses.replace(ins, body=tuple(edit(i) for i in ins.body))
        return dataclasses.replace(ins, **changes) if isinstance(ins, kind) else ins

    return _with_program(job, (edit(i) for i in job.program.instructions))


def test_outputs_beyond_the_standard_ones_and_timed_waits_are_refused(job):
    """A job from elsewhere (cell.toml's are refused before: test_cell_toml_refuses_what_urscript_cannot_state)."""
    with pytest.raises(CodegenError, match="standard outputs are 0..7"):
        render(_edited(job, ir.SetDO, signal=9))
    with pytest.raises(CodegenError, match="time-out"):
        render(_edited(job, ir.WaitDI, timeout=2.0))


def test_zone_model_makes_corners_at_a_movec_fine():
    model = post_for("urscript").zone_model()
    z = ir.Zone(False, 0.01)
    T = lambda x: ir.Target("base", sp.pose(None, [x, 0.0, 0.0]))  # noqa: E731
    via = ir.Target("base", sp.pose(None, [0.35, 0.05, 0.0]))
    seq = [ir.MoveL("a", T(0.2), ir.Speed(), z), ir.MoveC("b", via, T(0.4), ir.Speed(), z),
           ir.MoveL("c", T(0.6), ir.Speed(), z), ir.MoveL("d", T(0.8), ir.Speed(), z),
           ir.MoveL("e", T(1.0), ir.Speed())]
    out, notes = apply_zones(seq, sp.pose(None, [0.0, 0.0, 0.0]), model=model)
    assert [o.zone.fine for o in out] == [True, True, False, False, True]
    assert any(n.code == "zone_changed" and "circular move" in n.text for n in notes)


def test_program_names_are_urscript_identifiers():
    assert program_name("ur5e_cell") == "ur5e_cell"
    assert program_name("3 cell-A") == "p_3_cell_A"
    assert program_name("while") == "while_prog"
    with pytest.raises(CodegenError, match="at most"):
        program_name("x" * 40)


def test_cli_emit_with_robot_and_lang(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1767225600")
    out = tmp_path / "o"
    assert main(["emit", str(CELL), "--robot", "ur5e", "--lang", "urscript", "--out", str(out), "--no-replay"]) == 0
    assert (out / "ur5e_cell.script").read_bytes() == GOLDEN.read_bytes()


def test_movej_speed_is_the_leading_axis_speed_verify_timed():
    """On the UR10e (base and shoulder 120 deg/s, wrist 180 deg/s) the leading axis of a joint move
    runs, in verify's trajectory, at what the post writes as movej's v (and never faster)."""
    from olpsim.codegen.urscript.motion import lead_speed, predecessors
    from olpsim.ik import ur
    from olpsim.ik.program import solve_program
    from olpsim.robot import load_robot
    from olpsim.robot.pin_model import Kinematics
    from olpsim.verify.trajectory import lever_arms, time_program

    spec = load_robot("ur10e")
    sp_ = ir.Speed(joint_pct=50.0)
    home = np.radians([0, -90, 90, -90, -90, 0])
    qs = [home + np.radians(d) for d in ([5, 0, 0, 0, 0, 80], [30, -5, 5, 0, 0, 70], [70, -5, 5, 0, 0, 120])]
    body = [ir.MoveJ(f"step_{i}", ir.Target("base", ir.ro(ur.fk(spec.ur, q))), sp_) for i, q in enumerate(qs, 1)]
    h = ir.MoveJ("home", None, sp_, joints=tuple(home), label="home")
    prog = ir.Program("T", spec.name, ir.ro(np.eye(4)), (("base", ir.ro(np.eye(4))),), ir.numbered((h, *body)),
                      tuple(home))
    solved = solve_program(prog, spec)
    assert solved.ok
    traj = time_program(solved, spec, lever=lever_arms(spec, Kinematics(spec), 0.2), max_step=0.002)
    starts = predecessors(solved)
    numbers = np.array([traj.moves[k].number for k in traj.move])
    checked = 0
    for m in solved.motions[1:]:
        (q0,) = starts[m.number]
        lead = int(np.argmax(np.abs(m.joints - q0)))
        peak = float(np.abs(traj.qd[numbers == m.number, lead]).max())
        v = lead_speed(spec, 50.0, q0, m.joints)
        assert peak == pytest.approx(v, rel=1e-6)
        checked += 1
    assert checked == 3
    # the three moves lead with wrist 3, then axis 1 (120 deg/s), then wrist 3 again held back by axis 1
    v = [lead_speed(spec, 50.0, starts[m.number][0], m.joints) for m in solved.motions[1:]]
    assert v[0] == pytest.approx(0.5 * np.radians(180)) and v[1] == pytest.approx(0.5 * np.radians(120))
    assert v[2] == pytest.approx(0.5 * np.radians(150))  # 50 deg of wrist 3 in the time of 40 deg of axis 1


def test_nested_loops_read_back_clean_and_a_changed_inner_count_is_seen(job):
    """The post writes nested cycles with cycle2; the reader unrolls them as the plan's steps are."""
    home, loop, *rest = job.program.instructions
    assert isinstance(loop, ir.Loop) and loop.count == 2
    deep = _with_program(job, (home, ir.Loop(2, (ir.Loop(3, loop.body),)), *rest))
    files = render(deep)
    (name, text), = files.items()
    assert "    cycle2 = 0\n    while cycle2 < 3:" in text
    post = post_for("urscript")
    assert post.compare(deep, files) == []
    moves = post.read_program(files).moves
    assert len(moves) == 2 + 2 * 3 * (len(_read(job)) - 2) // 2
    diffs = post.compare(deep, {name: text.replace("while cycle2 < 3:", "while cycle2 < 2:")})
    assert diffs[-1].code == "missing"  # a third of the inner cycles short; the steps after it shift too
    assert post.compare(job, files)[-1].code == "extra"  # the files of the nested job are not the plain job's


def _config(**op):
    return config_from_dict({"robot": "ur5e", "program": {"languages": ["urscript"]},
                             "operations": {"A": {"kind": "grasp", "do": 1, "value": True, "wait_s": 0.5, **op}}})


@pytest.mark.parametrize(("op", "key", "what"), [
    ({"wait_s": 0.0004}, "operations.A.wait_s", "0.0004 s would be written as no wait"),
    ({"do": 8}, "operations.A.do", "8: a URScript program sets and reads the controller's standard digital I/O"),
    ({"wait_di": 12}, "operations.A.wait_di", "12: a URScript"),
])
def test_cell_toml_refuses_what_urscript_cannot_state(op, key, what):
    post = post_for("urscript")
    post.check_cell(_config())  # the same operation within the controller's range is taken
    with pytest.raises(InputError, match=f"^cell.toml: {key}: {what}"):
        post.check_cell(_config(**op))
    assert post.stated_time(0.0015) == 0.002 and post.wait_resolution_s == 0.001


def test_a_controller_key_of_another_language_is_refused():
    pl_mm = [5, 10, 20, 30, 40, 50, 60, 70]
    cfg = config_from_dict({"robot": "ur5e", "program": {"languages": ["urscript"], "pl_mm": pl_mm}})
    with pytest.raises(InputError, match="a urscript controller has no pl_mm"):
        post_for("urscript").check_cell(cfg)


def test_urscript_states_no_configuration(job):
    post = post_for("urscript")
    m = job.solved.motions[1]
    assert post.config_of(job.spec, m.joints, m.branch) is None
    assert post.configuration(job.spec, m.joints, m.branch) == {}
    assert post.written_kind(m.instruction) == "MoveAbsJ" and not post.checks_config("MoveL")


@pytest.mark.parametrize("seconds", [0.0015, 0.0025, 1.0005, 0.001])
def test_a_dwell_is_written_as_the_read_back_states_it(job, seconds):
    timed = _edited(job, ir.Wait, seconds=seconds)
    files = render(timed)
    post = post_for("urscript")
    assert post.compare(timed, files) == []
    (name, text), = files.items()
    assert f"sleep({post.stated_time(seconds):.3f})" in text
