"""Every program ``emit`` writes passes ``olpsim verify --program`` against its own cell (issue 29, item 1):
the bundled examples in their own languages, and a line-arc cell (an arc right after a joint move, as a
FreeCAD-made GP7 cell had it) on robots of every other language."""

from __future__ import annotations

from pathlib import Path

import pytest
from _roundtrip import emitted

from olpsim import pipeline

EXAMPLES = ["pick_place", "blend_corner", "fixture_calib", "obstacle_path", "hp6_pick", "kuka_pick", "lrmate_cell",
            "ur5e_cell"]
#: kuka_pick's path runs a line into an arc after the joint move to its entry; per other language, an arm
#: that reaches it (one arm a language: the languages are what is tested, not the arms)
ARM_OF = {"inform": "motoman_gp7", "ls": "fanuc_lrmate200id", "urscript": "ur5e"}


def _verify_written(example: str, robot: str | None, tmp_path: Path) -> None:
    cell, report, files = emitted(example, robot)
    for name, text in files.items():
        (tmp_path / name).write_bytes(text.encode("ascii"))
    main = next(n for n in files if not n.lower().endswith(".dat"))
    again = pipeline.verify_program(cell, tmp_path / main, replay=False)
    assert again.ok, again.text()
    if cell.config.cycles == 1:  # the read program runs every cycle; the plan's report times one
        assert again.cycle_time_s == pytest.approx(report.cycle_time_s, rel=0.02, abs=0.05)


@pytest.mark.parametrize("example", EXAMPLES)
def test_an_emitted_example_verifies_as_a_program(example, tmp_path):
    _verify_written(example, None, tmp_path)


@pytest.mark.parametrize("language", sorted(ARM_OF))
def test_an_arc_after_a_joint_move_verifies_as_a_program_on_every_language(language, tmp_path):
    _verify_written("kuka_pick", ARM_OF[language], tmp_path)


def test_a_linear_move_to_where_the_robot_stands_is_no_motion():
    """INFORM states a circle's start as a point of its own: after a joint move to that very point it
    is a linear move of no length, which verification must not time (its joints differ by rounding
    noise only); a linear move that does go somewhere stays."""
    import numpy as np

    from olpsim import spatial as sp
    from olpsim.codegen.model import FrameData, Move, Pose, ProgramFile, ToolData, Where
    from olpsim.plan import ir
    from olpsim.program.build import build
    from olpsim.robot import robot_for

    cell = pipeline.read(Path(__file__).resolve().parents[1] / "examples" / "obstacle_path")
    spec = robot_for(cell.config)
    down = sp.quat_to_matrix([0.0, 0.0, 1.0, 0.0])
    A, B, C = (Pose(sp.pose(down, p)) for p in ([0.4, 0.0, 0.3], [0.45, 0.05, 0.3], [0.5, 0.0, 0.3]))
    nudged = Pose(sp.pose(down, [0.4, 0.0, 0.3 + 1e-9]))
    common = {"tool": "TOOL0", "frame": "base"}

    def move(line, kind, target, via=None):
        return Move(Where("J.JBI", line), kind, target=target, via=via, joint_pct=10.0 if kind == "MoveJ" else None,
                    tcp=None if kind == "MoveJ" else 0.1, **common)

    prog = ProgramFile("J", "inform", "J.JBI", (ToolData("TOOL0", number=0),), (FrameData("base", np.eye(4)),),
                       (move(1, "MoveJ", A), move(2, "MoveL", nudged), move(4, "MoveC", C, B), move(5, "MoveL", A)))
    built = build(prog, cell, spec)
    kinds = [type(m).__name__ for m in ir.motions(built.program)]
    assert kinds == ["MoveJ", "MoveC", "MoveL"]
    assert [str(w) for _, w in built.lines] == ["J.JBI:1", "J.JBI:4", "J.JBI:5"]


def test_a_program_that_starts_with_a_linear_move_is_timed_from_home(tmp_path):
    """The robot's start is unknown to a program whose first move is linear (issue 29, item 2): it is
    taken to start at cell.toml's home, says so, and the move is timed from there (it used to be
    timed 0 s, a joint-speed finding at the first line)."""
    cell, report, files = emitted("pick_place")
    (name, text), = files.items()
    lines = [ln for ln in text.split("\r\n") if "MoveAbsJ j0001" not in ln]
    edited = "\r\n".join(lines).replace("MoveJ p0002, v1000\\T:=0.675,", "MoveL p0002, vl150,")
    (tmp_path / name).write_bytes(edited.encode("ascii"))
    again = pipeline.verify_program(cell, tmp_path / name, replay=False)
    assert again.ok, again.text()
    first = again.moves[0]
    assert first.line.endswith(":34") and first.t1 - first.t0 > 0.5  # from home, at 150 mm/s
    assert [(n.code, n.where) for n in again.notes if n.code == "program_start"] == [("program_start", f"{name}:34")]


def _two_frames(w):
    """frame_a (a fixture holding only its marker) before frame_b, which holds both steps."""
    from olpsim import spatial as sp
    from olpsim.scene import step_writer as sw

    from _cells import DOWN, tool

    a = w.assembly("frame_a")
    w.add("frame_a", a, sp.pose(None, (300, -300, 0)))
    w.add("marker_a", w.part("marker_a", sw.box(10, 10, 10)), sp.pose(None, (0, 0, 0)), parent=a)
    b = w.assembly("frame_b")
    w.add("frame_b", b, sp.pose(sp.rot_z(0.3), (350, 0, 100)))
    t = tool(w)
    w.add("step_1", t, sp.pose(DOWN, (50, -100, 150)), parent=b)
    w.add("step_2", t, sp.pose(DOWN, (50, 100, 150)), parent=b)


@pytest.mark.parametrize("language", ["inform", "ls"])
def test_user_frames_are_numbered_alike_by_the_post_and_verify_program(language, tmp_path):
    """A frame the program does not use still takes its number: the post numbered only the used ones
    (frame_b was UF 1), verify --program the cell's (UF 1 is frame_a), so the program was verified in
    another frame than it was written for."""
    from _cells import write_cell

    robot = {"inform": "motoman_mh5", "ls": "fanuc_lrmate200id"}[language]
    d = write_cell(tmp_path / "cell", _two_frames, f'robot = "{robot}"\n')
    cell = pipeline.read(d)
    report = pipeline.check(cell, replay=False)
    assert report.ok, report.text()
    files = pipeline.emit(report, cell)
    (name, text), = files.items()
    (d / name).write_bytes(text.encode("ascii"))
    again = pipeline.verify_program(cell, d / name, replay=False)
    assert again.ok, again.text()
    assert again.cycle_time_s == pytest.approx(report.cycle_time_s, abs=1e-6)  # the same motion, frame_b's
