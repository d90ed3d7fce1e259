"""End-to-end speed and scaling (issue 10), each figure beside a peer measured in the same run.

    python bench/bench_e2e.py [--sizes 10 100 1000 10000] [--baseline REV] [--repeat 3] [--write]

1. ``olpsim emit`` on each bundled example as a user runs it (a fresh process: interpreter start
   and imports included; the MuJoCo replay on), best of ``--repeat``. Peer: a bare
   ``python -c "import OCP, pinocchio, coal, mujoco, trimesh, scipy.interpolate"``, what loading
   olpsim's stack costs before any work. With ``--baseline REV`` the same command is also timed on
   that git revision of olpsim (checked out into a temporary folder, run through PYTHONPATH) in
   this run: the before/after of the optimisation.
2. The same run split by stage, in a fresh process: start (interpreter + ``olpsim.scene``),
   read (STEP, in its child, while the parent imports the later stages), plan, IK, checks,
   replay, emit (render + read-back). Peer: OCCT alone reading the same file
   (``STEPCAFControl_Reader`` ReadFile + Transfer, names on, OCP already imported).
3. Scaling: synthetic cells (``bench/synthetic.py``: a grid of N targets and N/10 paths in reach
   of an IRB 120) with N = 10 ... 10,000, each in a fresh process: time per stage, time per
   target, peak memory (max RSS of the parent and of the reader's child), and the OCCT-alone
   read as the peer. Goals: time per target within 1.2x from one decade to the next; <= 2 GB
   at 10,000 targets; <= 5 s end to end per bundled example.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
#: Subprocesses run here, never in the checkout: ``python -m``/``-c`` put the working directory first on
#: sys.path, which would shadow a --baseline revision on PYTHONPATH with the checkout's olpsim.
RUN_DIR = Path(tempfile.gettempdir())
STACK = "import OCP, pinocchio, coal, mujoco, trimesh, scipy.interpolate"


def wall(cmd, n=3, env=None) -> float:
    best = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        p = subprocess.run(cmd, check=False, capture_output=True, env=env, timeout=3600, cwd=RUN_DIR)
        best = min(best, time.perf_counter() - t)
        if p.returncode not in (0, 1):
            raise SystemExit(f"{cmd}: exit {p.returncode}\n{p.stderr.decode(errors='replace')}")
    return best


# One cell through every stage, in a fresh process, as `olpsim emit` runs them. Tolerant of an
# older olpsim (a --baseline revision): without verify(timings=...) plan/ik/checks are one figure.
STAGES = r"""
import json, resource, sys, time
t_start = time.perf_counter()
try:  # what the command line of this revision does before numpy loads
    from olpsim.cli import _single_threaded_blas
    _single_threaded_blas()
except ImportError:
    pass
from olpsim.scene import load_cell
t = {"start": time.perf_counter() - t_start}
replay = sys.argv[2] == "1"
try:
    from olpsim.cli._warm import stage_imports
    warm = stage_imports(replay=replay, codegen=True)
    def meanwhile():
        t0 = time.perf_counter(); warm(); t["imports"] = time.perf_counter() - t0
except ImportError:
    meanwhile = None
t0 = time.perf_counter()
cell = load_cell(sys.argv[1], meanwhile=meanwhile) if meanwhile else load_cell(sys.argv[1])
t["read"] = time.perf_counter() - t0
from olpsim.robot import robot_for
try:  # plan + solve + verify, through the pipeline (a revision before it: verify(cell, ...) did all three)
    from olpsim.pipeline import check as verify
except ImportError:
    from olpsim.verify.run import verify
spec = robot_for(cell.config)
t0 = time.perf_counter()
laps = {}
try:
    rep = verify(cell, spec, replay=replay, timings=laps)
    t.update({k: laps.get(k, 0.0) for k in ("plan", "ik", "checks", "replay")})
    t["plan"] += laps.get("setup", 0.0)
except TypeError:
    rep = verify(cell, spec, replay=replay)
    t["checks"] = time.perf_counter() - t0
t0 = time.perf_counter()
from olpsim.codegen import compare, job_from_report, post_for
if rep.ok:
    job = job_from_report(rep, cell, spec=spec)
    files = post_for(spec.language).render(job)
    assert not compare(job, files, spec.language)
t["emit"] = time.perf_counter() - t0
t["total"] = time.perf_counter() - t_start
t.update(samples=rep.samples, targets=len(cell.steps), paths=len(cell.paths), ok=rep.ok,
         rss_parent_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
         rss_child_mb=resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0)
print(json.dumps(t))
"""

# The peer for the read stage: OCCT alone in a fresh process, importing OCP and reading with the settings
# olpsim uses (olpsim's reader child imports OCP too), without tessellation, naming or checks.
BARE_READ = r"""
import json, sys, time
t0 = time.perf_counter()
from OCP.STEPCAFControl import STEPCAFControl_Reader
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDocStd import TDocStd_Document
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_DocumentTool
doc = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
XCAFApp_Application.GetApplication_s().InitDocument(doc)
XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 1.0)
r = STEPCAFControl_Reader(); r.SetNameMode(True)
r.ReadFile(sys.argv[1]); t1 = time.perf_counter()
r.Transfer(doc); t2 = time.perf_counter()
print(json.dumps({"parse": t1 - t0, "transfer": t2 - t1, "read": t2 - t0}))
"""


def _json_run(code: str, args, env=None) -> dict:
    p = subprocess.run([PY, "-c", code, *map(str, args)], capture_output=True, text=True, timeout=7200, env=env,
                       cwd=RUN_DIR)
    if p.returncode != 0:
        raise SystemExit(p.stderr)
    return json.loads(p.stdout.strip().splitlines()[-1])


def stages(step: Path, replay: bool, env=None) -> dict:
    return _json_run(STAGES, [step, "1" if replay else "0"], env)


def bare_read(step: Path, n: int = 1) -> float:
    return min(_json_run(BARE_READ, [step])["read"] for _ in range(n))


def checkout(rev: str, into: Path) -> Path:
    """``rev`` of this repository as a plain folder (git archive), for --baseline."""
    into.mkdir(parents=True, exist_ok=True)
    arc = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=arc, check=True)
    return into


def _versions() -> str:
    out = []
    for d in ("numpy", "pin", "coal", "mujoco", "cadquery-ocp-novtk", "trimesh", "scipy"):
        try:
            out.append(f"{d} {metadata.version(d)}")
        except metadata.PackageNotFoundError:
            pass
    return ", ".join(out)


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="*", default=[10, 100, 1000, 10000])
    ap.add_argument("--baseline", metavar="REV", help="also time `olpsim emit` and the scaling at this git revision")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args(argv)
    t_all = time.perf_counter()
    env = dict(os.environ, SOURCE_DATE_EPOCH="1765584000")
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # both revisions run from their byte-code caches, as installed
    tmp = Path(tempfile.mkdtemp(prefix="olpsim_bench_e2e_"))
    base_env = None
    if args.baseline:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", args.baseline], capture_output=True,
                             text=True, check=True).stdout.strip()
        base_env = dict(env, PYTHONPATH=str(checkout(args.baseline, tmp / "baseline")))
        probe = subprocess.run([PY, "-c", "import olpsim; print(olpsim.__file__)"], capture_output=True, text=True,
                               env=base_env, cwd=RUN_DIR).stdout
        assert probe.startswith(str(tmp / "baseline")), f"the baseline run would import {probe}"
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                          text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    head += " (plus uncommitted changes)" if dirty else ""
    out = ["## End to end and scaling (issue 10)", "",
           f"Run {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} on {_cpu()} ({os.cpu_count()} cores), "
           f"CPython {platform.python_version()}, {platform.system()} {platform.release()}; {_versions()}. "
           f"olpsim at {head}"
           + (f"; baseline {rev}" if args.baseline else "") + ". `python bench/bench_e2e.py"
           + (f" --baseline {args.baseline}" if args.baseline else "") + "`. All figures from this one run; "
           "the machine is shared, so timings carry 10-30 % noise between runs.", "",
           f"### `olpsim emit` on the bundled examples (fresh process, replay on; best of {args.repeat})", "",
           f"Peer: `python -c \"{STACK}\"`, loading olpsim's libraries one after the other and doing nothing.", ""]
    peer = wall([PY, "-c", STACK], n=args.repeat, env=env)
    head_cols = "| example | olpsim emit | peer: import the stack | emit / peer |"
    rule = "|---|---|---|---|"
    if args.baseline:
        head_cols += f" before ({rev}) | after / before |"
        rule += "---|---|"
    out += [head_cols + " goal <= 5 s |", rule + "---|"]
    for name in ("pick_place", "obstacle_path"):
        cmd = [PY, "-m", "olpsim", "emit", str(ROOT / "examples" / name), "--out", str(tmp / name), "--overwrite"]
        t = wall(cmd, n=args.repeat, env=env)
        row = f"| {name} | {t:.2f} s | {peer:.2f} s | {t / peer:.2f}x |"
        if args.baseline:
            tb = wall(cmd[:-2] + [str(tmp / (name + "_base")), "--overwrite"], n=args.repeat, env=base_env)
            row += f" {tb:.2f} s | {t / tb:.2f}x |"
        out.append(row + f" {'met' if t <= 5 else 'NOT met'} |")

    cols = ("start", "imports", "read", "plan", "ik", "checks", "replay", "emit", "total")
    out += ["", "### By stage (fresh process, replay on, one run, s)", "",
            "*start*: interpreter and `olpsim.scene`; *imports*: the later stages' libraries, imported by the "
            "parent while the reader's child reads; *read*: from the fork to the built cell (the child imports OCP, "
            "reads, tessellates and names; it overlaps *imports*, so it is at least as long); *checks*: timing, "
            "limits, singularities, collision and clearance; *emit*: render and read back. Peer: OCCT alone in a "
            "fresh process (import OCP, ReadFile, Transfer).", "",
            "| example | " + " | ".join(cols) + " | peer: OCCT read | read / peer |",
            "|---|" + "---|" * (len(cols) + 2)]
    for name in ("pick_place", "obstacle_path"):
        step = ROOT / "examples" / name / "cell.step"
        s = stages(step, True, env)
        pr = bare_read(step, n=args.repeat)
        out.append(f"| {name} | " + " | ".join(f"{s.get(k, float('nan')):.2f}" for k in cols)
                   + f" | {pr:.3f} | {s['read'] / pr:.2f}x |")

    sys.path.insert(0, str(ROOT / "bench"))
    from synthetic import write_cell

    out += ["", "### Scaling: synthetic cells (IRB 120; N sequence numbers: 9/10 targets, 1/10 paths)", "",
            "Each size in a fresh process, replay on. *per N*: the stages from read to emit over N, ms. *growth*: "
            "per N against the previous decade (the goal: <= 1.2x). *OCCT read*: the peer, OCCT alone on the same "
            "file. Max RSS: the larger of the parent and the reader's child.", ""]
    hdr = ("| N | samples | ok | read s | plan s | ik s | checks s | replay s | emit s | per N ms | growth | "
           "max RSS MB | OCCT read s | read / OCCT |")  # OCCT read: import OCP + ReadFile + Transfer
    rule = "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    if args.baseline:
        hdr += f" before ({rev}): per N ms | after / before |"
        rule += "---|---|"
    out += [hdr, rule]
    prev = None
    rows = []
    for n in args.sizes:
        step = write_cell(n, tmp / f"g{n}")
        s = stages(step, True, env)
        work = sum(s.get(k, 0.0) for k in ("read", "plan", "ik", "checks", "replay", "emit"))
        per = work / n * 1000
        growth = f"{per / prev:.2f}x" if prev else "-"
        pr = bare_read(step)
        row = (f"| {n} | {s['samples']} | {'pass' if s['ok'] else 'FAIL'} | {s['read']:.2f} | {s['plan']:.2f} | "
               f"{s['ik']:.2f} | {s['checks']:.2f} | {s['replay']:.2f} | {s['emit']:.2f} | {per:.2f} | {growth} | "
               f"{max(s['rss_parent_mb'], s['rss_child_mb']):.0f} | {pr:.2f} | {s['read'] / pr:.2f}x |")
        if args.baseline:
            b = stages(step, True, base_env)
            bwork = sum(b.get(k, 0.0) for k in ("read", "plan", "ik", "checks", "replay", "emit"))
            row += f" {bwork / n * 1000:.2f} | {work / bwork:.2f}x |"
        out.append(row)
        rows.append((n, per, prev, max(s['rss_parent_mb'], s['rss_child_mb']), pr, work, s['read']))
        prev = per
        print(row, file=sys.stderr, flush=True)
    if rows:
        grow = [(n, per / p) for n, per, p, *_ in rows if p]
        worst = max(grow, key=lambda g: g[1]) if grow else None
        n_big, _, _, rss_big, occt_big, work_big, read_big = rows[-1]
        out += [""]
        if worst:
            out.append(f"- Growth of the time per N from one decade to the next: at most **{worst[1]:.2f}x** "
                       f"(into N = {worst[0]}); goal <= 1.2x: {'met' if worst[1] <= 1.2 else 'NOT met'}.")
        own = [(r[0], (r[5] - r[4]) / r[0] * 1000) for r in rows]  # without OCCT's own read (the peer)
        own_grow = [(n, per / own[i - 1][1]) for i, (n, per) in enumerate(own) if i]
        if own_grow:
            w = max(own_grow, key=lambda g: g[1])
            per_n = ", ".join(f"{p:.2f} ms at N = {n}" for n, p in own)
            out.append(f"- The same without OCCT's read of the file (the peer column subtracted): at most "
                       f"**{w[1]:.2f}x** (into N = {w[0]}); per N {per_n}.")
        out.append(f"- Peak memory at N = {n_big}: **{rss_big:.0f} MB**; goal <= 2048 MB: "
                   f"{'met' if rss_big <= 2048 else 'NOT met'}.")
        out.append(f"- At N = {n_big}, OCCT alone reading the file takes {occt_big:.1f} s, "
                   f"{100 * occt_big / work_big:.0f} % of the whole run: OCCT's STEP transfer grows faster than "
                   f"N when one product is instanced N times (the tool model at every target), as the peer column "
                   f"shows. What olpsim adds to the read (read - OCCT: checks of the file, the instance tree, "
                   f"meshes, naming, the pipe) is "
                   + ", ".join(f"{r[6] - r[4]:.2f} s at N = {r[0]}" for r in rows) + ".")
    out += ["", f"Total {time.perf_counter() - t_all:.0f} s.", ""]
    shutil.rmtree(tmp, ignore_errors=True)
    text = "\n".join(out)
    print(text)
    if args.write:
        from bench_sections import write_section

        write_section(ROOT / "bench" / "RESULTS.md", "## End to end and scaling (issue 10)", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
