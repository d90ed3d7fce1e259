"""The cold command's time, and what ending it with ``os._exit`` saves (issue 29 item 12).

    python bench/bench_exit.py [--pairs 7] [--write]     # --write: update the section in bench/RESULTS.md

Each row is a fresh process timed from start to exit, as a user runs it, ``--pairs`` times:

- *before*: the command's whole run (:func:`olpsim.cli.run_command`), then the interpreter's
  ordinary exit, with its teardown (every extension module unloaded: OpenCASCADE's bindings,
  MuJoCo, Pinocchio, coal);
- *after*: the same run ending as ``olpsim`` now ends (:func:`olpsim.cli.console`: the clean-up,
  then ``os._exit``).

The two run pair by pair, alternately first, and the ratio is taken within each pair (the machine is
shared: a pair sees the same load). Beside them the floor: ``python -c 'import OCP.STEPControl'``,
the CAD kernel's import alone, with the ordinary exit and with ``os._exit`` (what the kernel's
teardown alone costs). Wall and CPU seconds, medians over the pairs.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
RUN_DIR = Path(tempfile.gettempdir())  # never the checkout: -c puts the working directory on sys.path
BEFORE = "import sys; sys.argv[0] = 'olpsim'; from olpsim.cli import run_command; sys.exit(run_command())"
AFTER = "import sys; sys.argv[0] = 'olpsim'; from olpsim.cli import console; console()"
FLOOR_BEFORE = "import OCP.STEPControl"
FLOOR_AFTER = "import os, OCP.STEPControl; os._exit(0)"
HEADING = "## Ending a command (issue 29)"


def once(argv: list[str], env: dict) -> tuple[float, float]:
    """(wall s, CPU s) of one run: CPU is user + system of the process and the children it reaped."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(argv, capture_output=True, env=env, cwd=RUN_DIR, timeout=600, check=False)
    took = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise SystemExit(f"{argv}: exit {p.returncode}\n{p.stderr.decode(errors='replace')}")
    return took, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def pairs(before: list[str], after: list[str], n: int, env: dict) -> tuple[list, list]:
    b, a = [], []
    for i in range(n):
        if i % 2:
            a.append(once(after, env))
            b.append(once(before, env))
        else:
            b.append(once(before, env))
            a.append(once(after, env))
    return b, a


def row(what: str, b: list, a: list) -> str:
    cells = [what]
    for j in (0, 1):  # wall, CPU
        x, y = [v[j] for v in b], [v[j] for v in a]
        ratios = [p / q for p, q in zip(x, y, strict=True)]
        cells += [f"{statistics.median(x):.2f}", f"{statistics.median(y):.2f}",
                  f"**{statistics.median(ratios):.2f}×** ({min(ratios):.2f}-{max(ratios):.2f})"]
    return "| " + " | ".join(cells) + " |"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=7)
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args(argv)
    t_all = time.perf_counter()
    tmp = Path(tempfile.mkdtemp(prefix="olpsim_bench_exit_"))
    env = dict(os.environ, SOURCE_DATE_EPOCH="1767225600",
               PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    env.pop("OLPSIM_NO_FORK", None)
    pick = str(ROOT / "examples" / "pick_place")
    commands = [
        ("`olpsim emit` examples/pick_place", ["emit", pick, "--out", str(tmp / "out"), "--overwrite"]),
        ("`olpsim inspect` examples/pick_place", ["inspect", pick]),
    ]
    lines = [HEADING, "",
             f"Run {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, CPython {platform.python_version()}, "
             f"{platform.system()} {platform.release()}, {os.cpu_count()} cores (shared). `python bench/bench_exit.py "
             f"--pairs {args.pairs}`: {args.pairs} pairs per row, each pair *before* (the command's run, then the "
             "interpreter's ordinary exit and teardown) and *after* (the same run ending as `olpsim` now ends: its "
             "clean-up, then `os._exit`, olpsim/cli/_exit.py), alternately first; the ratio is taken within each "
             "pair. Wall seconds from process start to exit, and CPU seconds (user + system of the process and "
             "of the children it reaped: less moved by the other jobs on a shared machine); medians, and the "
             "median of the pairs' ratios with their range.", "",
             f"Load average at the start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.", "",
             "| run | wall before s | wall after s | wall before / after | CPU before s | CPU after s | "
             "CPU before / after |",
             "|---|---|---|---|---|---|---|"]
    try:
        for what, cmd in commands:
            b, a = pairs([PY, "-c", BEFORE, *cmd], [PY, "-c", AFTER, *cmd], args.pairs, env)
            lines.append(row(what, b, a))
        b, a = pairs([PY, "-c", FLOOR_BEFORE], [PY, "-c", FLOOR_AFTER], args.pairs, env)
        lines.append(row("floor: `python -c 'import OCP.STEPControl'`", b, a))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    lines += ["", "The floor is the CAD kernel's import alone; its *before - after* is what unloading OpenCASCADE's "
              "bindings costs at the interpreter's exit. A command's own *before - after* is the teardown of what "
              "its process imported: `emit` reads the STEP file in a forked child (which already ends with "
              "`os._exit`), so its parent unloads MuJoCo, Pinocchio, coal, trimesh and scipy, not OpenCASCADE.", "",
              f"Total {time.perf_counter() - t_all:.0f} s.", ""]
    sys.path.insert(0, str(ROOT / "bench"))
    from bench_sections import publish

    publish(HEADING, "\n".join(lines), args.write)
    return 0


if __name__ == "__main__":
    sys.exit(main())
