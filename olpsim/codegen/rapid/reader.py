"""Reading an ABB RAPID module (``.mod``) for verification: a generous subset, executed.

What a real module holds, not only what olpsim writes (docs/verify_program.md §RAPID lists it
exactly): an optional ``%%%`` header; ``MODULE name [(attributes)]``; comments anywhere;
declarations in any order, ``[LOCAL|TASK] VAR|PERS|CONST`` of num, bool, string, robtarget,
jointtarget, speeddata, zonedata, tooldata, wobjdata, loaddata, confdata, pos, orient and
signal types; ``PROC`` routines without parameters; in them ``MoveJ``/``MoveL``/``MoveC``
(``\\V``, ``\\T``, ``\\Z``, ``\\WObj``), ``MoveAbsJ`` (also ``\\NoEOffs``), ``ConfJ``/``ConfL``,
``SetDO``/``Set``/``Reset``, ``WaitDI``, ``WaitTime``, ``FOR``/``WHILE``/``IF`` whose bounds and
conditions the reader can evaluate, assignments, ``Incr``/``Decr``, calls of the module's own
procedures, ``TPWrite``/``TPErase`` (no motion), ``RETURN``, ``EXIT``. Targets may be inline
aggregates, named data, or ``Offs()``/``RelTool()`` of them.

The module is executed, not pattern-matched: loops are unrolled and calls inlined, so every
step carries the line of the statement that made it. Anything else raises
:class:`~olpsim.codegen.model.ProgramReadError` naming ``file:line`` and the construct; nothing
is guessed. FUNC, TRAP and RECORD definitions are skipped (a call of one is refused where it
happens); a routine's ERROR/UNDO/BACKWARD handler is skipped (it runs only on an error).
"""

from __future__ import annotations

import math
import re

import numpy as np

from ... import conventions as cv
from ... import spatial as sp
from .. import model as limits
from ..model import Dwell, FrameData, Move, Pose, ProgramFile, ProgramReadError, SetOut, Step, ToolData, WaitIn, Where
from .syntax import Data, Opt, Reader, Routine, Tok, split_args

#: The RAPID reference's predefined speeddata: v_tcp mm/s (v_ori 500 deg/s for all); vmax is 5000
#: here as the reference's table gives it for most robots (UNVERIFIED per robot model).
PREDEFINED_SPEEDS = {f"v{v}": v for v in (5, 10, 20, 30, 40, 50, 60, 80, 100, 150, 200, 300, 400, 500, 600,
                                        800, 1000, 1500, 2000, 2500, 3000, 4000, 5000, 6000, 7000)}
PREDEFINED_SPEEDS["vmax"] = 5000
#: Predefined zonedata: pzone_tcp (mm); fine is a stop point.
PREDEFINED_ZONES = {"z0": 0.3, "z1": 1, "z5": 5, "z10": 10, "z15": 15, "z20": 20, "z30": 30, "z40": 40,
                    "z50": 50, "z60": 60, "z80": 80, "z100": 100, "z150": 150, "z200": 200}


class _Stop(Exception):
    """EXIT: the program ends."""


class _Return(Exception):
    pass


class Machine(Reader):
    """The reader plus an interpreter of the subset (see the module docstring)."""

    def __init__(self, text: str, file: str, max_steps: int | None = None):
        super().__init__(text, file)
        self.max_steps = limits.MAX_STEPS if max_steps is None else max_steps
        self.steps: list[Step] = []
        self.conf = {"ConfJ": True, "ConfL": True}  # the controller's default: \On
        self.tools: dict[str, ToolData] = {}
        self.frames: dict[str, FrameData] = {}
        self.depth = 0
        self.locals: list[dict[str, Data]] = []
        self.budget = 0  # statements executed

    # --- lookup --------------------------------------------------------------------
    def lookup(self, name: str, line: int) -> Data | None:
        key = name.lower()
        for scope in reversed(self.locals):
            if key in scope:
                return scope[key]
        return self.data.get(key)

    def value_of(self, d: Data, line: int):
        if not d.evaluated:
            if d.expr is None:
                if d.type in ("num", "dnum"):
                    d.value = 0.0
                elif d.type == "bool":
                    d.value = False
                elif d.type == "string":
                    d.value = ""
                elif d.type.startswith("signal"):
                    d.value = ("signal", d.name)
                else:
                    raise self.err(line, f"{d.name} ({d.type}) has no value in this module")
            else:
                d.evaluated = True  # a reference to itself while it is evaluated: refused below
                d.value = None
                d.value = self.eval(d.expr, d.line)
            d.evaluated = True
        if d.value is None:
            raise self.err(line, f"{d.name} refers to itself")
        return d.value

    def name_value(self, name: str, line: int):
        d = self.lookup(name, line)
        if d is not None:
            return self.value_of(d, line)
        low = name.lower()
        if low in PREDEFINED_SPEEDS:
            return [float(PREDEFINED_SPEEDS[low]), 500.0, 5000.0, 1000.0]
        if low == "fine":
            return [True, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        if low in PREDEFINED_ZONES:
            r = float(PREDEFINED_ZONES[low])
            return [False, r, 1.5 * r, 1.5 * r, 0.15 * r, 1.5 * r, 0.15 * r]
        if low == "tool0":
            return [True, [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]],
                    [0.001, [0.0, 0.0, 0.001], [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0]]
        if low == "wobj0":
            return [False, True, "", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]]]
        if low in ("true", "false"):
            return low == "true"
        if low in self.routines:
            raise self.err(line, f"{name} is a {self.routines[low].kind.lower()} routine; calling it is outside "
                                 "the subset olpsim reads")
        raise self.err(line, f"{name} is not declared in this module (data in another module is outside the "
                             "subset olpsim reads)")

    # --- expressions -----------------------------------------------------------------
    def eval(self, toks, line: int):
        toks = list(toks)
        if not toks:
            raise self.err(line, "an empty expression")
        saved = getattr(self, "_ex", None), getattr(self, "_ep", 0), getattr(self, "_el", line)
        self._ex, self._ep, self._el = toks, 0, line
        try:
            v = self._or()
            if self._ep != len(toks):
                t = toks[self._ep]
                raise self.err(t.line, f"{t.text!r} in an expression the reader cannot evaluate")
        finally:
            self._ex, self._ep, self._el = saved
        return v

    def _pk(self) -> str:
        return self._ex[self._ep].up if self._ep < len(self._ex) else ""

    def _tk(self) -> Tok:
        if self._ep >= len(self._ex):
            raise self.err(self._el, "the expression ends early")
        self._ep += 1
        return self._ex[self._ep - 1]

    def _or(self):
        v = self._and()
        while self._pk() in ("OR", "XOR"):
            op = self._tk().up
            w = self._and()
            v = (bool(v) or bool(w)) if op == "OR" else (bool(v) != bool(w))
        return v

    def _and(self):
        v = self._not()
        while self._pk() == "AND":
            self._tk()
            w = self._not()
            v = bool(v) and bool(w)
        return v

    def _not(self):
        if self._pk() == "NOT":
            self._tk()
            return not self._not()
        return self._cmp()

    def _cmp(self):
        v = self._sum()
        if self._pk() in ("<", "<=", ">", ">=", "=", "<>"):
            op = self._tk().text
            w = self._sum()
            self._num(v), self._num(w)
            return {"<": v < w, "<=": v <= w, ">": v > w, ">=": v >= w, "=": v == w, "<>": v != w}[op]
        return v

    def _num(self, v):
        if isinstance(v, bool) or not isinstance(v, float):
            raise self.err(self._el, "a comparison or arithmetic of something that is not a number")
        if not math.isfinite(v) or abs(v) > limits.MAX_NUMBER:
            raise self.err(self._el, f"a value beyond {limits.MAX_NUMBER:g}")
        return v

    def _sum(self):
        v = self._prod()
        while self._pk() in ("+", "-"):
            op = self._tk().text
            w = self._prod()
            if isinstance(v, str) and isinstance(w, str) and op == "+":
                v = v + w
                continue
            v = self._num(v) + self._num(w) if op == "+" else self._num(v) - self._num(w)
        return v

    def _prod(self):
        v = self._unary()
        while self._pk() in ("*", "/", "DIV", "MOD"):
            op = self._tk().up
            w = self._num(self._unary())
            v = self._num(v)
            if op == "*":
                v = v * w
            elif w == 0:
                raise self.err(self._el, "a division by zero")
            elif op == "/":
                v = v / w
            elif op == "DIV":
                v = float(math.trunc(v / w))
            else:
                v = float(math.fmod(v, w))
        return v

    def _unary(self):
        if self._pk() in ("-", "+"):
            neg = self._tk().text == "-"
            v = self._num(self._unary())
            return -v if neg else v
        return self._primary()

    def _primary(self):
        t = self._tk()
        if t.text == "(":
            v = self._or()
            if self._tk().text != ")":
                raise self.err(t.line, "')' missing")
            return v
        if t.text == "[":
            out: list = []
            if self._pk() == "]":
                self._tk()
                return out
            while True:
                out.append(self._or())
                s = self._tk().text
                if s == "]":
                    return out
                if s != ",":
                    raise self.err(t.line, f"expected ',' or ']' in an aggregate, got {s!r}")
        if t.text.startswith('"'):
            return t.text[1:-1].replace('""', '"')
        if re.fullmatch(r"\d+(?:\.\d*)?(?:[Ee][+-]?\d+)?|\.\d+(?:[Ee][+-]?\d+)?", t.text):
            v = float(t.text)
            if not math.isfinite(v) or abs(v) > limits.MAX_NUMBER:
                raise self.err(t.line, f"{t.text[:30]}: a number beyond {limits.MAX_NUMBER:g}")
            return v
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", t.text):
            raise self.err(t.line, f"{t.text!r} in an expression the reader cannot evaluate")
        if self._pk() == "(":
            return self._function(t)
        if self._pk() == ".":
            raise self.err(t.line, f"{t.text}.<component>: component access is outside the subset olpsim reads")
        return self.name_value(t.text, t.line)

    def _function(self, name: Tok):
        self._tk()  # (
        args, depth, cur = [], 0, []
        while True:
            t = self._tk()
            if depth == 0 and t.text == ")":
                break
            depth += {"(": 1, "[": 1, ")": -1, "]": -1}.get(t.text, 0)
            cur.append(t)
        args = split_args(cur)
        fn = name.up
        if fn == "OFFS":
            pos = [a for a in args if not isinstance(a, Opt)]
            if len(pos) != 4 or len(pos) != len(args):
                raise self.err(name.line, "Offs(point, x, y, z) takes four arguments")
            p, dx, dy, dz = (self.eval(a, name.line) for a in pos)
            rt = self._robtarget(p, name.line)
            return [[rt[0][0] + self._num(dx), rt[0][1] + self._num(dy), rt[0][2] + self._num(dz)]] + rt[1:]
        if fn == "RELTOOL":
            pos = [a for a in args if not isinstance(a, Opt)]
            opts = {a.name.lower(): a for a in args if isinstance(a, Opt)}
            if len(pos) != 4 or set(opts) - {"rx", "ry", "rz"}:
                raise self.err(name.line, "RelTool(point, dx, dy, dz [\\Rx] [\\Ry] [\\Rz]) is what the reader "
                                          "evaluates")
            p, dx, dy, dz = (self.eval(a, name.line) for a in pos)
            rt = self._robtarget(p, name.line)
            R = sp.quat_to_matrix(np.asarray(rt[1], dtype=float))
            trans = np.asarray(rt[0], float) + R @ np.array([self._num(dx), self._num(dy), self._num(dz)])
            # the RAPID reference, RelTool: first about x, then the new y, then the new z of the tool
            for axis, rot in (("rx", sp.rot_x), ("ry", sp.rot_y), ("rz", sp.rot_z)):
                if axis in opts:
                    o = opts[axis]
                    if o.expr is None:
                        raise self.err(name.line, f"\\{o.name} needs a value")
                    R = R @ rot(math.radians(self._num(self.eval(o.expr, name.line))))
            q = sp.matrix_to_quat(R)
            return [[float(v) for v in trans], [float(v) for v in q]] + rt[2:]
        if fn in ("ABS", "SQRT", "ROUND", "TRUNC"):
            if len(args) != 1 or isinstance(args[0], Opt):
                raise self.err(name.line, f"{name.text}() with other than one argument")
            x = self._num(self.eval(args[0], name.line))
            if fn == "SQRT" and x < 0:
                raise self.err(name.line, "Sqrt of a negative number")
            return {"ABS": abs(x), "SQRT": math.sqrt(max(x, 0.0)), "ROUND": float(round(x)),
                    "TRUNC": float(math.trunc(x))}[fn]
        raise self.err(name.line, f"{name.text}() is a function the reader cannot evaluate (it evaluates Offs, "
                                  "RelTool, Abs, Sqrt, Round, Trunc)")

    def _robtarget(self, v, line: int) -> list:
        ok = (isinstance(v, list) and len(v) == 4 and all(isinstance(x, list) for x in v)
              and len(v[0]) == 3 and len(v[1]) == 4 and len(v[2]) == 4)
        if not ok:
            raise self.err(line, "not a robtarget [[x,y,z],[q1,q2,q3,q4],[cf1,cf4,cf6,cfx],[extax]]")
        return v

    # --- execution -------------------------------------------------------------------
    def run(self) -> None:
        mains = [r for r in self.routines.values() if r.kind == "PROC" and r.name.lower() == "main"]
        procs = [r for r in self.routines.values() if r.kind == "PROC" and not r.params]
        if mains:
            entry = mains[0]
        elif len(procs) == 1:
            entry = procs[0]
        else:
            raise ProgramReadError(f"{self.file}: no PROC main, and not exactly one PROC without parameters "
                                   f"({', '.join(r.name for r in procs) or 'none'}): which one runs is not known")
        if entry.params:
            raise self.err(entry.line, f"PROC {entry.name} has parameters")
        try:
            self.call(entry, entry.line)
        except _Stop:
            pass

    def call(self, r: Routine, line: int) -> None:
        if self.depth >= limits.MAX_CALL_DEPTH:
            raise self.err(line, f"calls nested deeper than {limits.MAX_CALL_DEPTH} (recursion?)")
        self.depth += 1
        self.locals.append({})
        try:
            self.exec_block(r.body)
        except _Return:
            pass
        finally:
            self.locals.pop()
            self.depth -= 1

    def emit(self, step: Step) -> None:
        if len(self.steps) >= self.max_steps:
            raise self.err(step.at.line, f"more than {self.max_steps} steps executed: a loop the reader will not "
                                         "unroll")
        self.steps.append(step)

    def exec_block(self, body: list) -> None:
        for st in body:
            self.exec(st)

    def _count(self, line: int) -> None:
        self.budget += 1
        if self.budget > 10 * self.max_steps:
            raise self.err(line, "the loop runs too long for the reader to unroll")

    def exec(self, st: tuple) -> None:
        op, line = st[0], st[1]
        self._count(line)
        if op == "decl":
            decl: Data = st[2]
            self.locals[-1][decl.name.lower()] = Data(decl.storage, decl.type, decl.name, decl.expr, decl.line)
            return
        if op == "for":
            _, _, var, lo, hi, step, body = st
            a, b = self._num(self.eval(lo, line)), self._num(self.eval(hi, line))
            s = self._num(self.eval(step, line)) if step is not None else (1.0 if b >= a else -1.0)
            if s == 0:
                raise self.err(line, "FOR with STEP 0")
            v = a
            scope = {var.lower(): Data("VAR", "num", var, None, line, v, True)}
            self.locals.append(scope)
            try:
                while (v <= b) if s > 0 else (v >= b):
                    scope[var.lower()].value = v
                    self.exec_block(body)
                    v += s
            finally:
                self.locals.pop()
            return
        if op == "while":
            _, _, cond, body = st
            while self._bool(self.eval(cond, line), line):
                self._count(line)
                self.exec_block(body)
            return
        if op == "if":
            for ln, cond, body in st[2]:
                if cond is None or self._bool(self.eval(cond, ln), ln):
                    self.exec_block(body)
                    return
            return
        if op == "assign":
            _, _, name, expr = st
            d = self.lookup(name, line)
            if d is None:
                raise self.err(line, f"{name} is not declared in this module")
            if d.storage == "CONST":
                raise self.err(line, f"{name} is a CONST")
            if d.storage == "PERS":
                raise self.err(line, f"{name} is a PERS: it keeps its value between runs, so what the file "
                                     "declares is not what a later run starts from; olpsim reads assignments to "
                                     "VAR only")
            d.value, d.evaluated, d.line = self.eval(expr, line), True, line  # its value now comes from this line
            return
        self.instruction(line, st[2], st[3])

    def _bool(self, v, line: int) -> bool:
        if not isinstance(v, bool):
            raise self.err(line, "a condition that is not a bool")
        return v

    # --- instructions --------------------------------------------------------------------
    def instruction(self, line: int, name: str, toks: list[Tok]) -> None:
        at = Where(self.file, line)
        low = name.lower()
        try:
            args = split_args(toks)
        except ProgramReadError as e:
            raise self.err(line, str(e)) from None
        pos = [a for a in args if not isinstance(a, Opt)]
        opts = {a.name.lower(): a for a in args if isinstance(a, Opt)}

        def only(*allowed: str) -> None:
            bad = set(opts) - set(allowed)
            if bad:
                raise self.err(line, f"{name} \\{sorted(bad)[0]}: an option outside the subset olpsim reads")

        if low in ("movej", "movel", "movec", "moveabsj"):
            self.move(at, name, pos, opts, only)
            return
        if low in ("confj", "confl"):
            only("on", "off")
            if pos or len(opts) != 1:
                raise self.err(line, f"{name} takes \\On or \\Off")
            self.conf["ConfJ" if low == "confj" else "ConfL"] = "on" in opts
            return
        if low in ("setdo", "set", "reset"):
            only()
            n = 2 if low == "setdo" else 1
            if len(pos) != n:
                raise self.err(line, f"{name} with {len(pos)} argument(s)")
            value = True if low == "set" else False if low == "reset" else self._num(self.eval(pos[1], line))
            if value not in (0.0, 1.0, True, False):
                raise self.err(line, f"{name}: a digital value is 0 or 1")
            self.emit(SetOut(at, self.signal(pos[0], line), bool(value)))
            return
        if low == "waitdi":
            only("maxtime")
            if len(pos) != 2:
                raise self.err(line, "WaitDI signal, value")
            value = self._num(self.eval(pos[1], line))
            if value not in (0.0, 1.0):
                raise self.err(line, "WaitDI: a digital value is 0 or 1")
            t = opts.get("maxtime")
            timeout = self._num(self.eval(t.expr, line)) if t is not None and t.expr else None
            self.emit(WaitIn(at, self.signal(pos[0], line), bool(value), timeout))
            return
        if low == "waittime":
            only("inpos")
            if len(pos) != 1:
                raise self.err(line, "WaitTime time")
            s = self._num(self.eval(pos[0], line))
            if s < 0:
                raise self.err(line, "WaitTime of a negative time")
            self.emit(Dwell(at, s))
            return
        if low in ("incr", "decr"):
            if len(pos) != 1 or len(pos[0]) != 1 or opts:
                raise self.err(line, f"{name} variable")
            d = self.lookup(pos[0][0].text, line)
            if d is None or d.type not in ("num", "dnum") or d.storage in ("CONST", "PERS"):
                raise self.err(line, f"{name} of {pos[0][0].text}, not a num VAR (a PERS keeps its value between "
                                     "runs)")
            d.value, d.evaluated = self._num(self.value_of(d, line)) + (1.0 if low == "incr" else -1.0), True
            return
        if low in ("tpwrite", "tperase", "stop"):  # the pendant's display; STOP: the operator restarts
            return
        if low == "return":
            raise _Return
        if low == "exit":
            raise _Stop
        r = self.routines.get(low)
        if r is not None and r.kind == "PROC":
            if r.params or args:
                raise self.err(line, f"{name}: a procedure with parameters is outside the subset olpsim reads")
            self.call(r, line)
            return
        if r is not None:
            raise self.err(line, f"{name} is a {r.kind}; calling it is outside the subset olpsim reads")
        raise self.err(line, f"{name}: an instruction outside the subset olpsim reads (or a routine in another "
                             "module)")

    def signal(self, toks, line: int) -> int:
        """A digital signal's number: the digits its name ends in (do1, D_OUT_5, diGripper2)."""
        if len(toks) != 1:
            raise self.err(line, "a signal is named by its name")
        m = re.search(r"(\d{1,6})$", toks[0].text)
        if not m:
            raise self.err(line, f"signal {toks[0].text}: olpsim maps a signal to cell.toml's do/di numbers by "
                                 "the digits its name ends in, and this one has none")
        return int(m.group(1))

    def named(self, toks, type_: str, line: int) -> tuple[str, object]:
        """(name, value) of a tool or work-object argument: a name, declared here, predefined or not."""
        if len(toks) != 1 or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", toks[0].text):
            raise self.err(line, f"the {type_} must be given by name")
        name = toks[0].text
        d = self.lookup(name, line)
        if d is not None:
            if d.type != type_:
                raise self.err(line, f"{name} is {d.type}, not {type_}")
            if d.expr is None and not d.evaluated:
                return name, None  # declared without a value (a PERS set elsewhere): found in the cell by name
            return name, self.value_of(d, line)
        if name.lower() in ("tool0", "wobj0"):
            return name, self.name_value(name, line)
        return name, None  # declared in another module: found by name in the cell

    def move(self, at: Where, name: str, pos, opts, only) -> None:
        line = at.line
        self._el = line  # the line numbers outside an expression are checked for (_num)
        low = name.lower()
        only("v", "t", "z", "wobj", "noeoffs")
        n = {"movec": 5, "movej": 4, "movel": 4, "moveabsj": 4}[low]
        if len(pos) != n:
            raise self.err(line, f"{name} with {len(pos)} positional arguments, {n} expected")
        *points, speed_t, zone_t, tool_t = pos
        tool_name, tool = self.named(tool_t, "tooldata", line)
        wobj = opts.get("wobj")
        wobj_name, wobj_v = ("wobj0", self.name_value("wobj0", line)) if wobj is None or wobj.expr is None else \
            self.named(list(wobj.expr), "wobjdata", line)
        self._tool(tool_name, tool, line)
        self._frame(wobj_name, wobj_v, line)
        sp_v = self.eval(speed_t, line)
        if not (isinstance(sp_v, list) and len(sp_v) == 4):
            raise self.err(line, "the speed is not a speeddata [v_tcp, v_ori, v_leax, v_reax]")
        tcp, ori = self._num(sp_v[0]), self._num(sp_v[1])
        speed_data = (self._num(sp_v[2]) / 1000.0, math.radians(self._num(sp_v[3])))
        if "v" in opts:
            o = opts["v"]
            if o.expr is None:
                raise self.err(line, "\\V needs a value")
            tcp = self._num(self.eval(o.expr, line))
        duration = None
        if "t" in opts:
            o = opts["t"]
            if o.expr is None:
                raise self.err(line, "\\T needs a value")
            duration = self._num(self.eval(o.expr, line))
        z_v = self.eval(zone_t, line)
        if not (isinstance(z_v, list) and len(z_v) == 7 and isinstance(z_v[0], bool)):
            raise self.err(line, "the zone is not a zonedata [finep, pzone_tcp, ...]")
        zone = None if z_v[0] else self._num(z_v[1]) / 1000.0
        zd = [self._num(v) for v in z_v[2:]]  # pzone_ori, pzone_eax mm; zone_ori deg; zone_leax mm; zone_reax deg
        zone_data = () if z_v[0] else (zd[0] / 1000.0, zd[1] / 1000.0, math.radians(zd[2]), zd[3] / 1000.0,
                                        math.radians(zd[4]))
        if "z" in opts:
            o = opts["z"]
            if o.expr is None:
                raise self.err(line, "\\Z needs a value")
            zone = None if z_v[0] else self._num(self.eval(o.expr, line)) / 1000.0
        if tcp <= 0 or ori <= 0:
            raise self.err(line, "a speed of zero or less")
        common = dict(tool=tool_name, frame=wobj_name, tcp=tcp / 1000.0, orientation=math.radians(ori),
                      duration=duration, zone=zone, speed_data=speed_data, zone_data=zone_data)
        if low == "moveabsj":
            jt = self.eval(points[0], line)
            if not (isinstance(jt, list) and len(jt) == 2 and isinstance(jt[0], list) and len(jt[0]) == 6):
                raise self.err(line, "MoveAbsJ's target is not a jointtarget [[j1..j6],[extax]]")
            joints = tuple(math.radians(self._num(v)) for v in jt[0])
            self._extax(jt[1], line)
            self.emit(Move(at, "MoveAbsJ", joints=joints, check_config=False, **common))
            return
        if "noeoffs" in opts:
            raise self.err(line, f"{name} \\NoEOffs: an option of MoveAbsJ")
        poses = [self.pose(p, line) for p in points]
        check = self.conf["ConfJ" if low == "movej" else "ConfL"]
        kind = {"movej": "MoveJ", "movel": "MoveL", "movec": "MoveC"}[low]
        self.emit(Move(at, kind, target=poses[-1], via=poses[0] if kind == "MoveC" else None, check_config=check,
                       **common))

    def pose(self, toks, line: int) -> Pose:
        rt = self._robtarget(self.eval(toks, line), line)
        q = np.asarray([self._num(v) for v in rt[1]], dtype=float)
        if abs(float(np.linalg.norm(q)) - 1.0) > 1e-3:
            raise self.err(line, f"the orientation {rt[1]} is not a unit quaternion")
        name, declared = "", None
        if len(toks) == 1 and (d := self.lookup(toks[0].text, line)) is not None:
            name, declared = d.name, Where(self.file, d.line)
        self._extax(rt[3], declared.line if declared is not None else line)  # where the value is written
        cf = [self._num(v) for v in rt[2]]
        if any(v != int(v) for v in cf):
            raise self.err(line, f"confdata {rt[2]} is not four integers")
        T = cv.pose_from_abb([self._num(v) for v in rt[0]], q / np.linalg.norm(q))
        return Pose(T, tuple(int(v) for v in cf), name, declared)

    def _extax(self, v, line: int) -> None:
        """External-axis values: 9E9 (no axis) for each, until olpsim models external axes; a value
        is refused, never dropped."""
        vals = v if isinstance(v, list) else [v]
        for k, x in enumerate(vals, 1):
            if not isinstance(x, (int, float)) or isinstance(x, bool) or abs(float(x) - 9e9) > 1.0:
                raise self.err(line, f"external axis e{k} = {x!r}: olpsim models no external axes yet (a value other "
                                     "than 9E9 would be ignored, so it is refused)")

    def _tool(self, name: str, v, line: int) -> None:
        self._el = line
        if v is None:
            data = ToolData(name)
        else:
            ok = (isinstance(v, list) and len(v) == 3 and isinstance(v[0], bool) and isinstance(v[1], list)
                  and isinstance(v[2], list) and len(v[2]) == 6 and isinstance(v[2][1], list) and len(v[2][1]) == 3
                  and isinstance(v[2][2], list) and len(v[2][2]) == 4)
            if not ok:
                raise self.err(line, f"tooldata {name} is not [robhold, tframe, [mass, cog, aom, ix, iy, iz]]")
            T = cv.pose_from_abb(v[1][0], np.asarray(v[1][1], float) / np.linalg.norm(v[1][1]))
            load = v[2]
            cog = tuple(self._num(c) / 1000.0 for c in load[1])
            inertia = (*(self._num(c) for c in load[2]), *(self._num(c) for c in load[3:6]))
            data = ToolData(name, T, self._num(load[0]), (cog[0], cog[1], cog[2]), inertia, robhold=bool(v[0]),
                            declared=self._declared(name, line))
        self._record(self.tools, name, data, line, "tooldata")

    def _frame(self, name: str, v, line: int) -> None:
        if v is None:
            data = FrameData(name)
        else:
            ok = (isinstance(v, list) and len(v) == 5 and isinstance(v[0], bool) and isinstance(v[1], bool)
                  and isinstance(v[2], str))
            if not ok:
                raise self.err(line, f"wobjdata {name} is not [robhold, ufprog, ufmec, uframe, oframe]")
            uf, of = (cv.pose_from_abb(f[0], np.asarray(f[1], float) / np.linalg.norm(f[1])) for f in (v[3], v[4]))
            # the world frame is the robot base (a single-robot controller's default)
            data = FrameData(name, uf @ of, (("uframe", uf), ("oframe", of)), robot_held=v[0], moving=not v[1],
                             unit=v[2], declared=self._declared(name, line))
        self._record(self.frames, name, data, line, "wobjdata")

    def _declared(self, name: str, line: int) -> Where | None:
        d = self.lookup(name, line)
        return Where(self.file, d.line) if d is not None else None

    def _record(self, table: dict, name: str, data, line: int, what: str) -> None:
        old = table.get(name)
        if old is None:
            table[name] = data
        elif _key(old) != _key(data):
            raise self.err(line, f"{what} {name} changes value while the program runs: outside the subset")


def _key(data: ToolData | FrameData) -> tuple:
    """What a tool's or frame's value is, to see it change."""
    out: list = []
    for f in data.__dataclass_fields__:
        if f == "declared":
            continue
        v = getattr(data, f)
        if isinstance(v, np.ndarray):
            v = tuple(np.round(v, 9).ravel())
        elif f == "parts":
            v = tuple((k, tuple(np.round(T, 9).ravel())) for k, T in v)
        out.append(v)
    return tuple(out)


def read_rapid(text: str, file: str = "module.mod", max_steps: int | None = None) -> ProgramFile:
    """The steps the module's entry routine (``main``) runs, with their lines (see the module docstring);
    ``max_steps``: at most this many (default :data:`olpsim.codegen.model.MAX_STEPS`)."""
    m = Machine(text, file, max_steps)
    m.read_module()
    m.run()
    return ProgramFile(m.module, "rapid", file, tuple(m.tools.values()), tuple(m.frames.values()), tuple(m.steps))
