"""Write the repaired cell: ``DIR/cell.step`` (the original assembly plus the vias) and ``cell.toml``.

Nothing is written into DIR unless the repaired cell, read back from the written STEP file,
passes the real verification (the stages in order, with the MuJoCo replay as cell.toml says):
the cell is first written into a hidden folder beside DIR, read and verified there, and only then
are its two files moved into DIR (docs/repair.md §5).
"""

from __future__ import annotations

import datetime as dt
import shutil
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec
    from ..scene.cell import Cell
    from ..verify.report import Report
    from .run import RepairResult


def time_stamp() -> str:
    """The STEP header's time: ``SOURCE_DATE_EPOCH`` when set (reproducible files), else now (UTC)."""
    from ..environ import source_date_epoch

    sde = source_date_epoch()
    when = dt.datetime.fromtimestamp(sde, tz=dt.timezone.utc) if sde is not None else dt.datetime.now(dt.timezone.utc)
    return when.strftime("%Y-%m-%dT%H:%M:%S")


def _write_step(src: str, dst: str, vias: list, tool_path: str, T_U_F_tool: np.ndarray, stamp: str) -> str:
    from ..scene.via_writer import write_with_vias

    return str(write_with_vias(src, dst, vias, tool_path, T_U_F_tool, stamp))


def _as_drawn(cell: Cell) -> Cell:
    """``cell`` as the STEP file draws it. A cell.toml [calibration] moves what a measured frame holds
    (:mod:`olpsim.scene.calibrated`), not the file's placements: the vias copy the first tool model,
    placed by its pose in its own flange frame (the drawn flange pose against the drawn placement),
    and a via in a measured frame is written at its drawn pose there, which the calibration moves
    to the planned one again when the cell is read."""
    if not cell.calibrated:
        return cell
    from dataclasses import replace

    from ..scene import read_cell

    cfg = cell.config
    return read_cell(cell.source, replace(cfg, calibration=replace(cfg.calibration, measured=())))


def placements(result: RepairResult, cell: Cell) -> list[tuple[str, str, np.ndarray]]:
    """(name, parent instance path, T_U_F as drawn) of every via: beside its step, in the fixture that
    holds it (docs/repair.md §5)."""
    from .run import cell_via

    drawn, out = _as_drawn(cell), []
    for v in result.vias:
        via = cell_via(cell, v)
        T = np.asarray(v.T_U_F, dtype=float)
        if via.frame:  # undo the frame's calibration, D = T_U_B(built) @ inv(T_U_B(drawn))
            built = next(f for f in cell.frames if f.name == via.frame)
            as_drawn = next(f for f in drawn.frames if f.name == via.frame)
            T = np.asarray(as_drawn.T_U_B) @ np.linalg.inv(np.asarray(built.T_U_B)) @ T
        out.append((via.name, via.instance_path.rsplit("/", 1)[0], T))
    return out


def check_out(cell: Cell, out: str | Path, overwrite: bool, what: str = "repaired", doing: str = "repaired") -> Path:
    """DIR for a cell written from ``cell``: not the cell's own folder, and no cell in it unless
    ``overwrite`` (``what``: the written cell's adjective, ``doing``: what is done to ``cell``)."""
    from .. import files

    out = files.check_dir(out)
    if out.exists() and Path(cell.source).parent.resolve() == out.resolve():
        raise InputError(f"{out}: is the folder of the cell being {doing}; write the {what} cell into another DIR "
                         "(the original stays as it is)")
    for name in ("cell.step", "cell.toml"):
        if (out / name).exists() and not overwrite:
            raise InputError(f"{out / name}: exists; pass --overwrite to replace the {what} cell in {out}")
    return out


def write_verified(cell: Cell, spec: RobotSpec, out: Path, write_step, *, replay: bool | None = None,
                   extra: dict[str, bytes] | None = None, tag: str = "repair") -> Report:
    """``write_step(path)`` writes the new cell.step; cell.toml is copied beside it in a hidden folder
    beside ``out``; the cell is read back and verified there, and only when it passes are its files
    (and ``extra``: name -> bytes) moved into ``out``. Returns the report of the cell read back."""
    from .. import files, pipeline
    from ..scene import config_path

    stage = out.absolute().parent / f".{out.name}.{tag}"
    shutil.rmtree(stage, ignore_errors=True)
    stage.mkdir(parents=True)
    try:
        write_step(stage / "cell.step")
        toml = config_path(Path(cell.source))
        if toml is not None and Path(toml).is_file():
            shutil.copyfile(toml, stage / "cell.toml")
        again = pipeline.read(stage, spec.name)  # the robot written for (a --robot override included)
        report = pipeline.check(again, spec, replay=replay)
        if report.ok:
            files.ensure_dir(out)
            for name in ("cell.step", "cell.toml"):
                if (stage / name).exists():
                    files.write_atomic(out / name, (stage / name).read_bytes())
            for name, data in sorted((extra or {}).items()):
                files.write_atomic(out / name, data)
        return report
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def write_repaired(result: RepairResult, cell: Cell, spec: RobotSpec, out: str | Path, *,
                   replay: bool | None = None, overwrite: bool = False) -> Report:
    """Write the repaired cell of an ok ``result`` into ``out`` and return its verification report
    (read back from the written files). A report that fails leaves ``out`` untouched: the caller
    reports it (exit 1)."""
    from ..scene.contain import contained

    out = check_out(cell, out, overwrite)
    if not cell.steps:
        raise InputError(f"{cell.source}: the cell has no step_* tool model to copy as the vias' tool model")
    first = next(s for s in _as_drawn(cell).steps if s.instance_path == cell.steps[0].instance_path)
    vias = placements(result, cell)

    def write_step(path: Path) -> None:
        contained(str(cell.source), _write_step, str(cell.source), str(path), vias, first.instance_path,
                  np.asarray(first.T_U_F), time_stamp())

    return write_verified(cell, spec, out, write_step, replay=replay)
