"""Reading a Fanuc TP program in its ASCII form (``.LS``) for verification.

docs/verify_program.md §Fanuc LS lists the subset exactly: ``/PROG name`` with its ``/ATTR``
(and ``/APPL``) sections skipped; ``/MN`` lines ``n:  instruction ;`` (continuation lines ``:``);
``!`` comments and ``//`` disabled lines; ``J P[n] v% FINE``, ``L P[n] v mm/sec FINE``,
``C P[a] : P[b] v mm/sec FINE``; ``UFRAME_NUM=n``, ``UTOOL_NUM=n``; ``DO[n]=ON|OFF``; ``WAIT t(sec)``;
``WAIT DI[n]=ON|OFF``; ``R[n]=k``, ``R[n]=R[n]+k`` / ``-k``; ``LBL[n]``, ``JMP LBL[n]``,
``IF R[n]<op>k,JMP LBL[m]``; ``PAUSE`` and ``MESSAGE[...]`` (no motion); ``END``; ``/POS`` with
``P[n]{ GP1: UF : u, UT : t, [CONFIG : '...',] X … R }`` or joint values ``J1 … J6`` (the
controller's: a coupled J3 is converted by the robot's data); ``/END``.

Executed like the other readers (jumps followed, at most :data:`olpsim.program.limits.MAX_STEPS`
steps), every step with its file line. Refused naming the line: ``CNT`` (a rounding percentage the
verification does not model), other speed units, position registers (``PR[n]``), motion options,
``CALL``, other groups, every other instruction.
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from ... import conventions as cv
from .. import model as limits
from ..model import Dwell, FrameData, Move, Pose, ProgramFile, ProgramReadError, SetOut, Step, ToolData, WaitIn, Where

_LINE = re.compile(r"^\s*(\d{1,6})?\s*:\s*(.*?)\s*;?\s*$")
_FIELD = re.compile(r"\b(X|Y|Z|W|P|R|J[1-6])\s*=\s*([-+]?\d+(?:\.\d*)?)\s*(mm|deg)\b")
_NUM = re.compile(r"^[-+]?\d+(?:\.\d*)?$")
_REG = r"R\[(\d{1,6})(?::[^\]]*)?\]"
_SET_R = re.compile(rf"{_REG}\s*=\s*(?:R\[(\d{{1,6}})(?::[^\]]*)?\]\s*([-+])\s*)?([-+]?\d{{1,9}})")
_JMP = re.compile(rf"(?:IF\s+{_REG}\s*(<=|>=|<>|<|>|=)\s*([-+]?\d{{1,9}})\s*,\s*)?JMP\s+LBL\[(\d{{1,6}})\]")


def _f(text: str, where: str) -> float:
    if not _NUM.match(text.strip()) or len(text.strip()) > 20:
        raise ProgramReadError(f"{where}: {text.strip()[:20]!r} is not a number")
    return float(text)


def _config(text: str, where: str) -> tuple[int, ...]:
    """``'N U T, 0, 0, 0'`` -> (flip N, elbow down, behind, turn, turn, turn) as 0/1 and integers."""
    try:
        c = cv.parse_fanuc_config(text)
    except ValueError as e:
        raise ProgramReadError(f"{where}: {e}") from None
    return (int(not c["flip"]), int(c["elbow_down"]), int(c["rear"]), *(int(t) for t in c["turns"]))


def read_ls(text: str, file: str = "PROG.LS") -> ProgramFile:
    """The steps the program runs (see the module docstring)."""
    lines = text.splitlines()

    def err(i: int, what: str) -> ProgramReadError:
        return ProgramReadError(f"{file}:{i}: {what}")

    k = next((j for j, s in enumerate(lines) if s.strip()), None)
    if k is None or not re.match(r"^/PROG\s+\S+", lines[k].strip()):
        raise err((k or 0) + 1, "a TP program starts with /PROG name")
    name = lines[k].split()[1]
    section = "attr"
    body: list[tuple[int, str]] = []  # (file line, instruction text)
    pos_text: list[tuple[int, str]] = []
    for i in range(k + 2, len(lines) + 1):
        s = lines[i - 1].strip()
        if not s:
            continue
        if s.startswith("/"):
            key = s.split()[0]
            if key in ("/ATTR", "/APPL"):
                section = "attr"
            elif key == "/MN":
                section = "mn"
            elif key == "/POS":
                section = "pos"
            elif key == "/END":
                section = "end"
            else:
                raise err(i, f"{key}: a section outside the subset olpsim reads")
            continue
        if section == "attr":
            continue
        if section == "end":
            raise err(i, "text after /END")
        if section == "pos":
            pos_text.append((i, s))
            continue
        m = _LINE.match(lines[i - 1])
        if not m:
            raise err(i, f"{s[:40]!r} is not a program line 'n: instruction ;'")
        if m.group(1) is None:  # a continuation of the line before (C P[a] : P[b] ...)
            if not body:
                raise err(i, "a continuation line without its instruction")
            j, prev = body[-1]
            body[-1] = (j, f"{prev} : {m.group(2)}")
            continue
        body.append((i, m.group(2)))
    if section != "end":
        raise err(len(lines), "/END missing")
    positions = _positions(pos_text, file)
    labels: dict[int, int] = {}
    for idx, (i, s) in enumerate(body):
        lm = re.fullmatch(r"LBL\[(\d{1,6})(?::[^\]]*)?\]", s)
        if lm:
            if int(lm.group(1)) in labels:
                raise err(i, f"LBL[{lm.group(1)}] twice")
            labels[int(lm.group(1))] = idx
    steps: list[Step] = []
    regs: dict[int, float] = {}
    tools: dict[str, None] = {}
    frames: dict[str, np.ndarray | None] = {}
    uframe: int | None = None
    utool: int | None = None
    pc, executed = 0, 0

    def target(ref: str, i: int) -> tuple[Pose | None, tuple[float, ...] | None, str]:
        m = re.fullmatch(r"P\[(\d{1,6})(?::[^\]]*)?\]", ref)
        if not m:
            raise err(i, f"{ref[:20]!r}: a position P[n] (position registers PR[n] are outside the subset)")
        n = int(m.group(1))
        if n not in positions:
            raise err(i, f"P[{n}] is not in /POS")
        uf, ut, pose, joints, where = positions[n]
        if uframe is not None and uf != uframe:
            raise err(i, f"P[{n}] was taught in UF {uf} (line {where}), the program runs UFRAME_NUM={uframe}")
        if utool is not None and ut != utool:
            raise err(i, f"P[{n}] was taught with UT {ut} (line {where}), the program runs UTOOL_NUM={utool}")
        tools[f"UT{ut}"] = None
        frame = "base" if uf == 0 else f"UF#{uf}"
        frames[frame] = np.eye(4) if uf == 0 else None
        return pose, joints, frame

    def speed(term: str, i: int, joint: bool) -> dict[str, Any]:
        parts = term.split()
        if len(parts) < 2:
            raise err(i, f"{term[:30]!r}: a speed and FINE")
        sp, zone, extra = parts[0], parts[1], parts[2:]
        if extra:
            raise err(i, f"{' '.join(extra)[:20]}: a motion option outside the subset olpsim reads")
        if zone != "FINE":
            raise err(i, f"{zone}: only FINE is read (CNT's rounding is a percentage the verification does not "
                         "model)")
        if joint:
            m = re.fullmatch(r"(\d{1,3})%", sp)
            if not m or not 1 <= int(m.group(1)) <= 100:
                raise err(i, f"{sp}: a joint speed is 1..100%")
            return {"joint_pct": float(m.group(1))}
        m = re.fullmatch(r"(\d{1,5}(?:\.\d*)?)mm/sec", sp)
        if not m or float(m.group(1)) <= 0:
            raise err(i, f"{sp}: a linear speed in mm/sec is what olpsim reads")
        return {"tcp": float(m.group(1)) / 1000.0}

    while pc < len(body):
        i, s = body[pc]
        pc += 1
        executed += 1
        if executed > 10 * limits.MAX_STEPS or len(steps) > limits.MAX_STEPS:
            raise err(i, "the program runs too long for the reader to unroll its jumps")
        if not s or s.startswith("!") or s.startswith("//") or s.startswith("LBL["):
            continue
        at = Where(file, i)
        m = re.fullmatch(r"(J|L)\s+(\S+)\s+(.+)", s)
        if m and not s.startswith("LBL"):
            pose, joints, frame = target(m.group(2), i)
            common = dict(tool=f"UT{utool if utool is not None else positions_tool(positions, m.group(2))}",
                          frame=frame, **speed(m.group(3), i, m.group(1) == "J"))
            if joints is not None:
                if m.group(1) != "J":
                    raise err(i, "L to joint values is outside the subset")
                steps.append(Move(at, "MoveAbsJ", joints=joints, check_config=False, **common))
            else:
                steps.append(Move(at, "MoveJ" if m.group(1) == "J" else "MoveL", target=pose, **common))
            continue
        m = re.fullmatch(r"C\s+(\S+)\s*:\s*(\S+)\s+(.+)", s)
        if m:
            via, _, frame_a = target(m.group(1), i)
            end, _, frame_b = target(m.group(2), i)
            if via is None or end is None or frame_a != frame_b:
                raise err(i, "C between Cartesian positions of one frame is what olpsim reads")
            steps.append(Move(at, "MoveC", target=end, via=via, frame=frame_a,
                              tool=f"UT{utool if utool is not None else positions_tool(positions, m.group(2))}",
                              **speed(m.group(3), i, False)))
            continue
        m = re.fullmatch(r"(UFRAME_NUM|UTOOL_NUM)\s*=\s*(\d{1,3})", s)
        if m:
            if m.group(1) == "UFRAME_NUM":
                uframe = int(m.group(2))
            else:
                utool = int(m.group(2))
            continue
        m = re.fullmatch(r"DO\[(\d{1,6})(?::[^\]]*)?\]\s*=\s*(ON|OFF)", s)
        if m:
            steps.append(SetOut(at, int(m.group(1)), m.group(2) == "ON"))
            continue
        m = re.fullmatch(r"WAIT\s+([\d.]+)\s*\(sec\)", s)
        if m:
            steps.append(Dwell(at, _f(m.group(1), str(at))))
            continue
        m = re.fullmatch(r"WAIT\s+DI\[(\d{1,6})(?::[^\]]*)?\]\s*=\s*(ON|OFF)", s)
        if m:
            steps.append(WaitIn(at, int(m.group(1)), m.group(2) == "ON"))
            continue
        m = _SET_R.fullmatch(s)
        if m:
            r, other, op, value = int(m.group(1)), m.group(2), m.group(3), float(m.group(4))
            if other is not None:
                if int(other) not in regs:
                    raise err(i, f"R[{other}] is not set in this program: its value is not known")
                value = regs[int(other)] + (value if op == "+" else -value)
            regs[r] = value
            continue
        m = _JMP.fullmatch(s)
        if m:
            go = True
            if m.group(1) is not None:
                r = int(m.group(1))
                if r not in regs:
                    raise err(i, f"R[{r}] is not set in this program: the jump cannot be evaluated")
                v, w = regs[r], float(m.group(3))
                go = {"<": v < w, "<=": v <= w, ">": v > w, ">=": v >= w, "=": v == w, "<>": v != w}[m.group(2)]
            if int(m.group(4)) not in labels:
                raise err(i, f"LBL[{m.group(4)}] is not in this program")
            if go:
                pc = labels[int(m.group(4))]
            continue
        if s == "END":
            break
        if s == "PAUSE" or s.startswith("MESSAGE["):  # the operator restarts; the pendant's display
            continue
        raise err(i, f"{s[:40]!r}: outside the TP subset olpsim reads")
    return ProgramFile(name, "ls", file, tuple(ToolData(t, number=int(t[2:])) for t in tools),
                       tuple(FrameData(k, T, number=int(k[3:]) if k.startswith("UF#") else None)
                             for k, T in frames.items()), tuple(steps))


def positions_tool(positions: dict, ref: str) -> int:
    m = re.fullmatch(r"P\[(\d{1,6})", ref.split(":")[0].rstrip("]"))
    return positions[int(m.group(1))][1] if m else 0


def _positions(text: list[tuple[int, str]], file: str) -> dict[int, tuple[int, int, Pose | None, tuple | None, int]]:
    """P[n] -> (UF, UT, pose or None, controller joints (rad) or None, line)."""
    out: dict[int, tuple[int, int, Pose | None, tuple | None, int]] = {}
    k = 0
    while k < len(text):
        i, s = text[k]
        m = re.fullmatch(r"P\[(\d{1,6})(?::[^\]]*)?\]\s*\{", s)
        if not m:
            raise ProgramReadError(f"{file}:{i}: {s[:40]!r}: expected P[n]{{")
        n = int(m.group(1))
        block: list[str] = []
        k += 1
        while k < len(text) and text[k][1] != "};":
            block.append(text[k][1])
            k += 1
        if k >= len(text):
            raise ProgramReadError(f"{file}:{i}: P[{n}] is not closed with }};")
        k += 1
        joined = " ".join(block)
        where = f"{file}:{i}"
        if "GP2" in joined:
            raise ProgramReadError(f"{where}: P[{n}] has a second motion group: outside the subset")
        if not joined.startswith("GP1:"):
            raise ProgramReadError(f"{where}: P[{n}] without GP1:")
        uf = re.search(r"UF\s*:\s*(\d{1,3})", joined)
        ut = re.search(r"UT\s*:\s*(\d{1,3})", joined)
        if not uf or not ut:
            raise ProgramReadError(f"{where}: P[{n}] without UF and UT")
        cfg = re.search(r"CONFIG\s*:\s*'([^']*)'", joined)
        fields = {a: _f(b, where) for a, b, _ in _FIELD.findall(joined)}
        if n in out:
            raise ProgramReadError(f"{where}: P[{n}] twice")
        if set("XYZWPR") <= set(fields):
            T = cv.pose_from_fanuc([fields["X"], fields["Y"], fields["Z"]], [fields["W"], fields["P"], fields["R"]])
            config = _config(cfg.group(1), where) if cfg else None
            out[n] = (int(uf.group(1)), int(ut.group(1)), Pose(T, config, f"P[{n}]", Where(file, i)), None, i)
        elif {f"J{j}" for j in range(1, 7)} <= set(fields):
            q = tuple(math.radians(fields[f"J{j}"]) for j in range(1, 7))
            out[n] = (int(uf.group(1)), int(ut.group(1)), None, q, i)
        else:
            raise ProgramReadError(f"{where}: P[{n}] has neither X..R nor J1..J6")
    return out
