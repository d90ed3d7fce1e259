"""Stage 2 of a placement study: one candidate fully verified, in a worker that keeps the cell.

A worker (a local process or a Ray actor, :mod:`.engine`) is made once from the cell's files
(:class:`Worker`: the STEP file's and cell.toml's bytes, so a worker on another machine of a
cluster needs no shared disk): it imports the stack, reads the cell and builds the robot's
models once. A task is then one candidate: the cell with its ``robot_base`` (and the pedestal in
it) moved to the candidate's mounting (:func:`moved_cell`; the targets never move), planned,
solved and verified by :func:`olpsim.pipeline.check` with the cell's own settings (the MuJoCo
replay as cell.toml says). The answer is plain data (:func:`summary`), the same on either engine.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec
    from ..scene.cell import Cell
    from ..verify.report import Report


def moved_cell(cell: Cell, T_U_M: np.ndarray) -> Cell:
    """``cell`` with the robot standing at ``T_U_M``: the robot_base and its pedestal moved rigidly."""
    from ..scene.cell import Body, RobotBase

    base = cell.robot_base
    assert base is not None  # the study refuses a cell without one (olpsim.place.run)
    T = np.array(T_U_M, dtype=float)  # a copy: it is made read-only below
    D = T @ np.linalg.inv(np.asarray(base.T_U_M, dtype=float))  # old {U} placement -> new
    ped = tuple(Body(b.name, b.instance_path, D @ np.asarray(b.T_U_X), b.mesh.transformed(D), b.frame)
                for b in base.pedestal)
    T.flags.writeable = False
    return replace(cell, robot_base=RobotBase(base.instance_path, T, ped))


def limit_margin_deg(report: Report, spec: RobotSpec) -> float | None:
    """The smallest distance (deg) of any joint from its limit over the verified trajectory."""
    traj = report.trajectory
    if traj is None or not traj.n:
        return None
    q = np.asarray(traj.q)
    lo, hi = np.asarray(spec.lower), np.asarray(spec.upper)
    return float(np.degrees(min((q - lo).min(), (hi - q).min())))


def _num(x: float | None, nd: int = 3) -> float | None:
    return None if x is None or not math.isfinite(x) else round(float(x), nd)


def summary(index: int, report: Report, spec: RobotSpec, seconds: float) -> dict:
    """A candidate's verification as plain data (picklable, JSON-ready)."""
    from ..findings import line

    return {"index": index, "verified": bool(report.ok), "cycle_time_s": _num(report.cycle_time_s),
            "clearance_mm": _num(report.minimum_clearance_mm, 2), "limit_margin_deg": _num(limit_margin_deg(report,
                                                                                                           spec), 2),
            "findings": [f"{f.kind.value}: {line(f)}" for f in report.findings],
            "kinds": sorted({f.kind.value for f in report.findings}), "seconds": round(seconds, 3)}


def warm() -> None:
    """Import every stage's libraries now (pinocchio, coal, trimesh, scipy, MuJoCo): the first task
    then costs a verification, as every other one does, not 3-5 s of imports."""
    import trimesh  # noqa: F401
    from scipy.interpolate import BSpline  # noqa: F401

    from .. import plan  # noqa: F401
    from ..robot import pin_model  # noqa: F401
    from ..verify import replay, run  # noqa: F401


class Worker:
    """The stack imported and the cell loaded: :meth:`verify` runs one candidate."""

    def __init__(self, name: str, step: bytes, toml: bytes | None, robot: str | None, replay: bool | None):
        import os
        import tempfile

        from .. import pipeline
        from ..robot import robot_for
        from ..robot.pin_model import Kinematics

        warm()
        self._dir = tempfile.TemporaryDirectory(prefix="olpsim-place-")
        folder = os.path.join(self._dir.name, name)
        os.mkdir(folder)
        with open(os.path.join(folder, "cell.step"), "wb") as f:
            f.write(step)
        if toml is not None:
            with open(os.path.join(folder, "cell.toml"), "wb") as f:
                f.write(toml)
        self.cell = pipeline.read(folder, robot)
        self.spec = robot_for(self.cell.config)
        self.kin = Kinematics(self.spec)
        self.replay = replay
        self.drawn = np.asarray(self.cell.T_U_M)

    def verify(self, index: int, T_U_M: list) -> dict:
        from .. import pipeline

        t0 = time.perf_counter()
        report = pipeline.check(moved_cell(self.cell, np.asarray(T_U_M, dtype=float)), self.spec,
                                replay=self.replay, kin=self.kin)
        return summary(index, report, self.spec, time.perf_counter() - t0)

    def ping(self) -> bool:
        return True
