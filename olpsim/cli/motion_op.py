"""The worker's ``motion`` operation (docs/serve.md): verify a cell and hand a CAD add-in what it
needs to show the verified motion in its own document.

Writes into ``out``: one binary STL per moving body (a robot link, the tool, a carried part; mm, in
the body's own frame) and answers the report (what ``verify --json`` prints) with the motion: per
shown frame its time, each moving body's pose in {U} (mm, quaternion w x y z) and the TCP (mm).
The bodies and frames are those of report.html's 3D view (:func:`olpsim.report.scene3d.build_view`:
frames a real sample each, about 30 a second), the links drawn as the collision check sees them
(their URDF collision geometry, a mesh by its convex hull).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def write_stl(path: Path, vertices_m: np.ndarray, faces: np.ndarray) -> None:
    """A binary STL of a triangle mesh, in millimetres."""
    from ..files import write_atomic

    v = np.asarray(vertices_m, float)[np.asarray(faces, np.int64)] * 1000.0  # (m, 3, 3)
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    norm = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.divide(n, norm, out=np.zeros_like(n), where=norm > 0)
    rec = np.zeros(len(v), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["n"], rec["v"] = n, v
    write_atomic(path, b"olpsim".ljust(80, b" ") + np.uint32(len(v)).tobytes() + rec.tobytes())


def motion(cell_arg: str, out: str, robot: str | None = None, replay: bool | None = None,
           report_dir: str | None = None) -> tuple[int, dict]:
    """``(exit status, {"report", "motion"})`` of the cell at ``cell_arg``; ``report_dir``: also
    report.json and report.html there, as ``verify --report`` writes them."""
    from .. import pipeline
    from ..files import clean, ensure_dir
    from ..report import write_report_dir
    from ..report.scene3d import build_view
    from ..robot import robot_for
    from ..scene import resolve_cell

    step, _ = resolve_cell(cell_arg)
    cell = pipeline.read(step, robot)
    spec = robot_for(cell.config)
    report = pipeline.check(cell, spec, replay=replay)
    view = build_view(cell, spec, report)
    if report_dir:
        write_report_dir(report_dir, report, spec=spec, view=view)
    shown: dict = {"bodies": [], "meshes": [], "t_s": [], "poses": [], "tcp_mm": []}
    if view is not None:
        from ..report.scene3d import link_visuals

        checked = link_visuals(spec, collision=True)  # the links as the collision check sees them
        folder = ensure_dir(out)
        for i, m in enumerate(view.meshes):
            if m.body < 0:
                continue  # the cell's own geometry is in the document already
            name = f"body_{i:02d}.stl"
            link = m.name.split("/", 1)[1] if m.role == "robot" else ""
            v, f = checked[link] if link in checked else (m.vertices, m.faces)
            write_stl(folder / name, v, f)
            shown["meshes"].append({"name": m.name, "role": m.role, "body": m.body, "file": str(folder / name)})
        xyzq = np.asarray(view.poses, float)  # (k, b, 7): x y z qx qy qz qw, m
        shown["bodies"] = list(view.bodies)
        shown["t_s"] = [float(t) for t in view.t]
        shown["poses"] = [[[*(p[:3] * 1000.0), float(p[6]), *p[3:6]] for p in frame] for frame in xyzq]
        shown["tcp_mm"] = (np.asarray(view.tcp, float) * 1000.0).tolist()
        shown["convention"] = "x y z in mm, then the quaternion w x y z, of each body in {U}"
    return (0 if report.ok else 1), {"report": clean(report.to_json()), "motion": clean(shown, 4)}
