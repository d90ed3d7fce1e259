"""Holes a review of the read-back found (each edit used to read back with no difference): what a
circle's start states in INFORM, a home written in a frame the job does not have, a stop at a
circle's start that says more than where it is, a RAPID PERS counted in a loop, and a loop's later
cycles repeating a difference."""

from __future__ import annotations

import pytest
from _roundtrip import ROOT, emitted

from olpsim import pipeline
from olpsim.program import ProgramReadError


@pytest.fixture(scope="module")
def drum():
    cell, report, files = emitted("drum_glue", "motoman_hp6")
    (name, text), = files.items()
    assert "MOVC C00003" in text and "MOVL C00006" in text  # an arc after a MOVL, then a separator between arcs
    return cell, report, name, text


@pytest.mark.parametrize(("what", "old", "new"), [
    ("configuration of a circle's start", "C00003=", "///RCONF 1,0,0,0,0,0\r\nC00003="),
    ("tool of a circle's start", "C00003=", "///TOOL 2\r\nC00003="),
    ("tool of a circle point", "C00004=", "///TOOL 2\r\nC00004="),
    ("configuration of a separator between arcs", "C00006=", "///RCONF 1,0,0,0,0,0\r\nC00006="),
])
def test_what_a_circles_start_states_is_read_back(drum, what, old, new):
    cell, report, name, text = drum
    restore = {"C00003=": "C00004=", "C00004=": "C00005=", "C00006=": "C00007="}.get(old)
    edited = text.replace(old, new, 1)
    if restore:  # the edit holds for one position only: the header is set back before the next
        back = new.split("\r\n")[0].replace("1,0,0,0,0,0", "0,0,0,0,0,0").replace("TOOL 2", "TOOL 1")
        edited = edited.replace(restore, f"{back}\r\n{restore}", 1)
    assert edited != text
    assert pipeline.readback(report, cell, {name: edited}), what


def test_a_home_written_in_a_frame_the_job_has_not_is_a_difference():
    cell, report, files = emitted("hp6_pick")
    (name, text), = files.items()
    home = next(ln for ln in text.split("\r\n") if ln.startswith("C00000="))
    moved = "C00000=100.000,100.000,100.000," + home.split(",", 3)[3]
    edited = text.replace("///USER 1\r\n", "///USER 2\r\n", 1).replace(home + "\r\n", moved + "\r\n///USER 1\r\n", 1)
    assert edited != text
    assert "frame" in [d.code for d in pipeline.readback(report, cell, {name: edited})]


def test_an_rconf_field_after_l_to_q_is_refused_not_dropped():
    cell, report, files = emitted("obstacle_path")  # a DX100: 24 RCONF fields, the post writes 0 after l..q
    (name, text), = files.items()
    edited = text.replace("///RCONF 0,0,0,0,0,0,0,", "///RCONF 0,0,0,0,0,0,1,", 1)
    assert edited != text
    assert "unreadable" in [d.code for d in pipeline.readback(report, cell, {name: edited})]


def test_a_stop_where_the_robot_stands_is_no_motion_only_before_a_circle(tmp_path):
    """verify --program drops a linear move of no length only at a circle's start, where it says nothing
    more: a fine stop after a zone at the same point stays, so the corner is not verified as a fly-by."""
    from olpsim.program import read_program
    from olpsim.program.build import build
    from olpsim.robot import robot_for

    cell, _, files = emitted("pick_place")
    (name, text), = files.items()
    old = "MoveL p0006, vl150, fine, gripper\\WObj:=frame_table;"
    edited = text.replace(old, old.replace("fine", "z50") + "\r\n    " + old, 1)
    (tmp_path / name).write_text(edited)
    built = build(read_program(tmp_path / name), cell, robot_for(cell.config))
    sources = [(type(i).__name__, i.zone.fine) for i in built.program.instructions if hasattr(i, "zone")][:5]
    assert sources[3:5] == [("MoveL", False), ("MoveL", True)]


def test_a_pers_counted_in_a_loop_is_refused(tmp_path):
    mod = ("MODULE M\n  LOCAL PERS num n := 0;\n  CONST robtarget p := [[400,0,400],[0,0,1,0],[0,0,0,0],"
           "[9E9,9E9,9E9,9E9,9E9,9E9]];\n  PROC main()\n    WHILE n < 1 DO\n      MoveJ p, v100, fine, tool0;\n"
           "      Incr n;\n    ENDWHILE\n  ENDPROC\nENDMODULE\n")
    from olpsim.codegen.rapid.reader import read_rapid

    with pytest.raises(ProgramReadError, match=r"^M\.mod:7: .*PERS"):
        read_rapid(mod, "M.mod")


def test_a_difference_in_a_loop_is_reported_once():
    cell, report, files = emitted("kuka_pick")  # two cycles
    assert cell.config.cycles == 2
    dat = next(n for n in files if n.endswith(".dat"))
    text = files[dat]
    import re

    m = re.search(r"S (\d+),T (\d+)", text)
    edited = text[:m.start()] + f"S {int(m.group(1)) ^ 1},T {m.group(2)}" + text[m.end():]
    diffs = pipeline.readback(report, cell, {**files, dat: edited})
    keys = [(d.code, d.motion, str(d.at)) for d in diffs]
    assert keys and len(keys) == len(set(keys))


def test_the_fixes_leave_every_example_clean():
    for example in ("obstacle_path", "hp6_pick", "pick_place", "kuka_pick", "lrmate_cell", "ur5e_cell"):
        cell, report, files = emitted(example)
        assert pipeline.readback(report, cell, files) == [], example
    assert ROOT.is_dir()
