"""Issue 15, names: every name cell.toml gives or the drawing holds is read as written, or refused by name.

Found before the fix: ``program.name = "PICK\\n"`` and ``tool.name = "t\\n"`` were accepted (the
pattern's ``$`` matches before a trailing newline) and mangled into ``PICK_``/``t_``, and on INFORM
the error blamed a line ending of the job instead of the key; a ``[motion.steps]`` key of a
non-ASCII digit was step 1 (``"\\u0661"``) or an internal error (``"\\u00b2"``: ``str.isdigit()`` is
true, ``int()`` raises); an entry for a step the cell lacks was ignored; ``frame_Tisch_\\u00fc`` was
told it "needs a name"; ``step 1`` (a space) became an obstacle without a word. Now a name with a
control character is exit 2 naming its key and the character; step keys are ASCII digits of a step
of the cell (checked where config and cell meet, :func:`olpsim.scene.build.build_cell`); a rule
prefix followed by a character the rules do not allow says which; and a name that looks like a rule
name but is none is a note in ``inspect`` and the report (not an error: a stair's ``step 1`` is an
obstacle). Each case is a real cell through ``olpsim`` in process; one runs in a subprocess too.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass, field

import pytest

from olpsim import spatial as sp
from olpsim.scene import step_writer as sw

from _cells import EPOCH, base_toml, check_error, emit, run, two_steps, write_cell

INFORM = base_toml("motoman_mh5")


@dataclass
class Bad:
    name: str
    toml: str
    says: tuple[str, ...]
    build: object = field(default=two_steps)
    step_names: tuple[tuple[str, str], ...] = ()  # (ASCII placeholder, the name as STEP spells it)


def _x2(text: str) -> str:
    """``text`` as ISO 10303-21 spells it in a string: every non-ASCII character in a ``\\X2\\`` run."""
    out, run_ = [], []
    for ch in text + "\0":
        if ord(ch) > 126 and ch != "\0":
            run_.append(f"{ord(ch):04X}")
            continue
        if run_:
            out.append("\\X2\\" + "".join(run_) + "\\X0\\")
            run_ = []
        if ch != "\0":
            out.append(ch)
    return "".join(out)


def _named(*names: str):
    """The two targets, the second named ``names[1]`` when given, plus components named ``names[2:]``."""
    def build(w):
        two_steps(w, (names[0], names[1]) if len(names) > 1 else ("step_1", "step_2C"))
        for n in names[2:]:
            w.add(n, w.part("block", sw.box(40, 40, 40)), sp.pose(None, (600, 0, 0)))
    return build


def _path3(name: str = "path_3"):
    def build(w):
        two_steps(w)
        w.add(name, w.part("curve", sw.compound(sw.line((400, -100, 150), (400, 100, 150)))))
    return build


A = base_toml()
BAD = [
    # --- names in cell.toml with a control character (the "$" let a trailing "\n" through)
    Bad("program_name_trailing_newline", A + '[program]\nname = "PICK\\n"\n', ("program.name", "U+000A")),
    Bad("program_name_trailing_newline_inform", INFORM + '[program]\nname = "PICK\\n"\n', ("program.name", "U+000A")),
    Bad("program_name_carriage_return", A + '[program]\nname = "PICK\\r"\n', ("program.name", "U+000D")),
    Bad("program_name_tab_inside", A + '[program]\nname = "PI\\tCK"\n', ("program.name", "U+0009")),
    Bad("program_name_nul", A + '[program]\nname = "PICK\\u0000"\n', ("program.name", "U+0000")),
    Bad("program_name_escape", A + '[program]\nname = "\\u001b[31mPICK"\n', ("program.name", "U+001B")),
    Bad("program_name_next_line_c1", A + '[program]\nname = "PICK\\u0085"\n', ("program.name", "U+0085")),
    Bad("program_name_line_separator", A + '[program]\nname = "PICK\\u2028"\n', ("program.name", "ASCII")),
    Bad("program_name_non_ascii_letter", A + '[program]\nname = "Pr\u00fcfung"\n', ("program.name", "ASCII")),
    Bad("tool_name_trailing_newline", A + '[tool]\nname = "gripper\\n"\n', ("tool.name", "U+000A")),
    Bad("tool_name_trailing_newline_inform", INFORM + '[tool]\nname = "gripper\\n"\n', ("tool.name", "U+000A")),
    Bad("tool_name_delete_char", A + '[tool]\nname = "grip\\u007fper"\n', ("tool.name", "U+007F")),
    Bad("expect_trailing_newline", 'expect = "pass\\n"\n' + A, ("expect", "pass")),
    Bad("operation_letter_trailing_newline", A + '[operations."C\\n"]\ndo = 4\n',
        ('[operations."C\\n"]', "single capital letters")),
    Bad("key_with_trailing_newline", '"cycles\\n" = 2\n' + A, ('"cycles\\n": unknown key',)),
    # --- [motion.steps] keys: ASCII digits of a step the cell has
    Bad("steps_key_arabic_indic_digit", A + '[motion.steps]\n"\u0661" = "linear"\n',
        ('motion.steps."\\u0661"', "digits 0-9")),
    Bad("steps_key_superscript_two", A + '[motion.steps]\n"\u00b2" = "linear"\n', ('motion.steps."\\u00b2"', "0-9")),
    Bad("steps_key_fullwidth_digit", A + '[motion.steps]\n"\uff12" = "linear"\n', ("motion.steps.", "0-9")),
    Bad("steps_key_negative", A + '[motion.steps]\n-2 = "linear"\n', ("motion.steps.-2", "step numbers")),
    Bad("steps_key_of_5000_digits", A + "[motion.steps]\n" + "9" * 5000 + ' = "linear"\n',
        ("motion.steps.", "5000 characters", "0-9")),
    Bad("steps_key_for_a_missing_step", A + '[motion.steps]\n7 = "linear"\n',
        ("cell.toml: motion.steps.7", "no step 7", "its steps: 1, 2")),
    Bad("steps_key_zero", A + '[motion.steps]\n0 = "linear"\n', ("motion.steps.0", "no step 0")),
    Bad("steps_key_for_a_path", A + '[motion.steps]\n3 = "linear"\n', ("motion.steps.3", "path_3 is a path"),
        _path3()),
    Bad("steps_key_given_twice", A + '[motion.steps]\n2 = "linear"\n02 = "joint"\n',
        ("motion.steps.02", "already given as motion.steps.2")),
    # --- rule names in the drawing with characters the rules do not allow (written as an exporter
    # writes them: ISO 10303-21's \\X2\\ escapes, which OCCT decodes)
    Bad("frame_with_a_non_ascii_letter", A, ("cell/frame_Tisch_\u00fc:", "not a valid frame name", "ASCII letters",
                                              "'\u00fc' (U+00FC)"), _named("step_1", "step_2C", "frame_TischQQ"),
        (("frame_TischQQ", "frame_Tisch_\u00fc"),)),
    Bad("frame_with_cjk_letters", A, ("frame_\u6d4b\u8bd5", "not a valid frame name", "U+6D4B"),
        _named("step_1", "step_2C", "frame_QQ"), (("frame_QQ", "frame_\u6d4b\u8bd5"),)),
    Bad("risk_with_an_accent", A, ("risk_zone_\u00e9", "not a valid risk name", "U+00E9"),
        _named("step_1", "step_2C", "risk_zoneQQ"), (("risk_zoneQQ", "risk_zone_\u00e9"),)),
    Bad("part_with_a_tab", A, ("not a valid part name", "U+0009"), _named("step_1", "step_2C", "part_boxQQ"),
        (("part_boxQQ", "part_a\tbox"),)),
    Bad("frame_without_a_name", A, ("cell/frame_:", "needs a name after 'frame_'"),
        _named("step_1", "step_2C", "frame_")),
    Bad("step_with_an_arabic_indic_number", A, ("step_\u0661", "not a valid step name"),
        _named("step_QQ", "step_2C"), (("step_QQ", "step_\u0661"),)),
]


@pytest.mark.parametrize("case", BAD, ids=[c.name for c in BAD])
def test_a_bad_name_is_refused_by_name(case: Bad, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    d = write_cell(tmp_path / "cell", case.build, case.toml)
    step = d / "cell.step"
    for placeholder, name in case.step_names:
        text = step.read_text(encoding="ascii")
        assert text.count(f"'{placeholder}'") >= 1
        step.write_text(text.replace(f"'{placeholder}'", f"'{_x2(name)}'"), encoding="ascii")
    out = tmp_path / "out"
    line = check_error(*emit(d, out, capsys), case.says, out)
    if case.build is two_steps or case.name.startswith("steps_key"):
        assert str(d / "cell.toml") in line  # the file is named, then the key


def test_the_corpus_is_distinct():
    assert len({c.name for c in BAD}) == len(BAD) >= 25


GOOD_STEPS = [
    ('[motion.steps]\n2 = "linear"\n', 2, "linear"),
    ('[motion.steps]\n002 = "linear"\n', 2, "linear"),  # leading zeros are the same number
    ('[motion.steps]\n1 = "joint"\n2 = "joint"\n', 1, "joint"),
]


@pytest.mark.parametrize("toml, step, motion", GOOD_STEPS, ids=["plain", "leading_zeros", "both_steps"])
def test_steps_of_the_cell_are_taken(toml, step, motion, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    d = write_cell(tmp_path / "cell", two_steps, A + '[motion]\nstep = "joint"\n' + toml)
    rc, stdout, err = run(["plan", str(d), "--json"], capsys)
    assert rc == 0, err
    source = "step_1" if step == 1 else "step_2C"
    moves = [m for m in json.loads(stdout)["instructions"] if m.get("source") == source]
    assert moves and moves[0]["type"] == ("MoveL" if motion == "linear" else "MoveJ"), moves


# ---------------------------------------------------------------- names like rule names: a note

NEAR = [
    # (name of an extra component, what the note suggests, solid?)
    ("step 3", "step_3", True),
    ("Step3A", "step_3A", True),
    ("step-3 ", None, True),  # "-3" is exporter decoration (SolidWorks): the name is "step", no note
    ("path 4", "path_4", False),
    ("robot base", "robot_base", True),
    ("frame table", "frame_table", True),
    ("orient-a", "orient_a", True),
    ("part 1", None, True),  # Part1 is a CAD default name: not a near miss
    ("stepper motor", None, True),
]


def _extra(name: str, solid: bool):
    def build(w):
        two_steps(w)
        if solid:
            w.add(name, w.part(name, sw.box(40, 40, 40)), sp.pose(None, (600, 200, 0)))
        else:
            w.add(name, w.part(name, sw.compound(sw.line((600, 0, 0), (650, 0, 0)))))
    return build


@pytest.mark.parametrize("name, meant, solid", NEAR, ids=[n for n, _, _ in NEAR])
def test_a_name_like_a_rule_name_is_read_as_written_with_a_note(name, meant, solid, tmp_path, capsys):
    d = write_cell(tmp_path / "cell", _extra(name, solid))
    rc, stdout, err = run(["inspect", str(d), "--json"], capsys)
    assert rc == 0 and err == "", err
    j = json.loads(stdout)
    assert [s["name"] for s in j["steps"]] == ["step_1", "step_2C"]  # never a target
    if solid:
        assert len(j["obstacles"]) == 1  # read as the rules say: an obstacle
    if meant is None:
        assert j["notes"] == []
    else:
        (note,) = j["notes"]
        assert note["code"] == "not_a_rule_name" and repr(meant) in note["text"]
        assert ("an obstacle" in note["text"]) == solid
        rc, text, err = run(["inspect", str(d)], capsys)
        assert rc == 0 and f"note: {note['text']}" in text.splitlines()


def test_the_note_is_in_the_report(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    d = write_cell(tmp_path / "cell", _extra("step 3", True))
    out = tmp_path / "out"
    rc, stdout, err = emit(d, out, capsys)
    assert rc == 0, err
    notes = json.loads((out / "report.json").read_text())["notes"]
    assert notes and notes[0]["code"] == "not_a_rule_name" and "'step_3'" in notes[0]["text"]
    assert (out / "OLPSIM.mod").is_file()  # an obstacle of that name is no error
    rc, text, err = run(["verify", str(d), "--no-replay"], capsys)
    assert rc == 0 and "note: " in text and "'step 3' is no rule name" in text


def test_in_a_subprocess_the_inform_name_error_is_one_line(tmp_path):
    """The error once blamed a line ending of the job; now it names the key, alone on stderr."""
    d = write_cell(tmp_path / "cell", two_steps, INFORM + '[program]\nname = "PICK\\n"\n')
    p = subprocess.run([sys.executable, "-m", "olpsim", "emit", str(d), "--out", str(tmp_path / "out"),
                        "--no-replay"], capture_output=True, text=True, timeout=300,
                       env={**__import__("os").environ, "SOURCE_DATE_EPOCH": EPOCH})
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.count("\n") == 1 and "program.name" in p.stderr and "U+000A" in p.stderr, p.stderr
    assert not (tmp_path / "out").exists()


def test_the_tool_is_reached_by_its_own_name(tmp_path, capsys, monkeypatch):
    """A clean name goes into the program as written (no mangling)."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    d = write_cell(tmp_path / "cell", two_steps, A + '[program]\nname = "PICK"\n[tool]\nname = "gripper"\n')
    out = tmp_path / "out"
    rc, _, err = emit(d, out, capsys)
    assert rc == 0, err
    text = (out / "PICK.mod").read_text()
    assert "MODULE PICK" in text and "tooldata gripper :=" in text

