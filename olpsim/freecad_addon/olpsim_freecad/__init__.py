"""olpsim inside FreeCAD: the add-on's Python API (what the workbench calls; macros and tests too).

Every function exports the document with FreeCAD's own STEP exporter (plus the settings as
cell.toml) and asks the warm ``olpsim serve`` worker (:mod:`.worker`); none imports olpsim, which
runs in its own environment. Errors (olpsim's exit 2 or 3, a worker that died) raise
:class:`OlpsimError` carrying olpsim's message, and leave the document unchanged. docs/freecad.md.

- :func:`settings` the settings object; :func:`verify`, :func:`emit`, :func:`repair`, :func:`calibrate`;
- :func:`tag` names a selection by the naming rules; :func:`inspect` what olpsim reads in the document;
- :func:`show_motion` the verified motion in the document (:mod:`.motion`); :mod:`.gui` the workbench.
"""

from __future__ import annotations

import json
import os

from .document import OBJECTS_KEY, export, settings, with_objects
from .naming import tag
from .worker import OlpsimError, call, shutdown

__all__ = ["OBJECTS_KEY", "OlpsimError", "calibrate", "emit", "export", "inspect", "repair", "settings", "show_motion",
           "shutdown", "tag", "verify", "with_objects"]


def _doc(doc):
    import FreeCAD as App  # noqa: N813

    doc = doc or App.ActiveDocument
    if doc is None:
        raise OlpsimError({"code": "bad_input", "message": "no document is open", "file": None, "line": None})
    return doc


def inspect(doc=None, **overrides) -> dict:
    """What olpsim reads in the document: ``olpsim inspect --json``."""
    doc = _doc(doc)
    return call("inspect", cell=export(doc, overrides))[1]


def verify(doc=None, report_dir: str | None = None, **overrides) -> dict:
    """The document's cell verified: the dict of ``olpsim verify --json``, each finding with the FreeCAD
    objects involved (:data:`OBJECTS_KEY`). ``overrides``: settings by property name
    (``motion_linear_speed_mm_s=200``, ``verify_replay=False``); ``report_dir``: write report.html there."""
    doc = _doc(doc)
    folder = export(doc, overrides)
    fields = {"report": report_dir} if report_dir else {}
    return with_objects(doc, call("verify", cell=folder, **fields)[1])


def emit(doc=None, out_dir: str = "", overwrite: bool = False, **overrides) -> dict:
    """Verify, then write the controller program into ``out_dir``: ``{"ok", "language", "files" (the paths
    written), "report"}`` (the report as :func:`verify` returns it). Nothing is written when
    verification fails (``ok`` false, ``files`` empty)."""
    doc = _doc(doc)
    if not out_dir:
        raise OlpsimError({"code": "bad_input", "message": "emit: give out_dir, the folder for the program",
                           "file": None, "line": None})
    folder = export(doc, overrides)
    status, result, _ = call("emit", cell=folder, out=os.path.abspath(out_dir), report=folder, overwrite=overwrite)
    with open(os.path.join(folder, "report.json"), encoding="utf-8") as f:
        report = json.load(f)
    report.pop("emitted", None)
    return {"ok": status == 0, "language": result.get("language"), "files": list(result.get("files") or []),
            "report": with_objects(doc, report)}


def repair(doc=None, time_limit_s: float = 10.0, seed: int = 1, **overrides) -> dict:
    """Vias that make a colliding program pass (olpsim repair, needs OMPL), inserted into the document as
    top-level tool models labelled ``via_<n>_<k>``: the dict of ``olpsim repair --json`` plus
    ``inserted`` (``[{"Name", "Label"}]``). Nothing is inserted when no repair was found."""
    from .vias import insert_vias

    doc = _doc(doc)
    folder = export(doc, overrides)
    _, result, _ = call("repair", cell=folder, out=os.path.join(folder, "repaired"), overwrite=True,
                        time_limit_s=float(time_limit_s), seed=int(seed))
    vias = [v for m in result.get("moves") or [] for v in m.get("vias") or []]
    result["inserted"] = insert_vias(doc, vias) if result.get("ok") and result.get("written") else []
    return result


def calibrate(doc=None, points: str = "", frame: str | None = None, **overrides) -> dict:
    """Fit a frame (or, without ``frame``, the cell's placement) from points touched on the real cell
    (``olpsim calibrate frame --json``: the measured pose in the robot base, the residuals)."""
    doc = _doc(doc)
    folder = export(doc, overrides)
    fields = {"frame": frame} if frame else {}
    return call("calibrate", cell=folder, points=os.path.abspath(points), **fields)[1]


def show_motion(doc=None, report_dir: str | None = None, **overrides):
    """The verified motion in the document: the robot's links follow it (:class:`.motion.Motion`)."""
    from .motion import show_motion as show

    return show(_doc(doc), report_dir, **overrides)
