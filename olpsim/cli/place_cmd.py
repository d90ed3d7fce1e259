"""``olpsim place CELL --region x=A..B,y=A..B[,z=A..B][,yaw=A..B] --out DIR [--robot R] [--step MM]
[--yaw-step DEG] [--top K] [--objective cycle|clearance|margin] [--engine local|ray] [--address ADDR]
[-j N] [--json] [--overwrite]``.

Exit 0: a placement verifies; DIR holds it as a cell (the robot_base moved in cell.step, cell.toml
copied) that ``olpsim verify DIR`` passes, with report.html (the map) and place.json. 1: no candidate
verifies (the best tries and why each failed), nothing written. 2: bad input, or ``--engine ray``
without Ray (docs/place.md).
"""

from __future__ import annotations

import sys

from ._out import print_json


def register(sub) -> None:
    p = sub.add_parser("place", help="where the robot should stand: a placement study over a region")
    p.add_argument("cell", help="a STEP file or a folder with cell.step")
    p.add_argument("--region", required=True, metavar="x=A..B,y=A..B[,z=A..B][,yaw=A..B]",
                   help="candidates in the assembly's frame: mm, and deg for yaw")
    p.add_argument("--out", required=True, metavar="DIR", help="write the best placement as a cell here")
    p.add_argument("--robot", help="override the robot named in cell.toml")
    p.add_argument("--step", type=float, default=50.0, metavar="MM", help="grid step in x, y, z (default 50 mm)")
    p.add_argument("--yaw-step", type=float, default=15.0, metavar="DEG", help="grid step in yaw (default 15 deg)")
    p.add_argument("--top", type=int, default=4, metavar="K", help="verify the best K fully (default 4)")
    p.add_argument("--objective", default="cycle", choices=("cycle", "clearance", "margin"),
                   help="rank by cycle time (default), clearance to the cell or joint-limit margin")
    p.add_argument("--engine", default="local", choices=("local", "ray"),
                   help="local worker processes (default) or Ray (the extra olpsim[ray])")
    p.add_argument("--address", metavar="ADDR", help="--engine ray: an existing Ray cluster (default: a local Ray)")
    p.add_argument("-j", "--jobs", type=int, default=None, metavar="N",
                   help="workers (default: the number of CPUs, at most K)")
    p.add_argument("--json", action="store_true", help="print the ranking as JSON")
    p.add_argument("--overwrite", action="store_true", help="replace cell.step and cell.toml already in DIR")
    p.set_defaults(func=run)


def text(d: dict) -> str:
    def pose(p: dict) -> str:
        return f"x {p['x_mm']:g} y {p['y_mm']:g} z {p['z_mm']:g} mm, yaw {p['yaw_deg']:g} deg"

    lines = [f"{'PLACED' if d['ok'] else 'NO PLACEMENT'}: {d['cell']} on {d['robot']}, region {d['region']}: "
             f"{d['count']} candidates, {d['reachable']} reach every target, {d['checked']} verified, "
             f"{d['verified']} pass (objective {d['objective']})",
             f"  drawn at {pose(d['drawn'])}"]
    if d["best"]:
        b = d["best"]
        lines.append(f"  best   {pose(b['pose'])}: cycle {b['cycle_time_s']} s, clearance {b['clearance_mm']} mm, "
                     f"limit margin {b['limit_margin_deg']} deg")
    shown = [c for c in d["candidates"] if c["checked"]] or d["candidates"][:5]
    if not d["ok"]:
        lines.append("  the best tries:" if shown else "  no candidate")
    for c in shown[:10]:
        state = "pass" if c["verified"] else "FAIL" if c["checked"] else f"reach {c['reach']:.0%}"
        lines.append(f"  #{c['rank']:<3} {pose(c['pose'])}: {state}"
                     + (f", cycle {c['cycle_time_s']} s" if c["verified"] else ""))
        why = c["findings"][:3] or ([f"cannot reach {c['unreachable']}"] if c["unreachable"] else [])
        if not c["verified"]:
            lines += [f"        {w}" for w in why]
    if d["written"]:
        lines.append(f"  written: {d['written']}/cell.step, cell.toml, report.html, place.json "
                     f"(olpsim verify {d['written']} passes)")
    return "\n".join(lines) + "\n"


def run(args) -> int:
    import json

    from .. import pipeline
    from ..files import check_dir
    from ..place import parse_region, place
    from ..place.page import render_page, to_json
    from ..place.write import check_out, write_placed
    from ..report.progress import progress_bar
    from ..scene import resolve_cell
    from ._warm import stage_imports

    region = parse_region(args.region)
    if args.engine == "ray":
        from ..place.engine import require_ray

        require_ray()  # exit 2 naming the extra, before anything is read
    elif args.address:
        from ..errors import InputError

        raise InputError("--address is for --engine ray (a Ray cluster's address)")
    step, _ = resolve_cell(args.cell)
    check_dir(args.out)
    cell = pipeline.read(step, args.robot, meanwhile=stage_imports())
    check_out(cell, args.out, args.overwrite)
    from ..robot import robot_for

    spec = robot_for(cell.config)
    quiet = args.json
    bar: dict = {}

    def started(n: int) -> None:
        bar["cm"] = progress_bar(f"place: verifying {n} candidate(s) on {args.engine}", n, quiet, eta=True)
        bar["step"] = bar["cm"].__enter__()

    def done(r: dict) -> None:
        bar["step"](1)

    try:
        result = place(cell, region, spec=spec, robot=args.robot, step_mm=args.step, yaw_step_deg=args.yaw_step,
                       top=args.top, objective=args.objective, engine=args.engine, address=args.address,
                       workers=args.jobs, started=started, done=done)
    finally:
        if "cm" in bar:
            bar["cm"].__exit__(None, None, None)
    written, final = None, None
    if result.ok:
        best = result.ranked[0].candidate
        d = to_json(result, str(args.out))
        extra = {"report.html": render_page(result).encode(),
                 "place.json": (json.dumps(d, indent=2, sort_keys=True) + "\n").encode()}
        final = write_placed(cell, spec, best.T_U_M(result.drawn_T_U_M), args.out, extra, overwrite=args.overwrite)
        written = str(args.out) if final.ok else None
    d = to_json(result, written)
    if args.json:
        print_json(d)
    else:
        sys.stdout.write(text(d))
        if final is not None and not final.ok:
            from ..findings import line

            sys.stdout.write("  the placed cell, read back, fails verification (nothing written):\n"
                             + "".join(f"    {line(f)}\n" for f in final.findings))
    return 0 if written else 1
