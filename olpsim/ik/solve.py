"""Every inverse-kinematics solution of a flange pose, with branch bits and margins.

Poses are given as ``T_R_F`` (the flange in the vendor base frame R: what a pendant or
a controller program shows); :func:`T_M_F_from_T_R_F` gives the URDF-base pose the
kinematics work in. OPW arms (:mod:`olpsim.ik.opw`) and Universal Robots arms with UR's DH
table (:mod:`olpsim.ik.ur`) are solved in closed form through :mod:`olpsim.ik.closed`, all
eight branches, then every whole-turn duplicate of joints with more than a turn of
travel, then the joint-limit filter. Arms without either (the URDF-only UR5) use
Pinocchio damped least squares from several seeds (:mod:`olpsim.ik.dls`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec

from . import closed
from .opw import turn_offsets
from .types import Branch, IkSolution, Margins, OpwBatch, T_M_F_from_T_R_F, T_R_F_from_T_M_F

__all__ = ["LIMIT_EPS", "Branch", "IkSolution", "Margins", "OpwBatch", "T_M_F_from_T_R_F", "T_R_F_from_T_M_F",
           "solve", "solve_opw_batch", "solve_opw_batch_M"]

#: Joint values this far (rad) outside a limit are taken as on it (IK round-off).
LIMIT_EPS = 1e-10


def _freeze(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False  # fresh arrays only: nobody else holds their base
    return a


_TURNS: dict[tuple, tuple[np.ndarray, list]] = {}


def _turns(spec: RobotSpec):
    key = (spec.name, tuple(spec.lower), tuple(spec.upper))
    if key not in _TURNS:
        turns = turn_offsets(spec.lower, spec.upper)  # (m, 6)
        per_joint = [np.unique(turns[:, j]) for j in range(6)]
        index = [np.searchsorted(per_joint[j], turns[:, j]) for j in range(6)]
        _TURNS[key] = (turns, [(j, per_joint[j], index[j]) for j in range(6)])
    return _TURNS[key]


def solve_opw_batch_M(spec: RobotSpec, T_M_F: np.ndarray, *, threads: int = 1) -> OpwBatch:
    """All in-limit solutions of flange poses ``T_M_F`` (N, 4, 4) of an OPW robot.

    ``threads`` > 1 splits a large batch over worker threads (numpy releases the GIL in
    its loops); the result is identical to the single-threaded one.
    """
    if not spec.closed_form:
        raise ValueError(f"{spec.name} has no closed-form (OPW or UR) kinematics; use olpsim.ik.dls")
    T = np.asarray(T_M_F, dtype=float).reshape(-1, 4, 4)
    if threads > 1 and T.shape[0] >= 2000:
        return _threaded(spec, T, threads)
    return _solve_chunk(spec, T)


def _threaded(spec: RobotSpec, T: np.ndarray, threads: int) -> OpwBatch:
    from concurrent.futures import ThreadPoolExecutor

    parts = np.array_split(T, threads)
    with ThreadPoolExecutor(threads) as ex:
        res = list(ex.map(lambda P: _solve_chunk(spec, P), parts))
    offsets = np.cumsum([0] + [len(P) for P in parts])
    counts = np.concatenate([r.counts for r in res])
    start = np.zeros(T.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=start[1:])

    def cat(name):
        return _freeze(np.concatenate([getattr(r, name) for r in res]))

    return OpwBatch(
        # offsets[k]: the first pose of part k; its last entry (the total) starts no part
        joints=cat("joints"),
        pose=_freeze(np.concatenate([r.pose + o for r, o in zip(res, offsets[:-1], strict=True)])),
        start=_freeze(start), slot=cat("slot"), rear=cat("rear"), elbow_down=cat("elbow_down"),
        axis5_negative=cat("axis5_negative"), limit_margin=cat("limit_margin"), wrist=cat("wrist"),
        elbow=cat("elbow"), shoulder=cat("shoulder"), n_branches=cat("n_branches"),
    )


def _solve_chunk(spec: RobotSpec, T: np.ndarray) -> OpwBatch:
    n = T.shape[0]
    q8, exists = closed.branches(spec, T)  # (n, 8, 6), (n, 8): OPW or UR

    turns, per_joint = _turns(spec)
    lo, hi = np.asarray(spec.lower), np.asarray(spec.upper)
    # validity of every (pose, branch, turn combination), joint by joint, without
    # building the (n, 8, m, 6) array of candidates
    valid = np.broadcast_to(exists[:, :, None], (n, 8, turns.shape[0]))
    for j, ks, idx in per_joint:
        v = q8[:, :, j, None] + (2 * np.pi) * ks  # (n, 8, len(ks)); NaN compares False
        ok = (v >= lo[j] - LIMIT_EPS) & (v <= hi[j] + LIMIT_EPS)
        valid = valid & (ok if len(ks) == turns.shape[0] and np.array_equal(idx, np.arange(len(ks)))
                         else ok[:, :, idx])
    if spec.coupled:  # the controller's J3 = j3 - f*j2 has its own range (docs/fanuc-ls.md §2)
        f = spec.j23_factor
        c3 = (q8[:, :, 2, None] + (2 * np.pi) * turns[:, 2]) - f * (q8[:, :, 1, None] + (2 * np.pi) * turns[:, 1])
        clo, chi = float(spec.controller_lower[2]), float(spec.controller_upper[2])
        valid = valid & (c3 >= clo - LIMIT_EPS) & (c3 <= chi + LIMIT_EPS)
    ni, si, mi = np.nonzero(valid)
    # gather joint by joint (contiguous rows), add the turns, clip, limit margin
    Q = np.take(np.ascontiguousarray(q8.reshape(-1, 6).T), ni * 8 + si, axis=1)  # (6, S)
    lim = np.full(Q.shape[1], np.inf)
    for j, ks, _ in per_joint:
        x = Q[j]
        if len(ks) > 1 or ks[0] != 0:
            x += (2 * np.pi) * np.take(turns[:, j], mi)
        np.clip(x, lo[j], hi[j], out=x)
        np.minimum(lim, x - lo[j], out=lim)
        np.minimum(lim, hi[j] - x, out=lim)
    if spec.coupled:
        c3 = Q[2] - spec.j23_factor * Q[1]
        np.minimum(lim, c3 - float(spec.controller_lower[2]), out=lim)
        np.minimum(lim, float(spec.controller_upper[2]) - c3, out=lim)
    q = Q.T.copy()
    if spec.ur is not None:
        # a UR's bits and margins are 2 pi-periodic in every joint but the sign of q5: taken on the
        # eight branches and gathered (a pose has up to 8 * 64 duplicates inside +-360 deg)
        s8 = closed.sides(spec, np.where(exists[..., None], q8, 0.0))
        r = ni * 8 + si
        sides = dataclasses.replace(
            s8, rear=s8.rear.reshape(-1)[r], elbow_down=s8.elbow_down.reshape(-1)[r], axis5_negative=q[:, 4] < 0.0,
            wrist=s8.wrist.reshape(-1)[r], elbow=s8.elbow.reshape(-1)[r], shoulder=s8.shoulder.reshape(-1)[r])
    else:
        sides = closed.sides(spec, q)
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(ni, minlength=n), out=start[1:])
    return OpwBatch(
        joints=_freeze(q), pose=_freeze(ni), start=_freeze(start), slot=_freeze(si),
        rear=_freeze(sides.rear), elbow_down=_freeze(sides.elbow_down),
        axis5_negative=_freeze(sides.axis5_negative), limit_margin=_freeze(lim),
        wrist=_freeze(sides.wrist), elbow=_freeze(sides.elbow), shoulder=_freeze(sides.shoulder),
        n_branches=_freeze(exists.sum(-1)),
    )


def solve_opw_batch(spec: RobotSpec, T_R_F: np.ndarray, *, threads: int = 1) -> OpwBatch:
    """All in-limit solutions of flange poses ``T_R_F`` (N, 4, 4) in the vendor base frame."""
    return solve_opw_batch_M(spec, T_M_F_from_T_R_F(spec, T_R_F), threads=threads)


def solve(spec: RobotSpec, T_R_F: np.ndarray, *, kin=None, **dls_options) -> tuple[IkSolution, ...]:
    """Every solution inside the joint limits of one flange pose ``T_R_F`` (4x4, vendor base).

    OPW and UR robots: the complete closed-form set. Others: distinct converged solutions of
    damped least squares from several seeds (:func:`olpsim.ik.dls.solve_dls`), which may
    miss branches; ``kin`` is an optional :class:`olpsim.robot.pin_model.Kinematics`.
    """
    T_R_F = np.asarray(T_R_F, dtype=float)
    if T_R_F.shape != (4, 4):
        raise ValueError(f"solve takes one 4x4 pose, got shape {T_R_F.shape}")
    if spec.opw is not None:
        return _solve_one(spec, T_M_F_from_T_R_F(spec, T_R_F))
    if spec.ur is not None:  # the batch path on one pose (UR: no scalar copy of the equations)
        return _solve_chunk(spec, T_M_F_from_T_R_F(spec, T_R_F)[None]).solutions(0)
    from .dls import solve_dls

    return solve_dls(spec, T_R_F, kin=kin, **dls_options)


# --- one pose: the same equations in scalar Python (numpy's per-call overhead dominates a
# single pose); tests check it against the batch path on thousands of poses.

_TWO_PI = 2.0 * math.pi


def _wrap1(x: float) -> float:
    return x - _TWO_PI * round(x / _TWO_PI)


def _branches_one(p, T: np.ndarray) -> list[tuple[int, list[float]]]:
    """(slot, robot joints in [-pi, pi]) of the existing branches of one pose T_M_F."""
    from .opw import REACH_EPS, WRIST_SINGULAR_EPS

    (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz) = T[:3].tolist()
    cx, cy, cz = px - p.c4 * r02, py - p.c4 * r12, pz - p.c4 * r22
    nx2 = cx * cx + cy * cy - p.b * p.b
    if nx2 < 0.0:
        if nx2 <= -REACH_EPS:
            return []
        nx2 = 0.0
    nx = math.sqrt(nx2)
    k = math.hypot(p.a2, p.c3)
    psi3 = math.atan2(p.a2, p.c3)
    base = math.atan2(cy, cx)
    off, sg = p.offsets, p.signs
    out = []
    for sh, x1 in ((0, nx), (1, -nx)):
        t1 = base - math.atan2(p.b, x1)
        dx, dz = x1 - p.a1, cz - p.c1
        cphi = (dx * dx + dz * dz - p.c2 * p.c2 - k * k) / (2.0 * p.c2 * k)
        if not abs(cphi) <= 1.0 + REACH_EPS:
            continue
        phi0 = math.acos(min(1.0, max(-1.0, cphi)))
        s1, c1 = math.sin(t1), math.cos(t1)
        a2d = math.atan2(dx, dz)
        for el, phi in ((0, phi0), (1, -phi0)):
            t2 = a2d - math.atan2(k * math.sin(phi), p.c2 + k * math.cos(phi))
            t3 = phi - psi3
            s23, c23 = math.sin(t2 + t3), math.cos(t2 + t3)
            e0 = (c1 * c23, s1 * c23, -s23)
            e2 = (c1 * s23, s1 * s23, c23)
            q02 = e0[0] * r02 + e0[1] * r12 + e0[2] * r22
            q12 = -s1 * r02 + c1 * r12
            q22 = e2[0] * r02 + e2[1] * r12 + e2[2] * r22
            sin5 = math.hypot(q02, q12)
            if sin5 < WRIST_SINGULAR_EPS:
                t5 = 0.0 if q22 >= 0.0 else math.pi
                t4 = 0.0
                t6 = math.atan2(-s1 * r00 + c1 * r10, -s1 * r01 + c1 * r11)
            else:
                t5 = math.atan2(sin5, q22)
                t4 = math.atan2(q12, q02)
                q20 = e2[0] * r00 + e2[1] * r10 + e2[2] * r20
                q21 = e2[0] * r01 + e2[1] * r11 + e2[2] * r21
                t6 = math.atan2(q21, -q20)
            for w, d4, s5, d6 in ((0, 0.0, 1.0, 0.0), (1, math.pi, -1.0, math.pi)):
                th = (t1, t2, t3, t4 + d4, s5 * t5, t6 + d6)
                out.append((4 * w + 2 * sh + el, [_wrap1((th[j] + off[j]) * sg[j]) for j in range(6)]))
    out.sort(key=lambda x: x[0])
    return out


def _solve_one(spec: RobotSpec, T_M_F: np.ndarray) -> tuple[IkSolution, ...]:
    import itertools

    p = spec.opw
    assert p is not None  # solve() calls this for OPW arms only
    lo, hi = spec.lower.tolist(), spec.upper.tolist()
    _, per_joint = _turns(spec)
    ks = [[_TWO_PI * k for k in pj[1].tolist()] for pj in per_joint]
    kk = math.hypot(p.a2, p.c3)
    psi3 = math.atan2(p.a2, p.c3)
    out = []
    for slot, q in _branches_one(p, np.asarray(T_M_F, dtype=float)):
        options = []
        for j in range(6):
            vals = [min(hi[j], max(lo[j], q[j] + d)) for d in ks[j]
                    if lo[j] - LIMIT_EPS <= q[j] + d <= hi[j] + LIMIT_EPS]
            if not vals:
                break
            options.append(vals)
        else:
            # branch geometry, as olpsim.ik.config.arm_sides (scalar)
            t2 = q[1] * p.signs[1] - p.offsets[1]
            phi = _wrap1(q[2] * p.signs[2] - p.offsets[2] + psi3)
            t5 = abs(_wrap1(q[4] * p.signs[4] - p.offsets[4]))
            along = p.a1 + p.c2 * math.sin(t2) + kk * math.sin(t2 + phi)
            across = kk * math.sin(phi)
            elbow = min(abs(phi), math.pi - abs(phi))
            wrist = min(t5, math.pi - t5)
            for combo in itertools.product(*options):
                lim = min(min(v - a, b - v) for v, a, b in zip(combo, lo, hi, strict=True))
                if spec.coupled:
                    c3 = combo[2] - spec.j23_factor * combo[1]
                    lim = min(lim, c3 - float(spec.controller_lower[2]), float(spec.controller_upper[2]) - c3)
                    if lim < -LIMIT_EPS:
                        continue
                out.append(IkSolution(
                    joints=np.array(combo),
                    branch=Branch(along < 0.0, across < 0.0, combo[4] < 0.0),
                    margins=Margins(limit=lim, wrist=wrist, elbow=elbow, shoulder=abs(along)),
                    slot=slot,
                ))
    return tuple(out)
