"""Build examples/tjoint_weld/cell.step with FreeCAD: a T-joint of two plates, welded along both sides.

    freecadcmd tools/make_tjoint_weld.py      # Debian: apt-get install freecad-python3

The cell (mm; an ABB IRB 120 at the origin): a table, a base plate on it, a web plate standing on the
base plate, and the two fillet seams where they meet, each an ``App::Part`` (``seam_1``, ``seam_2``)
holding one ``Part::Line`` drawn on the joint line. ``seam_1`` runs along +X on the -Y side of the
web, ``seam_3`` back along -X on its +Y side (a seam runs the way its first edge is drawn). ``step_2``
between them is the torch as a tool model (a body, a nozzle, the wire sticking out 15 mm, and a
vertex where it meets the flange), held over the web on the way from one side to the other. The file
is committed; this script is how it was made (FreeCAD's own STEP exporter, as a user's cell is written).
"""

from __future__ import annotations

import os
import sys

import Part  # noqa: F401  (registers the Part workbench's object types)

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from _freecadkit import box, export, nozzle_tool, obj  # noqa: E402

OUT = os.path.join(HERE, "..", "examples", "tjoint_weld", "cell.step")
X0, X1 = 300.0, 460.0  # the plates' extent along X
TOP = 158.0  # the base plate's top face (the table's top at 150, the plate 8 mm thick)
WEB = 4.0  # half the web's thickness


def seam(doc, label: str, a, b):
    part = obj(doc, "App::Part", label)
    line = obj(doc, "Part::Line", f"{label}_line")
    line.X1, line.Y1, line.Z1 = a
    line.X2, line.Y2, line.Z2 = b
    part.addObject(line)
    return part


def cell(doc) -> list:
    return [
        box(doc, "table", (300, 300, 150), (230, -150, 0)),
        box(doc, "base_plate", (X1 - X0, 120, 8), (X0, -60, TOP - 8)),
        box(doc, "web_plate", (X1 - X0, 2 * WEB, 60), (X0, -WEB, TOP)),
        seam(doc, "seam_1", (X0, -WEB, TOP), (X1, -WEB, TOP)),
        nozzle_tool(doc, "step_2", (380, 0, 420), "wire", 0.5, 6),
        seam(doc, "seam_3", (X1, WEB, TOP), (X0, WEB, TOP)),
    ]


def main() -> int:
    export("tjoint_weld", cell, OUT)
    return 0


if __name__ == "__main__" or True:  # freecadcmd runs the script with __name__ set to the file's
    rc = main()
    if __name__ == "__main__":
        sys.exit(rc)
