"""bench/bench_freecad.py's FreeCAD side (run by freecadcmd): the first and second verify through the
add-on, timed from ``import olpsim_freecad``, on tests/freecad/cell.py's cell; the times and the
exported folder go to ``$OLPSIM_BENCH_OUT`` (freecadcmd does not say when a script raised)."""

import json
import os
import sys
import time
import traceback

OUT = os.environ["OLPSIM_BENCH_OUT"]
result: dict = {}
try:
    t0 = time.perf_counter()
    import FreeCAD as App  # noqa: N813
    import olpsim_freecad as ofc

    sys.path.insert(0, os.environ["OLPSIM_TESTS_FREECAD"])
    import cell

    doc = App.newDocument("olpsim_bench")
    _, step2, _ = cell.build(doc)
    first = ofc.verify(doc)
    result["first_s"] = time.perf_counter() - t0
    result["folder"] = ofc.export(doc, folder=os.path.join(os.path.dirname(OUT), "cell"))
    step2.Placement = App.Placement(App.Vector(350, -80, 250), cell.DOWN)  # one tool model moved 20 mm
    doc.recompute()
    t1 = time.perf_counter()
    second = ofc.verify(doc)
    result["second_s"] = time.perf_counter() - t1
    result["ok"] = [first["ok"], second["ok"]]
    result["samples"] = first["samples"]
    ofc.shutdown()
except BaseException:
    result["error"] = traceback.format_exc()
with open(OUT, "w", encoding="utf-8") as f:
    json.dump(result, f)
