"""Branches chosen for a whole program: continuity, configuration kept along linear moves, findings named."""

import numpy as np
import pytest

from olpsim import spatial as sp
from olpsim.codegen import post_for
from olpsim.findings import describe, where
from olpsim.ik.program import dense_poses, flange_pose, solve_program
from olpsim.plan import ir
from olpsim.robot import load_robot
from olpsim.robot.pin_model import Kinematics

from _robots import ALL, OPW

SPEED = ir.Speed()


def program(robot, targets_R, kinds, home=None):
    """A program in the robot base frame: MoveJ/MoveL/MoveC to flange poses (tool = flange)."""
    spec = load_robot(robot)
    home = tuple(spec.home) if home is None else home
    body = [ir.MoveJ("home", None, SPEED, joints=home, label="home")]
    for i, (T, kind) in enumerate(zip(targets_R, kinds, strict=True), 1):
        if kind == "J":
            body.append(ir.MoveJ(f"step_{i}", ir.Target("base", T), SPEED))
        elif kind == "L":
            body.append(ir.MoveL(f"step_{i}", ir.Target("base", T), SPEED))
        else:
            via_T, to_T = T
            body.append(ir.MoveC(f"path_{i}", ir.Target("base", via_T), ir.Target("base", to_T), SPEED))
    return spec, ir.Program("T", robot, ir.ro(np.eye(4)), (("base", ir.ro(np.eye(4))),), tuple(body), home)


def fk_deg(spec, *q):
    return Kinematics(spec).fk(np.radians(q))


@pytest.mark.parametrize("robot", OPW)
def test_every_motion_reaches_its_target_and_keeps_its_configuration(robot):
    spec = load_robot(robot)
    s5 = int(spec.opw.signs[4])  # the same wrist branch on every arm: raw theta5 > 0
    d2, d3 = (-90, 90) if spec.vendor == "KUKA" else (0, 0)  # KUKA's zero: the upper arm horizontal
    A = fk_deg(spec, 10, 20 + d2, -10 + d3, 30, s5 * 40, 20)
    B = fk_deg(spec, -15, 25 + d2, -5 + d3, 10, s5 * 50, -30)
    C = fk_deg(spec, 5, 10 + d2, 5 + d3, -20, s5 * 35, 60)
    spec, prog = program(robot, [A, B, C], "JLL")
    solved = solve_program(prog, spec)
    assert solved.ok, solved.findings
    kin = Kinematics(spec)
    for m in solved.motions[1:]:
        T = flange_pose(prog, m.instruction.target)
        assert np.allclose(kin.fk(m.joints), T, atol=1e-9), m.name
    # linear moves: the whole dense path in one configuration, continuous joints
    for m in solved.motions[2:]:
        steps = np.abs(np.diff(m.path_joints, axis=0)).max()
        assert steps < np.radians(2.0), m.name
        first, here = _config(spec, solved.motions[1]), _config(spec, m)
        # the branch: RAPID cfx; KRL Status; Fanuc F/N U/D T/B; INFORM flip, upper/lower, front/rear
        branch = {"rapid": slice(3, 4), "krl": slice(0, 1)}.get(spec.language, slice(0, 3))
        assert here[branch] == first[branch], m.name


def _config(spec, m):
    """The configuration data of a solved motion, as its robot's post encodes it."""
    return post_for(spec.language).config_of(spec, m.joints, m.branch)


def test_first_target_is_chosen_nearest_home():
    spec = load_robot("abb_irb120")
    q_near_home = np.radians([5, 5, 5, 5, 35, 5])
    spec, prog = program("abb_irb120", [Kinematics(spec).fk(q_near_home)], "J")
    m = solve_program(prog, spec).motions[1]
    assert np.allclose(m.joints, q_near_home, atol=1e-9)
    assert _config(spec, m) == (0, 0, 0, 0)


def test_linear_move_through_the_wrist_singularity_is_a_named_finding():
    spec = load_robot("abb_irb120")
    A = fk_deg(spec, 0, 30, 0, 0, 20, 0)
    B = fk_deg(spec, 0, 30, 0, 0, -20, 0)
    spec, prog = program("abb_irb120", [A, B], "JL")
    solved = solve_program(prog, spec)
    codes = {f.cause.code for f in solved.findings}
    assert "axis5_sign_crossing" in codes or "configuration_change" in codes
    f = [f for f in solved.findings if f.cause.code in ("axis5_sign_crossing", "configuration_change")][0]
    assert where(f) == "step_2 (MoveL #3)" and (f.motion, f.source, f.move_kind) == (3, "step_2", "MoveL")
    assert 0.4 < f.fraction < 0.6  # the tilt crosses zero half way


def test_unreachable_target_is_named_and_stops():
    spec = load_robot("abb_irb120")
    far = sp.pose(sp.rot_y(np.pi / 2), [1.5, 0.0, 0.5])
    spec, prog = program("abb_irb120", [far, fk_deg(spec, 0, 0, 0, 0, 30, 0)], "JJ")
    solved = solve_program(prog, spec)
    assert not solved.ok
    (f,) = solved.findings
    assert f.kind == "unreachable" and where(f) == "step_1 (MoveJ #2)"


def test_move_circular_solves_the_via_point():
    spec = load_robot("abb_irb120")
    kin = Kinematics(spec)
    start = fk_deg(spec, 0, 20, 0, 0, 40, 0)
    centre = start[:3, 3] + [0.0, 0.05, 0.0]
    via = start.copy()
    via[:3, 3] = centre + [0.05, 0.0, 0.0]
    end = start.copy()
    end[:3, 3] = centre + [0.0, 0.05, 0.0]
    spec, prog = program("abb_irb120", [start, (via, end)], "JC")
    solved = solve_program(prog, spec)
    assert solved.ok, solved.findings
    m = solved.motions[2]
    assert np.allclose(kin.fk(m.via_joints), via, atol=1e-9)
    post = post_for(spec.language)
    assert post.config_of(spec, m.via_joints, m.via_branch) == _config(spec, m)
    # the dense path really is on the circle
    P = dense_poses(start, end, via)[:, :3, 3]
    assert np.allclose(np.linalg.norm(P - centre, axis=1), 0.05, atol=1e-12)


def test_motoman_rconf_and_ur5_without_configuration():
    spec = load_robot("motoman_gp7")
    spec, prog = program("motoman_gp7", [fk_deg(spec, 10, 10, 10, 10, -40, 10)], "J")
    m = solve_program(prog, spec).motions[1]
    assert len(post_for("inform").configuration(spec, m.joints, m.branch)["rconf"]) == 24  # YRC1000 dialect
    assert len(_config(spec, m)) == 6  # what the reader hands on: the six fields l..q, without the dialect's zeros
    spec = load_robot("ur5")
    T = Kinematics(spec).fk(np.radians([10, -80, 80, -90, -90, 10]))
    spec, prog = program("ur5", [T], "J")
    solved = solve_program(prog, spec)
    assert solved.ok and post_for("rapid").config_of(spec, solved.motions[1].joints, solved.motions[1].branch) is None
    assert np.allclose(Kinematics(spec).fk(solved.motions[1].joints), T, atol=1e-7)


def test_linear_moves_interpolate_the_tcp_not_the_flange():
    """With a 200 mm tool, turning about the TCP keeps the TCP still while the flange swings."""
    spec = load_robot("abb_irb120")
    kin = Kinematics(spec)
    tool = sp.pose(None, [0.0, 0.0, 0.2])
    T_a = kin.fk(np.radians([0, 20, 10, 0, 50, 0])) @ tool
    T_b = T_a @ sp.pose(sp.rot_x(np.radians(15)))  # same TCP point, tool turned 15 deg
    body = (ir.MoveJ("home", None, SPEED, joints=tuple(spec.home)),
            ir.MoveJ("step_1", ir.Target("base", T_a), SPEED),
            ir.MoveL("step_2", ir.Target("base", T_b), SPEED))
    prog = ir.Program("T", "abb_irb120", ir.ro(tool), (("base", ir.ro(np.eye(4))),), body, tuple(spec.home))
    solved = solve_program(prog, spec, kin=kin)
    assert solved.ok, solved.findings
    m = solved.motions[2]
    tcp = np.array([(kin.fk(q) @ tool)[:3, 3] for q in m.path_joints])
    assert np.abs(tcp - T_a[:3, 3]).max() < 1e-9
    flange = np.array([kin.fk(q)[:3, 3] for q in m.path_joints])
    assert np.ptp(flange, axis=0).max() > 0.02  # the flange did move
    assert m.path_length == pytest.approx(0.0, abs=1e-12) and m.path_angle == pytest.approx(np.radians(15))


def test_linear_move_follows_its_branch_past_a_joint_limit():
    """Like a controller, the continuation does not hop branches at a limit: the excursion is
    left for the limit check to report (axis 4 of the IRB 120 stops at +-160 deg)."""
    spec = load_robot("abb_irb120")
    kin = Kinematics(spec)
    q_a = np.radians([0, 20, 10, 150, 40, 0])
    A = kin.fk(q_a)
    axis4 = kin.link_poses_M(q_a)["link_4"]  # its x axis is axis 4
    wc = A[:3, 3] - 0.072 * A[:3, 2]  # the wrist centre, 72 mm behind the flange
    turn = sp.pose(None, wc) @ sp.pose(_axis_angle(axis4[:3, 0], np.radians(25))) @ sp.pose(None, -wc)
    B = turn @ A
    spec, prog = program("abb_irb120", [A, B], "JL", home=tuple(q_a))
    solved = solve_program(prog, spec, kin=kin)
    path = solved.motions[2].path_joints
    assert np.degrees(path[-1, 3]) == pytest.approx(175.0, abs=1e-6)  # past the 160 deg limit, no hop
    assert np.allclose(path[-1, [0, 1, 2, 4]], q_a[[0, 1, 2, 4]], atol=1e-9)
    # the target is reachable inside the limits only with the wrist flipped: "reachable with
    # another configuration", which no linear move can do
    (f,) = solved.findings
    assert (f.kind, f.cause.code) == ("config_flip", "needs_configuration_change")
    assert "needs a configuration change" in describe(f)
    assert solved.motions[2].joints is None  # nothing after this move is solved


def _axis_angle(axis, angle):
    k = np.asarray(axis) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("robot", ALL)
def test_every_motion_carries_its_branch_bits_and_flange_pose(robot):
    """What a post needs without solving anything: the branch of the joints it writes and ``T_R_F``
    at the target; for home (no Cartesian target) FK of the home joints and their own branch."""
    from olpsim.ik.select import branch_of as _branch_of

    spec = load_robot(robot)
    kin = Kinematics(spec)
    s5 = -1 if robot.startswith("motoman") else 1
    kuka = spec.vendor == "KUKA"  # KUKA's zero has the upper arm horizontal: the same arm is A2 - 90, A3 + 90
    ur = spec.vendor == "Universal Robots"
    A = fk_deg(spec, 10, -70 if ur or kuka else 20, 80 if ur or kuka else -10, 30,
               s5 * 40, 20)
    start = fk_deg(spec, 0, -60 if ur else -70 if kuka else 20,
                   70 if ur else 90 if kuka else 0, 0, s5 * 40, 0)
    via, end = start.copy(), start.copy()
    via[:3, 3] += [0.03, 0.03, 0.0]
    end[:3, 3] += [0.0, 0.06, 0.0]
    spec, prog = program(robot, [A, start, (via, end)], "JLC")
    solved = solve_program(prog, spec)
    assert solved.ok, solved.findings
    home, *rest = solved.motions
    np.testing.assert_allclose(home.T_R_F, kin.fk(np.asarray(prog.home)), atol=1e-12)
    for m in rest:
        np.testing.assert_allclose(m.T_R_F, flange_pose(prog, m.instruction.target), atol=1e-12)
    for m in solved.motions:
        assert not m.T_R_F.flags.writeable
        for q, b in ((m.joints, m.branch), (m.via_joints, m.via_branch)):
            if q is None:
                assert b is None
            elif not spec.closed_form:
                assert b is None, m.name
            else:
                assert b == _branch_of(spec, q), m.name
    assert solved.motions[-1].via_joints is not None


def _loop(spec, first, kinds_targets, home):
    body = tuple(ir.MoveJ(f"step_{i}", ir.Target("base", T), SPEED) if k == "J" else
                 ir.MoveL(f"step_{i}", ir.Target("base", T), SPEED) for i, (k, T) in enumerate(kinds_targets, 1))
    h = ir.MoveJ("home", None, SPEED, joints=home, label="home")
    ins = ir.numbered((h, ir.Loop(2, body), h))
    wrap = ins[1].body[0]
    return ir.Program("T", spec.name, ir.ro(np.eye(4)), (("base", ir.ro(np.eye(4))),), ins, home, wraparound=wrap)


def test_the_loop_wraparound_is_solved_by_the_ik_stage():
    """cycles > 1 (issue 13): the plan names the motion cycle 2 goes back to; IK solves that move from
    the body's last joints: a MoveJ arrives at the joints cycle 1 programs (ConfJ)."""
    spec = load_robot("abb_irb120")
    home = tuple(np.radians([0, 0, 0, 0, 30, 0]))
    A, B = fk_deg(spec, 10, 20, 10, 0, 40, 0), fk_deg(spec, -20, 25, 5, 10, 45, 30)
    prog = _loop(spec, "J", [("J", A), ("J", B)], home)
    solved = solve_program(prog, spec)
    assert solved.ok and solved.wraparound is not None
    w = solved.wraparound
    first, last = solved.motions[1], solved.motions[2]
    assert (prog.wraparound.n, first.number) == (2, 2)
    assert [m.instruction.label for m in w.motions] == ["end of cycle 1", ""]
    assert np.allclose(w.motions[0].joints, last.joints) and np.allclose(w.motions[1].joints, first.joints)
    # no loop, no wrap-around
    assert solve_program(program("abb_irb120", [A, B], "JJ")[1], spec).wraparound is None


@pytest.mark.parametrize("axis4, code", [(0, "axis5_sign_crossing"), (170, "loop_configuration")])
def test_a_linear_wraparound_that_cannot_keep_its_configuration_is_a_finding(axis4, code):
    """The body starts with a MoveL (axis 5 positive) and ends with a MoveJ to a pose whose nearest
    solution has axis 5 negative, or the wrist turned by 180 deg: in cycle 2 the linear move back
    crosses the wrist singularity, or arrives in another configuration; cycle 1 never does."""
    spec = load_robot("abb_irb120")
    q_home = np.radians([10, 20, 10, 0, 30, 0])
    A, B = fk_deg(spec, 10, 20, 10, 0, 40, 0), fk_deg(spec, 10, 20, 10, axis4, -40, 0)
    prog = _loop(spec, "L", [("L", A), ("J", B)], tuple(q_home))
    solved = solve_program(prog, spec, configuration=lambda q, b: post_for("rapid").config_of(spec, q, b))
    assert not solved.findings  # cycle 1 is fine
    assert not solved.ok and solved.wraparound.findings
    for f in solved.wraparound.findings:
        assert f.wraparound and f.motion == 2 and f.t_s is None
        assert where(f) == "step_1 (cycle 2, MoveL back to the start of the loop)"
    assert [f.cause.code for f in solved.wraparound.findings] == [code]
    if code == "loop_configuration":
        (f,) = solved.wraparound.findings
        assert describe(f) == ("the move back to the start of the loop arrives in configuration "
                               "[0, 0, -4, 0], but cycle 1 programs [0, 0, 0, 0]")
