"""Write the best placement as a cell: ``DIR/cell.step`` (the robot_base moved) and ``cell.toml``.

As ``olpsim repair`` writes its cell (:mod:`olpsim.repair.write`): the cell is written into a
hidden folder beside DIR, read back from the written STEP file and verified with the real stages
(the cell's own settings, the replay as cell.toml says); only a cell that passes is moved into
DIR, with the study's ``report.html`` (the map of the region) and ``place.json`` beside it.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec
    from ..scene.cell import Cell
    from ..verify.report import Report


def _write_step(src: str, dst: str, base_path: str, T_U_M: np.ndarray, stamp: str) -> str:
    from ..scene.base_writer import write_with_base

    return str(write_with_base(src, dst, base_path, T_U_M, stamp))


def check_out(cell: Cell, out: str | Path, overwrite: bool) -> Path:
    """DIR, checked before the study runs: not the cell's own folder, no cell in it unless ``overwrite``."""
    from .. import files

    out = files.check_dir(out)
    if out.exists() and Path(cell.source).parent.resolve() == out.resolve():
        raise InputError(f"{out}: is the folder of the cell being studied; write the placed cell into another DIR "
                         "(the original stays as it is)")
    for name in ("cell.step", "cell.toml"):
        if (out / name).exists() and not overwrite:
            raise InputError(f"{out / name}: exists; pass --overwrite to replace the placed cell in {out}")
    return out


def write_placed(cell: Cell, spec: RobotSpec, T_U_M: np.ndarray, out: str | Path, extra: dict[str, bytes], *,
                 replay: bool | None = None, overwrite: bool = False) -> Report:
    """Write the cell with its robot at ``T_U_M`` into ``out`` (with the files ``extra``: name -> bytes)
    and return its verification report, read back from the written files. A report that fails leaves
    ``out`` untouched: the caller reports it (exit 1)."""
    from .. import files, pipeline
    from ..repair.write import time_stamp
    from ..scene import config_path
    from ..scene.contain import contained

    out = check_out(cell, out, overwrite)
    assert cell.robot_base is not None  # olpsim.place.run.check_cell
    stage = out.absolute().parent / f".{out.name}.place"
    shutil.rmtree(stage, ignore_errors=True)
    stage.mkdir(parents=True)
    try:
        contained(str(cell.source), _write_step, str(cell.source), str(stage / "cell.step"),
                  cell.robot_base.instance_path, np.asarray(T_U_M, dtype=float), time_stamp())
        toml = config_path(Path(cell.source))
        if toml is not None and Path(toml).is_file():
            shutil.copyfile(toml, stage / "cell.toml")
        again = pipeline.read(stage, spec.name)
        report = pipeline.check(again, spec, replay=replay)
        if report.ok:
            files.ensure_dir(out)
            for name in ("cell.step", "cell.toml"):
                if (stage / name).exists():
                    files.write_atomic(out / name, (stage / name).read_bytes())
            for name, data in sorted(extra.items()):
                files.write_atomic(out / name, data)
        return report
    finally:
        shutil.rmtree(stage, ignore_errors=True)
