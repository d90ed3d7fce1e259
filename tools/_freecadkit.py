"""What the FreeCAD cell scripts share (run inside ``freecadcmd``): objects with labels, boxes, and the
export of a document's objects with FreeCAD's own STEP writer."""

from __future__ import annotations

import os

import FreeCAD as App  # noqa: N813
import Import


def obj(doc, kind: str, label: str):
    """A new object of ``kind`` labelled ``label`` (its name: the label with ``_`` for the rest)."""
    o = doc.addObject(kind, label.replace(" ", "_").replace(":", "_").replace("-", "_").replace(".", "_"))
    o.Label = label
    return o


def box(doc, label: str, size, at):
    b = obj(doc, "Part::Box", label)
    b.Length, b.Width, b.Height = size
    b.Placement = App.Placement(App.Vector(*at), App.Rotation())
    return b


def export(name: str, build, path: str) -> None:
    """A document ``name`` filled by ``build(doc)`` (its objects to export), written to ``path``."""
    doc = App.newDocument(name)
    objs = build(doc)
    doc.recompute()
    Import.export(objs, path)
    App.closeDocument(doc.Name)
    print(f"{path}: {os.path.getsize(path)} bytes")


#: A tool model pointing down: its local +Z (flange -> tip) along the world's -Z.
DOWN = App.Rotation(App.Vector(0, 1, 0), 180)


def nozzle_tool(doc, label: str, at, tip: str, tip_radius: float, nozzle_end: float):
    """A process tool along its local +Z (flange -> tip): a body to 95 mm, a nozzle narrowing to radius
    ``nozzle_end`` at 105 mm, then ``tip`` (the wire, the needle) of ``tip_radius`` to 120 mm, the TCP
    (cell.toml [tool] xyz_mm); its work point (the flange) a vertex at its origin; placed at ``at``,
    pointing down."""
    part = obj(doc, "App::Part", label)
    body = obj(doc, "Part::Cylinder", f"{label}_body")
    body.Radius, body.Height = 12, 95
    nozzle = obj(doc, "Part::Cone", f"{label}_nozzle")
    nozzle.Radius1, nozzle.Radius2, nozzle.Height = 12, nozzle_end, 10
    nozzle.Placement = App.Placement(App.Vector(0, 0, 95), App.Rotation())
    end = obj(doc, "Part::Cylinder", f"{label}_{tip}")
    end.Radius, end.Height = tip_radius, 15
    end.Placement = App.Placement(App.Vector(0, 0, 105), App.Rotation())
    point = obj(doc, "Part::Vertex", f"{label}_point")
    for o in (body, nozzle, end, point):
        part.addObject(o)
    part.Placement = App.Placement(App.Vector(*at), DOWN)
    return part
