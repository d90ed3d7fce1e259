"""Run a FreeCAD scenario and write what it saw to a JSON file: FreeCAD's ``freecadcmd script.py``
exits 0 even when the script raises, so the outcome (``done``, or ``error`` with the traceback) is
in the file. ``end``: leave FreeCAD at once afterwards (the GUI would ask about unsaved work)."""

import json
import os
import traceback


def play(scenario, out: str, result: dict, end: bool = False) -> None:
    try:
        scenario()
        result["done"] = True
    except BaseException:
        result["error"] = traceback.format_exc()
    finally:
        with open(out, "w", encoding="utf-8") as f:
            json.dump(result, f, indent=1)
        if end:
            os._exit(0)
