# olpsim add-on for FreeCAD: the workbench (run by FreeCAD's GUI at start; docs/freecad.md).
import os

import FreeCADGui as Gui  # noqa: N813


class OlpsimWorkbench(Gui.Workbench):
    """Off-line robot programming with olpsim: tag, settings, verify, motion, emit, repair, calibrate."""

    MenuText = "olpsim"
    ToolTip = "Program the robot from the CAD model: verify, emit, repair (olpsim)"

    def __init__(self):
        import olpsim_freecad

        self.__class__.Icon = os.path.join(os.path.dirname(olpsim_freecad.__file__), "olpsim.svg")

    def Initialize(self):  # noqa: N802 (FreeCAD's name)
        from olpsim_freecad import gui

        gui.register()
        self.appendToolbar("olpsim", gui.COMMANDS)
        self.appendMenu("olpsim", gui.COMMANDS)

    def GetClassName(self):  # noqa: N802
        return "Gui::PythonWorkbench"


Gui.addWorkbench(OlpsimWorkbench())
