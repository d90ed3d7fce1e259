"""Write the best placement as a cell: ``DIR/cell.step`` (the robot_base moved) and ``cell.toml``.

As ``olpsim repair`` writes its cell (:func:`olpsim.repair.write.write_verified`): the cell is
written into a hidden folder beside DIR, read back from the written STEP file and verified with the
real stages (the cell's own settings, the replay as cell.toml says); only a cell that passes is
moved into DIR, with the study's ``report.html`` (the map of the region) and ``place.json`` beside it.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..repair import write as rw

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec
    from ..scene.cell import Cell
    from ..verify.report import Report


def _write_step(src: str, dst: str, base_path: str, T_U_M: np.ndarray, stamp: str) -> str:
    from ..scene.base_writer import write_with_base

    return str(write_with_base(src, dst, base_path, T_U_M, stamp))


def check_out(cell: Cell, out: str | Path, overwrite: bool) -> Path:
    """DIR, checked before the study runs: not the cell's own folder, no cell in it unless ``overwrite``."""
    return rw.check_out(cell, out, overwrite, what="placed", doing="studied")


def write_placed(cell: Cell, spec: RobotSpec, T_U_M: np.ndarray, out: str | Path, extra: dict[str, bytes], *,
                 replay: bool | None = None, overwrite: bool = False) -> Report:
    """Write the cell with its robot at ``T_U_M`` into ``out`` (with the files ``extra``: name -> bytes)
    and return its verification report, read back from the written files. A report that fails leaves
    ``out`` untouched: the caller reports it (exit 1)."""
    from ..scene.contain import contained

    out = check_out(cell, out, overwrite)
    base = cell.robot_base
    assert base is not None  # olpsim.place.run.check_cell

    def write_step(path: Path) -> None:
        contained(str(cell.source), _write_step, str(cell.source), str(path), base.instance_path,
                  np.asarray(T_U_M, dtype=float), rw.time_stamp())

    return rw.write_verified(cell, spec, out, write_step, replay=replay, extra=extra, tag="place")
