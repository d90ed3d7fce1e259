"""The one KRL reader: a KUKA program (``NAME.src`` with its data list ``NAME.dat``) executed into the
neutral :class:`~olpsim.codegen.model.ProgramFile`, for ``emit``'s read-back and ``verify --program``.

docs/verify_program.md §KRL lists the subset exactly. The ``.dat`` beside the ``.src`` (same name,
any case) gives the data: ``DECL [GLOBAL] E6POS|POS|E6AXIS|AXIS|FRAME|INT|REAL|BOOL name = value``;
the ``.src``: optional ``&`` header lines, ``DEF name( )`` … ``END`` (and further ``DEF``
subroutines of the same file), ``;`` comments (``;FOLD`` lines included), ``DECL`` of INT, REAL,
BOOL and positions, ``$TOOL``/``$BASE`` as FRAME literals or data (``TOOL_DATA[n]``/``BASE_DATA[n]``:
cell.toml's tool, the cell frame cell.toml ``[frames]`` numbers n), ``$VEL_AXIS[i]``, ``$VEL.CP``,
``$VEL.ORI1``/``ORI2``, ``$APO.CDIS``, ``$ACC.CP``/``ORI1``/``ORI2``, ``$ACC_AXIS[i]``, ``$LOAD.M``/
``CM``/``J`` (stated, not modelled), ``PTP``/``LIN``/``CIRC`` to data or literals with ``C_DIS``,
``$OUT[n] = TRUE|FALSE``, ``WAIT SEC``, ``WAIT FOR [NOT] $IN[n]``, ``FOR … TO … [STEP …] … ENDFOR``,
``WHILE``/``IF`` on INT/REAL/BOOL data, assignments, calls of the file's own subroutines, ``HALT``.

Executed like :mod:`..rapid.reader` (loops unrolled, calls inlined), each step with its file and line
and every value the program states of it: a PTP's ``$VEL_AXIS`` (``joint_pct``) and ``$ACC_AXIS[1..6]``
(``speed_data``, percent, 0: not set); a LIN's or CIRC's ``$VEL.CP`` (``tcp``), ``$VEL.ORI1``
(``orientation``), ``$ACC.CP`` (``acceleration``) and ``$VEL.ORI2``, ``$ACC.ORI1``, ``$ACC.ORI2``
(``speed_data``, rad/s and rad/s^2, 0: not set); ``C_DIS`` with ``$APO.CDIS`` (``zone``); each
point's Status and Turn (``Pose.config`` = ``(S, T)``, :meth:`.post.KrlPost.config_of`). External-axis
values other than 0 are refused naming the line that gives them; a UTF-8 byte-order mark at the
start of a file is read through (docs/krl.md §1); anything else raises
:class:`~olpsim.codegen.model.ProgramReadError` naming file:line and what stands there.
"""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

import numpy as np

from ... import conventions as cv
from ... import spatial as sp
from ...findings import Note
from .. import model as limits
from ..model import Dwell, FrameData, Move, Pose, ProgramFile, ProgramReadError, SetOut, Step, ToolData, WaitIn, Where

_ID = r"[A-Za-z_][A-Za-z0-9_]*"
_UNUM = r"(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_NUM = rf"[-+]?{_UNUM}"
_POS_TYPES = {"E6POS", "POS", "E6AXIS", "AXIS", "FRAME"}
_SIMPLE = {"INT", "REAL", "BOOL"}


def _strip(s: str) -> str:
    """A line without its ``;`` comment (KRL strings do not hold ``;`` in this subset)."""
    return s.split(";", 1)[0].strip()


def _struct(text: str, where: str) -> dict[str, float]:
    m = re.fullmatch(r"\{(.*)\}", text.strip())
    if not m:
        raise ProgramReadError(f"{where}: {text.strip()[:40]!r} is not a structure {{NAME value, ...}}")
    out: dict[str, float] = {}
    body = m.group(1).strip()
    if re.match(r"^[A-Za-z0-9_]+\s*:", body):  # {E6POS: X 1, ...}: the type prefix
        body = body.split(":", 1)[1]
    for part in body.split(","):
        f = re.fullmatch(rf"\s*([A-Za-z][A-Za-z0-9]*)\s+(?:({_NUM})|'B([01]{{1,16}})')\s*", part)
        if not f:
            raise ProgramReadError(f"{where}: {part.strip()[:30]!r} is not a field NAME value")
        key = f.group(1).upper()
        if f.group(3) is not None:  # S 'B010': a binary literal, as KUKA's editor may write Status and Turn
            if key not in ("S", "T"):
                raise ProgramReadError(f"{where}: {key} 'B{f.group(3)}': a binary literal is read for S and T only")
            v = float(int(f.group(3), 2))
        else:
            v = float(f.group(2))
        if abs(v) > limits.MAX_NUMBER:
            raise ProgramReadError(f"{where}: {f.group(2)[:30]}: a number beyond {limits.MAX_NUMBER:g}")
        if key in out:
            raise ProgramReadError(f"{where}: the field {key} twice")
        out[key] = v
    return out


#: The scalar system variables the reader takes (a move hands on those that apply to it).
_SCALARS = ("$VEL.CP", "$VEL.ORI1", "$VEL.ORI2", "$ACC.CP", "$ACC.ORI1", "$ACC.ORI2", "$APO.CDIS", "$LOAD.M")
#: Approximation criteria other than the distance one, refused by name.
_OTHER_APPROX = ("C_PTP", "C_ORI", "C_VEL", "C_SPL")
#: A UTF-8 byte-order mark at the start of a file, as decoded text (and as latin-1 shows its bytes).
BOMS = ("\ufeff", "\xef\xbb\xbf")


#: UTF-16 byte-order marks, decoded or as latin-1 shows their bytes: a file the reader does not take.
UTF16 = ("\ufffe", "\xff\xfe", "\xfe\xff")


def unmarked(text: str) -> str:
    """``text`` without a UTF-8 byte-order mark at its start (WorkVisual and the controller save
    files with or without one: docs/krl.md §1)."""
    for bom in BOMS:
        if text.startswith(bom):
            return text[len(bom):]
    return text


def _text(text: str, name: str) -> str:
    """A file's text as the reader takes it: a UTF-8 byte-order mark read through, UTF-16 refused."""
    if text.startswith(UTF16):
        raise ProgramReadError(f"{name}:1: a UTF-16 byte-order mark: the reader takes KRL files in ASCII, "
                               "ANSI or UTF-8")
    return unmarked(text)


class _Machine:
    def __init__(self, src: str, dat: str | None, src_name: str, dat_name: str, max_steps: int = limits.MAX_STEPS):
        self.src_name, self.dat_name = src_name, dat_name
        self.max_steps = max_steps
        self.data: dict[str, tuple[str, object, Where]] = {}  # NAME -> (type, value, where)
        self.steps: list[Step] = []
        self.tools: dict[str, ToolData] = {}
        self.frames: dict[str, FrameData] = {}
        self.tool: ToolData | None = None  # $TOOL as set (no load)
        self.base: str | None = None
        self.vel_axis: dict[int, float] = {}
        self.acc_axis: dict[int, float] = {}
        self.sys: dict[str, float] = {}  # _SCALARS as set
        self.cm: dict[str, float] | None = None  # $LOAD.CM
        self.inertia: dict[str, float] | None = None  # $LOAD.J
        self.budget = 0
        self.notes: dict[str, Note] = {}  # what the program sets that verification does not model, once each
        self.depth = 0
        if dat is not None:
            self.read_dat(dat)
        self.routines: dict[str, tuple[int, list[tuple[int, str]]]] = {}
        self.read_src(src)

    def err(self, file: str, line: int, what: str) -> ProgramReadError:
        return ProgramReadError(f"{file}:{line}: {what}")

    # --- files -------------------------------------------------------------------------
    def read_dat(self, text: str) -> None:
        lines = [(i, _strip(s)) for i, s in enumerate(text.splitlines(), 1)]
        lines = [(i, s) for i, s in lines if s and not s.startswith("&")]
        f = self.dat_name
        if not lines:
            raise self.err(f, 1, "the data list is empty (no DEFDAT name)")
        if not re.fullmatch(rf"DEFDAT\s+{_ID}(\s+PUBLIC)?", lines[0][1], re.I):
            raise self.err(f, lines[0][0], f"{_shown(lines[0][1])}: a data list starts with DEFDAT name [PUBLIC]")
        if lines[-1][1].upper() != "ENDDAT":
            raise self.err(f, lines[-1][0], f"{_shown(lines[-1][1])}: the data list does not end with ENDDAT")
        for i, s in lines[1:-1]:
            if re.match(r"EXT\s|EXTFCT\s|ENUM\s|STRUC\s", s, re.I):
                raise self.err(f, i, f"{s[:30]!r}: external declarations and types are outside the subset")
            self.declare(s, f, i, needs_value=True)

    def declare(self, s: str, file: str, i: int, needs_value: bool) -> None:
        m = re.fullmatch(rf"(?:DECL\s+)?(?:GLOBAL\s+)?(?:CONST\s+)?({_ID})\s+({_ID})\s*(?:=\s*(.+))?", s, re.I)
        if not m or not s.upper().startswith(("DECL", "GLOBAL", "CONST", *_POS_TYPES, *_SIMPLE)):
            raise self.err(file, i, f"{s[:40]!r} is not a declaration olpsim reads")
        type_, name, value = m.group(1).upper(), m.group(2).upper(), m.group(3)
        if "[" in name or (value is not None and value.strip().startswith("[")):
            raise self.err(file, i, f"{m.group(2)}: arrays are outside the KRL subset olpsim reads")
        if type_ not in _POS_TYPES | _SIMPLE:
            raise self.err(file, i, f"{m.group(1)} {m.group(2)}: the type {m.group(1)} is outside the subset "
                                    f"({', '.join(sorted(_POS_TYPES | _SIMPLE))})")
        if name in self.data:
            raise self.err(file, i, f"{m.group(2)} is declared twice")
        v: object = None
        if value is not None:
            v = self.value(type_, value, file, i)
        elif type_ in _SIMPLE:
            v = False if type_ == "BOOL" else 0.0
        self.data[name] = (type_, v, Where(file, i))

    def value(self, type_: str, text: str, file: str, i: int) -> object:
        if type_ in _POS_TYPES:
            return _struct(text, f"{file}:{i}")
        return self.expr(text, file, i)

    def read_src(self, text: str) -> None:
        f = self.src_name
        lines = [(i, _strip(s)) for i, s in enumerate(text.splitlines(), 1)]
        lines = [(i, s) for i, s in lines if s and not s.startswith("&")]
        k = 0
        while k < len(lines):
            i, s = lines[k]
            m = re.fullmatch(rf"(?:GLOBAL\s+)?DEF\s+({_ID})\s*\(\s*\)", s, re.I)
            if not m:
                if re.match(r"(GLOBAL\s+)?DEFFCT\s", s, re.I):
                    raise self.err(f, i, "DEFFCT (a function) is outside the KRL subset olpsim reads")
                raise self.err(f, i, f"{_shown(s)}: expected DEF name( ) (a subroutine with parameters is outside "
                                     "the subset)")
            body: list[tuple[int, str]] = []
            k += 1
            while k < len(lines) and lines[k][1].upper() != "END":
                body.append(lines[k])
                k += 1
            if k >= len(lines):
                raise self.err(f, i, f"DEF {m.group(1)} without END")
            k += 1
            self.routines[m.group(1).upper()] = (i, body)
        if not self.routines:
            raise ProgramReadError(f"{f}:1: the file holds no DEF name( ) (it is empty or comments only)")

    # --- expressions (INT, REAL, BOOL) ------------------------------------------------------
    def expr(self, text: str, file: str, i: int) -> object:
        """The value of an INT/REAL/BOOL expression: numbers, TRUE/FALSE, the program's INT, REAL and
        BOOL data, ``+ - * /``, comparisons ``== <> < <= > >=``, ``NOT AND OR``, parentheses."""
        py = text.strip()
        toks = re.findall(rf"{_UNUM}|{_ID}|==|<>|<=|>=|[-+*/()<>]|\S", py)  # a sign is an operator here
        pos = 0

        def fail(what: str) -> ProgramReadError:
            return self.err(file, i, f"{py[:40]!r}: {what}")

        def peek() -> str:
            return toks[pos].upper() if pos < len(toks) else ""

        def take() -> str:
            nonlocal pos
            if pos >= len(toks):
                raise fail("the expression ends early")
            pos += 1
            return toks[pos - 1]

        def num(v) -> float:
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise fail("arithmetic or a comparison of something that is not a number")
            if not math.isfinite(v) or abs(v) > limits.MAX_NUMBER:
                raise fail(f"a value beyond {limits.MAX_NUMBER:g}")
            return float(v)

        def or_():
            v = and_()
            while peek() == "OR":
                take()
                w = and_()
                v = self._bool(v, i) or self._bool(w, i)
            return v

        def and_():
            v = not_()
            while peek() == "AND":
                take()
                w = not_()
                v = self._bool(v, i) and self._bool(w, i)
            return v

        def not_():
            if peek() == "NOT":
                take()
                return not self._bool(not_(), i)
            return cmp_()

        def cmp_():
            v = sum_()
            if peek() in ("==", "<>", "<", "<=", ">", ">="):
                op = take()
                w = sum_()
                if op in ("==", "<>") and isinstance(v, bool) and isinstance(w, bool):
                    return (v == w) if op == "==" else (v != w)
                a, b = num(v), num(w)
                return {"==": a == b, "<>": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op]
            return v

        def sum_():
            v = prod()
            while peek() in ("+", "-"):
                op = take()
                w = num(prod())
                v = num(v) + w if op == "+" else num(v) - w
            return v

        def prod():
            v = unary()
            while peek() in ("*", "/"):
                op = take()
                w = num(unary())
                if op == "/" and w == 0:
                    raise fail("a division by zero")
                v = num(v) * w if op == "*" else num(v) / w
            return v

        def unary():
            if peek() in ("-", "+"):
                neg = take() == "-"
                v = num(unary())
                return -v if neg else v
            t = take()
            u = t.upper()
            if t == "(":
                v = or_()
                if take() != ")":
                    raise fail("')' missing")
                return v
            if re.fullmatch(_NUM, t):
                return num(float(t))
            if u in ("TRUE", "FALSE"):
                return u == "TRUE"
            if re.fullmatch(_ID, t) and u in self.data and self.data[u][0] in _SIMPLE:
                return self.data[u][1]
            raise fail(f"{t}: not a number, TRUE/FALSE or an INT, REAL or BOOL of this program: the reader "
                       "cannot evaluate it")

        v = or_()
        if pos != len(toks):
            raise fail(f"{toks[pos]!r}: the reader cannot evaluate it")
        return v

    # --- execution ------------------------------------------------------------------------
    def run(self, name: str) -> None:
        self.call(name.upper(), 0)

    def call(self, name: str, line: int) -> None:
        if self.depth >= limits.MAX_CALL_DEPTH:
            raise self.err(self.src_name, line, "calls nested too deep (recursion?)")
        self.depth += 1
        try:
            self.block(self.routines[name][1], 0, len(self.routines[name][1]))
        finally:
            self.depth -= 1

    def _end(self, body, k: int, opener: str, closer: str, stops: tuple[str, ...] = ()) -> int:
        """The index of the line closing the block opened at ``k``."""
        depth = 0
        for j in range(k + 1, len(body)):
            w = body[j][1].split()[0].upper() if body[j][1] else ""
            if w == opener:
                depth += 1
            elif w == closer:
                if depth == 0:
                    return j
                depth -= 1
            elif depth == 0 and w in stops:
                return j
        raise self.err(self.src_name, body[k][0], f"{opener} without {closer}")

    def block(self, body, a: int, b: int) -> None:
        k = a
        while k < b:
            i, s = body[k]
            self.budget += 1
            if self.budget > 10 * self.max_steps or len(self.steps) > self.max_steps:
                raise self.err(self.src_name, i, "the program runs too long for the reader to unroll")
            u = s.upper()
            word = u.split()[0]
            f = self.src_name
            if word == "FOR":
                m = re.fullmatch(rf"FOR\s+({_ID})\s*=\s*(.+?)\s+TO\s+(.+?)(?:\s+STEP\s+(.+))?", s, re.I)
                if not m:
                    raise self.err(f, i, f"{s[:40]!r}: FOR var = a TO b [STEP s]")
                end = self._end(body, k, "FOR", "ENDFOR")
                var = m.group(1).upper()
                if var not in self.data or self.data[var][0] != "INT":
                    raise self.err(f, i, f"FOR {m.group(1)}: the counter is not a DECL INT of this program")
                lo, hi = self._num(self.expr(m.group(2), f, i), i), self._num(self.expr(m.group(3), f, i), i)
                st = self._num(self.expr(m.group(4), f, i), i) if m.group(4) else 1.0
                if st == 0:
                    raise self.err(f, i, "FOR with STEP 0")
                v = lo
                while (v <= hi) if st > 0 else (v >= hi):
                    self.data[var] = ("INT", v, self.data[var][2])
                    self.block(body, k + 1, end)
                    v = self._num(self.data[var][1], i) + st
                k = end + 1
                continue
            if word == "WHILE":
                end = self._end(body, k, "WHILE", "ENDWHILE")
                cond = s[5:].strip()
                while self._bool(self.expr(cond, f, i), i):
                    self.budget += 1
                    if self.budget > 10 * self.max_steps:
                        raise self.err(f, i, "the loop runs too long for the reader to unroll")
                    self.block(body, k + 1, end)
                k = end + 1
                continue
            if word == "IF":
                m = re.fullmatch(r"IF\s+(.+?)\s+THEN", s, re.I)
                if not m:
                    raise self.err(f, i, f"{s[:40]!r}: IF cond THEN")
                end = self._end(body, k, "IF", "ENDIF")
                els = self._end(body, k, "IF", "ENDIF", ("ELSE",))
                if self._bool(self.expr(m.group(1), f, i), i):
                    self.block(body, k + 1, els)
                elif els != end:
                    self.block(body, els + 1, end)
                k = end + 1
                continue
            if word in ("LOOP", "REPEAT", "SWITCH", "GOTO", "INTERRUPT", "TRIGGER", "SPLINE", "SPL", "SLIN",
                        "SCIRC", "PTP_REL", "LIN_REL", "BAS", "EXIT", "CONTINUE", "RETURN"):
                raise self.err(f, i, f"{s.split()[0]}: outside the KRL subset olpsim reads")
            self.statement(i, s)
            k += 1

    def _num(self, v, i: int) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(self.src_name, i, "not a number")
        return float(v)

    def _bool(self, v, i: int) -> bool:
        if not isinstance(v, bool):
            raise self.err(self.src_name, i, "a condition that is not a BOOL")
        return v

    def statement(self, i: int, s: str) -> None:
        f = self.src_name
        at = Where(f, i)
        u = s.upper()
        if u.startswith(("DECL ", "INT ", "REAL ", "BOOL ", "E6POS ", "POS ", "E6AXIS ", "AXIS ", "FRAME ")):
            self.declare(s, f, i, needs_value=False)
            return
        if u == "HALT":  # the operator restarts
            return
        m = re.fullmatch(r"(PTP|LIN|CIRC)\s+(.+?)(?:\s+(C_[A-Z]+))?", s, re.I)
        if m:
            approx = (m.group(3) or "").upper()
            if approx and approx != "C_DIS":
                what = f"{m.group(3)}: approximation other than C_DIS" if approx in _OTHER_APPROX else \
                    f"{m.group(3)}: not an approximation olpsim reads"
                raise self.err(f, i, f"{what} (olpsim reads the distance criterion, C_DIS with $APO.CDIS)")
            self.move(at, m.group(1).upper(), m.group(2), bool(approx))
            return
        m = re.fullmatch(r"WAIT\s+SEC\s+(.+)", s, re.I)
        if m:
            t = self._num(self.expr(m.group(1), f, i), i)
            if t < 0:
                raise self.err(f, i, "WAIT SEC of a negative time")
            self.steps.append(Dwell(at, t))
            return
        m = re.fullmatch(r"WAIT\s+FOR\s+(NOT\s+)?\$IN\[(\d{1,6})\](?:\s*==\s*(TRUE|FALSE))?", s, re.I)
        if m:
            value = not m.group(1)
            if m.group(3) and m.group(3).upper() == "FALSE":
                value = not value
            self.steps.append(WaitIn(at, int(m.group(2)), value))
            return
        m = re.fullmatch(r"\$OUT\[(\d{1,6})\]\s*=\s*(TRUE|FALSE)", s, re.I)
        if m:
            self.steps.append(SetOut(at, int(m.group(1)), m.group(2).upper() == "TRUE"))
            return
        m = re.fullmatch(r"(\$[A-Za-z_][A-Za-z0-9_.]*)(?:\[(\d{1,6})\])?\s*=\s*(.+)", s)
        if m:
            self.system(at, m.group(1).upper(), m.group(2), m.group(3).strip())
            return
        m = re.fullmatch(rf"({_ID})\s*=\s*(.+)", s)
        if m:
            name = m.group(1).upper()
            if name not in self.data:
                raise self.err(f, i, f"{m.group(1)} is not declared in this program")
            type_, _, _ = self.data[name]
            self.data[name] = (type_, self.value(type_, m.group(2), f, i), at)
            return
        m = re.fullmatch(rf"({_ID})\s*\(\s*\)", s)
        if m:
            if m.group(1).upper() not in self.routines:
                raise self.err(f, i, f"{m.group(1)}( ): a routine of another module is outside the subset")
            self.call(m.group(1).upper(), i)
            return
        raise self.err(f, i, f"{s[:40]!r}: outside the KRL subset olpsim reads")

    def system(self, at: Where, name: str, index: str | None, value: str) -> None:
        f, i = at.file, at.line
        if name.startswith("$ACC"):
            self.notes.setdefault("$ACC", Note("not_modelled", f"{at}: {name} is read and not modelled: verification "
                                               "times every motion with its own acceleration model "
                                               "(docs/verify_program.md §KRL)", str(at)))
        if name in ("$TOOL", "$BASE"):
            self.frame_set(at, name, value)
            return
        if name in ("$VEL_AXIS", "$ACC_AXIS") and index is not None:
            k = int(index)
            if not 1 <= k <= 6:
                raise self.err(f, i, f"{name}[{index}]: an axis other than A1..A6 (external axes are not modelled)")
            (self.vel_axis if name == "$VEL_AXIS" else self.acc_axis)[k] = self._num(self.expr(value, f, i), i)
            return
        if index is None and name in _SCALARS:
            self.sys[name] = self._num(self.expr(value, f, i), i)
            return
        if index is None and name in ("$LOAD.CM", "$LOAD.J"):
            fr = self._struct_value(value, at, "FRAME" if name == "$LOAD.CM" else "")
            want = set("XYZABC") if name == "$LOAD.CM" else set("XYZ")
            if set(fr) != want:
                raise self.err(f, i, f"{name} = {_shown(value)}: {name} has {', '.join(sorted(want))}")
            if name == "$LOAD.CM":
                self.cm = fr
            else:
                self.inertia = fr
            return
        if index is None and name == "$LOAD":
            if not re.fullmatch(r"LOAD_DATA\[\d{1,6}\]", value, re.I):
                raise self.err(f, i, f"$LOAD = {_shown(value)}: the reader takes LOAD_DATA[n] or $LOAD.M, $LOAD.CM, "
                                     "$LOAD.J")
            self.sys.pop("$LOAD.M", None)
            self.cm = self.inertia = None  # the controller's load data: not stated in the program
            return
        if index is None and name in ("$BWDSTART", "$ADVANCE"):
            return  # no motion of their own (docs/verify_program.md)
        shown = f"{name}[{index}]" if index is not None else name
        raise self.err(f, i, f"{shown}: a system variable outside the KRL subset olpsim reads")

    def _struct_value(self, value: str, at: Where, type_: str) -> dict[str, float]:
        """A structure literal, or data of type ``type_`` (FRAME) by name."""
        if value.startswith("{"):
            return _struct(value, str(at))
        d = self.data.get(value.upper())
        if not type_ or d is None or d[0] != type_ or d[1] is None:
            raise self.err(at.file, at.line, f"{_shown(value)}: a structure literal {{...}}"
                                             f"{' or ' + type_ + ' data of this program' if type_ else ''} is what "
                                             "the reader takes here")
        return dict(d[1])  # type: ignore[call-overload]

    def frame_set(self, at: Where, name: str, value: str) -> None:
        """``$TOOL`` or ``$BASE``: a FRAME literal, FRAME data, or ``TOOL_DATA[n]``/``BASE_DATA[n]`` (the
        controller's, by number)."""
        f, i = at.file, at.line
        tool = name == "$TOOL"
        m = re.fullmatch(r"(TOOL_DATA|BASE_DATA)\[(\d{1,6})\]", value, re.I)
        if m:
            if (m.group(1).upper() == "TOOL_DATA") != tool:
                raise self.err(f, i, f"{name} = {value}: the wrong kind of data")
            key, T, number = f"{m.group(1).upper()}[{m.group(2)}]", None, int(m.group(2))
        else:
            if not value.startswith("{") and (value.upper() not in self.data or self.data[value.upper()][0] != "FRAME"):
                raise self.err(f, i, f"{name} = {_shown(value)}: a FRAME literal, FRAME data or "
                                     f"{'TOOL' if tool else 'BASE'}_DATA[n] is what the reader takes")
            fr = self._struct_value(value, at, "FRAME")
            key = name if value.startswith("{") else value.upper()
            T, number = self._frame_pose(fr, at, name), None
        if tool:
            self.tool = ToolData(key, T, number=number)
        else:
            self.base = _named(self.frames, FrameData(key, T, number=number))

    def _frame_pose(self, fr: dict[str, float], at: Where, what: str = "a FRAME") -> np.ndarray:
        if set(fr) != set("XYZABC"):
            extra = sorted(set(fr) - set("XYZABC"))
            ext = [k for k in extra if re.fullmatch(r"E\d", k)]
            if ext:
                raise self.err(at.file, at.line, f"{what}: external axis {ext[0]} in a FRAME: external axes are not "
                                                 "modelled")
            raise self.err(at.file, at.line, f"{what}: a FRAME has X, Y, Z, A, B, C"
                                             f"{' (not ' + ', '.join(extra) + ')' if extra else ''}")
        return cv.pose_from_kuka([fr["X"], fr["Y"], fr["Z"]], [fr["A"], fr["B"], fr["C"]])

    def current_tool(self, at: Where) -> str:
        """The tool of a move: ``$TOOL`` with the ``$LOAD`` in force, named as the program sets it."""
        t = self.tool
        assert t is not None
        mass, cog, inertia = self.sys.get("$LOAD.M"), None, None
        if self.inertia is not None and self.cm is None:
            raise self.err(at.file, at.line, "$LOAD.J without $LOAD.CM: the axes of the load's inertia are not known")
        if self.cm is not None:
            cm = self.cm
            cog = (cm["X"] / 1000.0, cm["Y"] / 1000.0, cm["Z"] / 1000.0)
            R = cv.pose_from_kuka([0.0, 0.0, 0.0], [cm["A"], cm["B"], cm["C"]])[:3, :3]
            q = sp.matrix_to_quat(R)
            q = q if q[0] >= 0 else -q
            j = (self.inertia["X"], self.inertia["Y"], self.inertia["Z"]) if self.inertia is not None else ()
            inertia = tuple(round(float(v), 12) for v in (*q, *j))
        return _named(self.tools, ToolData(t.name, t.T_F_T, mass, cog, inertia, number=t.number))

    def point(self, text: str, at: Where) -> tuple[str, dict[str, float], Where]:
        """A move's point: (its name, "" inline; its fields; the line that gives its value)."""
        text = text.strip()
        if text.startswith("{"):
            return "", _struct(text, str(at)), at
        name = text.upper()
        d = self.data.get(name)
        if d is None or d[0] not in _POS_TYPES or d[1] is None:
            raise self.err(at.file, at.line, f"{text[:30]}: not a position of this program (a computed or "
                                             "external target is outside the subset)")
        return text, d[1], d[2]  # type: ignore[return-value]

    def move(self, at: Where, op: str, args: str, cdis: bool) -> None:
        f, i = at.file, at.line
        zone = None
        if cdis:
            if "$APO.CDIS" not in self.sys:
                raise self.err(f, i, "C_DIS before $APO.CDIS: the corner distance is not known")
            zone = self.sys["$APO.CDIS"] / 1000.0
        if self.tool is None:
            raise self.err(f, i, f"{op} before $TOOL is set: the active tool is not known")
        parts = [p for p in re.split(r",(?![^{]*\})", args)]
        if (op == "CIRC") != (len(parts) == 2) or len(parts) > 2:
            raise self.err(f, i, f"{_shown(args)}: {'CIRC aux, end' if op == 'CIRC' else op + ' point'} is what "
                                 "the reader takes")
        points = [self.point(p, at) for p in parts]
        for name, fields, declared in points:
            _no_external_axes(name, fields, declared)
        common: dict[str, Any] = dict(tool=self.current_tool(at), zone=zone)
        if op == "PTP":
            pct = set(self.vel_axis.values())
            if len(pct) > 1:
                raise self.err(f, i, "PTP with different $VEL_AXIS per axis: not modelled")
            acc = tuple(self.acc_axis.get(k, 0.0) for k in range(1, 7)) if self.acc_axis else ()
            common.update(joint_pct=pct.pop() if pct else None, speed_data=acc)
        else:
            sys = self.sys
            rest = [sys.get(k) for k in ("$VEL.ORI2", "$ACC.ORI1", "$ACC.ORI2")]
            common.update(tcp=sys.get("$VEL.CP"), acceleration=sys.get("$ACC.CP"),
                          orientation=math.radians(sys["$VEL.ORI1"]) if "$VEL.ORI1" in sys else None,
                          speed_data=tuple(math.radians(v or 0.0) for v in rest) if any(v is not None for v in rest)
                          else ())
        name, fields, declared = points[-1]
        if {"A1", "A2", "A3", "A4", "A5", "A6"} <= set(fields):
            if op != "PTP":
                raise self.err(f, i, f"{op} to axis values ({name or 'an inline E6AXIS'}): KRL moves to axis values "
                                     "with PTP only")
            q = tuple(math.radians(fields[f"A{k}"]) for k in range(1, 7))
            if self.base is None:
                self.frames.setdefault("$ROBROOT", FrameData("$ROBROOT", np.eye(4)))
            self.steps.append(Move(at, "MoveAbsJ", frame=self.base or "$ROBROOT", joints=q, check_config=False,
                                   **common))
            return
        if self.base is None:
            raise self.err(f, i, f"{op} to a Cartesian point before $BASE is set: the active base is not known")
        poses = [self._pose(p, at) for p in points]
        kind = {"PTP": "MoveJ", "LIN": "MoveL", "CIRC": "MoveC"}[op]
        self.steps.append(Move(at, kind, frame=self.base, target=poses[-1], via=poses[0] if op == "CIRC" else None,
                               check_config=op == "PTP", **common))

    def _pose(self, p: tuple[str, dict[str, float], Where], at: Where) -> Pose:
        name, fr, declared = p
        if not set("XYZABC") <= set(fr):
            raise self.err(at.file, at.line, f"{name or 'the point'}: X, Y, Z, A, B, C are needed (a partial "
                                             "point is outside the subset)")
        T = cv.pose_from_kuka([fr["X"], fr["Y"], fr["Z"]], [fr["A"], fr["B"], fr["C"]])
        for k in ("S", "T"):
            if k in fr and (fr[k] != int(fr[k]) or fr[k] < 0):
                raise ProgramReadError(f"{declared}: {name or 'the point'}: {k} {fr[k]:g}: Status and Turn are whole "
                                       "numbers from 0")
        cfg = (int(fr["S"]), int(fr["T"])) if "S" in fr and "T" in fr else None
        return Pose(T, cfg, name, declared)


def _shown(text: str) -> str:
    """A line as a message quotes it: its first 40 characters."""
    return repr(text[:40])


def _no_external_axes(name: str, fields: dict[str, float], declared: Where) -> None:
    """External-axis values E1..E6 other than 0 are refused naming the line that gives them: olpsim does
    not model external axes, and dropping a value would verify another motion (issue 29)."""
    for k in sorted(fields):
        if re.fullmatch(r"E\d{1,2}", k) and fields[k] != 0.0:
            raise ProgramReadError(f"{declared}: {name or 'the point'}: external axis {k} = {fields[k]:g}: external "
                                   "axes are not modelled (olpsim reads 0 for E1..E6 only)")


def _named(table: dict, item):
    """The name of ``item`` (a :class:`ToolData` or :class:`FrameData`) in ``table``: its own name when
    that is free or holds the same values, else the name with ``#2``, ``#3``, ... (the program sets
    ``$TOOL`` or ``$BASE`` to another value): each distinct value is one tool or frame."""
    k = 1
    while True:
        key = item.name if k == 1 else f"{item.name}#{k}"
        have = table.get(key)
        if have is None:
            table[key] = dataclasses.replace(item, name=key)
            return key
        if _same_values(have, item):
            return key
        k += 1


def _same_values(a, b) -> bool:
    fields = [f.name for f in dataclasses.fields(a) if f.name != "name"]
    for f in fields:
        x, y = getattr(a, f), getattr(b, f)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if x is None or y is None or not np.allclose(x, y, atol=1e-12):
                return False
        elif x != y:
            return False
    return True


def read_krl(src: str, dat: str | None, src_name: str = "PROG.src", dat_name: str = "PROG.dat",
             max_steps: int = limits.MAX_STEPS) -> ProgramFile:
    """The steps a KRL program runs (see the module docstring); ``dat``: its data list, or None; at
    most ``max_steps`` of them. A UTF-8 byte-order mark at the start of either file is read through."""
    m = _Machine(_text(src, src_name), _text(dat, dat_name) if dat is not None else None, src_name, dat_name,
                 max_steps)
    first = next(iter(m.routines))
    m.run(first)
    return ProgramFile(first, "krl", src_name, tuple(m.tools.values()), tuple(m.frames.values()), tuple(m.steps),
                       tuple(m.notes.values()))
