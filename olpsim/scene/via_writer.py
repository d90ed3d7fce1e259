"""Write a cell's STEP assembly again with via tool models added (``olpsim repair``, docs/repair.md).

The original file is read into an XCAF document (names, colours and layers kept) and written
back with one new component per via, named ``via_<n>_<k>`` (the naming rule of README.md, "CAD
naming rules"), beside its step: in the sub-assembly that holds the step (a ``frame_*`` fixture, say),
placed relative to it, so that it moves with the fixture in the CAD package; a via before the
return home at the assembly's top. Each via is an instance of the cell's first tool model's own
prototype (what the scene reads as the tool model: its solids and its work point), placed so that
its work point and orientation are the via's flange pose: a designer copies the component into the
original CAD as it is. Nothing else in the assembly changes.

The STEP header's time stamp is the ``time_stamp`` given (the caller's ``SOURCE_DATE_EPOCH``),
so that the same cell gives the same bytes (docs/repair.md §4).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from . import _occ as o
from .occ_geometry import trsf_matrix
from .step_writer import trsf

_FILE_NAME = re.compile(r"(FILE_NAME\('(?:[^']|'')*',\s*')([^']*)(')")


def read_document(src: str | Path, why: str):
    """``(doc, shape tool, free shapes)`` of the STEP file ``src`` read into an XCAF document in mm
    (names, colours and layers kept); ``why`` ends the message of a file that cannot be read."""
    o.quiet()
    doc = o.new_document()
    o.XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 0.001)  # the document in mm, as the file is written
    reader = o.STEPCAFControl_Reader()
    reader.SetNameMode(True)
    reader.SetColorMode(True)
    reader.SetLayerMode(True)
    if reader.ReadFile(str(src)) != o.IFSelect_RetDone or not reader.Transfer(doc):
        raise InputError(f"{src}: the STEP file cannot be read again {why}")
    tool = o.XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    roots = o.LabelSequence()
    tool.GetFreeShapes(roots)
    return doc, tool, roots


def find_component(tool, roots, path: str, what: str = "component"):
    """The component label at instance path ``path`` (``root/…/name``) and its global placement."""
    from OCP.TDF import TDF_Label

    names = path.split("/")
    for i in range(1, roots.Length() + 1):
        label = roots.Value(i)
        if o.label_name(label) != names[0]:
            continue
        loc = o.TopLoc_Location()
        for name in names[1:]:
            comps = o.LabelSequence()
            o.XCAFDoc_ShapeTool.GetComponents_s(label, comps, False)
            hit = None
            for j in range(1, comps.Length() + 1):
                if o.label_name(comps.Value(j)) == name:
                    hit = comps.Value(j)
                    break
            if hit is None:
                break
            loc = loc.Multiplied(o.XCAFDoc_ShapeTool.GetLocation_s(hit))
            ref = TDF_Label()
            o.XCAFDoc_ShapeTool.GetReferredShape_s(hit, ref)
            label = ref if name != names[-1] else hit
        else:
            return label, loc
    raise InputError(f"cannot find the {what} {path} again in the STEP file")


def _assembly(tool, roots, path: str):
    """The prototype (assembly) label of the component at instance path ``path`` and its global
    placement; ``path`` a root's name: that root, unplaced."""
    from OCP.TDF import TDF_Label

    label, loc = find_component(tool, roots, path, "assembly")
    if "/" in path:
        proto = TDF_Label()
        o.XCAFDoc_ShapeTool.GetReferredShape_s(label, proto)
        label = proto
    if not o.XCAFDoc_ShapeTool.IsAssembly_s(label):
        raise InputError(f"{path}: is no assembly; a via cannot be added beside its step there")
    return label, loc


def write_with_vias(src: str | Path, dst: str | Path, vias: list[tuple[str, str, np.ndarray]], tool_path: str,
                    T_U_F_tool: np.ndarray, time_stamp: str) -> Path:
    """``dst``: the assembly of ``src`` plus one instance of the tool model at ``tool_path`` (whose
    flange pose is ``T_U_F_tool``) per ``(name, parent, T_U_F)`` of ``vias``, placed in the
    assembly at instance path ``parent`` (the one that holds its step: it moves with it) at the
    global flange pose ``T_U_F``; poses in metres, as drawn."""
    from OCP.TDF import TDF_Label

    doc, tool, roots = read_document(src, "to add the vias")
    root = roots.Value(1)
    if not o.XCAFDoc_ShapeTool.IsAssembly_s(root):
        raise InputError(f"{src}: its top shape is no assembly; the vias need one to be added to")
    comp, loc = find_component(tool, roots, tool_path, "tool model")
    proto = TDF_Label()
    o.XCAFDoc_ShapeTool.GetReferredShape_s(comp, proto)
    T_U_N = trsf_matrix(loc.Transformation())  # the tool model's placement, mm
    mm = np.diag([1000.0, 1000.0, 1000.0, 1.0])
    T_F_N = np.linalg.inv(mm @ np.asarray(T_U_F_tool) @ np.linalg.inv(mm)) @ T_U_N
    for name, parent, T_U_F in vias:
        into, at = _assembly(tool, roots, parent)
        T_U_P = trsf_matrix(at.Transformation())  # the parent's placement, mm
        T = np.linalg.inv(T_U_P) @ mm @ np.asarray(T_U_F, dtype=float) @ np.linalg.inv(mm) @ T_F_N
        label = tool.AddComponent(into, proto, o.TopLoc_Location(trsf(T)))
        o.TDataStd_Name.Set_s(label, o.TCollection_ExtendedString(name))
    return write_document(doc, tool, dst, time_stamp)


def write_document(doc, tool, dst: str | Path, time_stamp: str) -> Path:
    """Write the XCAF document ``doc`` to ``dst`` (AP214, mm), its header's time ``time_stamp``."""
    tool.UpdateAssemblies()
    w = o.STEPCAFControl_Writer()
    w.SetNameMode(True)
    w.SetColorMode(True)
    w.SetLayerMode(True)
    for key, val in (("write.step.schema", "AP214IS"), ("write.step.unit", "MM")):
        if not o.Interface_Static.SetCVal_s(key, val):
            raise InputError(f"STEP writer: cannot set {key} = {val}")
    if not w.Transfer(doc, o.STEPControl_AsIs):
        raise InputError("STEP writer: the transfer failed")
    dst = Path(dst)
    if int(w.Write(str(dst))) != int(o.IFSelect_RetDone):
        raise InputError(f"{dst}: the STEP file could not be written")
    text = dst.read_text(encoding="latin-1")
    text = _FILE_NAME.sub(lambda m: m.group(1) + time_stamp + m.group(3), text, count=1)
    dst.write_text(text, encoding="latin-1", newline="")
    return dst
