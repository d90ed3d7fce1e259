"""The add-on's headless scenario, run by ``freecadcmd`` (tests/test_freecad_addon.py runs it once).

FreeCAD's ``freecadcmd script.py`` exits 0 even when the script raises, so every outcome is
written to the JSON file ``$OLPSIM_SCENARIO_OUT`` (``error`` holds a traceback when it raised).
The cell is drawn from FreeCAD primitives the way a user models it (tests/freecad/cell.py).
"""

import os
import shutil
import sys
import time

sys.path.insert(0, os.environ["OLPSIM_TESTS_FREECAD"])  # this folder (freecadcmd may not set __file__)
from play import play  # noqa: E402

OUT = os.environ["OLPSIM_SCENARIO_OUT"]
KEEP = os.path.join(os.path.dirname(OUT), "exported")
result: dict = {"steps": []}


def keep(name: str, folder: str) -> None:
    """A copy of the exported cell (cell.step + cell.toml) for the test to run the CLI on."""
    dest = os.path.join(KEEP, name)
    os.makedirs(dest, exist_ok=True)
    for n in ("cell.step", "cell.toml"):
        shutil.copy(os.path.join(folder, n), os.path.join(dest, n))
    result.setdefault("kept", {})[name] = dest


def scenario() -> None:
    t0 = time.perf_counter()
    import FreeCAD as App  # noqa: N813
    import olpsim_freecad as ofc

    result["imports_olpsim"] = "olpsim" in sys.modules or "numpy" in sys.modules
    result["module_file"] = ofc.__file__
    import cell

    doc = App.newDocument("olpsim_cell")
    step1, step2, wall = cell.build(doc)

    s = ofc.settings(doc)
    result["settings_props"] = sorted(s.PropertiesList)
    result["tooltip"] = s.getDocumentationOfProperty("motion_linear_speed_mm_s")
    s.verify_replay = "false"  # keep the test short: the checks, without MuJoCo's replay
    s.program_name = "FCCELL"

    # 1. the cell as drawn passes; the first and second verify are timed from the import
    first = ofc.verify(doc)
    result["t_first_s"] = time.perf_counter() - t0
    result["verify_pass"] = first
    keep("pass", ofc.export(doc))
    t1 = time.perf_counter()
    ofc.verify(doc)
    result["t_second_s"] = time.perf_counter() - t1

    # 2. a tool model moved behind the wall: the joint move to it goes through the wall
    cell.behind_the_wall(step2)
    fail = ofc.verify(doc)
    result["verify_fail"] = fail
    keep("fail", ofc.export(doc))

    # 3. an error: olpsim's message, the document unchanged
    before = sorted(o.Name for o in doc.Objects)
    try:
        ofc.verify(doc, robot="no_such_robot")
        result["error_raised"] = None
    except ofc.OlpsimError as e:
        result["error_raised"] = {"message": str(e), "error": e.error, "status": e.status}
    result["unchanged_after_error"] = before == sorted(o.Name for o in doc.Objects)

    # 3b. the worker killed while a request is on its way (its death not seen before it is sent):
    # that request raises, the next starts a new worker
    import signal

    from olpsim_freecad import worker as w

    os.kill(w.worker().proc.pid, signal.SIGKILL)
    w.worker().proc.wait()
    alive = w.Worker.alive
    w.Worker.alive = lambda self: True
    try:
        ofc.verify(doc)
        result["worker_died"] = None
    except ofc.OlpsimError as e:
        result["worker_died"] = {"message": str(e), "error": e.error, "status": e.status}
    finally:
        w.Worker.alive = alive
    result["unchanged_after_death"] = before == sorted(o.Name for o in doc.Objects)

    # 4. repair: vias in the document, and the cell then passes
    rep = ofc.repair(doc, time_limit_s=5.0)
    result["repair"] = {"ok": rep.get("ok"), "inserted": rep.get("inserted"), "written": rep.get("written")}
    result["labels_after_repair"] = sorted(o.Label for o in doc.Objects if o.Label.startswith("via_"))
    after = ofc.verify(doc)
    result["verify_repaired"] = after
    keep("repaired", ofc.export(doc))

    # 5. emit: the program files, named in the answer
    out = os.path.join(os.path.dirname(OUT), "program")
    em = ofc.emit(doc, out)
    result["emit"] = {"ok": em["ok"], "files": em["files"], "language": em["language"]}
    result["emit_out"] = out

    # 6. emit of a failing cell writes nothing
    step1.Placement = App.Placement(App.Vector(350, 0, 150), cell.DOWN)  # inside the wall
    doc.recompute()
    out2 = os.path.join(os.path.dirname(OUT), "program_fail")
    em2 = ofc.emit(doc, out2)
    result["emit_fail"] = {"ok": em2["ok"], "files": em2["files"],
                           "written": sorted(os.listdir(out2)) if os.path.isdir(out2) else []}

    # 6b. the settings are saved with the document
    saved = os.path.join(os.path.dirname(OUT), "cell.FCStd")
    doc.saveAs(saved)
    App.closeDocument(doc.Name)
    doc = App.openDocument(saved)
    result["settings_reloaded"] = {"program_name": doc.getObject("olpsim_settings").program_name,
                                   "verify_replay": doc.getObject("olpsim_settings").verify_replay}
    wall = doc.getObject("Box")

    # 7. tag: a rule name checked before the label changes
    try:
        ofc.tag(wall, "step", 2)
        result["tag_duplicate"] = None
    except ValueError as e:
        result["tag_duplicate"] = str(e)
    try:
        ofc.tag(wall, "step", 1001)
        result["tag_copy"] = None
    except ValueError as e:
        result["tag_copy"] = str(e)
    result["tag_frame"] = ofc.tag(doc.addObject("Part::Box", "Fixture"), "frame", name="fix")
    ofc.shutdown()


play(scenario, OUT, result)
