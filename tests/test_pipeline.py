"""One pipeline (issue 13): read -> plan -> solve -> verify -> emit, re-exported by the package."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
from pathlib import Path

import pytest

import olpsim
from olpsim import pipeline

ROOT = Path(__file__).resolve().parents[1]
EPOCH = "1767225600"  # the golden programs' SOURCE_DATE_EPOCH (tests/test_codegen_golden.py)


def readme_example() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("\n## Python API\n", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    return code


def test_the_readme_example_runs_and_emits_the_golden_program(monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    code = readme_example()
    assert "replay=False" in code  # fast: no MuJoCo
    ns: dict = {}
    exec(compile(code, "README.md (Python API)", "exec"), ns)
    assert ns["report"].ok and capsys.readouterr().out == ""  # pick_place passes: nothing printed
    assert {k: v.encode("ascii") for k, v in ns["files"].items()} == {
        "PICKPLACE.mod": (ROOT / "tests" / "golden" / "PICKPLACE.mod").read_bytes()}


def test_the_package_re_exports_the_pipeline():
    assert olpsim.read is pipeline.read and olpsim.solve is pipeline.solve and olpsim.emit is pipeline.emit
    assert olpsim.check is pipeline.check and olpsim.run is pipeline.run
    # olpsim.plan and olpsim.verify are the stage packages too: callable, whatever was imported first
    import importlib

    importlib.import_module("olpsim.plan.ir")
    importlib.import_module("olpsim.verify.run")
    assert callable(olpsim.plan) and callable(olpsim.verify) and olpsim.plan.ir.Program
    from olpsim import plan, verify

    assert plan is olpsim.plan and verify is olpsim.verify
    with pytest.raises(AttributeError):
        olpsim.no_such_stage  # noqa: B018


def test_import_olpsim_stays_light():
    """The command line imports olpsim first: no numpy, no stage, until a stage is used."""
    code = ("import sys, olpsim; print(sorted(m for m in sys.modules if m.startswith('olpsim') or m == 'numpy')); "
            "from olpsim import plan, verify; print(callable(plan) and callable(verify))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={"PYTHONPATH": str(ROOT), "PATH": ""}).stdout.splitlines()
    assert out[0] == "['olpsim', 'olpsim.version']" and out[1] == "True"


def test_verify_takes_the_solved_program_and_neither_plans_nor_solves(monkeypatch):
    from olpsim.ik import program as ik_program
    from olpsim.plan import build as plan_build
    from olpsim.robot import robot_for

    cell = pipeline.read(ROOT / "examples" / "pick_place")
    spec = robot_for(cell.config)
    solved = pipeline.solve(pipeline.plan(cell, spec), spec)

    def forbidden(*a, **k):
        raise AssertionError("verify must not plan or solve")

    monkeypatch.setattr(plan_build, "build_program", forbidden)
    monkeypatch.setattr(ik_program, "solve_program", forbidden)
    monkeypatch.setattr(ik_program, "solve_wraparound", forbidden)
    report = pipeline.verify(solved, cell, spec, replay=False)
    assert report.ok and report.solved is solved
    assert olpsim.verify(solved, cell, replay=False).to_json() == report.to_json()


def test_check_and_run(tmp_path):
    laps: dict = {}
    cell = pipeline.read(ROOT / "examples" / "faults" / "wall_linear")
    report = pipeline.check(cell, replay=False, timings=laps)
    assert not report.ok and {"setup", "plan", "ik", "checks", "replay"} <= set(laps)
    assert report.solved.program.name == "WALL_LINEAR"
    from olpsim.codegen import CodegenError

    with pytest.raises(CodegenError, match="verification failed"):
        pipeline.emit(report, cell)
    failed, files = pipeline.run(ROOT / "examples" / "faults" / "wall_linear", replay=False)
    assert files == {} and failed.to_json() == report.to_json()


def test_a_read_back_that_differs_is_an_emit_mismatch(monkeypatch):
    """A post that writes what was not verified (here: every MoveL's speed doubled) is caught by the
    read-back before anything is returned: EmitMismatch, its differences as data."""
    from olpsim.codegen.rapid.post import RapidPost

    cell = pipeline.read(ROOT / "examples" / "pick_place")
    report = pipeline.check(cell, replay=False)
    real = RapidPost.speed
    monkeypatch.setattr(RapidPost, "speed", lambda self, sp: real(self, dataclasses.replace(sp, tcp=2 * sp.tcp)))
    with pytest.raises(pipeline.EmitMismatch, match=r"PICKPLACE\.mod:37: tcp of #3") as e:
        pipeline.emit(report, cell)
    assert list(e.value.files) == ["PICKPLACE.mod"]
    assert {d.code for d in e.value.problems} == {"tcp"}


def _report_json(report) -> dict:
    import json

    from olpsim.files import clean

    return json.loads(json.dumps(clean(report.to_json())))


def test_a_replay_that_cannot_run_is_said_so_not_dropped(monkeypatch):
    """Issue 13: MuJoCo missing, or the replay raising, is a note and ``replay.ran: false``."""
    cell = pipeline.read(ROOT / "examples" / "pick_place")
    monkeypatch.setitem(sys.modules, "olpsim.verify.replay", None)  # import olpsim.verify.replay fails
    r = pipeline.check(cell, replay=True)
    assert r.ok  # the checks stand on their own
    (note,) = [n for n in r.notes if n.code == "replay"]
    assert "MuJoCo cannot be imported" in note.text
    assert f"note: {note}" in r.text()
    assert _report_json(r)["replay"]["ran"] is False and "cannot be imported" in _report_json(r)["replay"]["reason"]
    monkeypatch.undo()

    from olpsim.verify import replay as replay_module

    def broken(*a, **k):
        raise RuntimeError("the model would not compile")

    monkeypatch.setattr(replay_module, "replay", broken)
    r = pipeline.check(cell, replay=True)
    assert [n.text for n in r.notes if n.code == "replay"] == [
        "MuJoCo replay not run: the replay failed (RuntimeError: the model would not compile)"]
    assert r.to_json()["replay"] == {"ran": False,
                                     "reason": "the replay failed (RuntimeError: the model would not compile)"}


def test_cell_toml_decides_the_replay_and_the_flag_overrides_it(tmp_path, monkeypatch):
    import shutil

    from olpsim.verify import replay as replay_module

    ran = []
    def counted(*a, **k):
        ran.append(1)
        raise RuntimeError("stop here")

    monkeypatch.setattr(replay_module, "replay", counted)
    src = ROOT / "examples" / "pick_place"
    shutil.copy(src / "cell.step", tmp_path / "cell.step")
    toml = (src / "cell.toml").read_text()
    (tmp_path / "cell.toml").write_text(toml.replace("[verify]\n", "[verify]\nreplay = false\n"))
    cell = pipeline.read(tmp_path)
    assert cell.config.verify.replay is False
    r = pipeline.check(cell)  # None: as cell.toml says
    assert not ran and r.replay is None and not [n for n in r.notes if n.code == "replay"]
    pipeline.check(cell, replay=True)  # the caller (a flag) wins
    assert ran == [1]
    assert pipeline.read(src).config.verify.replay is True  # the default


def test_an_unreachable_program_says_why_it_was_not_replayed():
    r = pipeline.check(pipeline.read(ROOT / "examples" / "faults" / "unreachable"), replay=True)
    assert r.replay == {"ran": False, "reason": "a motion is unreachable: the trajectory stops before it"}
