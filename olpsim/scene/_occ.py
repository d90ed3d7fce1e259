"""The small OCP compatibility layer: every OCP import of olpsim/scene goes through here.

OCP 7.x and 8.x differ (see docs/cad-step.md §5): collections moved
to ``OCP.collections``, downcasts lost their ``_s`` suffix, C++ out-parameters
are dropped, and ``TDF_Label.FindAttribute`` crashes the process when the
attribute is absent. Importing this module imports OCP (about 1.5 s), so the
command line imports it only when a command needs it.
"""

from __future__ import annotations

from OCP.Bnd import Bnd_Box
from OCP.BRep import BRep_Builder, BRep_Tool
from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.BRepBndLib import BRepBndLib
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeVertex
from OCP.BRepClass3d import BRepClass3d_SolidClassifier
from OCP.BRepExtrema import BRepExtrema_DistShapeShape, BRepExtrema_SupportType
from OCP.BRepGProp import BRepGProp_Face
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.GCPnts import GCPnts_AbscissaPoint, GCPnts_QuasiUniformDeflection
from OCP.GeomAbs import GeomAbs_BSplineCurve, GeomAbs_Circle, GeomAbs_Line
from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
from OCP.gp import gp_Pnt, gp_Vec
from OCP.IFSelect import IFSelect_RetDone
from OCP.Interface import Interface_Static
from OCP.Message import Message, Message_Gravity
from OCP.STEPCAFControl import STEPCAFControl_Reader, STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_AsIs
from OCP.TCollection import TCollection_AsciiString, TCollection_ExtendedString
from OCP.TDataStd import TDataStd_Name
from OCP.TDocStd import TDocStd_Document
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE, TopAbs_IN, TopAbs_REVERSED, TopAbs_SOLID, TopAbs_VERTEX
from OCP.TopExp import TopExp_Explorer
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS, TopoDS_Compound
from OCP.XCAFApp import XCAFApp_Application
from OCP.XCAFDoc import XCAFDoc_DocumentTool, XCAFDoc_ShapeTool

try:  # OCP 8
    from OCP.collections import Sequence_TCollection_AsciiString as AsciiStringSequence
    from OCP.collections import Sequence_TDF_Label as LabelSequence
except ImportError:  # pragma: no cover - OCP 7.x
    from OCP.TColStd import TColStd_SequenceOfAsciiString as AsciiStringSequence
    from OCP.TDF import TDF_LabelSequence as LabelSequence

BRepExtrema_IsInFace = BRepExtrema_SupportType.BRepExtrema_IsInFace

__all__ = [
    "Bnd_Box", "BRepBndLib", "BRepBuilderAPI_MakeVertex", "BRepClass3d_SolidClassifier",
    "BRepExtrema_DistShapeShape", "BRepExtrema_IsInFace", "BRepGProp_Face", "GeomAPI_ProjectPointOnSurf",
    "gp_Pnt", "gp_Vec", "TopAbs_IN",
    "BRep_Builder", "BRep_Tool", "BRepAdaptor_Curve", "BRepMesh_IncrementalMesh",
    "GCPnts_AbscissaPoint", "GCPnts_QuasiUniformDeflection", "GeomAbs_BSplineCurve",
    "GeomAbs_Circle", "GeomAbs_Line", "IFSelect_RetDone", "Interface_Static",
    "STEPCAFControl_Reader", "STEPCAFControl_Writer", "STEPControl_AsIs",
    "TCollection_AsciiString", "TCollection_ExtendedString", "TDataStd_Name", "TDocStd_Document",
    "TopAbs_EDGE", "TopAbs_FACE", "TopAbs_REVERSED", "TopAbs_SOLID", "TopAbs_VERTEX",
    "TopExp_Explorer", "TopLoc_Location", "TopoDS_Compound", "XCAFDoc_DocumentTool",
    "XCAFDoc_ShapeTool", "AsciiStringSequence", "LabelSequence",
    "as_edge", "as_face", "as_vertex", "label_name", "new_document", "quiet",
]


def _downcast(name: str):
    return getattr(TopoDS, name + "_s", None) or getattr(TopoDS, name)


as_edge = _downcast("Edge")
as_face = _downcast("Face")
as_vertex = _downcast("Vertex")


def label_name(label) -> str:
    """The ``TDataStd_Name`` of a label, or "" (checks the attribute first: FindAttribute may crash)."""
    guid = TDataStd_Name.GetID_s()
    if not label.IsAttribute(guid):
        return ""
    attr = TDataStd_Name()
    if not label.FindAttribute(guid, attr):
        return ""
    return attr.Get().ToExtString()


def label_entry(label) -> str:
    """The label's entry (e.g. ``0:1:1:2``): one key per product in the document."""
    from OCP.TDF import TDF_Tool

    s = TCollection_AsciiString()
    TDF_Tool.Entry_s(label, s)
    return s.ToCString()


def new_document() -> TDocStd_Document:
    doc = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
    XCAFApp_Application.GetApplication_s().InitDocument(doc)
    return doc


_quiet_done = False


def quiet() -> None:
    """Silence OCCT's console printers (translation banners, warnings) once per process."""
    global _quiet_done
    if _quiet_done:
        return
    printers = Message.DefaultMessenger_s().Printers()
    for i in range(1, printers.Length() + 1):
        printers.Value(i).SetTraceLevel(Message_Gravity.Message_Fail)
    _quiet_done = True
