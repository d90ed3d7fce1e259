"""The olpsim workbench's commands (FreeCAD GUI only; docs/freecad.md).

Each command is a function here that a macro calls synchronously, with no dialog
(:func:`verify`, :func:`show_motion`, :func:`emit`, :func:`repair`, :func:`calibrate`,
:func:`tag_selection`); the toolbar's command asks for what it needs (a file, a name) and calls it.
"""

from __future__ import annotations

import json
import os

import FreeCAD as App  # noqa: N813
import FreeCADGui as Gui  # noqa: N813

from . import OBJECTS_KEY, OlpsimError
from . import calibrate as _calibrate
from . import emit as _emit
from . import repair as _repair
from .document import SETTINGS, cell_keys, prop_name, settings, work_dir
from .motion import show_motion as _show_motion
from .naming import ROLES, tag

HERE = os.path.dirname(os.path.abspath(__file__))
ICON = os.path.join(HERE, "olpsim.svg")
COMMANDS = ["olpsim_Tag", "olpsim_Settings", "olpsim_Verify", "olpsim_ShowMotion", "olpsim_Emit", "olpsim_Repair",
            "olpsim_Calibrate"]
RED = (1.0, 0.15, 0.15)
#: Objects the last verify coloured: Name -> their colour before.
_coloured: dict = {}
#: The motion last shown (its slider panel moves it).
state: dict = {"motion": None, "report": None}


def _qt():
    from PySide import QtCore, QtGui

    return QtCore, QtGui


def _say(text: str) -> None:
    App.Console.PrintMessage(f"olpsim: {text}\n")


# --- colouring and selection ------------------------------------------------------------------

def _shapes(obj):
    """``obj`` and, for a group (an App::Part), its descendants that have a shape colour."""
    out = [obj] if hasattr(getattr(obj, "ViewObject", None), "ShapeColor") else []
    for child in getattr(obj, "Group", []) or []:
        out += _shapes(child)
    return out


def uncolour(doc) -> None:
    for name, colour in list(_coloured.items()):
        o = doc.getObject(name)
        if o is not None and o.ViewObject is not None:
            o.ViewObject.ShapeColor = colour
    _coloured.clear()


def colour_findings(doc, report: dict) -> list:
    """Colour every object a finding names red (the last verify's colours are restored first)."""
    uncolour(doc)
    done = []
    for f in report.get("findings") or []:
        for ref in f.get(OBJECTS_KEY) or []:
            o = doc.getObject(ref["Name"])
            for s in _shapes(o) if o is not None else []:
                if s.Name not in _coloured:
                    _coloured[s.Name] = s.ViewObject.ShapeColor
                    s.ViewObject.ShapeColor = RED
                    done.append(s.Name)
    return done


def select_finding(doc, finding: dict) -> None:
    Gui.Selection.clearSelection()
    for ref in finding.get(OBJECTS_KEY) or []:
        o = doc.getObject(ref["Name"])
        if o is not None:
            Gui.Selection.addSelection(o)


# --- the commands' functions (a macro calls these) --------------------------------------------

def verify(doc=None, open_report: bool = False, panel: bool = True) -> dict:
    """Verify: the findings in a list (click: the objects are selected), their objects coloured, the
    verified TCP path drawn as a wire (``olpsim_tcp_path``), report.html written (and opened in the
    browser with ``open_report``). The dict :func:`olpsim_freecad.verify` returns."""
    doc = doc or App.ActiveDocument
    report_dir = os.path.join(work_dir(doc), "report")
    motion = _show_motion(doc, report_dir=report_dir)
    for body in motion.bodies:  # Verify shows the path; Show motion the links
        if body is not None and body.ViewObject is not None:
            body.ViewObject.Visibility = False
    state["motion"], state["report"] = motion, motion.report
    colour_findings(doc, motion.report)
    verdict = "PASS" if motion.report.get("ok") else f"FAIL: {len(motion.report.get('findings') or [])} finding(s)"
    _say(f"{verdict}; report {os.path.join(report_dir, 'report.html')}")
    if panel:
        Gui.Control.closeDialog()
        Gui.Control.showDialog(FindingsPanel(doc, motion.report))
    if open_report:
        QtCore, QtGui = _qt()
        QtGui.QDesktopServices.openUrl(QtCore.QUrl.fromLocalFile(os.path.join(report_dir, "report.html")))
    return motion.report


def show_motion(doc=None, panel: bool = True):
    """Show motion: the robot's links, the tool and the carried parts follow the verified trajectory;
    a task panel holds the time slider. The :class:`~olpsim_freecad.motion.Motion` (``show(i)``)."""
    doc = doc or App.ActiveDocument
    motion = _show_motion(doc)
    state["motion"], state["report"] = motion, motion.report
    if panel:
        Gui.Control.closeDialog()
        Gui.Control.showDialog(MotionPanel(motion))
    return motion


def emit(doc=None, out_dir: str = "") -> dict:
    r = _emit(doc or App.ActiveDocument, out_dir)
    _say(f"wrote {', '.join(r['files'])}" if r["ok"] else "verification failed: no program written")
    return r


def repair(doc=None) -> dict:
    r = _repair(doc or App.ActiveDocument)
    got = ", ".join(v["Label"] for v in r.get("inserted") or [])
    _say(f"vias inserted: {got}" if got else "no via inserted" + ("" if r.get("ok") else ": no repair found"))
    return r


def calibrate(doc=None, points: str = "", frame: str | None = None) -> dict:
    """Calibrate: fit the frame from the readings, move the frame's placement to the measured pose
    (the robot stays where it is drawn), show the residuals. The fit's dict."""
    doc = doc or App.ActiveDocument
    r = _calibrate(doc, points, frame)
    if frame:
        obj = next((o for o in doc.Objects if o.Label.lower() == frame.lower()), None)
        if obj is not None:
            def pl(d):
                w, x, y, z = d["quat_wxyz"]
                return App.Placement(App.Vector(*d["xyz_mm"]), App.Rotation(x, y, z, w))

            doc.openTransaction("olpsim calibrate")
            obj.Placement = obj.Placement.multiply(pl(r["cad"]).inverse()).multiply(pl(r))
            doc.commitTransaction()
            doc.recompute()
    res = ", ".join(f"{n} {v:.3f}" for n, v in (r.get("residuals_mm") or {}).items())
    _say(f"rms {r.get('rms_mm', 0):.3f} mm; residuals (mm): {res}")
    return r


def tag_selection(role: str, number=None, ops: str = "", name: str | None = None, k=None) -> list:
    """Tag: each selected object labelled by the naming rules (numbers count up from ``number``)."""
    out = []
    for i, obj in enumerate(Gui.Selection.getSelection()):
        n = None if number is None else int(number) + i
        out.append(tag(obj, role, n, ops, name if i == 0 or name is None else f"{name}{i}", k))
    return out


# --- task panels ------------------------------------------------------------------------------

class FindingsPanel:
    """The findings of the last verify; clicking one selects its objects."""

    def __init__(self, doc, report: dict):
        QtCore, QtGui = _qt()
        self.doc, self.findings = doc, list(report.get("findings") or [])
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("olpsim: verify")
        lay = QtGui.QVBoxLayout(self.form)
        verdict = "PASS" if report.get("ok") else "FAIL"
        lay.addWidget(QtGui.QLabel(f"{verdict}: {report.get('program', '')} on {report.get('robot', '')}, "
                                   f"cycle time {report.get('cycle_time_s', 0):.2f} s"))
        self.list = QtGui.QListWidget()
        for f in self.findings:
            self.list.addItem(f"{f.get('kind')}  {f.get('move') or f.get('source')}: {f.get('detail', '')}")
        self.list.currentRowChanged.connect(self.pick)
        lay.addWidget(self.list)

    def pick(self, row: int) -> None:
        if 0 <= row < len(self.findings):
            select_finding(self.doc, self.findings[row])

    def getStandardButtons(self):  # noqa: N802 (FreeCAD's name)
        _, QtGui = _qt()
        return int(QtGui.QDialogButtonBox.Close)

    def reject(self):
        Gui.Control.closeDialog()


class MotionPanel:
    """The time slider of the shown motion."""

    def __init__(self, motion):
        QtCore, QtGui = _qt()
        self.motion = motion
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("olpsim: motion")
        lay = QtGui.QVBoxLayout(self.form)
        self.label = QtGui.QLabel()
        self.slider = QtGui.QSlider(QtCore.Qt.Horizontal)
        self.slider.setRange(0, max(0, len(motion) - 1))
        self.slider.valueChanged.connect(self.move)
        lay.addWidget(self.slider)
        lay.addWidget(self.label)
        self.move(0)

    def move(self, i: int) -> None:
        self.motion.show(i)
        t = self.motion.t_s[i] if 0 <= i < len(self.motion.t_s) else 0.0
        self.label.setText(f"t = {t:.2f} s of {self.motion.t_s[-1] if self.motion.t_s else 0:.2f} s")
        Gui.updateGui()

    def getStandardButtons(self):  # noqa: N802
        _, QtGui = _qt()
        return int(QtGui.QDialogButtonBox.Close)

    def reject(self):
        Gui.Control.closeDialog()


#: The settings the panel shows (the shop floor's: robot, speeds, home, approach/retract, cycles,
#: operations and their I/O); every other key is a property of the settings object.
PANEL_KEYS = ["robot", "program.name", "program.cycles", "motion.joint_speed_pct", "motion.linear_speed_mm_s",
              "motion.home_deg", "motion.approach_mm", "motion.retract_mm", "motion.zone", "tool.xyz_mm"]
#: The columns of the operations table: an operation letter's keys (docs/cell_toml.md, [operations.<letter>]).
OP_COLUMNS = ["letter", "kind", "do", "value", "wait_s", "wait_di", "wait_di_value"]
OP_ROWS = 6


def operations_from_rows(rows: list) -> dict:
    """The ``operations`` table of the panel's rows (``[letter, kind, do, ...]`` as text; an empty cell
    is olpsim's default): ``{"A": {"kind": "grasp", "do": 2}}``."""
    out: dict = {}
    for row in rows:
        letter = (row[0] or "").strip().upper()
        if not letter:
            continue
        values = {}
        for col, text in zip(OP_COLUMNS[1:], row[1:], strict=False):
            text = (text or "").strip()
            if text:
                try:
                    values[col] = json.loads(text.lower() if text.lower() in ("true", "false") else text)
                except ValueError:
                    values[col] = text
        out[letter] = values
    return out


class SettingsPanel:
    """Settings: the cell's main settings in a form; empty = olpsim's default."""

    def __init__(self, doc):
        _, QtGui = _qt()
        self.obj = settings(doc)
        docs = {k["key"]: k for k in cell_keys()}
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("olpsim: settings")
        lay = QtGui.QFormLayout(self.form)
        self.edits = {}
        for key in PANEL_KEYS:
            e = QtGui.QLineEdit(getattr(self.obj, prop_name(key), ""))
            k = docs.get(key, {})
            e.setPlaceholderText(str(k.get("default", "")))
            e.setToolTip(f"{k.get('doc', '')} ({k.get('type', '')})")
            lay.addRow(key, e)
            self.edits[key] = e
        ops = json.loads(self.obj.operations) if self.obj.operations.strip() else {}
        self.ops = QtGui.QTableWidget(max(OP_ROWS, len(ops) + 2), len(OP_COLUMNS))
        self.ops.setHorizontalHeaderLabels(OP_COLUMNS)
        self.ops.setToolTip(docs.get("operations", {}).get("doc", "") + ": a row per operation letter (A-Z); "
                            "an empty cell is olpsim's default")
        for r, (letter, values) in enumerate(sorted(ops.items())):
            self.ops.setItem(r, 0, QtGui.QTableWidgetItem(letter))
            for c, col in enumerate(OP_COLUMNS[1:], 1):
                if col in values:
                    v = values[col]
                    self.ops.setItem(r, c, QtGui.QTableWidgetItem(v if isinstance(v, str) else json.dumps(v)))
        lay.addRow(QtGui.QLabel("operations and their I/O"))
        lay.addRow(self.ops)
        lay.addRow(QtGui.QLabel(f"Every other cell.toml key: the properties of {SETTINGS}."))

    def rows(self) -> list:
        t = self.ops
        return [[t.item(r, c).text() if t.item(r, c) is not None else "" for c in range(t.columnCount())]
                for r in range(t.rowCount())]

    def accept(self):
        for key, e in self.edits.items():
            setattr(self.obj, prop_name(key), e.text().strip())
        ops = operations_from_rows(self.rows())
        self.obj.operations = json.dumps(ops) if ops else ""
        Gui.Control.closeDialog()

    def reject(self):
        Gui.Control.closeDialog()


# --- FreeCAD commands -------------------------------------------------------------------------

def _file(title: str, save: bool = False, directory: bool = False) -> str:
    _, QtGui = _qt()
    if directory:
        return QtGui.QFileDialog.getExistingDirectory(None, title)
    fn = QtGui.QFileDialog.getSaveFileName if save else QtGui.QFileDialog.getOpenFileName
    got = fn(None, title)
    return got[0] if isinstance(got, tuple) else got


def _guard(fn):
    def run():
        try:
            fn()
        except (OlpsimError, ValueError, KeyError) as e:
            App.Console.PrintError(f"{e}\n")
            _, QtGui = _qt()
            QtGui.QMessageBox.warning(None, "olpsim", str(e))
    return run


def _tag_dialog():
    _, QtGui = _qt()
    role, ok = QtGui.QInputDialog.getItem(None, "olpsim: tag", "role", list(ROLES), 0, False)
    if not ok:
        return
    if role in ("step", "path", "via"):
        text, ok = QtGui.QInputDialog.getText(None, "olpsim: tag", "number, then operation letters (2A)")
        if not ok:
            return
        digits = "".join(c for c in text if c.isdigit())
        if role == "via":
            k, ok = QtGui.QInputDialog.getInt(None, "olpsim: tag", f"via_{digits}_k: k", 1, 0)
            tag_selection(role, digits, k=k)
        else:
            tag_selection(role, digits, text[len(digits):].strip())
    elif role == "robot_base":
        tag_selection(role)
    else:
        name, ok = QtGui.QInputDialog.getText(None, "olpsim: tag", f"{role}_<name>: name")
        if ok:
            tag_selection(role, name=name)


class _Command:
    def __init__(self, text: str, tip: str, run):
        self.text, self.tip, self.run = text, tip, _guard(run)

    def GetResources(self):  # noqa: N802
        return {"Pixmap": ICON, "MenuText": self.text, "ToolTip": self.tip}

    def Activated(self):  # noqa: N802
        self.run()

    def IsActive(self):  # noqa: N802
        return App.ActiveDocument is not None


def register() -> None:
    def emit_dialog():
        out = _file("olpsim: the folder for the program", directory=True)
        if out:
            emit(out_dir=out)

    def calibrate_dialog():
        points = _file("olpsim: the readings (CSV name,cad_x..,robot_x..)")
        if points:
            sel = Gui.Selection.getSelection()
            calibrate(points=points, frame=sel[0].Label if sel else None)

    commands = {
        "olpsim_Tag": ("Tag", "Name the selection by olpsim's rules: step_<n>, path_<n>, frame_, part_, ...",
                       _tag_dialog),
        "olpsim_Settings": ("Settings", "The cell's settings: robot, speeds, home, approach, cycles, I/O",
                            lambda: Gui.Control.showDialog(SettingsPanel(App.ActiveDocument))),
        "olpsim_Verify": ("Verify", "Verify the motion: reach, limits, speeds, singularities, collisions",
                          lambda: verify(open_report=True)),
        "olpsim_ShowMotion": ("Show motion", "The robot follows the verified motion (time slider)", show_motion),
        "olpsim_Emit": ("Emit", "Verify, then write the controller program", emit_dialog),
        "olpsim_Repair": ("Repair", "Vias that take the colliding moves around obstacles (needs OMPL)", repair),
        "olpsim_Calibrate": ("Calibrate", "Fit the selected frame from points touched on the real cell",
                             calibrate_dialog),
    }
    for name, (text, tip, run) in commands.items():
        Gui.addCommand(name, _Command(text, tip, run))
