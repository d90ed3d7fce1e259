"""Read the robot cell: a STEP assembly (OCP/XCAF) plus ``cell.toml`` -> a frozen :class:`Cell`.

``load_cell(path)`` is the stage's entry point. Reading STEP imports OCP, which
takes a second or two; the modules that need it import it lazily.
"""

from __future__ import annotations

import math
from pathlib import Path

from .cell import Body, Cell, CellPath, Frame, Orient, RobotBase, Step
from .config import CellConfig, Operation, default_config, load_config
from .examples import config_path, example_names, examples_dir, resolve_cell
from .geometry import ArcParams, Mesh, Segment, SplineParams

__all__ = [
    "ArcParams", "Body", "Cell", "CellConfig", "CellPath", "Frame", "Mesh", "Operation", "Orient",
    "RobotBase", "Segment", "SplineParams", "Step", "config_path", "default_config", "example_names",
    "examples_dir", "load_cell", "load_config", "preload_kernel", "read_cell", "resolve_cell",
]


def read_cell(step_path, config: CellConfig | None = None, meanwhile=None) -> Cell:
    """The cell of one STEP file with the given settings (defaults when ``config`` is None).

    ``meanwhile()``, when given, runs in this process while the reader's child
    reads the file (on a second core): the caller's chance to import what its
    later stages need.
    """
    from .. import interrupt
    from .contain import can_fork, start
    from .step_check import check_step_text

    cfg = config or default_config()
    # OCCT runs in a forked child: a kernel crash on a malformed file is an InputError, not a dead process.
    # This process never imports OCP (the reader's module is imported in the child only). While the child
    # reads, this process checks the file as text (the checks that would otherwise come first in the child)
    # and runs ``meanwhile``; a problem the text check finds is reported, and the child stopped, as before.
    forked = can_fork()
    pending = start(str(step_path), _read_step, step_path, deviation=cfg.mesh.deviation_mm / 1000.0,
                    angle=math.radians(cfg.mesh.angle_deg), chord_tol=cfg.path.chord_tol_mm / 1000.0,
                    seam_step=cfg.process.sample_mm / 1000.0,
                    check=not forked)
    try:
        if forked:
            _checked(check_step_text, step_path)
        if meanwhile is not None:  # an error here wins over one the child may report (both are bugs or bad input)
            meanwhile()
        interrupt.check()  # a Ctrl-C that an imported library swallowed during meanwhile() still ends the run
    except BaseException:
        pending.cancel()
        raise
    sf = pending.result()
    from .build import build_cell

    return build_cell(sf, cfg)


def preload_kernel() -> None:
    """Import OCP (and the reader) in this process, for a process that reads many cells (a regress
    worker): every reader child then inherits the kernel instead of importing it (0.5 s) again.
    A single command does not call it: there, the child's import overlaps the parent's own."""
    from . import step_reader  # noqa: F401


def _checked(fn, step_path) -> None:
    """``fn(step_path)``, any error but InputError reported as one about the file (as the child does)."""
    from ..errors import InputError

    try:
        fn(step_path)
    except InputError:
        raise
    except Exception as e:  # a check that trips over a malformed file is still bad input, exit 2
        raise InputError(f"could not read {step_path}: {type(e).__name__}: {e}") from None


def _read_step(step_path, **kw):
    from .step_reader import read_step

    return read_step(step_path, **kw)


def load_cell(cell: str | Path | None = None, robot: str | None = None, meanwhile=None) -> Cell:
    """The cell at ``cell`` (a STEP file or a directory holding cell.step; None: the bundled example).

    ``cell.toml`` next to the STEP file is read when it exists; ``robot``
    (the --robot flag) overrides its robot. ``meanwhile``: see :func:`read_cell`.
    """
    step, _ = resolve_cell(cell)
    return read_cell(step, load_config(config_path(step), robot=robot), meanwhile=meanwhile)
