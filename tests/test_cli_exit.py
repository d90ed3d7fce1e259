"""Issue 29 item 12: the ``olpsim`` command ends with ``os._exit`` once its output is written and
flushed and its own clean-up has run (:mod:`olpsim.cli._exit`), not through the interpreter's
teardown (OpenCASCADE's bindings alone took 0.4 s to unload).

Every case runs the command in a subprocess of its own session (its own process group) and checks
its exit status, that every file it wrote is whole (byte for byte what ``main()`` writes in
process), that what it printed arrived, and that no process of its group is left. A probe module
shows which way the process ended: an ``atexit`` handler and a non-daemon thread (both must have
run: the clean-up the command relies on), a helper process a library left running (it must
not outlive the command) and an object that only the interpreter's teardown
deletes (it must not have been)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests._cells import EPOCH, run

ROOT = Path(__file__).resolve().parent.parent
PICK = ROOT / "examples" / "pick_place"
UNREACHABLE = ROOT / "examples" / "faults" / "unreachable"

#: The command with the probe: ``python -c PROBE OUT ARGS...``.
PROBE = r"""
import atexit, os, subprocess, sys, threading, time
out = sys.argv.pop(1)
# a library's helper process left running (glfw's import runs one that waits for a line on stdin)
helper = subprocess.Popen([sys.executable, "-c", "import sys, time; time.sleep(60); print('helper outlived olpsim')"])

def at_exit():
    print("probe: atexit ran")  # buffered: it must still be flushed

atexit.register(at_exit)

def late():
    time.sleep(0.3)
    with open(os.path.join(out, "thread.txt"), "w") as f:
        f.write("joined\n")

threading.Thread(target=late).start()  # not a daemon: an ordinary exit waits for it

class Teardown:  # deleted only when the interpreter tears down the __main__ module
    def __del__(self, write=os.write):
        write(1, b"probe: teardown\n")

kept = Teardown()
sys.argv[0] = "olpsim"
from olpsim.cli import console
console()
"""


def _env() -> dict:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "SOURCE_DATE_EPOCH": EPOCH}
    env.pop("OLPSIM_NO_FORK", None)
    return env


def _group_empty(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return True
    return False


def _command(tmp: Path, *argv: str) -> tuple[int, str, str]:
    """``olpsim ARGV`` with the probe, in its own session; (status, stdout, stderr) once its group is empty."""
    tmp.mkdir(parents=True, exist_ok=True)
    p = subprocess.Popen([sys.executable, "-c", PROBE, str(tmp), *argv], cwd=tmp, env=_env(),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = p.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, 9)
        p.communicate()
        raise AssertionError(f"olpsim {' '.join(argv)} did not end") from None
    end = time.monotonic() + 5.0  # the group's last member may still be on its way out
    while not _group_empty(p.pid) and time.monotonic() < end:
        time.sleep(0.02)
    assert _group_empty(p.pid), f"a process of olpsim {argv[0]}'s group outlived it"
    return p.returncode, out, err


def _ended_by_olpsim(tmp: Path, out: str) -> None:
    assert out.endswith("probe: atexit ran\n"), out[-500:]  # the handler ran, its output flushed, last
    assert "probe: teardown" not in out  # no interpreter teardown
    assert (tmp / "thread.txt").read_text() == "joined\n"  # the thread was joined before the end


def test_emit_ends_with_its_files_whole_and_no_child_left(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    rc, _, err = run(["emit", str(PICK), "--out", str(tmp_path / "ref" / "out"), "--report",
                      str(tmp_path / "ref" / "rep")], capsys)  # in process: the reference files
    assert rc == 0, err
    run_dir = tmp_path / "run"
    rc, out, err = _command(run_dir, "emit", str(PICK), "--out", str(tmp_path / "ref2" / "out"), "--report",
                            str(tmp_path / "ref2" / "rep"))
    assert rc == 0, err
    _ended_by_olpsim(run_dir, out)
    assert out.startswith("PASS: ") and "wrote " in out
    for sub in ("out", "rep"):
        names = sorted(p.name for p in (tmp_path / "ref" / sub).iterdir())
        assert names == sorted(p.name for p in (tmp_path / "ref2" / sub).iterdir()) and names
        for name in names:
            a = (tmp_path / "ref" / sub / name).read_bytes()
            b = (tmp_path / "ref2" / sub / name).read_bytes()
            if name.endswith(".json"):  # the report records its own folder
                a, b = (json.dumps({k: v for k, v in json.loads(x).items() if k != "emitted"}) for x in (a, b))
            assert a == b, name
    assert (tmp_path / "ref2" / "out" / "PICKPLACE.mod").read_text().rstrip().endswith("ENDMODULE")


def test_a_long_json_output_arrives_whole(tmp_path):
    rc, out, err = _command(tmp_path, "plan", str(PICK), "--json")
    assert rc == 0, err
    _ended_by_olpsim(tmp_path, out)
    j = json.loads(out[: -len("probe: atexit ran\n")])
    assert j["name"] == "PICKPLACE" and len(j["instructions"]) > 20


@pytest.mark.parametrize(("cell", "status"), [(UNREACHABLE, 1), (ROOT / "no_such_cell", 2)],
                         ids=["verification-fails", "bad-input"])
def test_the_exit_status_is_kept(tmp_path, cell, status):
    rc, out, err = _command(tmp_path, "emit", str(cell), "--out", str(tmp_path / "out"), "--no-replay")
    assert rc == status, err
    _ended_by_olpsim(tmp_path, out)
    written = sorted(p.name for p in (tmp_path / "out").iterdir()) if (tmp_path / "out").exists() else []
    if status == 1:  # the report says why; no program
        assert written == ["report.json"] and not json.loads((tmp_path / "out" / "report.json").read_text())["ok"]
    else:
        assert written == [] and err.startswith("olpsim: error: ") and len(err.strip().splitlines()) == 1


def test_regress_ends_with_its_pool_and_resource_tracker(tmp_path):
    """A spawned worker pool starts multiprocessing's resource tracker, a child of the command: it is
    stopped and waited for (it removes what it tracks), not left to notice that the command is gone."""
    import shutil

    cells = tmp_path / "cells"
    shutil.copytree(UNREACHABLE, cells / "unreachable")
    rc, out, err = _command(tmp_path / "run", "regress", str(cells), "-j", "1", "--no-replay", "--quiet")
    assert rc == 0, err
    _ended_by_olpsim(tmp_path / "run", out)
    assert "regress: all 1 cell(s) meet their expectation" in out
    assert "leaked" not in err, err  # the tracker's warning of semaphores nobody removed
