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
    path = cl_path(cl, frame.T_U_B if frame else np.eye(4), frame.name if frame else "", number, str(args.file),
                   cell.config.tool.T_F_T)
    cell = replace(cell, paths=tuple(sorted((*cell.paths, path), key=lambda p: p.number)))
    report = pipeline.check(cell, replay=False if args.no_replay else None)
    spin = _spin(path, frame.T_U_B if frame else np.eye(4))
    print(f"olpsim: {path.name}: {len(cl.points)} tool positions from {args.file}, in "
          f"{frame.name if frame else 'the cell origin'}; the rotation about the tool axis, by continuity from "
          f"the frame's X: {spin[0]:.1f} to {spin[1]:.1f} deg", file=sys.stderr)
    if args.json:
        print_json(report.to_json())
    else:
        sys.stdout.write(report.text())
    if not report.ok:
        return 1
    if args.out:
        from ..codegen.write import write_programs

        for p in write_programs(args.out, pipeline.emit(report, cell)):
            print(f"wrote {p}")
    return 0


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
