"""A ``seam_*`` as a path of torch poses: the bisector of the two faces that meet along it (README.md,
"CAD naming rules"; docs/cad-step.md §7).

At every sample the reader's child found (:mod:`.occ_seams`), the two faces of the joint give the
torch: its axis (the TCP's +Z, flange -> tip) along ``-(n1 + n2)``, into the joint; its x axis along
the travel direction; then turned by cell.toml ``[process] work_angle_deg`` about the travel
direction and ``travel_angle_deg`` about the new y axis (positive: the tip leads, a push; negative:
a drag). A seam's curve is the TCP's path (not the flange's, as a path_*'s is) and it runs the way
its first edge is drawn. Stations are kept where the orientation changes; the plan interpolates
between them by arc length (SLERP) and refines fast turns by the seed's risk rule.

A ``surface_*`` is a curve lying on one face (a sketch projected on it: glue, sealant, deburring):
the tool's axis along the face's inward normal (``-n``), its x axis along the travel direction, the
TCP ``[process] standoff_mm`` back along the axis from the curve. Both are turned last by ``[process]
spin_deg`` about the tool's axis (the rotation the process leaves free: a wrist away from its
singularity).
"""

from __future__ import annotations

import numpy as np

from .. import spatial as sp
from ..errors import InputError
from .cell import CellPath, Orient
from .geometry import Segment, project, ro
from .tree import SeamContacts

#: Two stations whose orientations differ less than this (rad) are one.
SAME_TURN = 1e-7


def _mm(p) -> str:
    return "(" + ", ".join(f"{v * 1000:.3f}" for v in p) + ") mm"


def _along(segs: tuple[Segment, ...], p: np.ndarray) -> tuple[float, float, np.ndarray]:
    """``(distance, arc length, direction of travel)`` of the chain's point nearest to ``p``."""
    best = (np.inf, 0.0, np.zeros(3))
    s0 = 0.0
    for seg in segs:
        d, s = project(seg, p)
        if d < best[0]:
            pts = np.asarray(seg.points)
            k = int(np.argmin(np.linalg.norm(pts[:-1] + np.diff(pts, axis=0) / 2 - p, axis=1)))
            best = (d, s0 + s, pts[k + 1] - pts[k])
        s0 += seg.length
    return best


def _to_end(a, b, s_end: float, p_end) -> tuple:
    """A station at arc length ``s_end`` (the chain's end beyond ``a``), its orientation carried on from
    ``b`` through ``a`` by arc length (SLERP past ``a``)."""
    if abs(a[0] - b[0]) < 1e-12:
        return (s_end, 0.0, a[2], np.asarray(p_end))
    t = (s_end - b[0]) / (a[0] - b[0])
    q = sp.slerp(sp.matrix_to_quat(b[2]), sp.matrix_to_quat(a[2]), t)
    return (s_end, 0.0, sp.quat_to_matrix(q), np.asarray(p_end))


def torch_rotation(n1, n2, travel, work_deg: float, travel_deg: float, where: str, spin_deg: float = 0.0
                   ) -> np.ndarray:
    """``R_U_T`` of the torch on the bisector of outward normals ``n1``, ``n2``, travelling along ``travel``."""
    b = np.asarray(n1, float) + np.asarray(n2, float)
    if np.linalg.norm(b) < 1e-6:
        raise InputError(f"{where}: its two faces face opposite ways (no joint between them to weld)")
    z = -b / np.linalg.norm(b)
    x = np.asarray(travel, float) - (np.asarray(travel, float) @ z) * z
    if np.linalg.norm(x) < 1e-9:
        raise InputError(f"{where}: it runs along the bisector of its faces, not along the joint")
    x /= np.linalg.norm(x)
    R0 = np.column_stack([x, np.cross(z, x), z])
    return R0 @ sp.rot_x(np.radians(work_deg)) @ sp.rot_y(np.radians(travel_deg)) @ sp.rot_z(np.radians(spin_deg))


def _face_under(name: str, where: str, smp, owners: set[str]) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    keep = [k for k, o in enumerate(smp.owners) if o in owners]
    if len(keep) == 1:
        return smp.normals[keep[0]], smp.normals[keep[0]], (smp.owners[keep[0]],)
    got = ", ".join(smp.owners[k] for k in keep)
    if not keep:
        raise InputError(f"{where}: {name} lies on no face of the cell's solids at {_mm(smp.point)}; a surface "
                         "curve is drawn on a face (a sketch projected on it)")
    raise InputError(f"{where}: {name} lies on {len(keep)} faces at {_mm(smp.point)} ({got}): where two faces "
                     "meet, the curve is a seam_* (the tool on their bisector), not a surface_*")


def _faces_at(name: str, where: str, smp, owners: set[str]) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    keep = [k for k, o in enumerate(smp.owners) if o in owners]
    if len(keep) == 2:
        return smp.normals[keep[0]], smp.normals[keep[1]], (smp.owners[keep[0]], smp.owners[keep[1]])
    got = ", ".join(smp.owners[k] for k in keep) or "none"
    if len(keep) < 2:
        raise InputError(f"{where}: no two faces of the cell's solids meet along {name} at {_mm(smp.point)} "
                         f"(faces it lies on: {got}); a seam is drawn on the line where two faces meet")
    raise InputError(f"{where}: {len(keep)} faces meet along {name} at {_mm(smp.point)} ({got}); a seam lies "
                     "where exactly two faces meet")


def seam_path(name: str, number: int, ops: str, where: str, segs: tuple[Segment, ...], closed: bool,
              contacts: SeamContacts | None, owners: set[str], cfg, frame: str, kind: str = "seam") -> CellPath:
    """The seam (or surface, ``kind``) as a :class:`CellPath`, its tool poses as stations (``orients``)."""
    samples = contacts.samples if contacts is not None else ()
    if not samples:
        raise InputError(f"{where}: no faces of the cell's solids {'meet along' if kind == 'seam' else 'lie under'} "
                         f"{name} (it holds no edge the faces could be found on)")
    pr, T_T_F = cfg.process, sp.inv(np.asarray(cfg.tool.T_F_T))
    surface = kind == "surface"
    work, travel = (0.0, 0.0) if surface else (pr.work_angle_deg, pr.travel_angle_deg)
    standoff = pr.standoff_mm / 1000.0 if surface else 0.0
    found, touched = [], []
    for smp in samples:
        n1, n2, by = (_face_under if surface else _faces_at)(name, where, smp, owners)
        touched += [o for o in by if o not in touched]
        dist, s, along = _along(segs, np.asarray(smp.point))
        t = np.asarray(smp.tangent) * (1.0 if np.asarray(smp.tangent) @ along >= 0 else -1.0)
        R = torch_rotation(n1, n2, t, work, travel, f"{where}: {name}", pr.spin_deg)
        found.append((s, dist, R, np.asarray(smp.point)))
    found.sort(key=lambda f: f[0])
    L = float(sum(g.length for g in segs))
    if len(found) > 1:  # the ends: the orientation carried on from the two samples beside each (SLERP)
        found = [_to_end(found[0], found[1], 0.0, segs[0].start), *found,
                 _to_end(found[-1], found[-2], L, segs[-1].end)]
    keep = []
    for i, f in enumerate(found):  # a station where the orientation changes, and at both ends
        prev = found[i - 1][2] if i else None
        nxt = found[i + 1][2] if i + 1 < len(found) else None
        if prev is None or nxt is None or any(sp.angle_between(f[2], o) > SAME_TURN for o in (prev, nxt)):
            keep.append(f)
    stations = []
    for s, dist, R, p in keep:
        T_U_T = ro(sp.pose(R, np.asarray(p) - standoff * R[:, 2]))
        stations.append(Orient(f"{name}@{s * 1000:.1f}mm", where, ro(T_U_T @ T_T_F), T_U_T, float(s), float(dist)))
    return CellPath(name, number, ops, where, segs, closed, tuple(stations), frame, kind=kind,
                    faces=tuple(touched), standoff=standoff)
