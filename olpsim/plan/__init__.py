"""From cell to motion program: the robot-independent IR and its builder (:func:`build_program`).

``olpsim.plan(cell, spec=None)`` is :func:`olpsim.pipeline.plan` (the builder with the zones the
controller can state); this package's names are ``olpsim.plan``'s attributes (:mod:`olpsim`).
"""

from __future__ import annotations

from .build import build_program
from .ir import Comment, Loop, MoveC, MoveJ, MoveL, Program, SetDO, Speed, Target, Wait, WaitDI, Zone, flatten, motions

__all__ = ["build_program", "Program", "MoveJ", "MoveL", "MoveC", "SetDO", "WaitDI", "Wait", "Comment",
           "Loop", "Speed", "Zone", "Target", "flatten", "motions"]
