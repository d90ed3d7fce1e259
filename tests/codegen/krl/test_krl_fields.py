"""Every field the KRL post writes, edited in an emitted .src/.dat pair: the read-back names it, and
``verify --program`` reads the changed value (issue 28)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _roundtrip import Edit, apply, check_edit, emitted

from olpsim import pipeline
from olpsim.codegen.model import Dwell, Move, SetOut, WaitIn
from olpsim.program import ProgramReadError, read_program


def _moves(p) -> list[Move]:
    return p.moves


def _axes(pct: int) -> str:
    return "".join(f"$VEL_AXIS[{i}] = {pct}\r\n" for i in range(1, 7))


def _tool(p):
    (tool,) = p.tools
    return tool


def _base(p):
    return next(f for f in p.frames if f.name != "$ROBROOT")


PICK = [
    Edit("TCP", ".src", "$TOOL = {X 0.0000,Y 0.0000,Z 110.0000", "$TOOL = {X 0.0000,Y 0.0000,Z 111.0000", "tool.T_F_T",
         lambda p: _tool(p).T_F_T[2, 3] == pytest.approx(0.111)),
    Edit("tool by number", ".src", "$TOOL = {X 0.0000,Y 0.0000,Z 110.0000,A 0.00000,B 0.00000,C 0.00000}",
         "$TOOL = TOOL_DATA[1]", "tool", lambda p: _tool(p).number == 1 and _moves(p)[0].tool == "TOOL_DATA[1]"),
    Edit("load mass", ".src", "$LOAD.M = 0.6", "$LOAD.M = 0.7", "tool.mass_kg", lambda p: _tool(p).mass_kg == 0.7),
    Edit("centre of gravity", ".src", "$LOAD.CM = {X 0,Y 0,Z 50,", "$LOAD.CM = {X 0,Y 0,Z 60,", "tool.cog",
         lambda p: _tool(p).cog == pytest.approx((0, 0, 0.06))),
    Edit("load axes", ".src", "Z 50,A 0,B 0,C 0}", "Z 50,A 90,B 0,C 0}", "tool.inertia",
         lambda p: _tool(p).inertia == pytest.approx((math.sqrt(0.5), 0, 0, math.sqrt(0.5)))),
    Edit("load inertia", ".src", "Z 50,A 0,B 0,C 0}\r\n", "Z 50,A 0,B 0,C 0}\r\n$LOAD.J = {X 0.01,Y 0.01,Z 0.02}\r\n",
         "tool.inertia", lambda p: _tool(p).inertia[4:] == (0.01, 0.01, 0.02)),
    Edit("load data by number", ".src", "$LOAD.M = 0.6\r\n$LOAD.CM = {X 0,Y 0,Z 50,A 0,B 0,C 0}\r\n",
         "$LOAD = LOAD_DATA[1]\r\n", "tool.mass_kg", lambda p: _tool(p).mass_kg is None),
    Edit("joint speed", ".src", _axes(30), _axes(40), "joint_pct", lambda p: _moves(p)[0].joint_pct == 40),
    Edit("axis acceleration", ".src", "  $APO.CDIS = 5\r\n", "  $APO.CDIS = 5\r\n  $ACC_AXIS[1] = 50\r\n",
         "speed_data", lambda p: _moves(p)[1].speed_data == (50, 0, 0, 0, 0, 0)),
    Edit("TCP speed", ".src", "$VEL.CP = 0.15", "$VEL.CP = 0.2", "tcp", lambda p: _moves(p)[2].tcp == 0.2),
    Edit("reorientation speed", ".src", "$VEL.ORI1 = 180", "$VEL.ORI1 = 200", "orientation",
         lambda p: _moves(p)[2].orientation == pytest.approx(math.radians(200))),
    Edit("second reorientation speed", ".src", "$VEL.ORI2 = 180", "$VEL.ORI2 = 90", "speed_data",
         lambda p: _moves(p)[2].speed_data[0] == pytest.approx(math.radians(90))),
    Edit("path acceleration", ".src", "  $VEL.CP = 0.15\r\n", "  $VEL.CP = 0.15\r\n  $ACC.CP = 2.5\r\n",
         "acceleration", lambda p: _moves(p)[2].acceleration == 2.5),
    Edit("reorientation acceleration", ".src", "  $VEL.CP = 0.15\r\n", "  $VEL.CP = 0.15\r\n  $ACC.ORI1 = 400\r\n",
         "speed_data", lambda p: _moves(p)[2].speed_data[1] == pytest.approx(math.radians(400))),
    Edit("corner distance", ".src", "$APO.CDIS = 5", "$APO.CDIS = 6", "zone", lambda p: _moves(p)[1].zone == 0.006),
    Edit("approximation dropped", ".src", "PTP XP0002 C_DIS", "PTP XP0002", "zone",
         lambda p: _moves(p)[1].zone is None),
    Edit("approximation added", ".src", "LIN XP0003\r\n", "LIN XP0003 C_DIS\r\n", "zone",
         lambda p: _moves(p)[2].zone == 0.005),
    Edit("base frame", ".src", "$BASE = {X 420.0000", "$BASE = {X 421.0000", "frame.T_R_B",
         lambda p: _base(p).T_R_B[0, 3] == pytest.approx(0.421)),
    Edit("base by number", ".src", "$BASE = {X 420.0000,Y -330.0000,Z 300.0000,A 0.00000,B 0.00000,C 0.00000}",
         "$BASE = BASE_DATA[1]", "frame", lambda p: _base(p).number == 1 and _moves(p)[1].frame == "BASE_DATA[1]"),
    Edit("output", ".src", "$OUT[1]=TRUE", "$OUT[2]=TRUE", "signal",
         lambda p: [s for s in p.steps if isinstance(s, SetOut)][0].signal == 2),
    Edit("output value", ".src", "$OUT[1]=TRUE", "$OUT[1]=FALSE", "value",
         lambda p: not [s for s in p.steps if isinstance(s, SetOut)][0].value),
    Edit("dwell", ".src", "WAIT SEC 0.500", "WAIT SEC 0.600", "wait",
         lambda p: [s for s in p.steps if isinstance(s, Dwell)][0].seconds == 0.6),
    Edit("input", ".src", "WAIT FOR $IN[2]", "WAIT FOR $IN[3]", "signal",
         lambda p: [s for s in p.steps if isinstance(s, WaitIn)][0].signal == 3),
    Edit("input value", ".src", "WAIT FOR $IN[2]", "WAIT FOR NOT $IN[2]", "value",
         lambda p: not [s for s in p.steps if isinstance(s, WaitIn)][0].value),
    Edit("cycles", ".src", "FOR CYCLE = 1 TO 2", "FOR CYCLE = 1 TO 3", "extra", lambda p: len(_moves(p)) == 2 + 3 * 15),
    Edit("kind", ".src", "LIN XP0003\r\n", "PTP XP0003\r\n", "kind", lambda p: _moves(p)[2].kind == "MoveJ"),
    Edit("circle point", ".src", "CIRC XC0025,XP0025", "CIRC XP0024,XP0025", "via",
         lambda p: _moves(p)[14].via.name == "XP0024"),
    Edit("home joints", ".dat", "XJ0001={A1 0.00000,A2 -90.00000", "XJ0001={A1 0.00000,A2 -85.00000", "joints",
         lambda p: _moves(p)[0].joints[1] == pytest.approx(math.radians(-85))),
    Edit("position", ".dat", "XP0002={X 60.0000", "XP0002={X 60.0020", "target",
         lambda p: _moves(p)[1].target.T_B_T[0, 3] == pytest.approx(0.060002)),
    Edit("orientation", ".dat", "XP0002={X 60.0000,Y 130.0000,Z 80.0000,A 180.00000",
         "XP0002={X 60.0000,Y 130.0000,Z 80.0000,A 179.00000", "target",
         lambda p: not np.allclose(_moves(p)[1].target.T_B_T, _moves(p)[3].target.T_B_T)),
    Edit("status", ".dat", "C 180.00000,S 2,T 2,", "C 180.00000,S 3,T 2,", "config",
         lambda p: _moves(p)[1].target.config == (3, 2)),
    Edit("turn", ".dat", "C 180.00000,S 2,T 2,", "C 180.00000,S 2,T 3,", "config",
         lambda p: _moves(p)[1].target.config == (2, 3)),
    Edit("status of a linear move's point", ".dat", "XP0003={X 60.0000,Y 130.0000,Z 20.0000,A 180.00000,B 0.00000,"
         "C 180.00000,S 2", "XP0003={X 60.0000,Y 130.0000,Z 20.0000,A 180.00000,B 0.00000,C 180.00000,S 6", "config",
         lambda p: _moves(p)[2].target.config == (6, 2) and not _moves(p)[2].check_config),
    Edit("circle point's status", ".dat", "XC0025={X 190.0000,Y 300.0000,Z 60.0000,A 180.00000,B 0.00000,C 180.00000,"
         "S 2", "XC0025={X 190.0000,Y 300.0000,Z 60.0000,A 180.00000,B 0.00000,C 180.00000,S 3", "via_config",
         lambda p: _moves(p)[14].via.config[0] == 3),
    Edit("line endings", ".src", "END\r\n", "END\n", "file"),
    Edit("data list name", ".dat", "DEFDAT KUKAPICK PUBLIC", "DEFDAT KUKAPIC2 PUBLIC", "file"),
    Edit("program name", ".src", "DEF KUKAPICK( )", "DEF KUKAPIC2( )", "file", lambda p: p.name == "KUKAPIC2"),
    Edit("loop counter", ".src", "DECL INT CYCLE\r\n", "", "unreadable"),
    Edit("a move more", ".src", "  LIN XP0003\r\n", "  LIN XP0003\r\n  LIN XP0003\r\n", "step"),
]


@pytest.mark.parametrize("edit", PICK, ids=[e.name for e in PICK])
def test_an_edited_field_of_kuka_pick_is_a_difference(edit, tmp_path):
    check_edit("kuka_pick", edit, tmp_path)


def _write(tmp_path, files) -> str:
    for name, text in files.items():
        (tmp_path / name).write_bytes(text.encode("latin-1"))
    return next(n for n in files if n.endswith(".src"))


@pytest.mark.parametrize(("file", "old", "new", "line", "word"), [
    (".dat", "S 2,T 2,E1 0.0,", "S 2,T 2,E1 1500,", 5, "external axis E1 = 1500"),
    (".dat", "A6 0.00000,E1 0.0,E2 0.0,", "A6 0.00000,E1 0.0,E2 -20,", 4, "external axis E2 = -20"),
    (".src", _axes(30), _axes(30).replace("[3] = 30", "[3] = 20"), 16, "different $VEL_AXIS"),
    (".src", "PTP XP0002 C_DIS", "PTP XP0002 C_PTP", 27, "C_PTP: approximation other than C_DIS"),
    (".dat", "C 180.00000,S 2,T 2,", "C 180.00000,S 2.5,T 2,", 5, "S 2.5"),
])
def test_what_the_reader_does_not_model_is_refused_naming_its_line(tmp_path, file, old, new, line, word):
    """External-axis values (issue 29, item 3), per-axis speeds, other approximations: never dropped;
    the read-back cannot read the program, and verify --program names the line."""
    cell, report, files = emitted("kuka_pick")
    edited = apply(files, Edit("refused", file, old, new, "unreadable"))
    assert [d.code for d in pipeline.readback(report, cell, edited)] == ["unreadable"]
    with pytest.raises(ProgramReadError) as e:
        read_program(tmp_path / _write(tmp_path, edited))
    assert str(e.value).startswith(f"KUKAPICK{file}:{line}: ") and word in str(e.value)


def test_a_byte_order_mark_is_read_through(tmp_path):
    """WorkVisual and the controller save with or without a UTF-8 byte-order mark (issue 29, item 4):
    the program reads as without it, and the read-back finds no difference."""
    cell, report, files = emitted("kuka_pick")
    marked = {k: "\ufeff" + v for k, v in files.items()}
    assert pipeline.readback(report, cell, marked) == []
    for name, text in marked.items():
        (tmp_path / name).write_bytes(text.encode("utf-8"))
    prog = read_program(tmp_path / "KUKAPICK.src")
    (tmp_path / "plain").mkdir()
    for name, text in files.items():
        (tmp_path / "plain" / name).write_bytes(text.encode("latin-1"))
    want = read_program(tmp_path / "plain" / "KUKAPICK.src")
    assert [(m.kind, m.at.line) for m in prog.moves] == [(m.kind, m.at.line) for m in want.moves]
    assert len(prog.moves) == 2 + 2 * 15
    report = pipeline.verify_program(cell, tmp_path / "KUKAPICK.src", replay=False)
    assert report.ok, report.text()
