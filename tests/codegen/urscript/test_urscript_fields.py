"""Every field the URScript post writes, edited in the emitted ur5e_cell program: the read-back names
it, and ``verify --program`` reads the changed value (issue 28)."""

from __future__ import annotations

import math

import pytest
from _roundtrip import Edit, apply, check_edit, emitted

from olpsim import pipeline
from olpsim.codegen.model import Dwell, Move, SetOut, WaitIn
from olpsim.program import ProgramReadError, read_program

EXAMPLE = "ur5e_cell"
HOME = "movej([0.0000000, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0.0000000], a=4.712389, v=0.942478)"
APPROACH = ("movej([-0.7991594, -1.3723978, 2.2415804, -2.4399789, -1.5707963, 0.7716369], a=4.712389, v=0.942478, "
            "r=0.005)")
PICK = "movel(p[-0.4000000, 0.2200000, 0.0100000, 3.1415927, 0.0000000, 0.0000000], a=0.75, v=0.15)"
RETRACT = "movel(p[-0.4000000, 0.2200000, 0.0700000, 3.1415927, 0.0000000, 0.0000000], a=0.75, v=0.15, r=0.005)"
VIA = "movec(p[-0.5200000, 0.0300000, 0.0500000, 3.1415927, 0.0000000, 0.0000000], "
ARC_END = "p[-0.4700000, 0.0800000, 0.0500000, 3.1415927, 0.0000000, 0.0000000], a=0.75, v=0.15, r=0, mode=0)"
TCP = "set_tcp(p[0.0000000, 0.0000000, 0.1100000, 0.0000000, 0.0000000, 0.0000000])"


def _at(p, line: int) -> Move:
    """The first move read from ``line`` of the program."""
    return next(m for m in p.moves if m.at.line == line)


def _of(p, kind) -> list:
    return [s for s in p.steps if isinstance(s, kind)]


def _pose(line: int, text: str):
    """The pose of the move on ``line`` read as the ``p[...]`` in ``text`` states it."""
    from olpsim import conventions as cv

    values = [float(v) for v in text.split("p[", 1)[1].split("]", 1)[0].split(",")]

    def check(p) -> bool:
        return bool(_at(p, line).target.T_B_T == pytest.approx(cv.pose_from_ur(values), abs=1e-12))

    return check


def _component(line: str, k: int, new: str) -> str:
    """``line`` with the ``k``-th number of its first ``p[...]`` replaced by ``new``."""
    head, rest = line.split("p[", 1)
    nums, tail = rest.split("]", 1)
    parts = nums.split(", ")
    parts[k] = new
    return f"{head}p[{', '.join(parts)}]{tail}"


POSE = [Edit(f"movel pose {name}", ".script", PICK, _component(PICK, k, new), "target",
             _pose(13, _component(PICK, k, new)))
        for k, (name, new) in enumerate([("x", "-0.4010000"), ("y", "0.2210000"), ("z", "0.0110000"),
                                         ("rx", "3.1315927"), ("ry", "0.0100000"), ("rz", "0.0100000")])]

FIELDS = [
    Edit("home joints", ".script", HOME, HOME.replace("-1.5707963, 1.5707963", "-1.4707963, 1.5707963"), "joints",
         lambda p: _at(p, 7).joints[1] == pytest.approx(-1.4707963)),
    Edit("movej joint", ".script", APPROACH, APPROACH.replace("-0.7991594", "-0.7981594"), "joints",
         lambda p: _at(p, 11).joints[0] == pytest.approx(-0.7981594)),
    Edit("wrist 3", ".script", APPROACH, APPROACH.replace("0.7716369]", "0.7726369]"), "joints",
         lambda p: _at(p, 11).joints[5] == pytest.approx(0.7726369)),
    Edit("movej v", ".script", APPROACH, APPROACH.replace("v=0.942478", "v=0.842478"), "joint_speed",
         lambda p: _at(p, 11).joint_speed == pytest.approx(0.842478)),
    Edit("movej a", ".script", APPROACH, APPROACH.replace("a=4.712389", "a=3.712389"), "acceleration",
         lambda p: _at(p, 11).acceleration == pytest.approx(3.712389)),
    Edit("movej r", ".script", APPROACH, APPROACH.replace("r=0.005", "r=0.008"), "zone",
         lambda p: _at(p, 11).zone == pytest.approx(0.008)),
    Edit("movej r left out", ".script", APPROACH, APPROACH.replace(", r=0.005", ""), "zone",
         lambda p: _at(p, 11).zone is None),
    Edit("home v", ".script", HOME, HOME.replace("v=0.942478", "v=1.0"), "joint_speed",
         lambda p: _at(p, 7).joint_speed == 1.0),
    *POSE,
    Edit("movel v", ".script", PICK, PICK.replace("v=0.15", "v=0.25"), "tcp", lambda p: _at(p, 13).tcp == 0.25),
    Edit("movel a", ".script", PICK, PICK.replace("a=0.75", "a=1.2"), "acceleration",
         lambda p: _at(p, 13).acceleration == 1.2),
    Edit("movel a left out", ".script", PICK, PICK.replace("a=0.75, ", ""), "acceleration",
         lambda p: _at(p, 13).acceleration == 1.2),  # the manual's default
    Edit("movel r added", ".script", PICK, PICK.replace("v=0.15)", "v=0.15, r=0.002)"), "zone",
         lambda p: _at(p, 13).zone == pytest.approx(0.002)),
    Edit("movel r", ".script", RETRACT, RETRACT.replace("r=0.005", "r=0.003"), "zone",
         lambda p: _at(p, 17).zone == pytest.approx(0.003)),
    Edit("movec via", ".script", VIA, VIA.replace("-0.5200000", "-0.5210000"), "via",
         lambda p: _at(p, 51).via.T_B_T[0, 3] == pytest.approx(-0.521)),
    Edit("movec end", ".script", ARC_END, ARC_END.replace("-0.4700000", "-0.4710000"), "target",
         lambda p: _at(p, 51).target.T_B_T[0, 3] == pytest.approx(-0.471)),
    Edit("movec v", ".script", ARC_END, ARC_END.replace("v=0.15", "v=0.2"), "tcp", lambda p: _at(p, 51).tcp == 0.2),
    Edit("movec a", ".script", ARC_END, ARC_END.replace("a=0.75", "a=0.5"), "acceleration",
         lambda p: _at(p, 51).acceleration == 0.5),
    Edit("movec blend", ".script", ARC_END, ARC_END.replace("r=0,", "r=0.01,"), "unreadable"),
    Edit("movec mode", ".script", ARC_END, ARC_END.replace("mode=0", "mode=1"), "unreadable"),
    Edit("movej t", ".script", APPROACH, APPROACH.replace("r=0.005", "t=2, r=0.005"), "unreadable"),
    Edit("kind", ".script", PICK, PICK.replace("movel(", "movej("), "kind", lambda p: _at(p, 13).kind == "MoveJ"),
    Edit("TCP z", ".script", TCP, TCP.replace("0.1100000", "0.1200000"), "tool.T_F_T",
         lambda p: p.tools[0].T_F_T[2, 3] == pytest.approx(0.12)),
    Edit("TCP rz", ".script", TCP, TCP.replace("0.0000000])", "0.1000000])"), "tool.T_F_T",
         lambda p: p.tools[0].T_F_T[0, 1] == pytest.approx(-math.sin(0.1))),
    Edit("no set_tcp", ".script", TCP, "sync()", "tool", lambda p: _at(p, 7).tool == "installation TCP"),
    Edit("a second set_tcp", ".script", "    # step_1A target\n", f"    # step_1A target\n    {TCP}\n", "tool",
         lambda p: _at(p, 14).tool == "set_tcp (line 13)"),
    Edit("output number", ".script", "set_standard_digital_out(1, True)", "set_standard_digital_out(2, True)",
         "signal", lambda p: _of(p, SetOut)[0].signal == 2),
    Edit("output value", ".script", "set_standard_digital_out(1, True)", "set_standard_digital_out(1, False)",
         "value", lambda p: not _of(p, SetOut)[0].value),
    Edit("sleep", ".script", "sleep(0.500)", "sleep(0.600)", "wait", lambda p: _of(p, Dwell)[0].seconds == 0.6),
    Edit("input number", ".script", "get_standard_digital_in(2)", "get_standard_digital_in(3)", "signal",
         lambda p: _of(p, WaitIn)[0].signal == 3),
    Edit("input value", ".script", "while not get_standard_digital_in(2)", "while get_standard_digital_in(2)",
         "value", lambda p: not _of(p, WaitIn)[0].value),
    Edit("loop count up", ".script", "while cycle < 2:", "while cycle < 3:", "extra",
         lambda p: len([m for m in p.moves if m.at.line == 13]) == 3),
    Edit("loop count down", ".script", "while cycle < 2:", "while cycle < 1:", "missing",
         lambda p: len([m for m in p.moves if m.at.line == 13]) == 1),
    Edit("loop start", ".script", "cycle = 0", "cycle = 1", "missing",
         lambda p: len([m for m in p.moves if m.at.line == 13]) == 1),
    Edit("loop step", ".script", "cycle = cycle + 1", "cycle = cycle + 2", "missing",
         lambda p: len([m for m in p.moves if m.at.line == 13]) == 1),
    Edit("a step more", ".script", "    sleep(0.500)\n", "    sleep(0.500)\n    set_standard_digital_out(3, True)\n",
         "step", lambda p: _of(p, SetOut)[1].signal == 3),
    Edit("def name", ".script", "def ur5e_cell():", "def other():", "file", lambda p: p.name == "other"),
    Edit("header mark", ".script", "# Generated by olpsim", "# Written by olpsim", "file"),
    Edit("a call after end", ".script", "\nend\n", "\nend\nur5e_cell()\n", "file", lambda p: p.name == "ur5e_cell"),
    Edit("line endings", ".script", "def ur5e_cell():\n", "def ur5e_cell():\r\n", "file"),
]


@pytest.mark.parametrize("edit", FIELDS, ids=[e.name for e in FIELDS])
def test_an_edited_field_of_ur5e_cell_is_a_difference(edit, tmp_path):
    check_edit(EXAMPLE, edit, tmp_path)


def test_the_emitted_program_reads_back_clean_and_emit_refuses_an_edit():
    cell, report, files = emitted(EXAMPLE)
    assert pipeline.readback(report, cell, files) == []
    edited = apply(files, FIELDS[0])
    (d,) = [d for d in pipeline.readback(report, cell, edited) if d.code == "joints"]
    assert str(d.at) == "ur5e_cell.script:7" and d.motion == report.solved.motions[0].number
    assert "the program says (0, -84.2704" in str(d)


def test_emit_refuses_a_program_whose_read_back_differs(monkeypatch):
    from olpsim.codegen.urscript.post import UrScriptPost

    cell, report, files = emitted(EXAMPLE)
    edited = apply(files, FIELDS[[e.name for e in FIELDS].index("movel v")])
    monkeypatch.setattr(UrScriptPost, "render", lambda self, job: dict(edited))
    with pytest.raises(pipeline.EmitMismatch, match=r"ur5e_cell\.script:13: tcp of #\d+: the program says 0\.25"):
        pipeline.emit(report, cell)


@pytest.mark.parametrize(("edit", "line", "what"), [
    (FIELDS[[e.name for e in FIELDS].index("movec blend")], 51, "a blend out of a movec"),
    (FIELDS[[e.name for e in FIELDS].index("movec mode")], 51, "mode=1"),
    (FIELDS[[e.name for e in FIELDS].index("movej t")], 11, "t="),
])
def test_what_the_reader_refuses_names_its_line(edit, line, what, tmp_path):
    _, _, files = emitted(EXAMPLE)
    (name, text), = apply(files, edit).items()
    (tmp_path / name).write_text(text)
    with pytest.raises(ProgramReadError, match=rf"^ur5e_cell\.script:{line}: .*{what}"):
        read_program(tmp_path / name)
