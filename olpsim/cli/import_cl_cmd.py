"""``olpsim import-cl FILE --cell CELL [--frame NAME] [--number N] [--robot NAME] [--json] [--no-replay]
[--out DIR]``.

A 5-axis CAM tool path (APT CL data or G-code, :mod:`olpsim.scene.cl`, docs/cl.md) becomes a path of
the cell, after its steps and paths (or as sequence ``--number``), in the cell's frame ``--frame``
(default: the program's frame, else the cell origin), and is verified like any other path; with
``--out`` the controller program is written when it passes."""

from __future__ import annotations

import sys
from dataclasses import replace


def register(sub) -> None:
    p = sub.add_parser("import-cl", help="a 5-axis CAM tool path (APT GOTO, G-code) as a verified path of a cell")
    p.add_argument("file", help="the CL file: APT CL data (GOTO / x, y, z, i, j, k) or G-code (G1 X Y Z I J K / A B C)")
    p.add_argument("--cell", required=True, help="a STEP file or a folder with cell.step")
    p.add_argument("--frame", help="the frame_* the CL's coordinates are in (default: the program's frame)")
    p.add_argument("--number", type=int, help="its sequence number (default: after the cell's last)")
    p.add_argument("--robot", help="override the robot named in cell.toml")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--no-replay", action="store_true", help="skip the MuJoCo replay (faster)")
    p.add_argument("--out", metavar="DIR", help="write the controller program here when it passes")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from .. import pipeline
    from ..errors import InputError
    from ..findings import Note
    from ..scene import resolve_cell
    from ..scene.cl import cl_path, read_cl
    from ._out import print_json

    cl = read_cl(args.file)  # bad input first: before the cell is read
    step, _ = resolve_cell(args.cell)
    cell = pipeline.read(step, args.robot)
    frames = {f.name.lower(): f for f in cell.frames}
    if args.frame and args.frame.lower() not in frames:
        raise InputError(f"--frame {args.frame!r}: not a frame of the cell (frames: "
                         f"{', '.join(f.name for f in cell.frames) or 'none'})")
    frame = frames[args.frame.lower()] if args.frame else cell.frame
    number = args.number if args.number is not None else 1 + max([x.number for x in cell.sequence], default=0)
    if number < 1 or any(x.number == number for x in cell.sequence):
        raise InputError(f"--number {number}: the cell already runs {number} (or it is below 1)")
    T_U_B = frame.T_U_B if frame else np.eye(4)

    def with_path(turn: float):
        path = cl_path(cl, T_U_B, frame.name if frame else "", number, str(args.file), cell.config.tool.T_F_T,
                       np.radians(turn))
        return path, replace(cell, paths=tuple(sorted((*cell.paths, path), key=lambda p: p.number)))

    turn, margin = _choose_turn(with_path, f"cl_{number}")
    path, cell = with_path(turn)
    spin = _spin(path, T_U_B)
    why = f"the largest joint margin, {margin:.1f} deg" if margin >= 0 else "none reaches every point"
    note = (f"{path.name}: {len(cl.points)} tool positions from {args.file}, in "
            f"{frame.name if frame else 'the cell origin'}; about the tool axis turned {turn:g} deg (of "
            f"{len(TURNS)} tried: {why}), {spin[0]:.1f} to {spin[1]:.1f} deg from the frame's X along the path")
    cell = replace(cell, notes=(*cell.notes, Note("cl_rotation", note, path.name)))  # how the turn was chosen
    report = pipeline.check(cell, replay=False if args.no_replay else None)
    if args.json:
        print_json(report.to_json())
    else:
        sys.stdout.write(report.text())
    if not report.ok:
        return 1
    if args.out:
        from ..codegen.write import write_programs

        for p in write_programs(args.out, pipeline.emit(report, cell)):
            print(f"wrote {p}", file=sys.stderr if args.json else sys.stdout)  # --json: stdout is the report
    return 0


#: The turns of the whole path about the tool axis that ``import-cl`` tries (deg), in this order.
TURNS = tuple(range(0, 360, 30))


def _choose_turn(with_path, name: str) -> tuple[float, float]:
    """The turn (deg) of :data:`TURNS` whose path every point of which the arm reaches (inverse
    kinematics without findings on the path's motions), with the largest smallest joint margin (deg)
    over them; ties to the first. ``(0, -1)`` when none reaches every point (verify then says where)."""
    import numpy as np

    from .. import pipeline
    from ..robot import robot_for
    from ..robot.pin_model import Kinematics

    best = (0.0, -1.0)
    spec = None
    kin = None
    for turn in TURNS:
        _, cell = with_path(float(turn))
        if spec is None:
            spec = robot_for(cell.config)
            kin = Kinematics(spec)
        solved = pipeline.solve(pipeline.plan(cell, spec, kin=kin), spec, kin=kin)
        if any(f.source == name for f in solved.findings):
            continue
        qs = [q for m in solved.motions if m.instruction.source == name
              for q in ([m.joints] if m.joints is not None else []) + list(m.path_joints if m.path_joints is not None
                                                                          else [])]
        if not qs:
            continue
        Q = np.asarray(qs)
        margin = float(np.degrees(np.min(np.minimum(Q - spec.lower, spec.upper - Q))))
        if margin > best[1] + 1e-9:
            best = (float(turn), margin)
    return best


def _spin(path, T_U_B) -> tuple[float, float]:
    """The smallest and largest angle (deg) of the tool's x axis about its z from the frame's X (projected
    onto the plane across the tool), over the path's stations."""
    import numpy as np

    out = []
    for o in path.orients:
        R = np.asarray(o.T_U_T)[:3, :3]
        x0 = T_U_B[:3, 0] - (T_U_B[:3, 0] @ R[:, 2]) * R[:, 2]
        if np.linalg.norm(x0) < 1e-9:
            continue
        out.append(float(np.degrees(np.arctan2(np.cross(x0, R[:, 0]) @ R[:, 2], x0 @ R[:, 0]))))
    return (min(out), max(out)) if out else (0.0, 0.0)
