"""What the URScript post states of a motion: ``a=``/``v=`` and the TCP target in the Base frame.

The post (:mod:`.post`) writes these numbers and states them to the read-back
(:meth:`~.post.UrScriptPost.statement`), rounded as written; the reasons are in
docs/urscript.md §4. ``movej``'s ``v`` is the speed of the leading axis (the one that travels
farthest): written as the leading axis's speed in verify's timing of the same move, so the
controller's synchronised move is the verified one (where a loop's first move starts from two
places, the slower of the two).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...plan import ir
from ...verify.trajectory import ACCEL_RATE
from ..base import CodegenError, fmt_g

if TYPE_CHECKING:
    from ...ik.program import SolvedMotion, SolvedProgram
    from ...robot.spec import RobotSpec

DECIMALS_SPEED = 6


def num(x: float) -> str:
    return fmt_g(x, DECIMALS_SPEED)


def predecessors(solved: SolvedProgram) -> dict[int, list[np.ndarray]]:
    """motion number -> the joints the arm holds when that motion starts, in any cycle: the previous
    motion's verified joints, and for the first motion of a repeated loop's body also the body's last
    (cycle 2 onwards). Home, the program's first motion, has none."""
    joints = {m.number: m.joints for m in solved.motions if m.joints is not None}
    out: dict[int, list[np.ndarray]] = {}

    def walk(instructions, prev):
        for ins in instructions:
            if isinstance(ins, ir.Loop):
                after = walk(ins.body, prev)
                if ins.count > 1 and after is not None:
                    walk(ins.body, after)
                prev = after
            elif isinstance(ins, ir.MOTIONS) and ins.n in joints:
                if prev is not None:
                    seen = out.setdefault(ins.n, [])
                    if not any(np.allclose(prev, q, atol=1e-12, rtol=0.0) for q in seen):
                        seen.append(np.asarray(prev))
                prev = joints[ins.n]
        return prev

    walk(solved.program.instructions, None)
    return out


def lead_speed(spec: RobotSpec, pct: float, q_from: np.ndarray | None, q_to: np.ndarray) -> float:
    """The leading axis's speed (rad/s) of verify's synchronised joint move from ``q_from`` to ``q_to``
    (olpsim.verify.trajectory: every axis at ``pct`` % of its maximum, the slowest in time sets the
    time, all on one profile): ``pct * min_j(vmax_j |dq_lead| / |dq_j|)``. The slowest axis's maximum
    when the move has no length or no start."""
    vmax = np.asarray(spec.max_speed, dtype=float)
    p = float(pct) / 100.0
    if q_from is None:
        return p * float(vmax.min())
    dq = np.abs(np.asarray(q_to, dtype=float) - np.asarray(q_from, dtype=float))
    lead = float(dq.max())
    moving = dq > 1e-12
    if lead <= 1e-12:
        return p * float(vmax.min())
    return p * float((vmax[moving] * lead / dq[moving]).min())


def _av(v: float) -> tuple[float, float]:
    """(a, v) as written: a = 5 v, both rounded to :data:`DECIMALS_SPEED`."""
    return float(num(ACCEL_RATE * v)), float(num(v))


def joint_speed(spec: RobotSpec, m: SolvedMotion, starts: list[np.ndarray] | None = None) -> tuple[float, float]:
    """(a, v) of a movej as written: the leading axis's speed verify timed from each joint vector
    the move can start from (``starts``, :func:`predecessors`), the smallest of them; a = 5 v."""
    pct = float(m.instruction.speed.joint_pct)
    froms: list[np.ndarray | None] = list(starts) if starts else [None]
    return _av(min(lead_speed(spec, pct, q0, np.asarray(m.joints)) for q0 in froms))


def tcp_speed(m: SolvedMotion) -> tuple[float, float]:
    """(a, v) of a movel/movec as written: the TCP speed verify timed, a = 5 v."""
    sp_ = m.instruction.speed
    if m.path_length < 1e-6:
        if m.path_angle > 1e-9:
            raise CodegenError(f"{m.name}: a linear move that only turns the tool: URScript's v is a TCP "
                               "speed and olpsim does not model how the controller times it")
        v = float(sp_.tcp)
    else:
        v = m.path_length / max(m.path_length / sp_.tcp, m.path_angle / sp_.orientation)
    return _av(v)


def tcp_in_base(program: ir.Program, target: ir.Target) -> np.ndarray:
    """``T_R_T``: the target composed with its calibration frame (targets are written in Base)."""
    return program.frame(target.frame) @ target.T_B_T
