"""When a ``///RCONF`` does not single out one joint solution, and the report's note that says where.

The manual's fields o, p, q ("R >= 180", "T >= 180", "S >= 180"; NX100 manual
HW0481924, "Manipulator Types") cannot tell T in (-360, -180) from T + 360 in
(0, 180): both give 0. So a Cartesian position can have two in-limit solutions
with one RCONF, a whole turn of an axis apart, and which one the controller
takes is not documented. Not a failure (the verified solution is one of them),
but the report names the positions so that they can be checked on the pendant,
or the axis limits narrowed.

The other solutions of a pose differ from the verified one in l (a wrist flip
turns R by 180 deg, and l splits R into half turns), in m (the other elbow) or
in n (the other shoulder); only whole-turn duplicates can share its RCONF, and
they are joint arithmetic: :func:`whole_turns` needs no inverse kinematics.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from typing import TYPE_CHECKING, Protocol

import numpy as np

from ...findings import Note

if TYPE_CHECKING:
    from ...ik.program import Branch, SolvedProgram
    from ...robot.spec import RobotSpec

#: Joint values this far (rad) outside a limit are taken as on it (the IK stage's round-off).
LIMIT_EPS = 1e-10
_TWO_PI = 2.0 * np.pi


class Solution(Protocol):
    """What a joint solution needs here (an ``olpsim.ik.solve.IkSolution`` has it); read-only, as
    the frozen solutions and motions are."""

    @property
    def joints(self) -> np.ndarray: ...

    @property
    def branch(self) -> Branch | None: ...


def rconf(joints: np.ndarray, branch: Branch | None) -> tuple[int, ...] | None:
    """RCONF ``l..q`` of joints (rad) on a branch, the one encoding the INFORM post writes and
    matches (:meth:`.post.InformPost.config_of`; :func:`olpsim.conventions.motoman_rconf`); None
    without branch bits."""
    from ... import conventions as cv

    if branch is None:
        return None
    return tuple(int(v) for v in cv.motoman_rconf(np.asarray(joints, dtype=float), branch.rear, branch.elbow_down))


def rconf_twin(spec: RobotSpec, sol: Solution, others: Iterable[Solution]) -> Solution | None:
    """Another in-limit solution of the same pose (among ``others``) with the same RCONF as ``sol``,
    or None (the manual's literal "T >= 180" does not separate T in (-360, -180) from T + 360)."""
    mine = rconf(sol.joints, sol.branch)
    return next((o for o in others if o is not sol and not np.allclose(o.joints, sol.joints)
                 and rconf(o.joints, o.branch) == mine), None)


def rconf_ambiguous(spec: RobotSpec, sol: Solution, others: Iterable[Solution]) -> bool:
    """True if :func:`rconf_twin` finds another solution with ``sol``'s RCONF."""
    return rconf_twin(spec, sol, others) is not None


def whole_turns(spec: RobotSpec, q: np.ndarray) -> list[np.ndarray]:
    """Every other joint vector ``q + 2 pi k`` (an integer k per joint) inside the joint limits: the
    solutions of q's pose in q's branch. Values per joint ascending, combinations in lexicographic
    order (the order of the IK stage's whole-turn duplicates)."""
    q = np.asarray(q, dtype=float)
    lo, hi = np.asarray(spec.lower, dtype=float), np.asarray(spec.upper, dtype=float)
    per_joint = []
    for j in range(q.shape[0]):
        k0 = int(np.ceil((lo[j] - LIMIT_EPS - q[j]) / _TWO_PI))
        k1 = int(np.floor((hi[j] + LIMIT_EPS - q[j]) / _TWO_PI))
        per_joint.append([(k, min(hi[j], max(lo[j], q[j] + _TWO_PI * k))) for k in range(k0, k1 + 1)])
    out = []
    for combo in itertools.product(*per_joint):
        if any(k for k, _ in combo):
            out.append(np.array([v for _, v in combo]))
    return out


def ambiguity_notes(solved: SolvedProgram, spec: RobotSpec) -> list[Note]:
    """The report's note naming the Cartesian positions (targets, circle points and the plan's home
    moves, which INFORM writes as Cartesian positions) whose RCONF also fits another in-limit
    solution. A move to joint values a read job states as such (``///PULSE``, labelled other than
    "home") states no RCONF: no note for it."""
    hits = []
    for m in solved.motions:
        if m.instruction.target is None and m.instruction.label != "home":
            continue
        for q, branch, what in ((m.joints, m.branch, ""), (m.via_joints, m.via_branch, " (circle point)")):
            if q is None or branch is None:
                continue
            q = np.asarray(q, dtype=float)
            mine = rconf(q, branch)
            twin = next((t for t in whole_turns(spec, q) if rconf(t, branch) == mine), None)
            if twin is not None:
                axis = int(np.argmax(np.abs(twin - q)))
                hits.append(f"{m.name}{what}: axis {axis + 1} at {np.degrees(q[axis]):.1f} deg or "
                            f"{np.degrees(twin[axis]):.1f} deg")
    if not hits:
        return []
    note = (f"RCONF does not single out the verified solution at {len(hits)} position(s): another in-limit "
            f"solution has the same RCONF (first: {hits[0]}); the controller's choice between them is not "
            "documented: check it on the pendant, or narrow that axis's limits in robot.toml")
    return [Note("controller", note)]
