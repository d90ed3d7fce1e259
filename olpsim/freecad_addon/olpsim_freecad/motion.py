"""Show motion: the robot's links, the tool and the carried parts in the document, following the
verified trajectory (the worker's ``motion`` operation), and the verified TCP path as a wire.

The add-on's own objects are named ``olpsim_*``: they are never exported, and a new motion
replaces the last one's.
"""

from __future__ import annotations

import os

import FreeCAD as App  # noqa: N813

from .document import OWN_PREFIX, export, with_objects, work_dir
from .worker import call

PATH = "olpsim_tcp_path"


def _placement(p):
    x, y, z, w, qx, qy, qz = p
    return App.Placement(App.Vector(x, y, z), App.Rotation(qx, qy, qz, w))


def clear(doc) -> None:
    """Remove the add-on's motion objects (links, TCP path) from the document."""
    for o in list(doc.Objects):
        if o.Name.startswith(OWN_PREFIX + "body_") or o.Name.startswith(PATH):
            doc.removeObject(o.Name)


class Motion:
    """The verified motion in the document: :meth:`show` puts frame ``i`` (0 .. ``len - 1``) on the
    links; ``t_s[i]`` is its time in the program."""

    def __init__(self, doc, data: dict, report: dict):
        import Mesh

        self.doc, self.report = doc, report
        self.t_s = list(data.get("t_s") or [])
        self.poses = list(data.get("poses") or [])
        self.bodies: list = []  # per moving body: its document object
        clear(doc)
        by_body = {}
        for m in data.get("meshes") or []:
            obj = doc.addObject("Mesh::Feature", f"{OWN_PREFIX}body_{m['body']:02d}")
            obj.Label = f"{OWN_PREFIX}{m['name'].replace('/', '_')}"
            obj.Mesh = Mesh.Mesh(m["file"])
            by_body[m["body"]] = obj
        self.bodies = [by_body.get(i) for i in range(len(data.get("bodies") or []))]
        self.path = None
        tcp = data.get("tcp_mm") or []
        if len(tcp) >= 2:
            import Part

            pts = [App.Vector(*p) for p in tcp]
            pts = [p for i, p in enumerate(pts) if i == 0 or (p - pts[i - 1]).Length > 1e-6]
            if len(pts) >= 2:
                self.path = doc.addObject("Part::Feature", PATH)
                self.path.Label = PATH
                self.path.Shape = Part.makePolygon(pts)
        self.show(0)
        doc.recompute()

    def __len__(self) -> int:
        return len(self.t_s)

    def show(self, i: int) -> None:
        if not self.poses:
            return
        i = max(0, min(int(i), len(self.poses) - 1))
        for obj, p in zip(self.bodies, self.poses[i], strict=False):
            if obj is not None:
                obj.Placement = _placement(p)


def show_motion(doc, report_dir: str | None = None, **overrides) -> Motion:
    """Verify the document and show its verified motion (:class:`Motion`); ``report_dir``: also
    report.json and report.html there. ``Motion.report`` is the dict :func:`olpsim_freecad.verify`
    returns."""
    folder = export(doc, overrides)
    fields = {"report": report_dir} if report_dir else {}
    _, result, _ = call("motion", cell=folder, out=os.path.join(work_dir(doc), "motion"), **fields)
    return Motion(doc, result.get("motion") or {}, with_objects(doc, result.get("report") or {}))
