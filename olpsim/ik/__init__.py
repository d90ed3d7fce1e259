"""Inverse kinematics: analytic OPW and UR branches and Pinocchio damped least squares.

Public API (poses ``T_R_F``: flange in the vendor base frame, metres and radians):

* :func:`solve` -- every in-limit solution of one pose; :func:`solve_opw_batch` for N poses.
* :class:`IkSolution`, :class:`Branch`, :class:`Margins`, :class:`OpwBatch` (:mod:`olpsim.ik.types`).
* :func:`choose`, :func:`select_sequence`, :func:`continue_along`; their findings are
  :class:`olpsim.findings.Finding` (also ``olpsim.ik.Finding``).
* :mod:`olpsim.ik.ur` -- Universal Robots closed form; :mod:`olpsim.ik.closed` -- the seam OPW and
  UR share (branches, branch geometry).
* :mod:`olpsim.ik.dls` -- damped least squares (imports Pinocchio).
"""

from ..findings import Finding
from .config import ArmSides, arm_sides, elbow_boundary_q3
from .opw import OpwParams, fk, ik_branches, wrist_centre
from .select import (
                     Continuation,
                     Selection,
                     branch_of,
                     choose,
                     configuration_pin,
                     continue_along,
                     move_time,
                     no_solution_finding,
                     select_sequence,
)
from .solve import solve, solve_opw_batch, solve_opw_batch_M
from .types import Branch, IkSolution, Margins, OpwBatch, T_M_F_from_T_R_F, T_R_F_from_T_M_F

__all__ = [
    "ArmSides", "Branch", "Continuation", "Finding", "IkSolution", "Margins", "OpwBatch", "OpwParams",
    "Selection", "T_M_F_from_T_R_F", "T_R_F_from_T_M_F", "arm_sides", "branch_of", "choose",
    "configuration_pin",
    "continue_along", "elbow_boundary_q3", "fk", "ik_branches", "move_time", "no_solution_finding",
    "select_sequence", "solve", "solve_opw_batch", "solve_opw_batch_M",
    "wrist_centre",
]
