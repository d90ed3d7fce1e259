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
