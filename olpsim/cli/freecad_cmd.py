"""``olpsim freecad install [--mod-dir DIR] [--json]``: the FreeCAD add-on (docs/freecad.md).

Writes ``<Mod>/olpsim/`` in the Addon Manager's layout: ``package.xml`` with a
``<content><workbench>`` item (FreeCAD 0.20.2 runs no Init.py/InitGui.py of a package.xml
without one), ``Init.py``, ``InitGui.py``, the package ``olpsim_freecad`` (pure standard library:
FreeCAD's Python has no numpy and never imports olpsim) and its icon, and records in
``olpsim_freecad/installed.json`` the olpsim this command ran from, so that the add-on starts that
``olpsim serve`` with no olpsim on PATH. ``<Mod>`` is resolved as FreeCAD resolves its user Mod
folder: ``$XDG_DATA_HOME/FreeCAD/Mod``, else ``$HOME/.local/share/FreeCAD/Mod``.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path

from ._out import print_json

#: The add-on's source: the files copied into the Mod folder.
ADDON = Path(__file__).resolve().parents[1] / "freecad_addon"
NAME = "olpsim"

PACKAGE_XML = """<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>olpsim</name>
  <description>Off-line robot programming from the CAD model: verify, emit, repair (olpsim {version})</description>
  <version>{semver}</version>
  <maintainer email="olpsim@example.org">olpsim</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>olpsim_freecad/olpsim.svg</icon>
  <content>
    <workbench>
      <name>olpsim</name>
      <classname>OlpsimWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>olpsim_freecad/olpsim.svg</icon>
    </workbench>
  </content>
</package>
"""


def register(sub) -> None:
    p = sub.add_parser("freecad", help="the FreeCAD add-on: olpsim freecad install (docs/freecad.md)")
    fs = p.add_subparsers(dest="what", metavar="WHAT", parser_class=type(p))
    fs.required = True
    i = fs.add_parser("install", help="write the olpsim workbench into FreeCAD's user Mod folder")
    i.add_argument("--mod-dir", metavar="DIR",
                   help="FreeCAD's Mod folder (default: $XDG_DATA_HOME/FreeCAD/Mod, else ~/.local/share/FreeCAD/Mod)")
    i.add_argument("--json", action="store_true", help="print {ok, addon, olpsim} as JSON")
    i.set_defaults(func=run_install)


def mod_dir(env: Mapping[str, str] | None = None) -> Path:
    """FreeCAD's user Mod folder, as FreeCAD resolves it on Linux."""
    e = os.environ if env is None else env
    base = e.get("XDG_DATA_HOME") or os.path.join(e.get("HOME") or os.path.expanduser("~"), ".local", "share")
    return Path(base) / "FreeCAD" / "Mod"


def olpsim_command() -> dict:
    """How the add-on starts olpsim: this interpreter running this olpsim package (found first on
    the worker's PYTHONPATH), and the console script it ran from, when it did."""
    pkg = Path(__file__).resolve().parents[2]
    script = Path(sys.argv[0]).resolve() if sys.argv and sys.argv[0] else None
    exe = str(script) if script is not None and script.name == "olpsim" and os.access(script, os.X_OK) else None
    return {"command": [sys.executable, "-m", "olpsim"], "pythonpath": str(pkg), "executable": exe}


def _semver(version: str) -> str:
    import re

    m = re.match(r"([0-9]+)\.([0-9]+)(?:\.([0-9]+))?", version)
    return f"{m.group(1)}.{m.group(2)}.{m.group(3) or 0}" if m else "0.0.0"


def install(target_mod: Path) -> Path:
    """Write the add-on into ``target_mod/olpsim`` (replacing an earlier one); its folder."""
    import json
    import shutil

    from ..errors import InputError
    from ..files import ensure_dir
    from ..version import __version__

    target_mod = ensure_dir(target_mod)
    dest = target_mod / NAME
    if dest.exists() and not (dest / "olpsim_freecad").is_dir():
        raise InputError(f"{dest}: exists and is not the olpsim add-on; remove it or choose another --mod-dir")
    tmp = target_mod / f".{NAME}.installing"
    shutil.rmtree(tmp, ignore_errors=True)
    shutil.copytree(ADDON, tmp, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "installed.json"))
    (tmp / "package.xml").write_text(PACKAGE_XML.format(version=__version__, semver=_semver(__version__)),
                                     encoding="utf-8")
    record = {**olpsim_command(), "version": __version__}
    (tmp / "olpsim_freecad" / "installed.json").write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    if dest.exists():
        shutil.rmtree(dest)
    tmp.rename(dest)
    return dest


def run_install(args) -> int:
    target = Path(args.mod_dir) if args.mod_dir else mod_dir()
    dest = install(target)
    rec = olpsim_command()
    if args.json:
        print_json({"ok": True, "addon": str(dest), "olpsim": rec["command"], "executable": rec["executable"]})
    else:
        print(f"olpsim: the FreeCAD add-on is in {dest}; restart FreeCAD and choose the olpsim workbench")
    return 0
