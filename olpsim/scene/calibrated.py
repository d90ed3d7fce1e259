"""The cell as built: cell.toml ``[calibration]``'s measured poses applied to the drawn cell.

The one place a calibration acts (docs/calibration.md): every later stage, and every post (RAPID
wobj, INFORM user frame, KRL $BASE, LS UFRAME), reads the moved cell and does not know.

- ``[calibration.cell]`` is ``T_R_U``, the cell origin in the robot base {R}: the robot is moved in
  {U} to where it really stands, ``T_U_R = inv(T_R_U)``, so ``T_U_M = T_U_R @ inv(T_M_R)``; its
  pedestal moves with it; the rest of the cell stays as drawn.
- ``[calibration.<frame>]`` is ``T_R_B``, the frame in {R}: the frame is moved to
  ``T_U_B' = T_U_R @ T_R_B`` (with the robot's placement above), and everything the frame holds
  (its marker, steps, paths with their orient models, parts, obstacles, risk zones) moves with it by
  ``D = T_U_B' @ inv(T_U_B)``: their poses in the frame are the drawn ones.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .. import spatial as sp
from ..errors import InputError
from .calib_config import CELL_KEY
from .cell import Body, Calibrated, Cell, CellPath, Frame, Orient, RobotBase, Step
from .geometry import Segment, ro


def _pts(D: np.ndarray, p: np.ndarray) -> np.ndarray:
    return ro(sp.transform_points(D, np.asarray(p, dtype=float).reshape(-1, 3)).reshape(np.shape(p)))


def _segment(D: np.ndarray, g: Segment) -> Segment:
    arc = spline = None
    if g.arc is not None:
        arc = replace(g.arc, center=_pts(D, g.arc.center), normal=ro(D[:3, :3] @ g.arc.normal),
                      mid=_pts(D, g.arc.mid))
    if g.spline is not None:
        spline = replace(g.spline, poles=_pts(D, g.spline.poles))
    return Segment(g.kind, _pts(D, g.start), _pts(D, g.end), g.length, _pts(D, g.points), arc, spline)


def _body(D: np.ndarray, b: Body) -> Body:
    return Body(b.name, b.instance_path, ro(D @ b.T_U_X), b.mesh.transformed(D), b.frame)


def _step(D: np.ndarray, s: Step) -> Step:
    return replace(s, T_U_F=ro(D @ s.T_U_F), T_U_T=ro(D @ s.T_U_T))


def _path(D: np.ndarray, p: CellPath) -> CellPath:
    orients = tuple(Orient(o.name, o.instance_path, ro(D @ o.T_U_F), ro(D @ o.T_U_T), o.s, o.distance)
                    for o in p.orients)
    return CellPath(p.name, p.number, p.ops, p.instance_path, tuple(_segment(D, g) for g in p.segments),
                    p.closed, orients, p.frame, p.kind, p.faces, p.standoff)


def _move_held(cell: Cell, name: str, D: np.ndarray) -> Cell:
    """Everything frame ``name`` holds moved by ``D`` (a motion in {U})."""
    def held(x) -> bool:
        return x.frame == name

    return replace(
        cell,
        steps=tuple(_step(D, s) if held(s) else s for s in cell.steps),
        vias=tuple(replace(v, T_U_F=ro(D @ v.T_U_F), T_U_T=ro(D @ v.T_U_T)) if held(v) else v for v in cell.vias),
        paths=tuple(_path(D, p) if held(p) else p for p in cell.paths),
        parts=tuple(_body(D, b) if held(b) else b for b in cell.parts),
        risk_zones=tuple(_body(D, b) if held(b) else b for b in cell.risk_zones),
        obstacles=tuple(_body(D, b) if held(b) else b for b in cell.obstacles),
    )


def calibrated(cell: Cell) -> Cell:
    """``cell`` with its measured poses applied (itself when cell.toml measured none)."""
    cal = cell.config.calibration
    if not cal.measured:
        return cell
    from ..robot import load_robot

    T_M_R = np.asarray(load_robot(cell.config.robot).T_M_R)
    T_U_R_cad = np.asarray(cell.T_U_M) @ T_M_R
    T_R_U_cad = sp.inv(T_U_R_cad)
    frames = {f.name.lower(): f for f in cell.frames}
    for m in cal.measured:
        if m.name.lower() != CELL_KEY and m.name.lower() not in frames:
            have = ", ".join(f.name for f in cell.frames) or "none"
            raise InputError(f"{m.key}: {m.name!r} is not a frame of the cell (frames: {have}; "
                             f"[calibration.{CELL_KEY}] is the cell's placement)")
        if m.robot and m.robot != cell.config.robot:
            raise InputError(f"{m.key}: robot = {m.robot!r}: measured in that robot's base, but the cell's robot is "
                             f"{cell.config.robot} (cell.toml robot or --robot): a pose in one robot's base frame "
                             f"does not place another; calibrate again with {cell.config.robot}")
    done: list[Calibrated] = []
    T_U_R = T_U_R_cad
    whole = cal.get(CELL_KEY)
    if whole is not None:
        T_U_R = sp.inv(np.asarray(whole.T_R_X))
        T_U_M = T_U_R @ sp.inv(T_M_R)
        D = T_U_M @ sp.inv(np.asarray(cell.T_U_M))
        rb = cell.robot_base
        pedestal = tuple(_body(D, b) for b in rb.pedestal) if rb else ()
        base = RobotBase(rb.instance_path if rb else "", ro(T_U_M), pedestal)
        cell = replace(cell, robot_base=base)
        done.append(Calibrated(CELL_KEY, ro(T_R_U_cad), ro(whole.T_R_X), whole.points, whole.rms_mm, whole.date))
    new_frames = []
    for f in cell.frames:
        fm = cal.get(f.name)
        if fm is None:
            new_frames.append(f)
            continue
        T_U_B = T_U_R @ np.asarray(fm.T_R_X)
        D = T_U_B @ sp.inv(np.asarray(f.T_U_B))
        new_frames.append(Frame(f.name, f.instance_path, ro(T_U_B), f.marker.transformed(D)))
        cell = _move_held(cell, f.name, D)
        done.append(Calibrated(f.name, ro(T_R_U_cad @ f.T_U_B), ro(fm.T_R_X), fm.points, fm.rms_mm, fm.date))
    return replace(cell, frames=tuple(new_frames), calibrated=tuple(done))
