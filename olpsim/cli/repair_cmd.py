"""``olpsim repair CELL --out DIR [--robot NAME] [--json] [--time-limit S] [--seed N] [--overwrite]``.

Exit 0: every failing move repaired, DIR holds the repaired cell and it verifies (or the program
passed already: nothing to repair, nothing written); 1: no repair (the findings are kept, each
failing move says what was tried), nothing written; 2: bad input, or OMPL is not installed
(docs/repair.md).
"""

from __future__ import annotations

import math
import sys

from ._out import print_json


def register(sub) -> None:
    p = sub.add_parser("repair", help="via tool models that make a colliding program pass (needs OMPL)")
    p.add_argument("cell", help="a STEP file or a folder with cell.step")
    p.add_argument("--out", required=True, metavar="DIR", help="write the repaired cell (cell.step, cell.toml) here")
    p.add_argument("--robot", help="override the robot named in cell.toml")
    p.add_argument("--json", action="store_true", help="print the repair as JSON")
    p.add_argument("--time-limit", type=float, default=10.0, metavar="S",
                   help="seconds the planner may take per failing move (default 10)")
    p.add_argument("--seed", type=int, default=1, metavar="N", help="the planner's random seed (default 1)")
    p.add_argument("--overwrite", action="store_true", help="replace cell.step and cell.toml already in DIR")
    p.set_defaults(func=run)


def _mm(T) -> list[float]:
    return [round(float(v) * 1000.0, 3) for v in T[:3, 3]]


def to_json(result, written: str | None, final, spec=None) -> dict:
    """The repair as JSON; ``joints_deg`` in the controller's (pendant) convention of ``spec``, as
    ``olpsim ik`` prints them (Fanuc: J3 coupled to J2), kinematic when ``spec`` is None."""
    import numpy as np

    from .. import spatial as sp

    def pendant_deg(q) -> list[float]:
        q = np.asarray(q, dtype=float)
        return [round(math.degrees(float(v)), 4) for v in (spec.to_controller(q) if spec is not None and len(q) else q)]

    def num(x):
        return None if x is None or not math.isfinite(x) else round(float(x), 3)

    moves = []
    for m in result.moves:
        moves.append({
            "motion": m.motion, "move": m.name, "step": m.number, "repaired": m.repaired, "note": m.note,
            "findings": [f.kind.value for f in m.findings],
            "clearance_before_mm": num(m.clearance_before_mm), "clearance_after_mm": num(m.clearance_after_mm),
            "clearance_gained_mm": num(m.clearance_after_mm - m.clearance_before_mm)
            if m.clearance_after_mm is not None and m.clearance_before_mm is not None else None,
            "planner": None if m.plan is None else {
                "name": m.plan.planner, "status": m.plan.status, "raw_states": m.plan.raw_states,
                "raw_length_rad": round(m.plan.raw_length, 6)},
            "vias": [{"name": v.name, "before_step": None if v.slot == "home" else v.number, "slot": v.slot,
                      "k": v.index, "xyz_mm": _mm(v.T_U_F),
                      "quat_wxyz": [round(float(c), 6) for c in sp.matrix_to_quat(v.T_U_F[:3, :3])],
                      "joints_deg": pendant_deg(v.joints)} for v in m.vias],
        })
    after = final if final is not None else result.after
    return {
        "ok": bool(result.ok and (final is None or final.ok)), "cell": result.before.cell,
        "robot": result.before.robot, "seed": result.seed, "time_limit_s": result.time_limit_s,
        "written": written, "cycle_time_before_s": round(result.before.cycle_time_s, 3),
        "cycle_time_after_s": None if after is None or not result.ok else round(after.cycle_time_s, 3),
        "moves": moves, "notes": [n.as_dict() for n in result.notes],
        "findings_before": [f.kind.value + " " + f.source for f in result.before.findings],
        "findings_after": [] if after is None else [f.kind.value + " " + f.source for f in after.findings],
    }


def text(result, written: str | None, final, spec=None) -> str:
    from ..findings import line

    d = to_json(result, written, final, spec)
    lines = [f"{'REPAIRED' if d['ok'] and written else 'PASS' if d['ok'] else 'NO REPAIR'}: {d['cell']} on "
             f"{d['robot']}, cycle time {d['cycle_time_before_s']:.2f} s"
             + (f" -> {d['cycle_time_after_s']:.2f} s" if d["cycle_time_after_s"] is not None and written else "")]
    lines += [f"  note: {n}" for n in d["notes"]]
    for m, mj in zip(result.moves, d["moves"], strict=True):
        for f in m.findings:
            lines.append(f"  fault     {line(f)}")
        if not m.repaired:
            lines.append(f"  no repair {m.name}: {m.note}")
            continue
        gained = mj["clearance_gained_mm"]
        lines.append(f"  repaired  {m.name}: {len(m.vias)} via{'s' if len(m.vias) != 1 else ''}"
                     + (f", clearance {mj['clearance_before_mm']:.1f} -> {mj['clearance_after_mm']:.1f} mm "
                        f"(+{gained:.1f} mm)" if gained is not None else ""))
        for v in mj["vias"]:
            x, y, z = v["xyz_mm"]
            q = ", ".join(f"{c:.6f}" for c in v["quat_wxyz"])
            before = {"": f"step {v['before_step']}", "home": "the return home"}.get(
                v["slot"], f"step {v['before_step']}'s {v['slot']} stroke")
            lines.append(f"    {v['name']:<10} X {x:9.3f} Y {y:9.3f} Z {z:9.3f}  Q[{q}]  (before {before})")
    if final is not None and not final.ok:
        lines.append("  the repaired cell, read back, fails verification (nothing written):")
        lines += [f"    {line(f)}" for f in final.findings]
    if written:
        lines.append(f"  written: {written}/cell.step, {written}/cell.toml")
    return "\n".join(lines) + "\n"


def run(args) -> int:
    from .. import pipeline
    from ..errors import InputError
    from ..repair.planner import require_ompl
    from ..scene import resolve_cell
    from ._warm import stage_imports

    require_ompl()  # exit 2 with how to install it, before the cell is read
    if not (args.time_limit > 0 and math.isfinite(args.time_limit)):
        raise InputError(f"--time-limit {args.time_limit}: expected a number of seconds greater than 0")
    if args.seed < 0:
        raise InputError(f"--seed {args.seed}: expected a whole number of 0 or more")
    step, _ = resolve_cell(args.cell)
    from ..files import check_dir

    check_dir(args.out)
    cell = pipeline.read(step, args.robot, meanwhile=stage_imports(replay=True))
    from ..repair import repair
    from ..repair.write import write_repaired
    from ..robot import robot_for

    spec = robot_for(cell.config)
    result = repair(cell, spec, time_limit=args.time_limit, seed=args.seed)
    written, final = None, None
    if result.ok and result.vias:
        final = write_repaired(result, cell, spec, args.out, overwrite=args.overwrite)
        written = str(args.out) if final.ok else None
    if args.json:
        print_json(to_json(result, written, final, spec))
    else:
        sys.stdout.write(text(result, written, final, spec))
    return 0 if result.ok and (final is None or final.ok) else 1
