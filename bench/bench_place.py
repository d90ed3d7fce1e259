"""``olpsim place``: candidates per second in each stage, on local processes and on a local Ray.

    python bench/bench_place.py [--sizes 4,8] [--workers 2] [--write]   # --write: update bench/RESULTS.md

On examples/place_cell (an IRB 120 whose last place is out of reach as drawn):

- stage 1 (batch IK, :func:`olpsim.place.reach.reach`): every candidate of a square region against
  every target, at two region sizes; candidates per second and the cost of one candidate;
- stage 2 (full verification, :func:`olpsim.pipeline.check` with the cell's own settings: the MuJoCo
  replay included) of the best K, at two K, on each engine with the same workers: the start-up
  (local: the spawned processes import the stack and read the cell; Ray: ``ray.init`` and the
  actors doing the same), the tasks' wall time, the verifications' own seconds measured inside
  the workers, and the engine's overhead per task = (wall x workers - the verifications' seconds)
  / K, against the mean verification;
- the cost model ``wall ~ K x cost / workers`` (cost: the mean verification) against the wall
  measured, at both K; and a Ray round trip of an empty actor call (what a task adds at the least).

Both engines run in the same process, one after the other, on the same machine.
"""

from __future__ import annotations

import argparse
import datetime as dt
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

CELL = ROOT / "examples" / "place_cell"


def stage1(n_side: int) -> dict:
    from olpsim import pipeline
    from olpsim.place import candidates, parse_region
    from olpsim.place.reach import reach, study_targets
    from olpsim.robot import robot_for

    cell = pipeline.read(CELL)
    spec = robot_for(cell.config)
    step = 300.0 / (n_side - 1)
    cs = candidates(parse_region("x=-100..200,y=-150..150"), cell.T_U_M, step, 15.0)
    tg = study_targets(cell, spec)
    best = min(_timed(lambda: reach(cell, spec, cs, tg)) for _ in range(3))
    return {"candidates": len(cs), "targets": len(tg.T_U_F), "s": best, "per_s": len(cs) / best,
            "us_per_candidate": best / len(cs) * 1e6}


def _timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def stage2(engine: str, k: int, workers: int) -> dict:
    from olpsim import pipeline
    from olpsim.place import parse_region, place

    cell = pipeline.read(CELL)
    t = time.perf_counter()
    r = place(cell, parse_region("x=0..150,y=-100..100"), step_mm=25.0, top=k, engine=engine, workers=workers)
    total = time.perf_counter() - t
    run = r.run
    assert run is not None and len(run.results) == k and r.ok
    costs = [x["seconds"] for x in run.results]
    mean = statistics.mean(costs)
    wall = run.wall_s
    overhead = (wall * workers - sum(costs)) / k
    return {"engine": engine, "k": k, "workers": workers, "startup_s": run.startup_s, "wall_s": wall,
            "total_s": total, "mean_verify_s": mean, "overhead_s": overhead, "model_s": k * mean / workers,
            "per_s": k / wall, "best": r.ranked[0].candidate.index}


def ray_round_trip(n: int = 200) -> float:
    import ray

    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:
        @ray.remote(num_cpus=1)
        class Echo:
            def ping(self) -> bool:
                return True

        a = Echo.remote()  # type: ignore[attr-defined]
        ray.get(a.ping.remote())
        t = time.perf_counter()
        for _ in range(n):
            ray.get(a.ping.remote())
        return (time.perf_counter() - t) / n
    finally:
        ray.shutdown()


SECTION = "## Placement studies (`bench/bench_place.py`, issue 34)"


def table(s1: list[dict], s2: list[dict], rtt: float) -> str:
    out = ["| stage 1: candidates | targets | s (best of 3) | candidates/s | us per candidate |",
           "|---|---|---|---|---|"]
    out += [f"| {r['candidates']} | {r['targets']} | {r['s']:.3f} | {r['per_s']:.0f} | {r['us_per_candidate']:.1f} |"
            for r in s1]
    out += ["", "| stage 2: engine | K | workers | start-up s | wall s | candidates/s | mean verification s | "
                "overhead per task s | overhead / verification | model K x cost / workers s | model / wall |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in s2:
        out.append(f"| {r['engine']} | {r['k']} | {r['workers']} | {r['startup_s']:.2f} | {r['wall_s']:.2f} | "
                   f"{r['per_s']:.2f} | {r['mean_verify_s']:.3f} | {r['overhead_s']:.3f} | "
                   f"{r['overhead_s'] / r['mean_verify_s']:.0%} | {r['model_s']:.2f} | "
                   f"{r['model_s'] / r['wall_s']:.2f} |")
    out += ["", f"A Ray round trip of an empty actor call: {rtt * 1000:.2f} ms (mean of 200)."]
    return "\n".join(out) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="4,8", help="K values of stage 2")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--write", action="store_true")
    a = ap.parse_args()
    t0 = time.perf_counter()
    s1 = [stage1(n) for n in (11, 41)]
    s2 = [stage2(e, int(k), a.workers) for e in ("local", "ray") for k in a.sizes.split(",")]
    bests = {r["best"] for r in s2 if r["k"] == int(a.sizes.split(",")[-1])}
    assert len(bests) == 1, "the engines ranked differently"
    rtt = ray_round_trip()
    for r in s1 + s2:
        print(r)
    when = dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    text = (f"Run {when}, `python bench/bench_place.py`, {a.workers} workers on a 2-core machine shared with other "
            f"jobs (times vary 20-50 % between runs); total {time.perf_counter() - t0:.0f} s.\n\n"
            + table(s1, s2, rtt))
    print(text)
    if a.write:
        sys.path.insert(0, str(ROOT / "bench"))
        from bench_sections import write_section

        write_section(ROOT / "bench" / "RESULTS.md", SECTION, f"{SECTION}\n\n{text}\n{NOTE}\n")
    return 0


NOTE = ("Stage 1 solves every candidate against every target (the motions' flange poses and poses every 10 mm "
        "along the linear moves) in one batch call per chunk; its cost is linear in candidates x targets. "
        "Stage 2's cost is one full verification per candidate (plan, IK, every check, the MuJoCo replay). "
        "The start-up (local: the spawned processes importing the stack and reading the cell; Ray: also "
        "ray.init) is apart, paid once per study, and an engine's overhead per task is what remains of the "
        "wall once the verifications are taken out. The model column predicts the wall from the mean "
        "verification alone: its ratio to the wall is the share of the engine's time spent verifying.")


if __name__ == "__main__":
    sys.exit(main())
