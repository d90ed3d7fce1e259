"""The URScript reader (olpsim/codegen/urscript/reader.py), the one ``emit``'s read-back and
``verify --program`` use: what it refuses names the line and the construct met (issue 29, item 4), and
how many steps it executes is the caller's (the read-back of a long program raises it).
Verification of read programs: tests/test_verify_program_urscript.py."""

from __future__ import annotations

import pytest

from olpsim.codegen import post_for
from olpsim.codegen.model import Move, ProgramReadError, ReadOptions, WaitIn
from olpsim.codegen.urscript.reader import read_urscript

Q = "[0, -1.5, 1.5, -1.5, -1.5, 0]"


@pytest.mark.parametrize(("text", "message"), [
    ("def Move(x, y):\n  sleep(1)\nend\n", "P.script:1: def Move(x, y): a def with parameters; a URScript program "
     "olpsim reads is one def name(): without parameters"),
    ("# a comment\ndef Move( x ):\nend\n", "P.script:2: def Move(x): a def with parameters"),
    ("def Move:\nend\n", "P.script:1: 'def Move:': a def olpsim cannot read"),
    (f"movej({Q})\n", f"P.script:1: 'movej({Q})' before any def"),
    ("", "P.script:1: no def name(): in the file"),
])
def test_the_first_line_refused_names_what_it_met(text, message):
    with pytest.raises(ProgramReadError) as e:
        read_urscript(text, "P.script")
    assert str(e.value).startswith(message), str(e.value)


@pytest.mark.parametrize(("body", "line", "what"), [
    ("  popup(\"x\")\n", 2, "popup(): a function outside"),
    ("  sleep(1)\n", 2, "end missing"),
    ("  while cycle < 2:\n  end\n", 2, "cycle is not set in this program"),
    ("  thread t():\n  end\n", 2, "'thread t():': outside the URScript subset"),
    ("  if True:\n  end\n", 2, "'if True:': outside"),
    (f"  movej({Q}, a=1, v=1, r=-1)\n", 2, "r= is a number >= 0"),
    (f"  movej({Q}, w=1)\n", 2, "w= is not one of its parameters"),
    (f"  movel({Q})\n", 2, "movel() to joint positions"),
    ("  while not get_standard_digital_in(1):\n    set_standard_digital_out(2, True)\n  end\n", 3,
     "a wait for an input holds only sync() or sleep(t)"),
    ("  set_standard_digital_out(8, True)\n", 2, "8.0: the controller's standard digital I/O are 0..7"),
])
def test_outside_the_subset_is_refused_naming_line_and_construct(body, line, what):
    end = "" if what == "end missing" else "end\n"
    with pytest.raises(ProgramReadError) as e:
        read_urscript("def a():\n" + body + end, "a.script")
    assert str(e.value).startswith(f"a.script:{line if end else 2}:") and what in str(e.value), str(e.value)


def test_after_end_only_a_call_of_the_program_is_read():
    assert read_urscript("def a():\n  sleep(1)\nend\na()\n", "a.script").name == "a"
    with pytest.raises(ProgramReadError, match=r"^a.script:3: 'movej\(\[0"):
        read_urscript(f"def a():\nend\nmovej({Q})\n", "a.script")


def test_loops_and_waits_are_executed_with_their_lines():
    prog = read_urscript("def a():\n  cycle = 0\n  while cycle < 2:\n    while get_standard_digital_in(3):\n"
                         "      sleep(0.01)\n    end\n    cycle = cycle + 1\n  end\nend\n", "a.script")
    assert [(type(s).__name__, s.at.line) for s in prog.steps] == [("WaitIn", 4), ("WaitIn", 4)]
    assert all(isinstance(s, WaitIn) and (s.signal, s.value, s.timeout) == (3, False, None) for s in prog.steps)


def test_every_move_states_a_v_r_and_no_configuration():
    prog = read_urscript(f"def a():\n  movej({Q}, 2.5, 0.5, 0, 0.01)\n  movel(p[0.4, 0, 0.3, 3.14, 0, 0])\nend\n",
                         "a.script")
    j, line = prog.moves
    assert (j.kind, j.acceleration, j.joint_speed, j.zone, j.check_config) == ("MoveAbsJ", 2.5, 0.5, 0.01, False)
    # left out: the manual's defaults (movel a = 1.2, v = 0.25); no configuration stated or checked
    assert (line.acceleration, line.tcp, line.zone, line.target.config, line.check_config) == (1.2, 0.25, None,
                                                                                              None, False)
    assert line.tool == "installation TCP" and prog.tool(line.tool).number == 0


def test_the_steps_executed_are_at_most_the_options_max_steps():
    text = f"def a():\n  k = 0\n  while k < 20:\n    movej({Q})\n    k = k + 1\n  end\nend\n"
    assert len(post_for("urscript").read_program({"a.script": text}).moves) == 20
    with pytest.raises(ProgramReadError, match=r"^a.script:\d+: the program runs too long"):
        post_for("urscript").read_program({"a.script": text}, ReadOptions(max_steps=10))
    assert all(isinstance(m, Move) for m in read_urscript(text, "a.script", max_steps=20).moves)


def test_a_program_is_one_file():
    with pytest.raises(ProgramReadError, match="one .script file, got 2"):
        post_for("urscript").read_program({"a.script": "def a():\nend\n", "b.script": "def b():\nend\n"})


@pytest.mark.parametrize(("line", "what"), [
    (f"set_tcp({Q})", "set_tcp(a joint list): set_tcp(pose) is what olpsim reads"),
    ("set_standard_digital_out(1, 1)", "set_standard_digital_out(1, 1): set_standard_digital_out(n, True|False)"),
    ("sleep(True)", "sleep(True): sleep(t) of a time"),
    ("movej(0.5)", "movej() of 0.5: movej(q) of a joint list or a pose"),
    ("movel(2)", "movel() to 2: a pose p[...]"),
    ("movej([0, 1, 2])", "[0, 1, 2]: a pose or joint list is six numbers"),
])
def test_a_call_of_the_wrong_values_names_what_it_met(line, what):
    with pytest.raises(ProgramReadError) as e:
        read_urscript(f"def a():\n  {line}\nend\n", "a.script")
    assert str(e.value).startswith(f"a.script:2: {what}"), str(e.value)
