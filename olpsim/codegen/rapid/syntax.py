"""The syntax of the RAPID subset :mod:`.rapid` executes: tokens, module structure, statements.

Split from the interpreter so that each stays small: :func:`tokenize` (comments to the end of the
line, an optional ``%%%`` header), :class:`Reader` (``MODULE``, declarations in any order, routines,
statements and their blocks) and :func:`split_args` (positional and ``\\Name[:=value]`` arguments).
Errors are :class:`~olpsim.codegen.model.ProgramReadError` naming ``file:line``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..model import ProgramReadError

ROUTINE_ENDS = {"FUNC": "ENDFUNC", "TRAP": "ENDTRAP", "RECORD": "ENDRECORD"}
TOKEN = re.compile(r'"(?:[^"]|"")*"|\d+(?:\.\d*)?(?:[Ee][+-]?\d+)?|\.\d+(?:[Ee][+-]?\d+)?|[A-Za-z][A-Za-z0-9_]*'
                   r"|:=|<=|>=|<>|[\[\](),;\\+\-*/<>=:{}.]|\S")


@dataclass(frozen=True)
class Tok:
    text: str
    line: int

    @property
    def up(self) -> str:
        return self.text.upper()


@dataclass
class Data:
    storage: str  # VAR, PERS, CONST, predefined
    type: str
    name: str
    expr: list | None  # tokens of the initial value, evaluated on first use
    line: int
    value: object = None
    evaluated: bool = False


@dataclass
class Routine:
    kind: str  # PROC, FUNC, TRAP
    name: str
    line: int
    params: bool
    body: list  # statements (PROC only)


def tokenize(text: str, file: str) -> list[Tok]:
    lines = text.splitlines()
    if lines and lines[0].strip() == "%%%":  # RobotStudio's header: %%% VERSION ... LANGUAGE ... %%%
        end = next((i for i in range(1, len(lines)) if lines[i].strip() == "%%%"), None)
        if end is None:
            raise ProgramReadError(f"{file}:1: the %%% header is not closed")
        lines = [""] * (end + 1) + lines[end + 1:]
    out = []
    for i, raw in enumerate(lines, 1):
        pos = 0
        while pos < len(raw):
            m = TOKEN.search(raw, pos)
            if m is None:
                break
            t = m.group(0)
            pos = m.end()
            if t == "!":  # a comment: the rest of the line
                break
            out.append(Tok(t, i))
    return out


class Reader:
    def __init__(self, text: str, file: str):
        self.file = file
        self.toks = tokenize(text, file)
        self.pos = 0
        self.data: dict[str, Data] = {}
        self.routines: dict[str, Routine] = {}
        self.module = ""

    # --- errors and tokens -------------------------------------------------------
    def err(self, line: int, what: str) -> ProgramReadError:
        return ProgramReadError(f"{self.file}:{line}: {what}")

    def peek(self, k: int = 0) -> Tok:
        if self.pos + k >= len(self.toks):
            last = self.toks[-1].line if self.toks else 1
            return Tok("<end>", last)
        return self.toks[self.pos + k]

    def next(self) -> Tok:
        t = self.peek()
        if t.text == "<end>":
            raise self.err(t.line, "the module ends early (ENDPROC/ENDMODULE missing?)")
        self.pos += 1
        return t

    def expect(self, text: str) -> Tok:
        t = self.next()
        if t.up != text.upper():
            raise self.err(t.line, f"expected {text!r}, got {t.text!r}")
        return t

    def ident(self) -> Tok:
        t = self.next()
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", t.text):
            raise self.err(t.line, f"expected a name, got {t.text!r}")
        return t

    # --- module structure --------------------------------------------------------
    def read_module(self) -> None:
        self.expect("MODULE")
        self.module = self.ident().text
        if self.peek().text == "(":  # module attributes: SYSMODULE, NOVIEW, ...
            while self.next().text != ")":
                pass
        while True:
            t = self.peek()
            if t.up == "ENDMODULE":
                self.next()
                break
            self.module_item()
        if self.peek().text != "<end>":
            raise self.err(self.peek().line, f"text after ENDMODULE: {self.peek().text!r}")

    def module_item(self) -> None:
        t = self.peek()
        if t.up in ("LOCAL", "TASK"):
            self.next()
            t = self.peek()
        if t.up in ("VAR", "PERS", "CONST"):
            d = self.declaration()
            key = d.name.lower()
            if key in self.data:
                raise self.err(d.line, f"{d.name} is declared twice")
            self.data[key] = d
            return
        if t.up == "PROC":
            self.next()
            name = self.ident()
            params = self.params()
            body = self.block({"ENDPROC"}, handlers=True)
            self.expect("ENDPROC")
            self._routine(Routine("PROC", name.text, name.line, params, body))
            return
        if t.up in ROUTINE_ENDS:
            self.next()
            end = ROUTINE_ENDS[t.up]
            name = self.ident()
            if t.up == "FUNC":  # FUNC type name (...)
                name = self.ident()
            while self.peek().up != end:
                if self.peek().up == "ENDMODULE" or self.peek().text == "<end>":
                    raise self.err(t.line, f"{t.text} {name.text} without {end}")
                self.next()
            self.next()
            self._routine(Routine(t.up, name.text, name.line, True, []))
            return
        raise self.err(t.line, f"{t.text!r} at module level is outside the RAPID subset olpsim reads "
                               "(declarations, PROC, FUNC, TRAP, RECORD)")

    def _routine(self, r: Routine) -> None:
        if r.name.lower() in self.routines or r.name.lower() in self.data:
            raise self.err(r.line, f"{r.name} is declared twice")
        self.routines[r.name.lower()] = r

    def params(self) -> bool:
        self.expect("(")
        if self.peek().text == ")":
            self.next()
            return False
        depth = 1
        while depth:
            t = self.next()
            depth += {"(": 1, ")": -1}.get(t.text, 0)
        return True

    def declaration(self) -> Data:
        storage = self.next()
        type_ = self.ident()
        name = self.ident()
        if self.peek().text == "{":
            raise self.err(name.line, f"{name.text}: arrays are outside the RAPID subset olpsim reads")
        expr = None
        if self.peek().text == ":=":
            self.next()
            expr = self.until(";")
        self.expect(";")
        return Data(storage.up, type_.text.lower(), name.text, expr, name.line)

    def until(self, *stops: str) -> list[Tok]:
        """The tokens up to (not including) a top-level one of ``stops``."""
        out: list[Tok] = []
        depth = 0
        while True:
            t = self.peek()
            if t.text == "<end>":
                raise self.err(t.line, f"missing {stops[0]!r}")
            if depth == 0 and (t.text in stops or t.up in stops):
                return out
            depth += {"(": 1, "[": 1, ")": -1, "]": -1}.get(t.text, 0)
            out.append(self.next())

    # --- statements ----------------------------------------------------------------
    def block(self, ends: set[str], handlers: bool = False) -> list:
        out: list = []
        while True:
            t = self.peek()
            if t.up in ends:
                return out
            if handlers and t.up in ("ERROR", "UNDO", "BACKWARD"):  # run only on an error: skipped
                while self.peek().up not in ends:
                    if self.peek().text == "<end>":
                        raise self.err(t.line, "a routine without its end")
                    self.next()
                return out
            if t.text == "<end>" or t.up == "ENDMODULE":
                raise self.err(t.line, f"{' or '.join(sorted(ends))} missing")
            out.append(self.statement())

    def statement(self) -> tuple:
        t = self.peek()
        u = t.up
        if u in ("VAR", "PERS", "CONST", "LOCAL", "TASK"):
            if u in ("LOCAL", "TASK"):
                self.next()
            return ("decl", t.line, self.declaration())
        if u == "FOR":
            self.next()
            var = self.ident()
            self.expect("FROM")
            lo = self.until("TO")
            self.expect("TO")
            hi = self.until("STEP", "DO")
            step = None
            if self.peek().up == "STEP":
                self.next()
                step = self.until("DO")
            self.expect("DO")
            body = self.block({"ENDFOR"})
            self.expect("ENDFOR")
            return ("for", t.line, var.text, lo, hi, step, body)
        if u == "WHILE":
            self.next()
            cond = self.until("DO")
            self.expect("DO")
            body = self.block({"ENDWHILE"})
            self.expect("ENDWHILE")
            return ("while", t.line, cond, body)
        if u == "IF":
            self.next()
            cond = self.until("THEN", ";")
            if self.peek().text == ";":
                raise self.err(t.line, "IF without THEN is outside the subset (write IF ... THEN ... ENDIF)")
            self.expect("THEN")
            arms: list[tuple[int, list[Tok] | None, list]] = [(t.line, cond, self.block({"ELSEIF", "ELSE", "ENDIF"}))]
            while self.peek().up == "ELSEIF":
                ln = self.next().line
                c = self.until("THEN")
                self.expect("THEN")
                arms.append((ln, c, self.block({"ELSEIF", "ELSE", "ENDIF"})))
            if self.peek().up == "ELSE":
                ln = self.next().line
                arms.append((ln, None, self.block({"ENDIF"})))
            self.expect("ENDIF")
            return ("if", t.line, arms)
        if u in ("TEST", "GOTO", "RAISE", "RETRY", "TRYNEXT", "CONNECT", "IDELETE", "ISIGNALDI"):
            raise self.err(t.line, f"{t.text} is outside the RAPID subset olpsim reads")
        name = self.ident()
        if self.peek().text == ":=":
            self.next()
            expr = self.until(";")
            self.expect(";")
            return ("assign", name.line, name.text, expr)
        args = self.until(";")
        self.expect(";")
        return ("call", name.line, name.text, args)


# --- values -------------------------------------------------------------------------

@dataclass(frozen=True)
class Opt:
    """An optional argument ``\\Name`` or ``\\Name:=value`` (tokens)."""

    name: str
    expr: tuple | None


def split_args(toks: list[Tok]) -> list[list[Tok] | Opt]:
    """Comma-separated arguments; ``\\Name[:=expr]`` is an optional argument of its own, with or
    without a comma before it (``v1000\\T:=2`` and ``tool0, \\WObj:=wobj1`` alike)."""
    items: list[list[Tok]] = [[]]
    depth = 0
    for t in toks:
        if depth == 0 and t.text == ",":
            items.append([])
            continue
        if depth == 0 and t.text == "\\" and items[-1]:
            items.append([])
        depth += {"(": 1, "[": 1, ")": -1, "]": -1}.get(t.text, 0)
        items[-1].append(t)
    out: list[list[Tok] | Opt] = []
    for it in items:
        if not it:
            continue
        if it[0].text == "\\":
            if len(it) < 2:
                raise ProgramReadError(f"line {it[0].line}: a lone '\\'")
            expr = tuple(it[3:]) if len(it) > 2 and it[2].text == ":=" else None
            if len(it) > 2 and it[2].text != ":=":
                raise ProgramReadError(f"line {it[0].line}: \\{it[1].text} followed by {it[2].text!r}")
            out.append(Opt(it[1].text, expr))
        else:
            out.append(it)
    return out
