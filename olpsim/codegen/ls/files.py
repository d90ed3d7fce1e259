"""The file rules of an ASCII TP program (docs/fanuc-ls.md §1), beyond what its statements say.

The reader (:mod:`.reader`) executes a program and skips its header; the controller's ASCII
upload relies on more: the sections ``/PROG``, ``/ATTR``, ``/MN``, ``/POS``, ``/END`` once each in
that order, ``/PROG`` naming the program its file is, ``/MN`` lines numbered 1, 2, … without gaps,
``LINE_COUNT`` their number and ``DEFAULT_GROUP`` motion group 1 alone.
"""

from __future__ import annotations

import re
from pathlib import PurePath

SECTIONS = ("/PROG", "/ATTR", "/MN", "/POS", "/END")
DEFAULT_GROUP = "1,*,*,*,*"
_NUMBERED = re.compile(r"^\s*(\d+)\s*:")
_ATTR = re.compile(r"^\s*(LINE_COUNT|DEFAULT_GROUP)\s*=\s*([^;]*);")


def check_ls(name: str, text: str) -> list[tuple[int, object, object]]:
    """Each rule the file ``name`` breaks: (line, what the rule wants, what the file has)."""
    lines = text.splitlines()
    out: list[tuple[int, object, object]] = []
    heads = [(i, s.split()[0]) for i, s in enumerate((x.strip() for x in lines), 1) if s.startswith("/")]
    if tuple(h for _, h in heads) != SECTIONS:
        at = next((i for (i, h), want in zip(heads, SECTIONS, strict=False) if h != want), len(lines))
        out.append((at, " ".join(SECTIONS), " ".join(h for _, h in heads)))
        return out
    start = dict((h, i) for i, h in heads)
    prog = lines[start["/PROG"] - 1].split()
    stem = PurePath(name).stem
    if len(prog) != 2 or prog[1] != stem:
        out.append((start["/PROG"], f"/PROG {stem}", " ".join(prog)))
    attrs = {}
    for i in range(start["/ATTR"] + 1, start["/MN"]):
        m = _ATTR.match(lines[i - 1])
        if m:
            attrs[m.group(1)] = (i, m.group(2).strip())
    numbers = [(i, int(m.group(1))) for i in range(start["/MN"] + 1, start["/POS"])
               if (m := _NUMBERED.match(lines[i - 1]))]
    for k, (i, n) in enumerate(numbers, 1):
        if n != k:
            out.append((i, f"line number {k}", f"line number {n}"))
            break
    count = attrs.get("LINE_COUNT")
    if count is None or count[1] != str(len(numbers)):
        out.append((count[0] if count else start["/ATTR"], f"LINE_COUNT = {len(numbers)}",
                    f"LINE_COUNT = {count[1]}" if count else None))
    group = attrs.get("DEFAULT_GROUP")
    if group is None or group[1].replace(" ", "") != DEFAULT_GROUP:
        out.append((group[0] if group else start["/ATTR"], f"DEFAULT_GROUP = {DEFAULT_GROUP}",
                    f"DEFAULT_GROUP = {group[1]}" if group else None))
    return out
