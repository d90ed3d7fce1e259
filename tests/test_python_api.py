"""The package-level functions are the pipeline's (issue 28): the README's Python API snippet runs, and
``olpsim.plan/verify/emit`` give the pipeline's results on obstacle_path, zones included."""

from __future__ import annotations

import os
import re
from pathlib import Path

import olpsim
from olpsim import pipeline
from olpsim.plan import ir
from olpsim.robot import robot_for

ROOT = Path(__file__).resolve().parents[1]


def test_the_readme_python_api_snippet_runs(capsys):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme[readme.index("## Python API"):]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)[:1]
    here = os.getcwd()
    os.chdir(ROOT)
    try:
        scope: dict = {}
        exec(compile(code, "README.md", "exec"), scope)  # noqa: S102 - the README's own example
    finally:
        os.chdir(here)
    assert scope["report"].ok and list(scope["files"]) == ["PICKPLACE.mod"]


def _zones(program: ir.Program) -> list[tuple[int, bool, float]]:
    return [(m.n, m.zone.fine, m.zone.radius) for m in ir.motions(program)]


def test_the_package_functions_are_the_pipelines_on_a_blended_inform_cell():
    cell = olpsim.read(ROOT / "examples" / "obstacle_path")
    spec = robot_for(cell.config)
    program = olpsim.plan(cell, spec)
    assert _zones(program) == _zones(pipeline.plan(cell, spec))
    assert sum(not fine for _, fine, _ in _zones(program)) > 100  # the position levels of cell.toml's pl_mm
    solved = olpsim.solve(program, spec)
    report = olpsim.verify(solved, cell, spec, replay=False)
    assert report.ok
    files = olpsim.emit(report, cell, spec)
    assert olpsim.readback(report, cell, files) == []
    _, again = pipeline.run(ROOT / "examples" / "obstacle_path", replay=False)
    assert again.keys() == files.keys()
