"""Build tests/fixtures/freecad/*.step with FreeCAD, the way a user draws a cell (issue 14).

    freecadcmd tools/make_freecad_cells.py      # Debian: apt-get install freecad-python3

Each tool model is an ``App::Part`` named ``step_<n>`` holding a body (a cylinder) and a work
point (a ``Part::Vertex``); a frame is an ``App::Part`` holding a small marker (and, as a fixture,
the targets and obstacles drawn on it); the robot base holds a plate. Names are FreeCAD labels,
which its STEP exporter writes as product names. The files are committed, so the test suite
needs no FreeCAD; this script is how they were made (FreeCAD's own exporter, not olpsim's writer).

FreeCAD writes a lone exported ``App::Part`` as the file's root product, and a root product has
no placement in STEP: its placement is lost (docs/cad-step.md). Every cell here therefore
exports more than one top-level object, as a drawn cell does.

Cells (mm; the ABB IRB 120 at the origin unless a robot_base places it; tools point down):

- ``parts_and_bodies``: steps as Part + body + vertex, ``frame_B`` with ``frame_B_marker``,
  ``robot_base`` with ``robot_base_plate``, an obstacle.
- ``fixture``: ``frame_fix`` a fixture turned 90 deg about Z holding two targets and a clamp.
- ``two_fixtures``: ``frame_left`` and ``frame_right``, each holding two targets.
- ``nested``: a target three sub-assemblies deep (table / jig / nest).
- ``decorated``: occurrence and body names as Inventor (``step_1:1``, ``Solid1``), SolidWorks
  (``step_2-1``, ``step_2``) and Fusion (``step_3 v1:1``, ``Body1``) write them.
- ``copied``: ``step_1``, ``step_3`` and a copy of ``step_3`` made with FreeCAD's copy (Edit > Copy,
  Paste: ``copyObject`` with its dependencies). FreeCAD 0.20 labels it ``step_004`` (the next number,
  three digits) and its body ``step_3_body001``.
- ``copied_label``: the same, the copy labelled ``step_3001``, as a later FreeCAD labelled it (issue 29).
"""

from __future__ import annotations

import os
import sys

import FreeCAD as App  # noqa: N813
import Part  # noqa: F401  (registers the Part workbench's object types)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from _freecadkit import box, export  # noqa: E402
from _freecadkit import obj as _obj  # noqa: E402

OUT = os.path.join(HERE, "..", "tests", "fixtures", "freecad")
DOWN = App.Rotation(App.Vector(0, 1, 0), 180)


def tool_model(doc, label: str, at, body_label: str | None = None, rot=DOWN):
    part = _obj(doc, "App::Part", label)
    body = _obj(doc, "Part::Cylinder", body_label or f"{label}_body")
    body.Radius, body.Height = 20, 60
    point = _obj(doc, "Part::Vertex", f"{label}_point")
    part.addObject(body)
    part.addObject(point)
    part.Placement = App.Placement(App.Vector(*at), rot)
    return part


def frame(doc, label: str, at, angle_deg: float = 0.0):
    part = _obj(doc, "App::Part", label)
    marker = _obj(doc, "Part::Box", f"{label}_marker")
    marker.Length, marker.Width, marker.Height = 30, 30, 1
    part.addObject(marker)
    part.Placement = App.Placement(App.Vector(*at), App.Rotation(App.Vector(0, 0, 1), angle_deg))
    return part


def parts_and_bodies(doc):
    base = _obj(doc, "App::Part", "robot_base")
    plate = box(doc, "robot_base_plate", (200, 200, 20), (-100, -100, -20))
    base.addObject(plate)
    return [base, frame(doc, "frame_B", (250, -250, 0)),
            tool_model(doc, "step_1", (300, -100, 250)), tool_model(doc, "step_2", (350, 100, 250)),
            box(doc, "wall", (100, 20, 100), (600, -10, 0))]


def fixture(doc):
    fix = frame(doc, "frame_fix", (300, 0, 50), 90)
    fix.addObject(tool_model(doc, "step_1", (0, -50, 150)))
    fix.addObject(tool_model(doc, "step_2", (0, 50, 150)))
    fix.addObject(box(doc, "clamp", (20, 20, 30), (80, -10, 0)))
    return [fix, box(doc, "floor", (1000, 1000, 10), (-500, -500, -400))]


def two_fixtures(doc):
    left, right = frame(doc, "frame_left", (250, 150, 50), 30), frame(doc, "frame_right", (250, -150, 50), -30)
    left.addObject(tool_model(doc, "step_1", (0, 0, 150)))
    left.addObject(tool_model(doc, "step_2", (60, 0, 150)))
    right.addObject(tool_model(doc, "step_3", (0, 0, 150)))
    right.addObject(tool_model(doc, "step_4", (60, 0, 150)))
    return [left, right]


def nested(doc):
    table, jig, nest = (_obj(doc, "App::Part", n) for n in ("table", "jig", "nest"))
    nest.addObject(tool_model(doc, "step_1", (0, 0, 50)))
    nest.Placement = App.Placement(App.Vector(10, 0, 0), App.Rotation())
    jig.addObject(nest)
    jig.Placement = App.Placement(App.Vector(0, 20, 0), App.Rotation())
    table.addObject(jig)
    table.Placement = App.Placement(App.Vector(300, 0, 150), App.Rotation())
    return [table, box(doc, "floor", (1000, 1000, 10), (-500, -500, -400))]


def decorated(doc):
    return [tool_model(doc, "step_1:1", (300, -100, 250), "Solid1"),
            tool_model(doc, "step_2-1", (350, 0, 250), "step_2"),
            tool_model(doc, "step_3 v1:1", (300, 100, 250), "Body1")]


def copied(doc, label: str | None = None):
    step_3 = tool_model(doc, "step_3", (350, 100, 250))
    copy = doc.copyObject(step_3, True)  # FreeCAD picks the copy's label ...
    if label:
        copy.Label = label  # ... or the one a later FreeCAD picks
    copy.Placement = App.Placement(App.Vector(300, 150, 250), DOWN)
    return [tool_model(doc, "step_1", (300, -100, 250)), step_3, copy]


CELLS = {"parts_and_bodies": parts_and_bodies, "fixture": fixture, "two_fixtures": two_fixtures,
         "nested": nested, "decorated": decorated, "copied": copied,
         "copied_label": lambda doc: copied(doc, "step_3001")}


def main() -> int:
    os.makedirs(OUT, exist_ok=True)
    for name, build in CELLS.items():
        export(name, build, os.path.join(OUT, f"{name}.step"))
    return 0


if __name__ == "__main__" or True:  # freecadcmd runs the script with __name__ set to the file's
    rc = main()
    if __name__ == "__main__":
        sys.exit(rc)
