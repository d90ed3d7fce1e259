"""The URScript reader: a Universal Robots program (``.script``) executed into the neutral model.

The one reader of the language (:meth:`olpsim.codegen.urscript.post.UrScriptPost.read_program`):
``emit``'s read-back and ``olpsim verify --program`` both use it. It hands on every value the post
writes: ``movej`` joints, ``movel``/``movec`` poses, ``a=`` (:attr:`~olpsim.codegen.model.Move.acceleration`),
``v=`` (``joint_speed`` of a ``movej``, ``tcp`` of the others), ``r=`` (``zone``), the TCP of
``set_tcp`` (the tool ``set_tcp (line n)``; none: the installation's TCP, tool number 0), outputs,
waits for inputs and sleeps, and the loops unrolled. URScript states no configuration
(``Pose.config`` None) and the controller checks none (``check_config`` False).

docs/verify_program.md §URScript lists the subset exactly: one ``def name():`` … ``end`` (the body
indented, ``#`` comments; a call ``name()`` of it after ``end`` is allowed, as RoboDK writes);
``set_tcp(pose)``; ``movej(q | pose, a=, v=, t=0, r=)``, ``movel(pose, a=, v=, t=0, r=)``,
``movec(pose_via, pose_to, a=, v=, r=0, mode=0)`` (keyword or positional, the manual's order);
``set_standard_digital_out(n, b)``; ``sleep(t)``; ``sync()``; a wait ``while [not]
get_standard_digital_in(n): sync() end``; ``[local|global] name = expression`` of numbers, booleans,
poses ``p[...]``, joint lists ``[...]``, ``pose_trans(a, b)``, ``d2r(x)``, ``+ - * /``; and
``while`` loops whose condition the reader can evaluate (constant bounds), unrolled.

Executed like the other readers (at most ``max_steps`` steps, :data:`olpsim.codegen.model.MAX_STEPS`
by default), every step with its file line. Targets are in the controller's Base frame (the robot's ``[vendor_base]``,
docs/urscript.md §3); units metres, radians, seconds. Refused naming the line: every other function
or statement (``if``, ``thread``, other ``def``\\ s, strings, ``t=`` > 0, ``mode=1``, a blend into or
out of a ``movec``, I/O other than the standard 0..7).
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from ... import conventions as cv
from ...findings import Note
from .. import model as limits
from ..model import Dwell, FrameData, Move, Pose, ProgramFile, ProgramReadError, SetOut, Step, ToolData, WaitIn, Where

#: URScript manual, movej/movel/movec: the defaults of a and v when the program leaves them out.
DEFAULTS = {"movej": (1.4, 1.05), "movel": (1.2, 0.25), "movec": (1.2, 0.25)}
#: The manual's parameter order (positional arguments after the target(s)).
PARAMS = {"movej": ("a", "v", "t", "r"), "movel": ("a", "v", "t", "r"), "movec": ("a", "v", "r", "mode")}
#: verify's trapezoid reaches full speed in 0.2 s (olpsim.verify.trajectory.ACCEL_RATE): a = 5 v.
ACCEL_RATE = 5.0
STANDARD_IO = range(0, 8)
#: The frame every pose is in: the controller's Base (docs/urscript.md §3).
BASE = "base"
#: The reader's name of the TCP ``set_tcp`` on line ``n`` sets (without one: the installation's).
SET_TCP = "set_tcp (line {n})"
INSTALLATION_TCP = "installation TCP"
#: The statements that are calls.
CALLS = ("movej", "movel", "movec", "set_tcp", "set_standard_digital_out", "sleep", "sync")
MAX_DEPTH = 40
MAX_LINE = 4000
NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)|(" + NAME +
                    r")|(<=|>=|==|!=|[-+*/()\[\],=<>:]))")
_OPS = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b,
        ">=": lambda a, b: a >= b, "==": lambda a, b: a == b, "!=": lambda a, b: a != b}


@dataclass(frozen=True, eq=False)
class _PoseV:
    T: np.ndarray
    name: str = ""
    declared: Where | None = None


@dataclass(frozen=True)
class _JointsV:
    q: tuple[float, ...]


@dataclass(frozen=True)
class _InputV:
    """``get_standard_digital_in(n)`` in a wait's condition: the loop runs while the input is ``loops_while``."""
    n: int
    loops_while: bool = True


class _Err(Exception):
    pass


@functools.lru_cache(maxsize=512)
def _tokens(text: str) -> tuple[str, ...]:
    """The tokens of one line (cached: an unrolled loop reads its lines again)."""
    out: list[str] = []
    k = 0
    while k < len(text):
        if text[k:].strip() == "":
            break
        m = _TOKEN.match(text, k)
        if not m or m.end() == k:
            raise _Err(f"{text[k:].strip()[:20]!r} is not URScript olpsim reads")
        out.append(m.group(m.lastindex or 0))
        k = m.end()
    return tuple(out)


class _Parser:
    """A recursive-descent evaluator of one line's expression against the variables so far."""

    def __init__(self, toks: tuple[str, ...], env: dict, where: Where):
        self.t, self.k, self.env, self.where, self.depth = toks, 0, env, where, 0

    def peek(self, off: int = 0) -> str | None:
        return self.t[self.k + off] if self.k + off < len(self.t) else None

    def take(self, want: str | None = None) -> str:
        tok = self.peek()
        if tok is None or (want is not None and tok != want):
            raise _Err(f"expected {want or 'more'} (at {tok or 'the end of the line'!r})")
        self.k += 1
        return tok

    def done(self) -> None:
        if self.peek() is not None:
            raise _Err(f"unexpected {self.peek()!r}")

    def expr(self):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise _Err("an expression nested too deep")
        try:
            return self._or()
        finally:
            self.depth -= 1

    def _or(self):
        a = self._and()
        if self.peek() in ("or", "and", "xor"):
            raise _Err(f"{self.peek()}: a boolean operator outside the subset olpsim reads")
        return a

    def _and(self):
        negate, nots = False, 0
        while self.peek() == "not":  # a loop, not a recursion: "not not ... x" of any length
            self.take()
            negate, nots = not negate, nots + 1
        if not nots:
            return self._cmp()
        v = self._cmp()
        if isinstance(v, _InputV):
            return _InputV(v.n, v.loops_while != negate)
        if not isinstance(v, bool):
            raise _Err("not of a value that is not a boolean")
        return v != negate

    def _cmp(self):
        a = self._sum()
        op = self.peek()
        if op in _OPS:
            self.take()
            b = self._sum()
            if isinstance(a, _InputV) and isinstance(b, bool) and op in ("==", "!="):
                return _InputV(a.n, a.loops_while == (b == (op == "==")))
            if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (a, b)):
                raise _Err(f"{op} of values that are not numbers")
            return _OPS[op](a, b)
        return a

    def _sum(self):
        return self._chain(("+", "-"), self._term)

    def _term(self):
        return self._chain(("*", "/"), self._unary)

    def _chain(self, ops: tuple[str, str], operand):
        """``operand (op operand)*``, left to right, for the operators ``ops`` of one precedence."""
        a = operand()
        while self.peek() in ops:
            op = self.take()
            a = _arith(a, operand(), op)
        return a

    def _unary(self):
        sign, signed = 1.0, False
        while self.peek() in ("-", "+"):  # a loop, not a recursion
            signed = True
            sign = -sign if self.take() == "-" else sign
        v = self._atom()
        return _arith(sign, v, "*") if signed else v

    def _list(self) -> list[float]:
        self.take("[")
        vals = [self.expr()]
        while self.peek() == ",":
            self.take()
            vals.append(self.expr())
        self.take("]")
        if len(vals) != 6 or not all(_isnum(v) for v in vals):
            raise _Err(f"[{', '.join(_kind(v) for v in vals)[:60]}]: a pose or joint list is six numbers")
        return [float(v) for v in vals]

    def _atom(self):
        tok = self.peek()
        if tok is None:
            raise _Err("an expression is missing")
        if tok[0].isdigit() or tok[0] == ".":
            self.take()
            v = float(tok)
            if not math.isfinite(v) or len(tok) > 30:
                raise _Err(f"{tok[:20]!r} is not a finite number")
            return v
        if tok == "(":
            self.take()
            v = self.expr()
            self.take(")")
            return v
        if tok == "[":
            return _JointsV(tuple(self._list()))
        if tok in ("True", "False"):
            self.take()
            return tok == "True"
        if tok == "p" and self.peek(1) == "[":
            self.take()
            return _PoseV(cv.pose_from_ur(self._list()))
        if not re.fullmatch(NAME, tok):
            raise _Err(f"unexpected {tok!r}")
        self.take()
        if self.peek() == "(":
            args = self.args()
            if any(k is not None for k, _ in args):
                raise _Err(f"{tok}(): keyword arguments")
            vals = [v for _, v in args]
            return _function(tok, vals)
        if tok not in self.env:
            raise _Err(f"{tok} is not set in this program: its value is not known")
        return self.env[tok]

    def args(self) -> list[tuple[str | None, object]]:
        self.take("(")
        out: list[tuple[str | None, object]] = []
        while self.peek() != ")":
            key = None
            if self.peek() is not None and self.peek(1) == "=" and re.fullmatch(NAME, self.peek() or ""):
                key = self.take()
                self.take("=")
            out.append((key, self.expr()))
            if self.peek() != ")":
                self.take(",")
        self.take(")")
        return out


def _kind(v) -> str:
    """A value as a refusal names what it met."""
    if isinstance(v, _PoseV):
        return "a pose"
    if isinstance(v, _JointsV):
        return "a joint list"
    if isinstance(v, _InputV):
        return "an input"
    return f"{v:g}" if _isnum(v) else str(v)


def _call(fn: str, pos: list, kw: dict) -> str:
    """A call as met: ``set_tcp(a joint list)``."""
    return f"{fn}({', '.join([*(_kind(v) for v in pos), *(f'{k}=' for k in kw)])})"


def _isnum(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _arith(a, b, op: str):
    if not (_isnum(a) and _isnum(b)):
        raise _Err(f"{op} of values that are not numbers (pose arithmetic is pose_trans)")
    if op == "/" and b == 0:
        raise _Err("a division by zero")
    v = {"+": a + b, "-": a - b, "*": a * b, "/": a / b if b else 0.0}[op]
    if not math.isfinite(v):
        raise _Err("a number out of range")
    return v


def _function(name: str, vals: list):
    if name == "pose_trans":
        if len(vals) != 2 or not all(isinstance(v, _PoseV) for v in vals):
            raise _Err("pose_trans(a, b) of two poses")
        return _PoseV(vals[0].T @ vals[1].T)
    if name == "d2r":
        if len(vals) != 1 or not _isnum(vals[0]):
            raise _Err("d2r(x) of a number")
        return math.radians(vals[0])
    if name == "get_standard_digital_in":
        if len(vals) != 1:
            raise _Err("get_standard_digital_in(n)")
        return _InputV(_io(vals[0]))
    raise _Err(f"{name}(): a function outside the URScript subset olpsim reads")


def _io(v) -> int:
    if not _isnum(v) or v != int(v) or int(v) not in STANDARD_IO:
        raise _Err(f"{v!r}: the controller's standard digital I/O are 0..7")
    return int(v)


def _lines(text: str) -> list[tuple[int, str]]:
    out = []
    for i, raw in enumerate(text.splitlines(), 1):
        s = raw.split("#", 1)[0].strip()
        if s:
            out.append((i, s))
    return out


def _blocks(lines: list[tuple[int, str]], k: int, file: str, depth: int = 0) -> tuple[list, int]:
    """The statements from ``lines[k]`` to their ``end`` (a ``while`` is ``(line, cond, body)``)."""
    body: list = []
    if depth > MAX_DEPTH:
        raise ProgramReadError(f"{file}:{lines[k - 1][0]}: loops nested too deep")
    while k < len(lines):
        i, s = lines[k]
        if len(s) > MAX_LINE:
            raise ProgramReadError(f"{file}:{i}: a line longer than {MAX_LINE} characters")
        if s == "end":
            return body, k + 1
        m = re.fullmatch(r"while\s+(.+?)\s*:", s)
        if m:
            inner, k = _blocks(lines, k + 1, file, depth + 1)
            body.append((i, m.group(1), inner))
            continue
        w = re.match(NAME, s)
        word = w.group(0) if w else ""
        if word in ("if", "elif", "else", "for", "def", "thread", "run", "kill", "join", "return", "break",
                    "continue", "halt", "pass") or s.endswith(":"):
            raise ProgramReadError(f"{file}:{i}: {s[:40]!r}: outside the URScript subset olpsim reads")
        body.append((i, s))
        k += 1
    raise ProgramReadError(f"{file}:{lines[-1][0] if lines else 1}: end missing")


class _Run:
    def __init__(self, file: str, max_steps: int = limits.MAX_STEPS):
        self.file = file
        self.max_steps = max_steps
        self.env: dict = {}
        self.steps: list[Step] = []
        self.tools: dict[str, np.ndarray | None] = {}
        self.tool = INSTALLATION_TCP
        self.notes: list[Note] = []
        self.accel_noted = False
        self.executed = 0

    def err(self, i: int, what: str) -> ProgramReadError:
        return ProgramReadError(f"{self.file}:{i}: {what}")

    def block(self, body: list) -> None:
        for node in body:
            self.executed += 1
            if self.executed > 10 * self.max_steps or len(self.steps) > self.max_steps:
                raise self.err(node[0], "the program runs too long for the reader to unroll its loops")
            try:
                if len(node) == 3:
                    self.loop(*node)
                else:
                    self.statement(*node)
            except _Err as e:
                raise self.err(node[0], str(e)) from None

    def parser(self, i: int, text: str) -> _Parser:
        return _Parser(_tokens(text), self.env, Where(self.file, i))

    def loop(self, i: int, cond: str, body: list) -> None:
        p = self.parser(i, cond)
        c = p.expr()
        p.done()
        if isinstance(c, _InputV):
            for node in body:
                if len(node) != 2 or not re.fullmatch(r"sync\(\s*\)|sleep\(.*\)", node[1]):
                    raise self.err(node[0], "a wait for an input holds only sync() or sleep(t)")
            self.steps.append(WaitIn(Where(self.file, i), c.n, not c.loops_while))
            return
        if not isinstance(c, bool):
            raise _Err("a while condition that is not a comparison or an input")
        while c:
            self.block(body)
            p = self.parser(i, cond)
            c = p.expr()
            if not isinstance(c, bool):
                raise _Err("a while condition that is not a comparison")
            self.executed += 1
            if self.executed > 10 * self.max_steps:
                raise _Err("the program runs too long for the reader to unroll its loops")

    def statement(self, i: int, s: str) -> None:
        at = Where(self.file, i)
        call = re.match(rf"({NAME})\s*\(", s)
        if call and call.group(1) not in CALLS:
            raise _Err(f"{call.group(1)}(): a function outside the URScript subset olpsim reads")
        toks = _tokens(s)
        if toks and toks[0] in ("local", "global") or (len(toks) > 1 and toks[1] == "="):
            if toks[0] in ("local", "global"):
                toks = toks[1:]
            if len(toks) < 3 or toks[1] != "=" or not re.fullmatch(NAME, toks[0]):
                raise _Err("an assignment name = expression")
            if toks[0] in ("p", "True", "False", "not", "local", "global"):
                raise _Err(f"{toks[0]}: a keyword is not a variable")
            p = _Parser(toks[2:], self.env, at)
            v = p.expr()
            p.done()
            if isinstance(v, _InputV):
                raise _Err("an input's value in a variable: outside the subset")
            if isinstance(v, _PoseV):
                v = _PoseV(v.T, toks[0], at)
            self.env[toks[0]] = v
            return
        if len(toks) < 3 or not re.fullmatch(NAME, toks[0]) or toks[1] != "(":
            raise _Err(f"{s[:40]!r}: outside the URScript subset olpsim reads")
        p = _Parser(toks[1:], self.env, at)
        args = p.args()
        p.done()
        self.call(at, toks[0], args)

    def call(self, at: Where, fn: str, args: list) -> None:
        pos = [v for k, v in args if k is None]
        kw = {k: v for k, v in args if k is not None}
        if len(kw) != sum(1 for k, _ in args if k is not None):
            raise _Err(f"{fn}(): a keyword argument twice")
        if fn in ("movej", "movel", "movec"):
            self.move(at, fn, pos, kw)
        elif fn == "set_tcp":
            if len(pos) != 1 or kw or not isinstance(pos[0], _PoseV):
                raise _Err(f"{_call(fn, pos, kw)}: set_tcp(pose) is what olpsim reads")
            self.tool = SET_TCP.format(n=at.line)
            self.tools[self.tool] = np.asarray(pos[0].T)
        elif fn == "set_standard_digital_out":
            if len(pos) != 2 or kw or not isinstance(pos[1], bool):
                raise _Err(f"{_call(fn, pos, kw)}: set_standard_digital_out(n, True|False) is what olpsim reads")
            self.steps.append(SetOut(at, _io(pos[0]), pos[1]))
        elif fn == "sleep":
            if len(pos) != 1 or kw or not _isnum(pos[0]) or not 0 <= pos[0] < 1e6:
                raise _Err(f"{_call(fn, pos, kw)}: sleep(t) of a time 0..1e6 s is what olpsim reads")
            self.steps.append(Dwell(at, float(pos[0])))
        elif fn == "sync":
            if args:
                raise _Err("sync() takes no arguments")
        else:
            raise _Err(f"{fn}(): a function outside the URScript subset olpsim reads")

    def move(self, at: Where, fn: str, pos: list, kw: dict) -> None:
        n_targets = 2 if fn == "movec" else 1
        if len(pos) < n_targets:
            raise _Err(f"{fn}() without its target")
        targets, rest = pos[:n_targets], pos[n_targets:]
        names = PARAMS[fn]
        if len(rest) > len(names):
            raise _Err(f"{fn}(): too many arguments")
        opts = dict(zip(names, rest, strict=False))
        for k, v in kw.items():
            if k not in names or k in opts:
                raise _Err(f"{fn}(): {k}= is not one of its parameters ({', '.join(names)}) or is given twice")
            opts[k] = v
        for k, v in opts.items():
            if not _isnum(v) or v < 0:
                raise _Err(f"{fn}(): {k}= is a number >= 0")
        a, v = float(opts.get("a", DEFAULTS[fn][0])), float(opts.get("v", DEFAULTS[fn][1]))
        if v <= 0 or a <= 0:
            raise _Err(f"{fn}(): a= and v= are > 0")
        if opts.get("t", 0) != 0:
            raise _Err(f"{fn}(): t= (a move timed by its duration) is not modelled by the verification")
        if fn == "movec" and opts.get("mode", 0) != 0:
            raise _Err("movec mode=1 (fixed orientation) is not modelled: mode=0 is what olpsim verifies")
        r = float(opts.get("r", 0))
        zone = r if r > 0 else None
        prev = next((s for s in reversed(self.steps) if isinstance(s, Move)), None)
        if fn == "movec" and zone is not None:
            raise _Err("a blend out of a movec (r > 0): the controller raises circular-blend errors there")
        if fn == "movec" and prev is not None and prev.zone is not None:
            raise _Err(f"a blend into a movec (r= on line {prev.at.line}): the controller raises circular-blend "
                       "errors there")
        if abs(a - ACCEL_RATE * v) > 1e-3 * ACCEL_RATE * v and not self.accel_noted:
            self.accel_noted = True
            self.notes.append(Note("not_modelled", f"{at}: {fn} a={a:g}: verify times every move on its own profile "
                                   "(full speed in 0.2 s, a = 5 v); the program's accelerations are not modelled",
                                   str(at)))
        common: dict[str, Any] = dict(tool=self.tool, frame=BASE, zone=zone, acceleration=a, check_config=False)
        self.tools.setdefault(self.tool, None)
        if fn == "movej":
            q = targets[0]
            if isinstance(q, _JointsV):
                self.steps.append(Move(at, "MoveAbsJ", joints=q.q, joint_speed=v, **common))
            elif isinstance(q, _PoseV):
                note = Note("assumed",
                            f"{at}: movej to a pose: the controller solves it nearest the joints it stands at; "
                            "verified in the solution nearest the previous joints", str(at))
                if note not in self.notes:
                    self.notes.append(note)
                self.steps.append(Move(at, "MoveJ", target=self.pose(q), joint_speed=v, **common))
            else:
                raise _Err(f"movej() of {_kind(q)}: movej(q) of a joint list or a pose is what olpsim reads")
            return
        if not all(isinstance(t, _PoseV) for t in targets):
            met = ", ".join(_kind(t) for t in targets)
            raise _Err(f"{fn}() to {'joint positions' if 'a joint list' in met else met}: a pose p[...] is what "
                       "olpsim reads")
        if fn == "movel":
            self.steps.append(Move(at, "MoveL", target=self.pose(targets[0]), tcp=v, **common))
        else:
            self.steps.append(Move(at, "MoveC", target=self.pose(targets[1]), via=self.pose(targets[0]), tcp=v,
                                   **common))

    @staticmethod
    def pose(v: _PoseV) -> Pose:
        return Pose(v.T, None, v.name, v.declared)


def _program_name(file: str, i: int, first: str) -> str:
    """The name of the program's ``def name():`` on its first line; refused naming what stands there."""
    m = re.fullmatch(rf"def\s+({NAME})\s*\(\s*\)\s*:", first)
    if m:
        return m.group(1)
    with_params = re.fullmatch(rf"def\s+({NAME})\s*\((.*)\)\s*:", first)
    if with_params:
        met = f"def {with_params.group(1)}({with_params.group(2).strip()[:30]}): a def with parameters"
    elif re.match(r"def\b", first):
        met = f"{first[:40]!r}: a def olpsim cannot read"
    else:
        met = f"{first[:40]!r} before any def"
    raise ProgramReadError(f"{file}:{i}: {met}; a URScript program olpsim reads is one def name(): without "
                           "parameters")


def read_urscript(text: str, file: str = "prog.script", max_steps: int = limits.MAX_STEPS) -> ProgramFile:
    """The steps the program runs (see the module docstring), at most ``max_steps`` of them."""
    lines = _lines(text)
    if not lines:
        raise ProgramReadError(f"{file}:1: no def name(): in the file")
    name = _program_name(file, *lines[0])
    body, k = _blocks(lines, 1, file)
    for j, s in lines[k:]:
        if not re.fullmatch(rf"{re.escape(name)}\s*\(\s*\)", s) or j != lines[-1][0]:
            raise ProgramReadError(f"{file}:{j}: {s[:40]!r} after the program's end (only a call {name}() is read)")
    run = _Run(file, max_steps)
    run.block(body)
    tools = tuple(ToolData(k, T, number=0 if T is None else None) for k, T in run.tools.items())
    return ProgramFile(name, "urscript", file, tools, (FrameData(BASE, np.eye(4)),), tuple(run.steps),
                       notes=tuple(run.notes))
