"""``olpsim robots [NAME] [--json]``: the robot library (built-in, then the user folder).

``olpsim robots import URDF --name NAME [--vendor V] [--controller C] [--language L] [--controller-joints]
[--force]`` writes an OPW robot fitted to a URDF into the user folder (docs/robots_import.md).
"""

from __future__ import annotations

import numpy as np

from ._out import num, print_json


def register(sub) -> None:
    p = sub.add_parser("robots", help="list the robot library, or show one robot, or import one from a URDF",
                       description="olpsim robots [NAME]: the library; olpsim robots import URDF --name NAME: "
                                   "fit an OPW robot to a URDF and write it to the user robot folder "
                                   "($OLPSIM_ROBOTS, docs/robots_import.md)")
    p.add_argument("name", nargs="?", help="a robot name (see the list), or 'import'")
    p.add_argument("urdf", nargs="?", help="with 'import': the URDF file")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--name", dest="import_name", metavar="NAME", help="with 'import': the new robot's name")
    p.add_argument("--vendor", help="with 'import': ABB, Yaskawa, KUKA, Fanuc, ... (sets the default controller and "
                                    "language)")
    p.add_argument("--controller", help="with 'import': the controller (and its dialect), e.g. IRC5, NX100, YRC1000")
    p.add_argument("--language", help="with 'import': rapid, inform, krl, ...")
    p.add_argument("--force", action="store_true", help="with 'import': replace a user robot of that name")
    p.add_argument("--flange", metavar="LINK",
                   help="with 'import': the flange link (default tool0, else the arm's end)")
    p.add_argument("--controller-joints", action="store_true",
                   help="with 'import' of a Fanuc arm: the URDF's joint values are the controller's (no J2/J3 "
                        "coupling; default: the ROS-Industrial convention, coupled as its driver does)")
    p.add_argument("--snap", action="store_true",
                   help="with 'import': make right angles the URDF rounds (1.570796 for pi/2) exact")
    p.set_defaults(func=run)


def _summary(s) -> dict:
    return {
        "name": s.name,
        "vendor": s.vendor,
        "model": s.model,
        "controller": s.controller,
        "language": s.language,
        "dof": s.dof,
        "reach_mm": s.reach_mm,
        "ik": "analytic (OPW)" if s.opw else "analytic (UR)" if s.ur else "numerical",
    }


def _detail(s) -> dict:
    d = _summary(s)
    d["dialect"] = s.dialect
    d["joints"] = [
        {
            "name": j.name,
            "min_deg": float(np.degrees(j.lower)),
            "max_deg": float(np.degrees(j.upper)),
            "max_speed_deg_s": float(np.degrees(j.max_speed)),
        }
        for j in s.joints
    ]
    d["home_deg"] = np.degrees(s.to_controller(s.home))  # pendant values, like the limits
    if s.coupled:
        d["j23_factor"] = s.j23_factor
    d["urdf"] = str(s.urdf_path)
    d["folder"] = str(s.folder)
    return d


def _library(name: str) -> str:
    from ..robot import robot_names

    return "built-in" if name in robot_names() else "user"


def _import(args) -> int:
    from pathlib import Path

    from ..errors import InputError
    from ..ik.opw import fk
    from ..robot.importer import import_robot
    from ..robot.spec import user_robots_dir

    if not args.urdf or not args.import_name:
        raise InputError("usage: olpsim robots import URDF --name NAME [--vendor V] [--controller C] [--language L] "
                         "[--controller-joints] [--snap] [--force]")
    r = import_robot(Path(args.urdf), args.import_name, user_robots_dir(), fk, vendor=args.vendor,
                     controller=args.controller, language=args.language, force=args.force, snap=args.snap,
                     flange=args.flange, controller_joints=args.controller_joints)
    o = r.opw
    if args.json:
        print_json({"name": r.name, "folder": str(r.folder), "fit_error_m": r.fit_error_m,
                    "fit_error_rad": r.fit_error_rad, "notes": list(r.notes),
                    "opw": {k: getattr(o, k) * 1000 for k in ("a1", "a2", "b", "c1", "c2", "c3", "c4")}
                    | {"offsets_deg": np.degrees(o.offsets), "signs": list(o.signs)}})
        return 0
    print(f"imported {r.name} into {r.folder}")
    print("  OPW  " + " ".join(f"{k}={num(getattr(o, k) * 1000, 3)}" for k in ("a1", "a2", "b", "c1", "c2", "c3", "c4"))
          + " mm")
    print("  offsets " + " ".join(num(v, 3) for v in np.degrees(o.offsets)) + " deg, signs "
          + " ".join(str(v) for v in o.signs))
    print(f"  fit against the URDF: {r.fit_error_m:.2g} m, {r.fit_error_rad:.2g} rad")
    for n in r.notes:
        print(f"  note: {n}")
    return 0


def run(args) -> int:
    from ..robot import load_robot, robot_names
    from ..robot.spec import user_robot_names

    if args.name == "import":
        return _import(args)
    if args.urdf or args.import_name:
        from ..errors import InputError

        raise InputError("a URDF and --name go with 'olpsim robots import'")
    if args.name:
        s = load_robot(args.name)
        if args.json:
            print_json(_detail(s) | {"library": _library(s.name)})
            return 0
        d = _detail(s)
        print(f"{s.name}: {s.vendor} {s.model}, controller {s.controller} ({s.dialect}), language {s.language}"
              f" ({_library(s.name)} robot)")
        print(f"  {s.dof} axes, reach {num(s.reach_mm, 0)} mm, IK {d['ik']}")
        print(f"  {'joint':<22}{'min deg':>10}{'max deg':>10}{'deg/s':>8}")
        for j in d["joints"]:
            print(f"  {j['name']:<22}{num(j['min_deg'], 1):>10}{num(j['max_deg'], 1):>10}"
                  f"{num(j['max_speed_deg_s'], 0):>8}")
        print("  home  " + " ".join(num(v, 1) for v in d["home_deg"]))
        print(f"  urdf  {d['urdf']}")
        return 0
    kinds = {n: "built-in" for n in robot_names()} | {n: "user" for n in user_robot_names()}
    specs = [load_robot(n) for n in kinds]
    if args.json:
        print_json([_summary(s) | {"library": kinds[s.name]} for s in specs])
        return 0
    w = max([14] + [len(s.name) + 2 for s in specs])  # the name column fits the longest name
    m = max([18] + [len(s.model) + 2 for s in specs])
    print(f"{'name':<{w}}{'vendor':<18}{'model':<{m}}{'language':<10}{'dof':>4}{'reach mm':>10}  library")
    for s in specs:
        print(f"{s.name:<{w}}{s.vendor:<18}{s.model:<{m}}{s.language:<10}{s.dof:>4}{num(s.reach_mm, 0):>10}"
              f"  {kinds[s.name]}")
    from ..robot.spec import user_robots_dir

    root = user_robots_dir()
    hidden = sorted(p.parent.name for p in root.glob("*/robot.toml") if p.parent.name in kinds
                    and kinds[p.parent.name] == "built-in") if root.is_dir() else []
    for n in hidden:  # a built-in robot wins: say so, or a cell naming it silently runs the built-in one
        print(f"note: the user robot {root / n} is hidden by the built-in {n}: every command uses the built-in; "
              "rename its folder and its robot.toml name")
    return 0
