"""5-axis CAM output as a path of the cell: ``olpsim import-cl FILE --cell CELL`` (docs/cl.md).

Two forms are read, in millimetres, in a frame of the cell:

- **APT CL data**: ``GOTO / x, y, z[, i, j, k]`` (the tool axis ``(i, j, k)``, from the tip towards the
  spindle; without it the last one, at first ``(0, 0, 1)``); ``PARTNO``, ``UNITS / MM``, ``MULTAX``,
  ``FEDRAT``, ``RAPID``, ``CUTTER``, ``LOADTL``, ``SPINDL``, ``COOLNT``, ``FINI``, ``END`` and ``$$``
  comments are accepted and carry no motion.
- **G-code**: ``G0``/``G1`` (modal) with ``X Y Z`` and the tool axis as ``I J K`` (a vector, as a
  CAM's "vector output" writes it) or as ``A B C`` (degrees: the axis ``Rz(C) Ry(B) Rx(A) (0, 0, 1)``, a
  head whose rotations turn the tool itself); ``G2``/``G3`` arcs in the XY plane with ``I J`` centre
  offsets (the tool axis held), as chords within :data:`ARC_CHORD`; ``G17 G21 G40 G49 G54 G80 G90
  G94``, ``F``, ``S``, ``T``, ``M`` words of spindle, coolant, tool change and program end, ``N`` numbers
  and ``( )``/``;`` comments carry no motion; moves before ``X``, ``Y`` and ``Z`` are all known start
  from wherever the machine is and are left out, as is a pose repeated. ``G20`` (inches), ``G91``
  (incremental), ``G18``/``G19`` and any other word are refused.

Anything else is bad input naming the line (exit 2). The tool's z (flange -> tip) is ``-(i, j, k)``;
the free rotation about it is chosen for continuity: the first point's x axis is the frame's X
projected onto the plane across the tool (its Y when X lies along the tool), every later one the
previous x carried over onto the new plane (parallel transport), so the tool never spins more than its
axis turns. What is left, one turn of the whole path about the tool's axis, ``import-cl`` chooses
by reach and joint margins (docs/cl.md §2).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import spatial as sp
from ..errors import InputError
from .cell import CellPath, Orient
from .geometry import Segment, ro

_APT_IGNORED = {"PARTNO", "UNITS", "MULTAX", "FEDRAT", "RAPID", "CUTTER", "LOADTL", "SPINDL", "COOLNT", "FINI",
                "END", "TLAXIS", "INTOL", "OUTTOL", "CLPRNT", "REMARK", "PPRINT", "SELCTL", "TLON", "NOPS"}
_G_IGNORED = {17, 21, 40, 49, 54, 80, 90, 94}
#: An arc (G2/G3) becomes chords within this of it (m).
ARC_CHORD = 1e-5
_M_IGNORED = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 30}
_WORD = re.compile(r"([A-Z])\s*([-+]?(?:\d+\.?\d*|\.\d+))")


@dataclass(frozen=True, eq=False)
class ClData:
    """Tool positions (n, 3) in metres and tool axes (n, 3), tip -> spindle, in the CL's frame;
    ``lines``: the line of the file each came from."""

    points: np.ndarray
    axes: np.ndarray
    lines: tuple[int, ...]


def _unit(v, where: str) -> np.ndarray:
    v = np.asarray(v, float)
    n = float(np.linalg.norm(v))
    if not np.all(np.isfinite(v)) or n < 1e-9:
        raise InputError(f"{where}: the tool axis {tuple(v)} is no direction")
    return v / n


def _apt(lines, name: str) -> list[tuple[np.ndarray, np.ndarray, int]]:
    out, axis = [], np.array([0.0, 0.0, 1.0])
    for k, raw in enumerate(lines, 1):
        s = raw.split("$$", 1)[0].strip()
        if not s:
            continue
        where = f"{name}:{k}"
        word = s.split("/", 1)[0].strip().upper()
        if word == "GOTO":
            try:
                v = [float(x) for x in s.split("/", 1)[1].split(",")]
            except (IndexError, ValueError):
                raise InputError(f"{where}: {s[:60]!r}: GOTO / x, y, z[, i, j, k] takes numbers") from None
            if len(v) not in (3, 6):
                raise InputError(f"{where}: {s[:60]!r}: GOTO takes 3 or 6 numbers, not {len(v)}")
            if len(v) == 6:
                axis = _unit(v[3:], where)
            out.append((np.array(v[:3]) / 1000.0, axis, k))
        elif word == "UNITS" and "MM" not in s.upper():
            raise InputError(f"{where}: {s[:60]!r}: only UNITS / MM is read")
        elif word not in _APT_IGNORED:
            raise InputError(f"{where}: {s[:60]!r}: {word} is not a word olpsim reads (docs/cl.md)")
    return out


def _arc(start: np.ndarray, end: np.ndarray, ij: tuple[float, float], cw: bool, where: str) -> list[np.ndarray]:
    """The points after ``start`` of an arc in the XY plane (G17) about ``start + (i, j)``, to ``end``
    (a full circle when they coincide), Z linear along it, as chords within :data:`ARC_CHORD`."""
    c = start[:2] + np.asarray(ij) / 1000.0
    r0, r1 = float(np.linalg.norm(start[:2] - c)), float(np.linalg.norm(end[:2] - c))
    if r0 < 1e-7 or abs(r0 - r1) > 1e-5:
        raise InputError(f"{where}: the arc's start and end are not on one circle about its centre "
                         f"({r0 * 1000:.4f} and {r1 * 1000:.4f} mm from it)")
    a0 = math.atan2(start[1] - c[1], start[0] - c[0])
    a1 = math.atan2(end[1] - c[1], end[0] - c[0])
    sweep = (a1 - a0) % (2 * math.pi)
    sweep = -((2 * math.pi - sweep) % (2 * math.pi)) if cw else sweep
    if abs(sweep) < 1e-9:
        sweep = -2 * math.pi if cw else 2 * math.pi
    step = 2 * math.acos(max(-1.0, 1 - ARC_CHORD / r0))
    n = max(1, int(math.ceil(abs(sweep) / step)))
    out = []
    for k in range(1, n + 1):
        t = k / n
        a = a0 + sweep * t
        out.append(np.array([c[0] + r0 * math.cos(a), c[1] + r0 * math.sin(a), start[2] + t * (end[2] - start[2])]))
    out[-1] = np.asarray(end, float)
    return out


def _gcode(lines, name: str) -> list[tuple[np.ndarray, np.ndarray, int]]:
    out: list[tuple[np.ndarray, np.ndarray, int]] = []
    axis, moving, mode = np.array([0.0, 0.0, 1.0]), False, 1
    pos: list[float | None] = [None, None, None]
    for k, raw in enumerate(lines, 1):
        s = re.sub(r"\([^)]*\)", " ", raw.split(";", 1)[0]).strip().upper()
        if not s or s == "%":
            continue
        where = f"{name}:{k}"
        rest = _WORD.sub(" ", s).strip()
        if rest:
            raise InputError(f"{where}: {raw.strip()[:60]!r}: {rest.split()[0]!r} is not a G-code word olpsim reads")
        words = [(w, float(v)) for w, v in _WORD.findall(s)]
        vec, abc, moved = {}, {}, False
        for w, v in words:
            if w == "G":
                if v in (0, 1, 2, 3):
                    moving, mode = True, int(v)
                elif int(v) != v or int(v) not in _G_IGNORED:
                    raise InputError(f"{where}: G{v:g} is not read (G0/G1 moves in millimetres, absolute: "
                                     "docs/cl.md)")
            elif w in "XYZ":
                pos["XYZ".index(w)] = v
                moved = True
            elif w in "IJK":
                vec[w] = v
            elif w in "ABC":
                abc[w] = v
            elif w == "M" and (int(v) != v or int(v) not in _M_IGNORED):
                raise InputError(f"{where}: M{v:g} is not read (docs/cl.md)")
            elif w not in "NFSTM":
                raise InputError(f"{where}: the word {w}{v:g} is not read (docs/cl.md)")
        if mode in (2, 3) and (moved or vec):
            if "K" in vec or abc:
                raise InputError(f"{where}: an arc is read in the XY plane (G17) with I J, the tool axis held")
            if not out or any(p is None for p in pos):
                raise InputError(f"{where}: an arc before any position")
            start = out[-1][0]
            end = np.array([p if p is not None else 0.0 for p in pos], float) / 1000.0
            out += [(p, axis, k) for p in _arc(start, end, (vec.get("I", 0.0), vec.get("J", 0.0)), mode == 2, where)]
            continue
        if vec and abc:
            raise InputError(f"{where}: the tool axis given twice (I J K and A B C)")
        if vec:
            axis = _unit([vec.get("I", 0.0), vec.get("J", 0.0), vec.get("K", 0.0)], where)
        elif abc:
            a, b, c = (math.radians(abc.get(w, 0.0)) for w in "ABC")
            axis = sp.rot_z(c) @ sp.rot_y(b) @ sp.rot_x(a) @ np.array([0.0, 0.0, 1.0])
        if moved or vec or abc:
            if not moving:
                raise InputError(f"{where}: a position before any G0/G1")
            if any(p is None for p in pos):
                continue  # from where the machine happens to be: no position of the cell's yet
            out.append((np.array(pos, float) / 1000.0, axis, k))
    return out


def read_cl(path) -> ClData:
    """The tool positions and axes of a CL file (APT when a line starts with GOTO, else G-code)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="ascii")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (UnicodeDecodeError, OSError) as e:
        raise InputError(f"{path}: not a readable CL file ({type(e).__name__})") from None
    lines = text.splitlines()
    apt = any(ln.strip().upper().startswith("GOTO") for ln in lines)
    found: list[tuple[np.ndarray, np.ndarray, int]] = []
    for p, a, k in (_apt if apt else _gcode)(lines, str(path)):
        if found and np.linalg.norm(p - found[-1][0]) < 1e-9 and np.linalg.norm(a - found[-1][1]) < 1e-12:
            continue  # the same pose again: no motion
        found.append((p, a, k))
    if len(found) < 2:
        raise InputError(f"{path}: holds {len(found)} tool position(s); a path needs at least 2")
    return ClData(ro([p for p, _, _ in found]), ro([a for _, a, _ in found]), tuple(k for _, _, k in found))


def _transport(x_prev: np.ndarray, z: np.ndarray) -> np.ndarray:
    x = x_prev - (x_prev @ z) * z
    return x / np.linalg.norm(x)


def cl_path(cl: ClData, T_U_B: np.ndarray, frame: str, number: int, name: str, T_F_T: np.ndarray,
            spin: float = 0.0) -> CellPath:
    """The CL as path ``number`` (kind "cl"): line segments through the tool positions (the TCP's path),
    a station per position (the tool's z along ``-axis``, x by continuity, every station turned by
    ``spin`` (rad) about its z: the one choice left)."""
    T_U_B = np.asarray(T_U_B, float)
    pts = T_U_B[:3, :3] @ np.asarray(cl.points).T
    pts = pts.T + T_U_B[:3, 3]
    zs = -(np.asarray(cl.axes) @ T_U_B[:3, :3].T)
    segs, s, stations = [], 0.0, []
    x = T_U_B[:3, 0] if abs(T_U_B[:3, 0] @ zs[0]) < 0.99 else T_U_B[:3, 1]
    T_T_F = sp.inv(np.asarray(T_F_T))
    for k, (p, z) in enumerate(zip(pts, zs, strict=True)):
        if k:
            d = float(np.linalg.norm(p - pts[k - 1]))
            if d < 1e-9:
                raise InputError(f"{name}: line {cl.lines[k]} repeats the position of line {cl.lines[k - 1]}")
            segs.append(Segment("line", pts[k - 1], p, d, np.array([pts[k - 1], p])))
            s += d
        x = _transport(x, z) if abs(x @ z) < 1 - 1e-9 else _transport(np.cross(z, x + 1e-3), z)
        R = np.column_stack([x, np.cross(z, x), z]) @ sp.rot_z(spin)
        T_U_T = ro(sp.pose(R, p))
        stations.append(Orient(f"{name}:{cl.lines[k]}", name, ro(T_U_T @ T_T_F), T_U_T, s, 0.0))
    return CellPath(f"cl_{number}", number, "", name, tuple(segs), False, tuple(stations), frame, kind="cl")
