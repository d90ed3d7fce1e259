"""The FreeCAD add-on against the command line (issue 30): a cold ``olpsim verify`` against the first
and the second verify through the add-on, on the same cell.

    python bench/bench_freecad.py [--runs N] [--write]   # --write: update the section in bench/RESULTS.md

Each run is a fresh ``freecadcmd`` (bench/freecad_scenario.py) with the add-on installed into a
temporary home: *first* is from ``import olpsim_freecad`` to the first verify's answer (the worker
starts, imports the stack, preloads the kernel, FreeCAD exports the STEP, the worker verifies);
*second* is a verify after moving one tool model 20 mm (export and verify only). *Cold CLI* is
``olpsim verify DIR --json`` as a new process on the STEP and cell.toml FreeCAD exported. The cell
is tests/freecad/cell.py's (two tool models and a wall, the ABB IRB 120), with the MuJoCo replay on
(cell.toml's default). Medians of N runs.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SECTION = "## The FreeCAD add-on (`bench/bench_freecad.py`, issue 30)"


def _env(home: Path) -> dict:
    return {**os.environ, "HOME": str(home), "PYTHONPATH": str(ROOT)}


def one_run(home: Path, work: Path) -> dict:
    out = work / "result.json"
    env = {"HOME": str(home), "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "OLPSIM_BENCH_OUT": str(out),
           "OLPSIM_TESTS_FREECAD": str(ROOT / "tests" / "freecad")}
    subprocess.run([shutil.which("freecadcmd") or "freecadcmd", str(ROOT / "bench" / "freecad_scenario.py")],
                   cwd=work, env=env, capture_output=True, timeout=600, check=False)
    d = json.loads(out.read_text())
    if "error" in d:
        raise RuntimeError(d["error"])
    return d


def cold_cli(folder: str, home: Path) -> float:
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "olpsim", "verify", folder, "--json"], env=_env(home),
                       capture_output=True, timeout=600, check=False)
    took = time.perf_counter() - t
    if r.returncode != 0:
        raise RuntimeError(r.stderr.decode())
    return took


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--write", action="store_true")
    a = ap.parse_args()
    started = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        home = Path(tmp) / "home"
        home.mkdir()
        subprocess.run([sys.executable, "-m", "olpsim", "freecad", "install"], env=_env(home), check=True,
                       capture_output=True)
        firsts, seconds, colds, samples = [], [], [], 0
        for i in range(a.runs):
            work = Path(tmp) / f"run{i}"
            work.mkdir()
            d = one_run(home, work)
            assert d["ok"] == [True, True], d
            firsts.append(d["first_s"])
            seconds.append(d["second_s"])
            samples = d["samples"]
            colds.append(cold_cli(d["folder"], home))
            print(f"run {i}: first {d['first_s']:.3f} s, second {d['second_s']:.3f} s, cold CLI {colds[-1]:.3f} s")
    f, s, c = (statistics.median(x) for x in (firsts, seconds, colds))
    when = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    text = "\n".join([
        SECTION, "",
        f"Run {when} on {platform.processor() or platform.machine()} ({os.cpu_count()} cores), Python "
        f"{platform.python_version()}, FreeCAD's freecadcmd (Debian 0.20.2); medians of {a.runs} runs. Total "
        f"{time.time() - started:.0f} s. The machine is shared: timings carry noise of 10-30 %.", "",
        f"The cell: tests/freecad/cell.py (two tool models and a wall, ABB IRB 120), {samples} samples checked, "
        "MuJoCo replay on.", "",
        "| measure | median s | min s | max s |", "|---|---|---|---|",
        f"| cold CLI: `olpsim verify DIR --json` (a new process) | {c:.3f} | {min(colds):.3f} | {max(colds):.3f} |",
        f"| add-on, first verify (from `import olpsim_freecad`: worker start, export, verify) | {f:.3f} | "
        f"{min(firsts):.3f} | {max(firsts):.3f} |",
        f"| add-on, second verify (one tool model moved 20 mm: export, verify) | {s:.3f} | {min(seconds):.3f} | "
        f"{max(seconds):.3f} |", "",
        f"Second / first: **{s / f:.2f}** (goal ≤ 0.5); second / cold CLI: **{s / c:.2f}**.", ""])
    print(text)
    if a.write:
        sys.path.insert(0, str(ROOT / "bench"))
        from bench_sections import write_section

        write_section(ROOT / "bench" / "RESULTS.md", SECTION, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
