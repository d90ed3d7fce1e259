"""The workbench under FreeCAD's GUI (xvfb-run), run by tests/test_freecad_gui.py: the workbench
activates, Verify runs from a macro (findings list, colours, TCP wire), Show motion moves the
links, and the 3D view is saved as a PNG. Results go to ``$OLPSIM_SCENARIO_OUT`` (FreeCAD does
not say when a script raised); FreeCAD is then ended with os._exit (no dialog about unsaved work).
"""

import os
import sys

sys.path.insert(0, os.environ["OLPSIM_TESTS_FREECAD"])  # this folder
from play import play  # noqa: E402

OUT = os.environ["OLPSIM_SCENARIO_OUT"]
result: dict = {}


def scenario() -> None:
    import cell
    import FreeCAD as App  # noqa: N813
    import FreeCADGui as Gui  # noqa: N813

    Gui.activateWorkbench("OlpsimWorkbench")
    result["workbench"] = Gui.activeWorkbench().name() if hasattr(Gui.activeWorkbench(), "name") else \
        type(Gui.activeWorkbench()).__name__
    result["commands"] = sorted(c for c in Gui.listCommands() if c.startswith("olpsim_"))
    from olpsim_freecad import gui

    doc = App.newDocument("olpsim_gui")
    _, step2, _ = cell.build(doc)
    cell.behind_the_wall(step2)
    ofc_settings = __import__("olpsim_freecad").settings(doc)
    ofc_settings.verify_replay = "false"
    report = gui.verify(doc)
    result["ok"] = report["ok"]
    result["findings"] = [f["kind"] for f in report["findings"]]
    result["coloured"] = sorted(gui._coloured)
    result["wall_colour"] = list(doc.getObject("Box").ViewObject.ShapeColor)[:3]
    panel = Gui.Control.activeDialog()
    result["panel"] = bool(panel)
    path = doc.getObject("olpsim_tcp_path")
    result["tcp_path_length_mm"] = path.Shape.Length if path is not None else 0.0
    motion = gui.show_motion(doc)
    result["frames"] = len(motion)
    moving = [b for b in motion.bodies if b is not None]
    first = [tuple(b.Placement.Base) for b in moving]
    motion.show(len(motion) // 2)
    moved = [b for b, p in zip(moving, first, strict=True) if (b.Placement.Base - App.Vector(*p)).Length > 1]
    result["links_moved"] = len(moved)
    result["links"] = len(moving)
    Gui.SendMsgToActiveView("ViewFit")
    Gui.ActiveDocument.ActiveView.viewIsometric()
    Gui.SendMsgToActiveView("ViewFit")
    shot = os.path.join(os.path.dirname(OUT), "view.png")
    Gui.ActiveDocument.ActiveView.saveImage(shot, 800, 600, "White")
    result["screenshot"] = shot

    # Settings: the task panel writes the settings object; Tag: the selection labelled
    panel = gui.SettingsPanel(doc)
    panel.edits["motion.linear_speed_mm_s"].setText("150")
    from PySide import QtGui

    for c, text in enumerate(["c", "io", "7", "true", "0.2"]):
        panel.ops.setItem(0, c, QtGui.QTableWidgetItem(text))
    panel.accept()
    result["speed_setting"] = ofc_settings.motion_linear_speed_mm_s
    result["operations_setting"] = ofc_settings.operations
    box = doc.addObject("Part::Box", "Clamp")
    Gui.Selection.clearSelection()
    Gui.Selection.addSelection(box)
    result["tagged"] = gui.tag_selection("risk", name="clamp zone")
    result["tagged_label"] = box.Label

    # Calibrate: four points touched 2 mm off in x: the frame moves by the fitted 2 mm
    frame = doc.addObject("App::Part", "frame_fix")
    frame.Label = "frame_fix"
    marker = doc.addObject("Part::Box", "frame_fix_marker")
    marker.Length, marker.Width, marker.Height = 30, 30, 1
    frame.addObject(marker)
    frame.Placement = App.Placement(App.Vector(300, -300, 0), App.Rotation())
    doc.recompute()
    points = os.path.join(os.path.dirname(OUT), "points.csv")
    cad = [(300, -300, 0), (400, -300, 0), (300, -200, 0), (300, -300, 100)]
    with open(points, "w", encoding="utf-8") as f:
        f.write("name,cad_x,cad_y,cad_z,robot_x,robot_y,robot_z\n")
        f.writelines(f"p{i},{x},{y},{z},{x + 2},{y},{z}\n" for i, (x, y, z) in enumerate(cad))
    fit = gui.calibrate(doc, points, "frame_fix")
    result["calibrate_rms_mm"] = fit["rms_mm"]
    result["frame_after"] = list(frame.Placement.Base)
    __import__("olpsim_freecad").shutdown()


play(scenario, OUT, result, end=True)
