"""The cell in a FreeCAD document: its settings object, its export (FreeCAD's own STEP writer plus
cell.toml), and the objects a name in olpsim's answer stands for.

The settings object ``olpsim_settings`` holds one string property per cell.toml key (cell_keys.json,
made from docs/cell_toml.md), its documentation as the tooltip. An empty property is an unset key:
olpsim's default. A value is read as JSON (``100``, ``[0, 0, 150]``, ``true``, ``{"A": {"do": 2}}``)
and otherwise as a string (``abb_irb120``, ``fine``).
"""

from __future__ import annotations

import json
import math
import os
import re
import tempfile

import FreeCAD as App  # noqa: N813

HERE = os.path.dirname(os.path.abspath(__file__))
SETTINGS = "olpsim_settings"
#: Objects of the add-on's own (the settings, the robot's links, the TCP wire): never exported.
OWN_PREFIX = "olpsim_"


def cell_keys() -> list[dict]:
    with open(os.path.join(HERE, "cell_keys.json"), encoding="utf-8") as f:
        return json.load(f)["keys"]


def prop_name(key: str) -> str:
    """The property of a cell.toml key: ``motion.linear_speed_mm_s`` -> ``motion_linear_speed_mm_s``."""
    return key.replace(".", "_")


def _group(key: str) -> str:
    return key.split(".")[0] if "." in key else "cell"


def settings(doc=None):
    """The document's settings object, created when missing (saved with the document)."""
    doc = doc or App.ActiveDocument
    obj = doc.getObject(SETTINGS)
    if obj is None:
        obj = doc.addObject("App::FeaturePython", SETTINGS)
        obj.Label = SETTINGS
    for k in cell_keys():
        name = prop_name(k["key"])
        if name not in obj.PropertiesList:
            tip = (f"cell.toml {k['key']}: {k['doc']} (type: {k['type']}; default: {k['default']}; "
                   "empty: olpsim's default)")
            obj.addProperty("App::PropertyString", name, _group(k["key"]), tip)
    return obj


def _value(text: str):
    try:
        return json.loads(text)
    except ValueError:
        return text


def settings_dict(doc, overrides: dict | None = None) -> dict:
    """The cell.toml tables of the settings object, with ``overrides`` (property names) applied."""
    obj = doc.getObject(SETTINGS)  # none yet: every key at olpsim's default (the document is not changed)
    out: dict = {}
    known = {prop_name(k["key"]): k["key"] for k in cell_keys()}
    extra = dict(overrides or {})
    bad = sorted(set(extra) - set(known))
    if bad:
        raise KeyError(f"{bad[0]}: not a cell setting; the settings are {', '.join(sorted(known))}")
    for name, key in known.items():
        raw = extra[name] if name in extra else getattr(obj, name, "")
        if isinstance(raw, str):
            if not raw.strip():
                continue
            raw = _value(raw.strip())
        table = out
        parts = key.split(".")
        for p in parts[:-1]:
            table = table.setdefault(p, {})
        table[parts[-1]] = raw
    return out


_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _toml_key(k: str) -> str:
    return k if _BARE.match(k) else json.dumps(k)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"{v!r}: not a cell.toml value")


def toml_text(tables: dict, prefix: str = "") -> str:
    """TOML of nested dicts (a table per dict; the standard library has no TOML writer)."""
    lines = [f"{_toml_key(k)} = {_toml_value(v)}" for k, v in tables.items() if not isinstance(v, dict)]
    text = ("\n".join(lines) + "\n") if lines else ""
    for k, v in tables.items():
        if isinstance(v, dict):
            name = f"{prefix}.{_toml_key(k)}" if prefix else _toml_key(k)
            text += f"\n[{name}]\n" + toml_text(v, name)
    return text


def work_dir(doc) -> str:
    """Where the document's cell is exported: one folder per document, under the temporary folder."""
    d = os.path.join(tempfile.gettempdir(), f"olpsim_freecad_{os.getuid() if hasattr(os, 'getuid') else 0}",
                     re.sub(r"[^A-Za-z0-9_-]", "_", doc.Name))
    os.makedirs(d, exist_ok=True)
    return d


#: Groups that only file objects away (the tree's folders): what they hold counts as top-level.
FOLDERS = ("App::DocumentObjectGroup",)


def top_level(doc) -> list:
    """The document's top-level objects with a shape (what a user selects to export the cell); an
    object in a folder (``App::DocumentObjectGroup``) counts as top-level."""
    out = []
    for o in doc.Objects:
        if o.Name.startswith(OWN_PREFIX) or o.Label.startswith(OWN_PREFIX):
            continue
        if not hasattr(o, "Shape") and o.TypeId != "App::Link":
            continue
        if any(not p.Name.startswith(OWN_PREFIX) and p.TypeId not in FOLDERS for p in o.InList):
            continue  # inside an App::Part, or the base of a boolean
        if o.TypeId.startswith("App::Origin") or o.TypeId in ("App::Line", "App::Plane"):
            continue
        out.append(o)
    return out


def export(doc, overrides: dict | None = None, folder: str | None = None) -> str:
    """``cell.step`` (FreeCAD's STEP exporter) and ``cell.toml`` (the settings) in ``folder``: the
    folder, which is the CELL every request names."""
    import Import

    folder = folder or work_dir(doc)
    os.makedirs(folder, exist_ok=True)
    doc.recompute()
    objs = top_level(doc)
    if not objs:
        raise ValueError(f"{doc.Label}: nothing to export (no top-level object with a shape)")
    step = os.path.join(folder, "cell.step")
    Import.export(objs, step)
    text = toml_text(settings_dict(doc, overrides))
    with open(os.path.join(folder, "cell.toml"), "w", encoding="utf-8") as f:
        f.write("# written by the olpsim FreeCAD add-on from the olpsim_settings object\n" + text)
    return folder


def objects_named(doc, names) -> list:
    """The document objects whose Label is one of ``names`` (olpsim's names: a component's path
    ``frame_fix/clamp``, a body ``obstacle/wall``), by every part of each name, ignoring case."""
    wanted = []
    for n in names:
        if not isinstance(n, str):
            continue
        parts = [p for p in n.split("/") if p]
        wanted += [p.lower() for p in parts if p.lower() not in ("obstacle", "tool", "part", "risk")]
    seen, out = set(), []
    for o in doc.Objects:
        if o.Label.lower() in wanted and o.Name not in seen and not o.Name.startswith(OWN_PREFIX):
            seen.add(o.Name)
            out.append(o)
    return out


#: The extra key of each finding: the FreeCAD objects it involves, ``[{"Name", "Label"}]``.
OBJECTS_KEY = "freecad_objects"


def _names(finding: dict) -> list:
    cause = finding.get("cause") or {}
    return [finding.get("source"), *(finding.get("bodies") or []), cause.get("worst_source")]


def with_objects(doc, report: dict) -> dict:
    """``report`` with, in each finding, the FreeCAD objects it names under :data:`OBJECTS_KEY`."""
    for f in report.get("findings") or []:
        f[OBJECTS_KEY] = [{"Name": o.Name, "Label": o.Label} for o in objects_named(doc, _names(f))]
    return report
