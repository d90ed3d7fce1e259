"""From cell to motion program (issue 4): small real STEP cells written with the XCAF writer."""

import json

import numpy as np
import pytest

from olpsim import spatial as sp
from olpsim.errors import InputError
from olpsim.plan import build_program, flatten, ir, motions
from olpsim.plan.curves import SegmentCurve
from olpsim.plan.listing import listing, program_json
from olpsim.scene import load_cell
from olpsim.scene.step_writer import StepWriter, arc, box, compound, cylinder, line, spline, vertex

DOWN = sp.rot_x(np.pi)


def T(R=None, p=(0, 0, 0)):
    return sp.pose(R, p)


def write_cell(folder, build, toml='robot = "abb_irb120"\n'):
    """``build(w, tool)`` places instances; returns the loaded Cell."""
    folder.mkdir(parents=True, exist_ok=True)
    w = StepWriter("cell")
    tool = w.part("gripper", compound(cylinder(20, 60), vertex((0, 0, 0))))
    build(w, tool)
    w.write(folder / "cell.step")
    (folder / "cell.toml").write_text(toml)
    return load_cell(folder / "cell.step")


def pick_place(w, tool):
    frame = w.part("frame_part", box(10, 10, 10))
    w.add("frame_table", frame, T(sp.rot_z(np.pi / 2), (350, 0, 100)))
    w.add("step_1A", tool, T(DOWN, (400, -100, 150)))
    w.add("step_2B", tool, T(DOWN, (400, 100, 150)))
    w.add("step_3", tool, T(DOWN, (300, 0, 300)))


@pytest.fixture(scope="module")
def pp(tmp_path_factory):
    cell = write_cell(tmp_path_factory.mktemp("pp"), pick_place)
    return cell, build_program(cell)


def test_sequence_operations_approach_retract(pp):
    _, prog = pp
    seq = [(type(i).__name__, getattr(i, "source", ""), getattr(i, "label", "")) for i in flatten(prog.instructions)]
    assert seq == [
        ("MoveJ", "home", "home"),
        ("MoveJ", "step_1A", "approach"), ("MoveL", "step_1A", "target"),
        ("SetDO", "step_1A", ""), ("Wait", "step_1A", ""), ("MoveL", "step_1A", "retract"),
        ("MoveJ", "step_2B", "approach"), ("MoveL", "step_2B", "target"),
        ("SetDO", "step_2B", ""), ("Wait", "step_2B", ""), ("MoveL", "step_2B", "retract"),
        ("MoveJ", "step_3", "target"),
        ("MoveJ", "home", "home"),
    ]
    grasp, release = [i for i in flatten(prog.instructions) if isinstance(i, ir.SetDO)]
    assert (grasp.signal, grasp.value, grasp.kind, grasp.operation) == (1, True, "grasp", "A")
    assert (release.signal, release.value, release.kind, release.operation) == (1, False, "release", "B")
    assert prog.home == pytest.approx(tuple(np.radians([0, 0, 0, 0, 30, 0])))


def test_targets_are_mapped_into_the_calibration_frame(pp):
    cell, prog = pp
    (name, T_R_B), = prog.frames
    assert name == "frame_table"
    # IRB 120 mounted at U, vendor base frame = base_link: T_R_B is the frame's CAD placement
    assert np.allclose(T_R_B, T(sp.rot_z(np.pi / 2), (0.35, 0, 0.1)))
    target = [m for m in motions(prog) if m.source == "step_1A" and m.label == "target"][0]
    assert target.target.frame == "frame_table"
    step = cell.steps[0]
    assert np.allclose(target.target.T_B_T, sp.inv(cell.frames[0].T_U_B) @ step.T_U_T)
    # worked by hand: U (0.4, -0.1, 0.15) in a frame turned 90 deg at (0.35, 0, 0.1) is (-0.1, -0.05, 0.05)
    assert np.allclose(target.target.T_B_T[:3, 3], [-0.1, -0.05, 0.05])


def test_approach_is_along_tool_minus_z(pp):
    _, prog = pp
    ms = [m for m in motions(prog) if m.source == "step_2B"]
    app, tgt, ret = (m.target.T_B_T for m in ms)
    z = tgt[:3, 2]
    assert np.allclose(app[:3, 3], tgt[:3, 3] - 0.05 * z)  # default approach_mm = 50
    assert np.allclose(ret[:3, 3], tgt[:3, 3] - 0.05 * z)
    assert np.allclose(app[:3, :3], tgt[:3, :3])
    assert ms[1].zone.fine and isinstance(ms[1], ir.MoveL) and isinstance(ms[2], ir.MoveL)


def test_no_frame_means_robot_base_and_robot_base_placement(tmp_path):
    def build(w, tool):
        base = w.part("base_part", box(200, 200, 100, corner=(-100, -100, -100)))
        w.add("robot_base", base, T(sp.rot_z(np.pi), (1000, 0, 100)))
        w.add("step_1", tool, T(DOWN, (700, 0, 300)))

    cell = write_cell(tmp_path, build)
    prog = build_program(cell)
    assert prog.frames[0][0] == "base" and np.allclose(prog.frames[0][1], np.eye(4))
    t = motions(prog)[1].target.T_B_T
    # robot at (1 m, 0, 0.1 m) turned 180 deg: the step 300 mm in front of it, 200 mm above the base
    assert np.allclose(t[:3, 3], [0.3, 0.0, 0.2])


def test_motoman_targets_are_in_the_vendor_base_frame(tmp_path):
    cell = write_cell(tmp_path, lambda w, tool: w.add("step_1", tool, T(DOWN, (400, 0, 500))),
                      'robot = "motoman_mh5"\n')
    t = motions(build_program(cell))[1].target.T_B_T
    assert np.allclose(t[:3, 3], [0.4, 0.0, 0.5 - 0.33])  # R is 330 mm above the mounting face


def test_sequence_tie_names_both(tmp_path):
    def build(w, tool):
        w.add("step_3", tool, T(DOWN, (400, 0, 200)))
        w.add("path_3", w.part("p", line((300, 0, 200), (400, 0, 200))))

    with pytest.raises(InputError, match="step_3.*path_3|path_3.*step_3"):
        build_program(write_cell(tmp_path, build))


def test_cycles_make_a_loop(tmp_path):
    cell = write_cell(tmp_path, pick_place, 'robot = "abb_irb120"\n[program]\ncycles = 3\n')
    prog = build_program(cell)
    assert [type(i).__name__ for i in prog.instructions] == ["MoveJ", "Loop", "MoveJ"]
    assert prog.instructions[1].count == 3
    assert len(prog.instructions[1].body) == 11
    # cycle 2 goes from the end of the body back to its first motion: the plan says which one
    assert prog.wraparound is prog.instructions[1].body[0] and prog.wraparound.n == 2
    assert build_program(write_cell(tmp_path / "once", pick_place)).wraparound is None


def test_the_plan_numbers_every_instruction_once_as_the_listing_does(tmp_path):
    """The IR carries the motion number (issue 13): execution order, a loop's body once, comments
    too; the listing, the IK stage and every later stage read ``n`` instead of counting."""
    cell = write_cell(tmp_path, pick_place, 'robot = "abb_irb120"\n[program]\ncycles = 3\n')
    prog = build_program(cell)
    flat = flatten(prog.instructions)
    assert [i.n for i in flat] == list(range(1, len(flat) + 1))
    assert flat[0] is not flat[-1] and (flat[0].n, flat[-1].n) == (1, 13)  # home twice: two numbers
    listed = [int(line[:4]) for line in listing(prog).splitlines() if line[:4].isdigit()]
    assert listed == [i.n for i in flat]
    # a hand-made program is numbered when it is made, comments included
    speed = ir.Speed()
    home = ir.MoveJ("home", None, speed, joints=(0.0,) * 6)
    body = (ir.Comment("start"), ir.MoveJ("step_1", ir.Target("base", np.eye(4)), speed), ir.Wait("step_1", 1.0))
    p = ir.Program("P", "abb_irb120", ir.ro(np.eye(4)), (("base", ir.ro(np.eye(4))),),
                   (home, ir.Loop(2, body), home), (0.0,) * 6)
    assert [(type(i).__name__, i.n) for i in flatten(p.instructions)] == [
        ("MoveJ", 1), ("Comment", 2), ("MoveJ", 3), ("Wait", 4), ("MoveJ", 5)]
    assert ir.numbered(p.instructions) == p.instructions  # numbering twice changes nothing
    assert all(a is b for a, b in zip(flatten(ir.numbered(p.instructions)), flatten(p.instructions), strict=True))


def path_cell(w, tool):
    w.add("step_1", tool, T(DOWN, (340, -170, 260)))  # near the path's start
    w.add("path_2", w.part("p2", compound(line((350, -150, 200), (350, 0, 200)),
                                          arc((350, 0, 200), (400, 50, 200), (350, 100, 200)))))
    w.add("orient_a", tool, T(DOWN, (350, -150, 200)))
    w.add("orient_mid", tool, T(DOWN @ sp.rot_z(np.pi / 8), (350, -75, 200)))
    w.add("orient_b", tool, T(DOWN @ sp.rot_z(np.pi / 4), (350, 100, 200)))


def test_path_line_arc_orientation_by_slerp(tmp_path):
    cell = write_cell(tmp_path, path_cell)
    prog = build_program(cell)
    ms = [m for m in motions(prog) if m.source == "path_2"]
    kinds = [(type(m).__name__, m.label) for m in ms]
    # entry, the line cut at orient_mid, the 180-degree arc as one MoveC
    assert kinds == [("MoveJ", "path entry"), ("MoveL", "path"), ("MoveL", "path"), ("MoveC", "path")]
    pts = [m.target.T_B_T[:3, 3] * 1000 for m in ms]
    assert np.allclose(pts[0], [350, -150, 200]) and np.allclose(pts[1], [350, -75, 200])
    assert np.allclose(pts[2], [350, 0, 200]) and np.allclose(pts[3], [350, 100, 200])
    assert np.allclose(ms[3].via.T_B_T[:3, 3] * 1000, [400, 50, 200])  # mid-arc
    R = [m.target.T_B_T[:3, :3] for m in ms]
    assert sp.angle_between(R[0], DOWN) < 1e-9  # orient_a
    assert sp.angle_between(R[1], DOWN @ sp.rot_z(np.pi / 8)) < 1e-9  # orient_mid met exactly
    assert sp.angle_between(R[3], DOWN @ sp.rot_z(np.pi / 4)) < 1e-9  # orient_b
    # at the arc's start (s = 150 mm of 307) SLERP between orient_mid (75) and orient_b (307)
    L = 150 + 50 * np.pi
    frac = (150 - 75) / (L - 75)
    expected = DOWN @ sp.rot_z(np.pi / 8 + frac * np.pi / 8)
    assert sp.angle_between(R[2], expected) < 1e-6


def test_path_entered_at_the_end_nearest_the_previous_target(tmp_path):
    def build(w, tool):
        w.add("step_1", tool, T(DOWN, (350, 120, 250)))  # near the path's end
        w.add("path_2", w.part("p2", line((350, -150, 200), (350, 100, 200))))
        w.add("orient_a", tool, T(DOWN, (350, -150, 200)))

    prog = build_program(write_cell(tmp_path, build))
    ms = [m for m in motions(prog) if m.source == "path_2"]
    assert np.allclose(ms[0].target.T_B_T[:3, 3] * 1000, [350, 100, 200])
    assert np.allclose(ms[-1].target.T_B_T[:3, 3] * 1000, [350, -150, 200])


def test_path_without_tool_model_holds_orientation_and_notes_it(tmp_path):
    def build(w, tool):
        w.add("step_1", tool, T(DOWN @ sp.rot_z(0.3), (300, 0, 250)))
        w.add("path_2", w.part("p2", line((350, -150, 200), (350, 100, 200))))

    prog = build_program(write_cell(tmp_path, build))
    assert any(n.code == "no_orientation" and n.where == "path_2" for n in prog.notes)
    for m in (m for m in motions(prog) if m.source == "path_2"):
        assert sp.angle_between(m.target.T_B_T[:3, :3], DOWN @ sp.rot_z(0.3)) < 1e-9


def test_spline_within_chord_tolerance(tmp_path):
    pts = [(300, -150, 200), (350, -50, 230), (320, 50, 180), (360, 150, 210)]

    def build(w, tool):
        w.add("path_1", w.part("p1", spline(pts)))
        w.add("orient_a", tool, T(DOWN, pts[0]))

    cell = write_cell(tmp_path, build, 'robot = "abb_irb120"\n[path]\nchord_tol_mm = 0.05\nmax_step_mm = 40\n')
    prog = build_program(cell)
    ms = [m for m in motions(prog) if m.source == "path_1"]
    assert all(isinstance(m, ir.MoveL) for m in ms[1:]) and len(ms) > 5
    curve = SegmentCurve(cell.paths[0].segments[0])
    dense = curve.point(np.linspace(0, curve.length, 4000))
    poly = np.array([m.target.T_B_T[:3, 3] for m in ms])
    if np.linalg.norm(poly[0] - dense[-1]) < np.linalg.norm(poly[0] - dense[0]):
        dense = dense[::-1]  # entered from the end nearer home
    assert np.allclose(poly[0], dense[0], atol=1e-9) and np.allclose(poly[-1], dense[-1], atol=1e-9)
    # every curve point is within the tolerance of the polyline, and no chord exceeds max_step
    a, b = poly[:-1], poly[1:]
    d = b - a
    t = np.clip(np.einsum("kij,ij->ki", dense[:, None, :] - a[None], d) / np.einsum("ij,ij->i", d, d), 0, 1)
    dist = np.linalg.norm(dense[:, None, :] - (a[None] + t[..., None] * d[None]), axis=2).min(axis=1)
    assert dist.max() <= 0.05e-3 + 1e-7
    assert np.linalg.norm(d, axis=1).max() <= 40e-3 + 1e-9


def test_risk_zone_moves_are_refined_at_equal_spacing(tmp_path):
    def build(w, tool):
        w.add("step_1", tool, T(DOWN, (350, -100, 200)))
        w.add("step_2", tool, T(DOWN @ sp.rot_z(0.2), (350, 100, 200)))
        w.add("risk_gap", w.part("riskbox", box(100, 60, 100, corner=(300, -30, 150))))

    cell = write_cell(tmp_path, build, 'robot = "abb_irb120"\n[risk]\nstep_mm = 5\nstep_deg = 1\n')
    prog = build_program(cell)
    risky = [m for m in motions(prog) if m.label.startswith("risk")]
    assert risky and all(isinstance(m, ir.MoveL) and m.label == "risk:risk_gap" for m in risky)
    pts = np.array([m.target.T_B_T[:3, 3] for m in risky])
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert steps.max() <= 5e-3 + 1e-9 and np.ptp(steps) < 1e-9  # eq. 14: equal spacing
    assert np.allclose(pts[-1], [0.35, 0.1, 0.2])
    R = [m.target.T_B_T[:3, :3] for m in risky]
    ang = [sp.angle_between(R[i], R[i + 1]) for i in range(len(R) - 1)]
    assert np.ptp(ang) < 1e-6  # SLERP: constant angular step


def test_fast_reorientation_is_refined(tmp_path):
    def build(w, tool):
        w.add("step_1", tool, T(DOWN, (350, -10, 200)))
        w.add("step_2", tool, T(DOWN @ sp.rot_z(np.radians(60)), (350, 10, 200)))

    toml = 'robot = "abb_irb120"\n[motion]\nstep = "linear"\n[risk]\nmax_deg_per_mm = 1.0\nstep_deg = 2\n'
    prog = build_program(write_cell(tmp_path, build, toml))
    risky = [m for m in motions(prog) if m.label == "risk:orientation"]
    assert len(risky) == 30  # 60 deg over 20 mm is 3 deg/mm: refined in 2 deg steps


def test_unknown_operation_letter_names_the_component(tmp_path):
    with pytest.raises(InputError, match="step_1C"):
        write_cell(tmp_path, lambda w, tool: w.add("step_1C", tool, T(DOWN, (400, 0, 200))))


def test_json_and_listing(pp):
    _, prog = pp
    d = json.loads(json.dumps(program_json(prog)))
    assert d["name"] == "OLPSIM" and "frame_table" in d["frames"]
    m = d["instructions"][2]
    assert m["type"] == "MoveL" and m["source"] == "step_1A" and m["frame"] == "frame_table"
    assert m["target"]["xyz_mm"] == pytest.approx([-100, -50, 50])
    text = listing(prog)
    assert "SetDO  DO1 = ON" in text and "step_2B approach" in text


def test_path_curve_carries_the_flange_and_the_tcp_is_offset(tmp_path):
    """DESIGN: a tool model's work point (on the curve) is the flange; the TCP follows at T_F_T."""
    def build(w, tool):
        w.add("step_1", tool, T(DOWN, (340, -170, 260)))
        w.add("path_2", w.part("p2", line((350, -150, 200), (350, 100, 200))))
        w.add("orient_a", tool, T(DOWN, (350, -150, 200)))

    toml = 'robot = "abb_irb120"\n[tool]\nxyz_mm = [0, 0, 120]\n'
    cell = write_cell(tmp_path, build, toml)
    prog = build_program(cell)
    for m in (m for m in motions(prog) if m.source == "path_2"):
        T_U_T = m.target.T_B_T  # no frame: B = R = U here
        flange = T_U_T @ sp.inv(cell.config.tool.T_F_T)
        assert abs(flange[2, 3] - 0.200) < 1e-9 and abs(flange[0, 3] - 0.350) < 1e-9  # on the curve
        assert abs(T_U_T[2, 3] - 0.080) < 1e-9  # the TCP 120 mm below it (tool pointing down)


def test_listing_numbers_are_the_move_numbers_findings_use(tmp_path):
    """'step_2B (MoveL #8)' in a report must be line 0008 of olpsim plan, loops or not."""
    cell = write_cell(tmp_path, pick_place, 'robot = "abb_irb120"\n[program]\ncycles = 2\n')
    prog = build_program(cell)
    lines = listing(prog).splitlines()
    flat = flatten(prog.instructions)
    for k, ins in enumerate(flat, 1):
        line = [ln for ln in lines if ln.startswith(f"{k:04d} ")]
        assert len(line) == 1
        if isinstance(ins, ir.MOTIONS):
            assert type(ins).__name__ in line[0] and ins.source in line[0]
    assert any(ln.strip() == "LOOP 2 TIMES" for ln in lines)
