"""Build examples/drum_glue/cell.step with FreeCAD: a bead of glue around a drum, on its curved face.

    freecadcmd tools/make_drum_glue.py      # Debian: apt-get install freecad-python3

The cell (mm; an ABB IRB 120 at the origin): a drum (a cylinder of radius 60 lying along X) on two
blocks on a table, and ``surface_1``, an ``App::Part`` holding a ``Part::Circle`` arc of the drum's
radius in the plane X = 380 around its axis: a curve lying on the drum's face, 60 deg over its top.
``step_2`` is the dispenser as a tool model (a body, a nozzle, a needle to the TCP, and the vertex
where it meets the flange), held above the drum after the bead. The file is committed; this script
is how it was made (FreeCAD's own STEP exporter).
"""

from __future__ import annotations

import os
import sys

import FreeCAD as App  # noqa: N813
import Part  # noqa: F401  (registers the Part workbench's object types)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from _freecadkit import box, export, nozzle_tool, obj  # noqa: E402

OUT = os.path.join(HERE, "..", "examples", "drum_glue", "cell.step")
AXIS = (380.0, 0.0, 200.0)  # the middle of the drum's axis (along X)
R = 60.0


def drum(doc):
    c = obj(doc, "Part::Cylinder", "drum")
    c.Radius, c.Height = R, 160
    c.Placement = App.Placement(App.Vector(AXIS[0] - 80, 0, AXIS[2]), App.Rotation(App.Vector(0, 1, 0), 90))
    return c


def bead(doc):
    """An arc of the drum's radius in the plane X = 380, from +Y to -Y over the top (150 to 210 deg in the
    circle's own plane, turned onto the drum's axis)."""
    part = obj(doc, "App::Part", "surface_1")
    arc = obj(doc, "Part::Circle", "surface_1_arc")
    arc.Radius, arc.Angle1, arc.Angle2 = R, 150, 210
    arc.Placement = App.Placement(App.Vector(*AXIS), App.Rotation(App.Vector(0, 1, 0), 90))
    part.addObject(arc)
    return part


def cell(doc) -> list:
    return [
        box(doc, "table", (300, 300, 100), (230, -150, 0)),
        box(doc, "block_left", (20, 80, 45), (AXIS[0] - 70, -40, 100)),
        box(doc, "block_right", (20, 80, 45), (AXIS[0] + 50, -40, 100)),
        drum(doc),
        bead(doc),
        nozzle_tool(doc, "step_2", (AXIS[0], 0, AXIS[2] + R + 200), "needle", 0.8, 4),
    ]


def main() -> int:
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    export("drum_glue", cell, OUT)
    return 0


if __name__ == "__main__" or True:  # freecadcmd runs the script with __name__ set to the file's
    rc = main()
    if __name__ == "__main__":
        sys.exit(rc)
