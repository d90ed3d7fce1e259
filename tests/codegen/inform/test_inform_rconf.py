"""INFORM: a position whose ///RCONF also fits another in-limit solution (a whole turn of an axis
away, the manual's "T >= 180" cannot tell them apart) is named in the report's notes."""

import numpy as np

from olpsim.codegen import InformPost
from olpsim.codegen.inform.rconf import rconf_ambiguous, whole_turns
from olpsim.ik.solve import solve
from olpsim.pipeline import check
from olpsim.robot import robot_for
from olpsim.robot.pin_model import Kinematics
from olpsim.scene import examples_dir, load_cell


def _report(name):
    cell = load_cell(examples_dir() / name)
    spec = robot_for(cell.config)
    return spec, check(cell, spec, replay=False)


def test_obstacle_path_names_its_ambiguous_positions_and_the_count_agrees_with_the_ik_command():
    spec, rep = _report("obstacle_path")
    assert rep.ok
    notes = [n.text for n in rep.notes if n.code == "controller" and n.text.startswith("RCONF")]
    assert len(notes) == 1
    # independent count: the scalar solver and rconf_ambiguous (what `olpsim ik` reports), position by position
    kin = Kinematics(spec)
    count = 0
    for m in rep.solved.motions:
        for q in (m.joints, m.via_joints):
            if q is None:
                continue
            sols = solve(spec, kin.fk(np.asarray(q)))
            mine = [s for s in sols if np.allclose(s.joints, q, atol=1e-6)]
            count += bool(mine) and rconf_ambiguous(spec, mine[0], sols)
    assert count > 0
    assert f"at {count} position(s)" in notes[0]
    assert "home (MoveJ #1): axis 6 at 0.0 deg or -360.0 deg" in notes[0]
    assert notes[0] in rep.text()


def test_rapid_cells_get_no_such_note():
    _, rep = _report("pick_place")
    assert rep.ok and not [n for n in rep.notes if n.code == "controller" and "RCONF" in n.text]


def _ik_twins(spec, solved) -> int:
    """An independent count of the positions with an RCONF twin: batch IK of every position, and the
    manual's RCONF (olpsim.conventions.motoman_rconf) of every in-limit solution of it."""
    from olpsim.conventions import motoman_rconf
    from olpsim.ik.opw import fk as opw_fk
    from olpsim.ik.solve import solve_opw_batch_M

    def configuration_data(spec, sol):
        return motoman_rconf(sol.joints, sol.branch.rear, sol.branch.elbow_down)

    Q = np.array([np.asarray(q, float) for m in solved.motions for q in (m.joints, m.via_joints) if q is not None])
    batch = solve_opw_batch_M(spec, opw_fk(spec.opw, Q))
    count = 0
    for i in range(len(Q)):
        sols = batch.solutions(i)
        mine = [s for s in sols if np.allclose(s.joints, Q[i], atol=1e-9)]
        if mine and any(not np.allclose(o.joints, Q[i]) and configuration_data(spec, o) == configuration_data(
                spec, mine[0]) for o in sols):
            count += 1
    return count


def test_the_inform_post_s_notes_hook_gives_the_report_s_note_without_solving():
    """InformPost.notes (whole turns of the verified joints, no IK) names as many positions as batch IK
    finds twins for, for the bundled cell and for a program with several twins; the pipeline puts the
    post's note in the report."""
    spec, rep = _report("obstacle_path")
    notes = InformPost().notes(rep.solved, spec)
    assert len(notes) == 1 and f"at {_ik_twins(spec, rep.solved)} position(s)" in notes[0].text
    assert notes[0] in rep.notes
    # a home without a twin (T = 200: T - 360 reads T < 180), then T at 160 (twin -200: both T < 180)
    # and 100 (twin -260), and one without (T = 240)
    from olpsim.ik.program import solve_program
    from olpsim.plan import ir

    speed = ir.Speed()
    kin = Kinematics(spec)
    home = tuple(np.radians([0, 0, 0, 0, -30, 200]))
    qs = [np.radians(v) for v in ([10, 20, -30, 40, -50, 160], [-20, 10, 10, -30, 40, 100],
                                  [0, 30, -20, -10, 60, 240])]
    body = [ir.MoveJ("home", None, speed, joints=home, label="home")]
    body += [ir.MoveJ(f"step_{i}", ir.Target("base", kin.fk(q)), speed) for i, q in enumerate(qs, 1)]
    prog = ir.Program("T", spec.name, ir.ro(np.eye(4)), (("base", ir.ro(np.eye(4))),), tuple(body), home)
    solved = solve_program(prog, spec)
    assert solved.ok
    got = InformPost().notes(solved, spec)
    assert _ik_twins(spec, solved) == 2
    assert got[0].code == "controller"
    text = got[0].text
    assert "at 2 position(s)" in text and "first: step_1 (MoveJ #2): axis 6 at 160.0 deg or -200.0 deg" in text


def test_whole_turns_are_the_ik_stage_s_duplicates_in_the_same_branch():
    spec, _ = _report("obstacle_path")
    kin = Kinematics(spec)
    rng = np.random.default_rng(13)
    for q in rng.uniform(spec.lower, spec.upper, size=(40, 6)):
        sols = solve(spec, kin.fk(q))
        mine = next(s for s in sols if np.allclose(s.joints, q, atol=1e-6))
        same = [s.joints for s in sols if s.slot == mine.slot and not np.allclose(s.joints, q, atol=1e-6)]
        turns = whole_turns(spec, q)
        assert len(turns) == len(same)
        for a, b in zip(turns, same, strict=True):
            np.testing.assert_allclose(a, b, atol=1e-6)


PULSES = "\r\n".join([
    "/JOB", "//NAME PULSES", "//POS", "///NPOS 2,0,0,0,0,0", "///TOOL 1", "///POSTYPE PULSE", "///PULSE",
    "C00000=0,0,0,0,-3000,0", "C00001=1000,0,0,0,-3000,0", "//INST", "///DATE 2026/01/01 00:00", "///ATTR SC,RW",
    "///GROUP1 RB1", "NOP", "MOVJ C00000 VJ=10.00", "MOVJ C00001 VJ=10.00", "MOVJ C00000 VJ=10.00", "END"]) + "\r\n"


def test_a_joint_target_gets_no_rconf_note(tmp_path):
    """A read job's ///PULSE positions state joint values, no RCONF: however many whole turns their
    axis 6 at 0 deg has, the report has no RCONF note (issue 29, item 3); the plan's home, written as a
    Cartesian position, keeps it."""
    from olpsim.pipeline import verify_program
    from olpsim.plan import ir

    cell = load_cell(examples_dir() / "obstacle_path")
    path = tmp_path / "PULSES.JBI"
    path.write_bytes(PULSES.encode("ascii"))
    rep = verify_program(cell, path, replay=False, pulses_per_deg=(100.0,) * 6)
    assert rep.ok, rep.text()
    assert not [n for n in rep.notes if n.code == "controller" and "RCONF" in n.text]
    spec = robot_for(cell.config)
    home = tuple(np.radians([0, 0, 0, 0, -30, 0]))
    for label, notes in (("home", 1), ("", 0)):
        prog = ir.Program("T", spec.name, ir.ro(np.eye(4)), (("base", ir.ro(np.eye(4))),),
                          (ir.MoveJ("home", None, ir.Speed(), joints=home, label=label),), home)
        from olpsim.ik.program import solve_program

        assert len(InformPost().notes(solve_program(prog, spec), spec)) == notes
