"""Build the placement-study example (examples/place_cell) through OCP's XCAF writer.

    python tools/make_place_example.py            # rewrites examples/place_cell/cell.step
    python tools/make_place_example.py --out DIR  # writes DIR/place_cell/cell.step instead

An ABB IRB 120 (reach 580 mm) on a pedestal at the assembly origin picks two boxes from a table and
places them on a second table; the second place is 660 mm from the robot's axis, out of its reach.
``olpsim place examples/place_cell --region x=0..150,y=-100..100`` finds where it should stand
(docs/place.md). All coordinates in mm, {U} = the assembly origin. cell.toml and README.md are
written by hand.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # _cellkit, also when loaded by its path

from _cellkit import box40, boxes, gripper, main

from olpsim.scene import step_writer as sw

NAME = "place_cell"


def place_cell(w: sw.StepWriter) -> None:
    base = w.assembly("robot_base_asm")
    w.add("pedestal", w.part("pedestal", sw.box(240, 240, 400, (-120, -120, -400))), parent=base)
    w.add("robot_base", base)
    w.add("table", w.part("table", sw.box(300, 300, 20, (250, -300, -20))))
    w.add("table_out", w.part("table_out", sw.box(260, 260, 20, (380, 20, -20))))
    boxes(w, gripper(w), box40(w), [(320, -200), (420, -200)], [(460, 120), (620, 150)], 0.0)


if __name__ == "__main__":
    sys.exit(main(NAME, place_cell, __doc__))
