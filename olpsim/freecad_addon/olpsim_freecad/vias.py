"""Vias from ``olpsim repair`` as tool models in the document: an ``App::Part`` labelled
``via_<n>_<k>`` at the via's flange pose, holding a small cylinder (the tool) and its work point."""

from __future__ import annotations

import FreeCAD as App  # noqa: N813


def _placement(xyz_mm, quat_wxyz):
    w, x, y, z = quat_wxyz
    return App.Placement(App.Vector(*xyz_mm), App.Rotation(x, y, z, w))


def insert_vias(doc, vias: list) -> list:
    """Insert each via (``{"name", "xyz_mm", "quat_wxyz"}``) as a top-level tool model; one transaction,
    so FreeCAD's undo takes them out together. ``[{"Name", "Label"}]`` of the parts inserted."""
    clash = [v["name"] for v in vias if any(o.Label.lower() == v["name"].lower() for o in doc.Objects)]
    if clash:
        raise ValueError(f"{clash[0]}: the document holds an object labelled so already")
    doc.openTransaction("olpsim repair: vias")
    out = []
    try:
        for v in vias:
            part = doc.addObject("App::Part", v["name"])
            part.Label = v["name"]
            body = doc.addObject("Part::Cylinder", f"{v['name']}_tool")
            body.Label = f"{v['name']}_tool"
            body.Radius, body.Height = 5, 20
            point = doc.addObject("Part::Vertex", f"{v['name']}_point")
            point.Label = f"{v['name']}_point"
            part.addObject(body)
            part.addObject(point)
            part.Placement = _placement(v["xyz_mm"], v["quat_wxyz"])
            out.append({"Name": part.Name, "Label": part.Label})
        doc.recompute()
    except Exception:
        doc.abortTransaction()
        raise
    doc.commitTransaction()
    return out
