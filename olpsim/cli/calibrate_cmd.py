"""``olpsim calibrate frame|tool``: fit the cell as built from readings of the real robot.

- ``calibrate frame CELL --points FILE [--frame NAME] [--write] [--json]``: a frame (or, without
  --frame, the cell's placement relative to the robot) from points touched with the TCP;
- ``calibrate tool ROBOT --joints FILE [--json] [--write CELL]``: the TCP from joint sets touching one point.

docs/calibration.md gives the file formats, the methods, the outlier rule and what --write stores.
"""

from __future__ import annotations

from ..errors import InputError
from ._out import num, print_json


def register(sub) -> None:
    p = sub.add_parser("calibrate", help="fit a frame, the cell's placement or the TCP from readings of the real robot")
    cs = p.add_subparsers(dest="what", metavar="WHAT", parser_class=type(p))
    cs.required = True
    f = cs.add_parser("frame", help="a frame (or the cell's placement) from points touched on the real cell")
    f.add_argument("cell", help="a .step/.stp file or a directory holding cell.step")
    f.add_argument("--points", required=True, metavar="FILE",
                   help="CSV name,cad_x,cad_y,cad_z,robot_x,robot_y,robot_z (mm; CAD {U} and robot base)")
    f.add_argument("--frame", default=None, metavar="NAME",
                   help="the frame_* to fit; without it, the whole cell's placement relative to the robot")
    f.add_argument("--write", action="store_true", help="store the measured pose in cell.toml [calibration.<frame>]")
    f.add_argument("--json", action="store_true", help="print one JSON object")
    f.set_defaults(func=run_frame)
    t = cs.add_parser("tool", help="the TCP from joint sets touching one fixed point")
    t.add_argument("robot", help="robot name (olpsim robots lists them)")
    t.add_argument("--joints", required=True, metavar="FILE",
                   help="CSV j1..jN: joint degrees as the pendant shows them, four or more orientations")
    t.add_argument("--write", default=None, metavar="CELL", help="store the TCP in CELL's cell.toml [tool] xyz_mm")
    t.add_argument("--json", action="store_true", help="print {xyz_mm, pivot_mm, residuals_mm, rms_mm}")
    t.set_defaults(func=run_tool)


def _cad_cell(cell_arg):
    """The cell as drawn (no measured pose applied) and its settings as read."""
    from dataclasses import replace

    from ..scene import config_path, load_config, read_cell, resolve_cell

    step, _ = resolve_cell(cell_arg)
    cfg = load_config(config_path(step))
    cad = replace(cfg, calibration=replace(cfg.calibration, measured=()))
    return step, cfg, read_cell(step, cad)


def run_frame(args) -> int:
    import numpy as np

    from .. import conventions as cv
    from .. import spatial as sp
    from ..calibrate.fit import deviation, fit_frame
    from ..calibrate.points import read_points
    from ..robot import load_robot
    from ..scene import config_path
    from ..scene.calib_config import CELL_KEY

    pts = read_points(args.points)  # before the STEP file: a bad CSV is named at once
    step, cfg, cell = _cad_cell(args.cell)
    frame = None
    if args.frame is not None:
        frame = next((f for f in cell.frames if f.name.lower() == args.frame.lower()), None)
        if frame is None:
            have = ", ".join(f.name for f in cell.frames) or "none"
            raise InputError(f"--frame {args.frame}: not a frame of {step} (frames: {have})")
    fit = fit_frame(pts.names, pts.cad_mm, pts.robot_mm, str(args.points))
    limit = cfg.calibration.max_rms_mm
    if fit.rms_mm > limit:
        worst = pts.names[int(np.argmax(fit.residuals_mm))]
        why = f"outliers: {', '.join(fit.outliers)}" if fit.outliers else f"largest residual: {worst}"
        raise InputError(f"{args.points}: the fit's RMS residual {fit.rms_mm:.3f} mm exceeds [calibration] "
                         f"max_rms_mm = {limit:g} mm ({why}, {fit.max_mm:.3f} mm); re-touch the points")
    if args.write and fit.outliers:  # a fit a named bad point pulls is not stored (docs/calibration.md)
        raise InputError(f"{args.points}: outliers {', '.join(fit.outliers)} (the fit uses every point given): "
                         "re-touch or remove them and run again; nothing written")
    T_R_U_cad = sp.inv(np.asarray(cell.T_U_M) @ np.asarray(load_robot(cfg.robot).T_M_R))
    if frame is not None:
        key, T_cad, T_meas = frame.name, T_R_U_cad @ frame.T_U_B, fit.T_R_U @ frame.T_U_B
    else:
        key, T_cad, T_meas = CELL_KEY, T_R_U_cad, np.asarray(fit.T_R_U)
    shift, turn = deviation(T_cad, T_meas)
    pose = cv.interface_from_pose(T_meas)
    out = {"frame": key, **pose,
           "residuals_mm": {n: r for n, r in zip(fit.names, fit.residuals_mm, strict=True)},
           "rms_mm": fit.rms_mm, "max_mm": fit.max_mm, "outliers": list(fit.outliers),
           "shift_mm": shift, "turn_deg": turn, "cad": cv.interface_from_pose(T_cad)}
    if args.write:
        from ..calibrate.store import write_pose

        write_pose(config_path(step), key, pose["xyz_mm"], pose["quat_wxyz"], len(fit.names), fit.rms_mm,
                   robot=cfg.robot)
    if args.json:
        print_json(out, digits=9)
        return 0
    what = f"frame {key}" if frame is not None else "the cell's placement (cell origin {U})"
    print(f"{step}: {what} in the robot base of {cfg.robot}, {fit.method} fit of {len(fit.names)} points")
    width = max(len(n) for n in fit.names)
    for n, r in zip(fit.names, fit.residuals_mm, strict=True):
        print(f"  {n:<{width}}  residual {num(r, 3)} mm" + ("  OUTLIER" if n in fit.outliers else ""))
    print(f"  rms {num(fit.rms_mm, 3)} mm, max {num(fit.max_mm, 3)} mm (limit: [calibration] max_rms_mm = {limit:g})")
    if fit.outliers:
        print(f"  outliers: {', '.join(fit.outliers)} (re-touch or remove them, then run again)")
    print(f"  measured  xyz_mm {' '.join(num(v, 3) for v in pose['xyz_mm'])}  quat_wxyz "
          f"{' '.join(num(v, 6) for v in pose['quat_wxyz'])}")
    cadp = cv.interface_from_pose(T_cad)
    print(f"  CAD       xyz_mm {' '.join(num(v, 3) for v in cadp['xyz_mm'])}  quat_wxyz "
          f"{' '.join(num(v, 6) for v in cadp['quat_wxyz'])}")
    print(f"  deviation from CAD: {num(shift, 3)} mm, {num(turn, 4)} deg")
    if args.write:
        print(f"  written: {config_path(step)} [calibration.{key}]")
    return 0


def run_tool(args) -> int:
    import numpy as np

    from ..calibrate.points import read_joints
    from ..calibrate.tcp import fit_tcp
    from ..robot import load_robot
    from ..robot.pin_model import Kinematics

    spec = load_robot(args.robot)
    q_deg, lines = read_joints(args.joints, spec.dof)
    lo, hi = np.degrees(spec.controller_lower), np.degrees(spec.controller_upper)
    for row, n in zip(q_deg, lines, strict=True):
        for i, v in enumerate(row):
            if not lo[i] <= v <= hi[i]:
                raise InputError(f"{args.joints}:{n}: j{i + 1} {v:g} deg is outside the limits of {spec.name} "
                                 f"[{lo[i]:g}, {hi[i]:g}]")
    kin = Kinematics(spec)
    T = np.array([kin.fk(spec.from_controller(np.radians(row))) for row in q_deg])
    fit = fit_tcp(T, str(args.joints))
    step = None
    if args.write is not None:
        from ..scene import config_path, load_config, resolve_cell

        step, _ = resolve_cell(args.write)
        cfg = load_config(config_path(step))
        if cfg.robot != spec.name:
            raise InputError(f"--write {args.write}: the cell's robot is {cfg.robot}, the joint sets are {spec.name}'s")
        if fit.rms_mm > cfg.calibration.max_rms_mm:
            raise InputError(f"{args.joints}: the fit's RMS residual {fit.rms_mm:.3f} mm exceeds [calibration] "
                             f"max_rms_mm = {cfg.calibration.max_rms_mm:g} mm; nothing written")
        from ..calibrate.store import write_tcp

        write_tcp(config_path(step), fit.xyz_mm)
    out = {"xyz_mm": list(fit.xyz_mm), "pivot_mm": list(fit.pivot_mm), "residuals_mm": list(fit.residuals_mm),
           "rms_mm": fit.rms_mm}
    if args.json:
        print_json(out, digits=9)
        return 0
    print(f"{spec.name}: TCP from {len(q_deg)} joint sets (orientation spread {num(fit.spread_deg, 1)} deg)")
    print(f"  tcp    xyz_mm {' '.join(num(v, 3) for v in fit.xyz_mm)}  (in the flange frame)")
    print(f"  pivot  xyz_mm {' '.join(num(v, 3) for v in fit.pivot_mm)}  (in the robot base)")
    for n, r in zip(lines, fit.residuals_mm, strict=True):
        print(f"  line {n}: residual {num(r, 3)} mm")
    print(f"  rms {num(fit.rms_mm, 3)} mm")
    if step is not None:
        print(f"  written: {step.with_name('cell.toml')} [tool] xyz_mm")
    return 0
