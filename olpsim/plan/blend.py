"""Zones (blends) as the controller will run them: the radius of every corner, decided once.

A motion with a zone other than fine does not stop at its target: the controller leaves
the programmed path when the TCP comes within the zone radius of the target and joins
the next motion the same distance after it (ABB ``zonedata`` ``pzone_tcp``; Motoman
``PL``; docs/blending.md). This module fixes, for every such corner, the radius that
verification models and that the post-processor writes:

- a corner exists only between two motions that follow each other directly; a zone
  before an I/O instruction, a wait, the end of a loop's body or the end of the program
  is made fine (the controller would run the instruction inside the corner, which
  olpsim does not model);
- the radius is clipped to half of the shorter neighbouring motion (TCP path length:
  the line, the arc, or for a joint move the straight distance between its end
  points), as controllers reduce a zone that overlaps the next one (RAPID reference,
  ``zonedata``: a zone larger than half the distance to the neighbouring point is
  reduced);
- a :class:`ZoneModel` (the post-processor's: what its controller can state) rounds the
  radius *down* to the largest level that fits, so what is written never blends wider
  than what was verified (a radius below the smallest level is fine), and says whether
  a motion may blend into a circular move.

Every clipped or rounded corner is reported in the program's notes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from .. import spatial as sp
from ..findings import Note
from . import ir

#: A corner whose radius comes out below this (m) is fine: nothing to blend.
MIN_RADIUS = 1e-4


@dataclass(frozen=True)
class ZoneModel:
    """What a controller can state of a zone: ``levels`` the radii (m, ascending) it can
    express (None: any radius), ``into_arcs`` whether a motion may blend into a circular
    move, ``why`` what the notes say when a zone has to be rounded (e.g. where the levels
    come from), ``out_of_arcs`` whether a circular move may blend into the next."""

    levels: tuple[float, ...] | None = None
    into_arcs: bool = True
    why: str = ""
    #: whether a circular move may blend into the next motion (URScript: no, docs/urscript.md)
    out_of_arcs: bool = True


def _circle_length(p0: np.ndarray, via: np.ndarray, p1: np.ndarray) -> float:
    circ = sp.circle_through(p0, via, p1)
    if circ is None:
        return float(np.linalg.norm(p1 - p0))
    c, _, sweep = circ
    return float(np.linalg.norm(p0 - c) * sweep)


def tcp_length(ins, T_prev: np.ndarray, frames_U: dict | None = None) -> float:
    """TCP path length (m) of a motion from the TCP pose ``T_prev`` (in {U} when ``frames_U``, the
    frames' ``T_U_B`` by name, is given; else in the motion's frame)."""
    if isinstance(ins, ir.MoveJ) and ins.target is None:
        return np.inf  # a joint target: its TCP path is not known here (only ends of programs)
    p0, p1 = np.asarray(T_prev)[:3, 3], in_U(ins.target, frames_U)[:3, 3]
    if isinstance(ins, ir.MoveC):
        return _circle_length(p0, in_U(ins.via, frames_U)[:3, 3], p1)
    return float(np.linalg.norm(p1 - p0))


def in_U(target: ir.Target, frames_U: dict | None) -> np.ndarray:
    """A target's pose in {U} (``frames_U``: ``T_U_B`` by frame name; None: the target's own frame)."""
    T = np.asarray(target.T_B_T)
    return T if frames_U is None else np.asarray(frames_U[target.frame]) @ T


def _round_down(r: float, levels: Sequence[float] | None) -> float:
    if levels is None:
        return r
    fits = [v for v in levels if v <= r + 1e-12]
    return max(fits) if fits else 0.0


def apply_zones(seq: Sequence, start_T: np.ndarray, home_T: np.ndarray | None = None,
                model: ZoneModel | None = None, frames_U: dict | None = None) -> tuple[list, list[Note]]:
    """The instructions ``seq`` (no loops inside) with every zone replaced by the radius the
    controller will run, and notes naming the corners whose zone was clipped or rounded.

    ``start_T``: the TCP pose before the first instruction; ``home_T``: the TCP pose of
    joint-valued moves (home), for the lengths next to them; both in {U} when ``frames_U`` (the
    frames' ``T_U_B`` by name) is given, else in the targets' one frame.
    The last motion of ``seq`` stops: pass a loop's body alone, so that its last motion
    (followed by the next cycle's first) is fine.
    """
    model = model or ZoneModel()
    levels = model.levels
    seq = list(seq)
    out = list(seq)
    T_prev = np.asarray(start_T, dtype=float)
    lengths: dict[int, float] = {}
    for i, ins in enumerate(seq):
        if isinstance(ins, ir.MOTIONS):
            if isinstance(ins, ir.MoveJ) and ins.target is None:
                T_to = home_T if home_T is not None else T_prev
                lengths[i] = float(np.linalg.norm(np.asarray(T_to)[:3, 3] - T_prev[:3, 3]))
            else:
                assert ins.target is not None  # only a MoveJ to joint values has none
                lengths[i] = tcp_length(ins, T_prev, frames_U)
                T_to = in_U(ins.target, frames_U)
            T_prev = np.asarray(T_to, dtype=float)
    clipped: list[str] = []
    rounded: list[str] = []
    made_fine: list[str] = []
    for i, ins in enumerate(seq):
        if not isinstance(ins, ir.MOTIONS) or ins.zone.fine:
            continue
        j = i + 1
        while j < len(seq) and isinstance(seq[j], ir.Comment):
            j += 1
        nxt = seq[j] if j < len(seq) else None
        where = f"{ins.source} ({type(ins).__name__}{', ' + ins.label if ins.label else ''})"
        if nxt is None or not isinstance(nxt, ir.MOTIONS) or (isinstance(nxt, ir.MoveC) and not model.into_arcs) \
                or (isinstance(ins, ir.MoveC) and not model.out_of_arcs):
            made_fine.append(where)
            out[i] = replace(ins, zone=ir.FINE)
            continue
        asked = float(ins.zone.radius)
        half = 0.5 * min(lengths[i], lengths[j])
        r = min(asked, half)
        q = _round_down(r, levels)
        if levels is not None and q < r - 1e-12:  # the controller cannot state it: what it can, or fine
            rounded.append(f"{where}: {_mm(asked)} -> {_mm(q)} mm")
        elif half < asked - 1e-9:  # not a clip: two risk points 2 mm apart give 0.999999.. mm
            clipped.append(f"{where}: {_mm(asked)} -> {_mm(half)} mm")
        r = q
        out[i] = replace(ins, zone=ir.FINE if r < MIN_RADIUS else ir.Zone(False, r))
    notes = []
    for what, items in (("clipped to half of the shorter neighbouring move", clipped),
                        ("rounded down to a zone the controller can express" + (f" ({model.why})" if model.why else ""),
                         rounded),
                        ("made fine (the next instruction is not a motion" + ("" if model.into_arcs else
                                                                               ", or a circular move")
                         + ("" if model.out_of_arcs else "; or the motion itself is a circular move") + ")",
                         made_fine)):
        if items:
            more = f" (and {len(items) - 3} more)" if len(items) > 3 else ""
            notes.append(Note("zone_changed", f"zone {what} at {len(items)} corner(s): {'; '.join(items[:3])}{more}"))
    return out, notes


def _mm(r: float) -> str:
    """A radius (m) in mm, with the digits that tell a clipped zone from the one asked for."""
    mm = r * 1000.0
    return f"{mm:.1f}" if mm >= 10.0 else f"{mm:.3f}"


def _tangents(ins, T_prev_U: np.ndarray, frames_U: dict | None) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions of travel of a linear or circular move at its start and at its end ({U})."""
    p0, p1 = np.asarray(T_prev_U)[:3, 3], in_U(ins.target, frames_U)[:3, 3]
    if isinstance(ins, ir.MoveC):
        circ = sp.circle_through(p0, in_U(ins.via, frames_U)[:3, 3], p1)
        if circ is not None:
            c, n, _ = circ
            t0, t1 = np.cross(n, p0 - c), np.cross(n, p1 - c)
            return t0 / np.linalg.norm(t0), t1 / np.linalg.norm(t1)
    d = p1 - p0
    d = d / max(float(np.linalg.norm(d)), 1e-15)
    return d, d


def _tidy(r: float) -> float:
    """A radius rounded down to a short decimal (0.01 mm below 1 mm, 0.1 mm below 10 mm, else 1 mm),
    so a path declares few zones; never larger than ``r``."""
    mm = r * 1000.0
    step = 0.01 if mm < 1.0 else 0.1 if mm < 10.0 else 1.0
    return float(np.floor(mm / step + 1e-9) * step) / 1000.0


def _leg(ins, T_prev_U: np.ndarray, frames_U: dict | None, r: float, at_end: bool, n: int = 16) -> np.ndarray:
    """Points (n+1, 3) of a linear or circular move within arc length ``r`` of its end (``at_end``) or
    of its start, ordered from the corner point outwards."""
    p0, p1 = np.asarray(T_prev_U)[:3, 3], in_U(ins.target, frames_U)[:3, 3]
    s = np.linspace(0.0, r, n + 1)
    if isinstance(ins, ir.MoveC):
        circ = sp.circle_through(p0, in_U(ins.via, frames_U)[:3, 3], p1)
        if circ is not None:
            c, axis, sweep = circ
            R = float(np.linalg.norm(p0 - c))
            start, sign = (p1, -1.0) if at_end else (p0, 1.0)
            K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            ang = sign * np.minimum(s / R, sweep)
            return np.array([c + (np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K) @ (start - c) for a in ang])
    d = p1 - p0
    L = max(float(np.linalg.norm(d)), 1e-15)
    u = d / L
    s = np.minimum(s, L)
    return (p1 - s[:, None] * u) if at_end else (p0 + s[:, None] * u)


def _corner_cut(leg_in: np.ndarray, leg_out: np.ndarray) -> float:
    """How far the modelled corner (the quadratic Bezier from the entry to the exit point with the
    corner point as control) comes from the two legs' own curves, m."""
    a, c, b = leg_in[-1], leg_in[0], leg_out[-1]
    u = np.linspace(0.0, 1.0, 33)[:, None]
    B = (1 - u) ** 2 * a + 2 * u * (1 - u) * c + u**2 * b
    legs = np.concatenate([leg_in[::-1], leg_out[1:]])
    seg_a, seg_b = legs[:-1], legs[1:]
    d = seg_b - seg_a
    L2 = np.maximum(np.einsum("ij,ij->i", d, d), 1e-30)
    t = np.clip(np.einsum("kij,ij->ki", B[:, None, :] - seg_a[None], d) / L2, 0.0, 1.0)
    near = seg_a[None] + t[..., None] * d[None]
    return float(np.linalg.norm(near - B[:, None, :], axis=2).min(axis=1).max())


def path_zones(moves: Sequence, start_U: np.ndarray, tol: float, frames_U: dict | None = None) -> list:
    """The linear and circular ``moves`` of one path (in order, from the TCP pose ``start_U``) with
    a zone at every inner point, the last stopping: the largest radius whose modelled corner (the
    quadratic Bezier of :mod:`olpsim.ik.blend`) stays within half of ``tol`` of the two legs' own
    curves near the point (lines and arcs, which lie within the tolerance of the CAD curve): first
    from the turn at the point (the apex is ``r sin(theta/2) / 2`` from it), then shrunk while the
    legs' curvature takes the corner farther (a line joining an arc at a tangent turns by 0 at the
    point and still bends within the zone). :func:`apply_zones` then clips it to half of the
    shorter neighbouring move and to what the controller can state; verification measures the
    path's deviation from the curve."""
    out = list(moves)
    T_prev = np.asarray(start_U, dtype=float)
    ends, starts, befores = [], [], []
    for ins in out:
        t0, t1 = _tangents(ins, T_prev, frames_U)
        starts.append(t0)
        ends.append(t1)
        befores.append(T_prev)
        T_prev = in_U(ins.target, frames_U)
    lengths = [tcp_length(ins, b, frames_U) for ins, b in zip(out, befores, strict=True)]
    for k in range(len(out) - 1):
        cos = float(np.clip(np.dot(ends[k], starts[k + 1]), -1.0, 1.0))
        s = np.sin(0.5 * np.arccos(cos))
        r = np.inf if s < 1e-12 else tol / s  # 0.5 * r * s <= tol / 2
        r = min(r, 1.0, 0.5 * lengths[k], 0.5 * lengths[k + 1])
        while r >= MIN_RADIUS:
            cut = _corner_cut(_leg(out[k], befores[k], frames_U, r, True),
                              _leg(out[k + 1], befores[k + 1], frames_U, r, False))
            if cut <= 0.5 * tol:
                break
            r *= 0.7
        r = _tidy(r)
        out[k] = replace(out[k], zone=ir.Zone(False, r) if r >= MIN_RADIUS else ir.FINE)
    if out:
        out[-1] = replace(out[-1], zone=ir.FINE)
    return out
