"""Stage 1 of a placement study: every candidate against every target at once (batch IK).

The cell is planned once where the robot is drawn; its targets (every motion's flange pose, and
poses along each linear and circular move every :data:`PATH_STEP_M`) are fixed in {U}, as the
targets never move. For candidate mounting ``T_U_M`` a target's flange pose in the robot's URDF
base is ``T_M_F = inv(T_U_M) @ T_U_F``; all candidates times all targets go through the batch
closed-form solver (:func:`olpsim.ik.solve.solve_opw_batch_M`: every branch, every whole turn,
the joint limits) in chunks, and a solution counts when it keeps the cell's limit margin and
singularity thresholds (cell.toml ``[verify]``). Per candidate:

- ``reach``: the share of targets with a solution that counts (1.0: every target);
- ``margin_deg``: over the targets, the smallest of the best solution's margins (limit, wrist,
  elbow, in degrees);
- ``joint_time_s``: an estimate of the joint moves' time: from home, each target's solution
  chosen nearest the previous one in synchronised move time (as the IK stage chooses), at the
  program's joint speed. The verified cycle time of stage 2 replaces it for the ranking.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import spatial as sp
from ..errors import InputError

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec
    from ..scene.cell import Cell
    from .region import Candidate

#: Poses along a Cartesian move are checked at most this far apart (m).
PATH_STEP_M = 0.01
#: Candidate-target poses solved in one batch call (bounds the memory of a large study).
CHUNK_POSES = 40_000


@dataclass(frozen=True, eq=False)
class Targets:
    """The study's fixed poses: ``T_U_F`` (N, 4, 4); ``sequence`` the rows of the motions' own
    targets in execution order, ``joint`` (len(sequence),) True where that motion is a joint move;
    ``names`` the component of each row."""

    T_U_F: np.ndarray
    sequence: np.ndarray
    joint: np.ndarray
    names: tuple[str, ...]
    joint_speed: float  # share of the robot's maximum joint speed the program runs at
    home: np.ndarray  # rad, where the program starts


@dataclass(frozen=True, eq=False)
class Reach:
    """Stage 1's result per candidate (arrays of length C, in candidate order)."""

    reach: np.ndarray
    margin_deg: np.ndarray
    joint_time_s: np.ndarray
    missing: tuple[str, ...]  # per candidate: the first target without a solution ("" when none)
    seconds: float

    @property
    def full(self) -> np.ndarray:
        return self.reach >= 1.0


def study_targets(cell: Cell, spec: RobotSpec) -> Targets:
    """The fixed targets of ``cell``, planned where its robot is drawn (:func:`olpsim.pipeline.plan`)."""
    from .. import pipeline
    from ..ik.program import dense_poses, flange_pose
    from ..plan import ir

    program = pipeline.plan(cell, spec)
    T_U_R = np.asarray(cell.T_U_M) @ np.asarray(spec.T_M_R)
    poses: list[np.ndarray] = []
    names: list[str] = []
    seq: list[int] = []
    joint: list[bool] = []
    prev = None
    for m in ir.motions(program):
        if m.target is None:  # a move to joint values (home): no pose to reach
            prev = None
            continue
        T1 = flange_pose(program, m.target)
        if isinstance(m, (ir.MoveL, ir.MoveC)) and prev is not None:
            via = flange_pose(program, m.via) if isinstance(m, ir.MoveC) else None
            dense = dense_poses(prev, T1, via)
            every = max(1, int(round(PATH_STEP_M / 1e-3)))
            for T in dense[every:-1:every]:
                poses.append(T_U_R @ T)
                names.append(m.source)
        seq.append(len(poses))
        joint.append(isinstance(m, ir.MoveJ))
        poses.append(T_U_R @ T1)
        names.append(m.source)
        prev = T1
    if not poses:
        raise InputError(f"{cell.source}: the program has no target to place the robot for (no step_* or path_*)")
    return Targets(np.asarray(poses), np.asarray(seq, dtype=np.int64), np.asarray(joint), tuple(names),
                   float(cell.config.motion.joint_speed_pct) / 100.0, np.asarray(program.home, dtype=float))


def _thresholds(cell: Cell) -> tuple[float, float, float, float]:
    v = cell.config.verify
    return (np.radians(v.limit_margin_deg), np.radians(v.wrist_deg), np.radians(v.elbow_deg), v.shoulder_mm / 1000.0)


def reach(cell: Cell, spec: RobotSpec, cands: tuple[Candidate, ...], targets: Targets | None = None) -> Reach:
    """Stage 1 over every candidate (see the module docstring)."""
    import time

    from ..ik.solve import solve_opw_batch_M

    if not spec.closed_form:
        raise InputError(f"{spec.name}: olpsim place needs an arm with closed-form IK (OPW or UR) for its batch "
                         "stage; this robot is solved numerically only")
    t0 = time.perf_counter()
    tg = study_targets(cell, spec) if targets is None else targets
    lim_m, wrist_m, elbow_m, shoulder_m = _thresholds(cell)
    drawn = np.asarray(cell.T_U_M)
    N, C = len(tg.T_U_F), len(cands)
    per = max(1, CHUNK_POSES // N)
    reach_n = np.zeros(C)
    margin = np.zeros(C)
    jtime = np.zeros(C)
    first_missing = np.full(C, -1)
    home = tg.home
    vmax = np.asarray(spec.max_speed) * max(tg.joint_speed, 1e-9)
    for c0 in range(0, C, per):
        chunk = cands[c0:c0 + per]
        n = len(chunk)
        T_M_U = np.stack([sp.inv(c.T_U_M(drawn)) for c in chunk])  # (n, 4, 4)
        T = np.einsum("cij,njk->cnik", T_M_U, tg.T_U_F).reshape(-1, 4, 4)
        b = solve_opw_batch_M(spec, T)
        ok = b.limit_margin >= lim_m - 1e-12
        ok &= b.wrist >= wrist_m
        ok &= b.elbow >= elbow_m
        ok &= b.shoulder >= shoulder_m
        pose = b.pose[ok]
        q = b.joints[ok]
        score = np.minimum(np.minimum(b.limit_margin[ok], b.wrist[ok]), b.elbow[ok])
        has = np.bincount(pose, minlength=n * N).reshape(n, N) > 0
        flat = np.full(n * N, -np.inf)
        np.maximum.at(flat, pose, score)
        best = flat.reshape(n, N)
        reach_n[c0:c0 + n] = has.mean(axis=1)
        margin[c0:c0 + n] = np.where(has.all(axis=1), np.degrees(best.min(axis=1)), 0.0)
        miss = ~has
        first_missing[c0:c0 + n] = np.where(miss.any(axis=1), miss.argmax(axis=1), -1)
        # the greedy branch choice along the motions' own targets, every candidate at once
        cur = np.repeat(home[None], n, axis=0)
        total = np.zeros(n)
        cand_of, target_of = pose // N, pose % N
        for s, row in enumerate(tg.sequence):
            sel = np.nonzero(target_of == row)[0]
            if not len(sel):
                continue
            cc = cand_of[sel]
            t = (np.abs(q[sel] - cur[cc]) / vmax).max(axis=1)
            order = np.lexsort((t, cc))
            firsts = order[np.r_[True, cc[order][1:] != cc[order][:-1]]]
            if tg.joint[s]:
                total[cc[firsts]] += t[firsts]
            cur[cc[firsts]] = q[sel[firsts]]
        jtime[c0:c0 + n] = total
    missing = tuple(tg.names[i] if i >= 0 else "" for i in first_missing)
    return Reach(reach_n, margin, jtime, missing, time.perf_counter() - t0)
