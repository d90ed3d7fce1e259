"""Build examples/cam_profile with FreeCAD: a cell (cell.step) and a tool path its Path workbench wrote
(profile.ngc).

    freecadcmd tools/make_cam_profile.py      # Debian: apt-get install freecad-python3

The tool path: FreeCAD's Path workbench (a Job on a 60 x 40 x 20 mm block, one Profile operation with
a 40 mm tool, one pass 5 mm below the block's top, LinuxCNC's post) writes G-code in the block's own
frame: lines and arcs (``G2``) around it 20 mm off its sides, the tool axis +Z throughout (FreeCAD
0.20's Path is 3-axis). The cell (mm; an ABB IRB 120 at the origin): a table, ``frame_block`` at the
block's corner holding the same block, and ``step_1``, the tool as a tool model over the block
(a body, a nozzle, a needle to the TCP). ``olpsim import-cl examples/cam_profile/profile.ngc --cell
examples/cam_profile --frame frame_block`` runs the tool path in that frame. Both files are
committed; this script is how they were made.
"""

from __future__ import annotations

import os
import sys

import FreeCAD as App  # noqa: N813
import Part  # noqa: F401  (registers the Part workbench's object types)
import PathScripts.PathJob as PathJob
import PathScripts.PathProfile as PathProfile
from PathScripts.post import linuxcnc_post

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from _freecadkit import box, export, nozzle_tool, obj  # noqa: E402

OUT = os.path.join(HERE, "..", "examples", "cam_profile")
BLOCK = (60, 40, 20)
CORNER = (330, -20, 250)  # where the block's corner (the frame) stands in the cell


def tool_path(path: str) -> None:
    """The Path workbench's profile around the block, posted for LinuxCNC without header or comments
    (so the file is the same on every run)."""
    doc = App.newDocument("cam")
    b = box(doc, "block", BLOCK, (0, 0, 0))
    doc.recompute()
    job = PathJob.Create("Job", [b], None)
    job.Tools.Group[0].Tool.Diameter = 40
    doc.recompute()
    op = PathProfile.Create("Profile")
    for prop in ("StartDepth", "FinalDepth", "StepDown"):
        op.setExpression(prop, None)  # FreeCAD binds them to the model's extent; set them instead
    op.StartDepth, op.FinalDepth, op.StepDown = BLOCK[2], BLOCK[2] - 5, 5
    doc.recompute()
    linuxcnc_post.export([op], path, "--no-show-editor --no-header --no-comments")
    App.closeDocument(doc.Name)
    print(f"{path}: {os.path.getsize(path)} bytes")


def cell(doc) -> list:
    frame = obj(doc, "App::Part", "frame_block")
    frame.addObject(box(doc, "block", BLOCK, (0, 0, 0)))
    frame.Placement = App.Placement(App.Vector(*CORNER), App.Rotation())
    return [box(doc, "table", (300, 300, 250), (200, -150, 0)), frame,
            nozzle_tool(doc, "step_1", (CORNER[0] + 30, 0, 400), "needle", 0.8, 4)]


def main() -> int:
    os.makedirs(OUT, exist_ok=True)
    tool_path(os.path.join(OUT, "profile.ngc"))
    export("cam_profile", cell, os.path.join(OUT, "cell.step"))
    return 0


if __name__ == "__main__" or True:  # freecadcmd runs the script with __name__ set to the file's
    rc = main()
    if __name__ == "__main__":
        sys.exit(rc)
