"""The faces of the cell's solids that meet along a ``seam_*`` (read in the reader's child, with OCP).

A seam is drawn as separate edges on the joint line, so it shares no topology with the solids: its faces
are found by geometry (docs/cad-step.md §7). At points of every seam edge at most ``step`` apart (and
:data:`END_INSET` inside its ends, not at them, where a third face may meet), each face of another
component's solids that the point lies on (within :data:`ON_FACE`) is a candidate; it is a face *of the
joint* when the point lies on its open side: a point of the face beside the seam, ``PROBE`` away across
the face, lifted ``PROBE`` along the face's outward normal, lies outside every solid. That keeps the two
faces the torch sees (a web's side and the base plate's top) and drops a face that lies against another
solid (the web's bottom face on the base plate). The result is plain data (:class:`~.tree.SeamSample`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _occ as o
from .geometry import ro
from .tree import SeamContacts, SeamSample

#: A seam point lies on a face within this distance (m).
ON_FACE = 1e-4
#: How far across the face and above it the open side is probed (m).
PROBE = 0.5e-3
#: An edge's first and last samples lie this far inside its ends (m): off a face that ends there.
END_INSET = 2 * ON_FACE


def _xyz(p) -> np.ndarray:
    return np.array([p.X(), p.Y(), p.Z()])


def _box(shape, grow: float):
    b = o.Bnd_Box()
    o.BRepBndLib.Add_s(shape, b)
    b.Enlarge(grow)
    return b


class _Solids:
    """The faces and solids of the components a seam may lie on, each with its box."""

    def __init__(self, owners: list[tuple[str, object]]):
        self.faces: list[tuple[str, Any, Any]] = []  # (owner path, face, box)
        self.solids: list[tuple[Any, Any]] = []  # (classifier, box)
        for path, shape in owners:
            exp = o.TopExp_Explorer(shape, o.TopAbs_FACE)
            while exp.More():
                f = o.as_face(exp.Current())
                self.faces.append((path, f, _box(f, ON_FACE)))
                exp.Next()
            exp = o.TopExp_Explorer(shape, o.TopAbs_SOLID)
            while exp.More():
                s = exp.Current()
                self.solids.append((o.BRepClass3d_SolidClassifier(s), _box(s, PROBE)))
                exp.Next()

    def inside(self, p: np.ndarray) -> bool:
        gp = o.gp_Pnt(*p)
        for cls, box in self.solids:
            if box.IsOut(gp):
                continue
            cls.Perform(gp, 1e-7)
            if cls.State() == o.TopAbs_IN:
                return True
        return False


def _on_face(face, p: np.ndarray) -> tuple[float, tuple[float, float]]:
    d = o.BRepExtrema_DistShapeShape(o.BRepBuilderAPI_MakeVertex(o.gp_Pnt(*p)).Vertex(), face)
    if not d.IsDone() or d.NbSolution() < 1:
        return np.inf, (0.0, 0.0)
    uv = d.ParOnFaceS2(1) if d.SupportTypeShape2(1) == o.BRepExtrema_IsInFace else _uv(face, p)
    return float(d.Value()), uv


def _uv(face, p: np.ndarray) -> tuple[float, float]:
    proj = o.GeomAPI_ProjectPointOnSurf(o.gp_Pnt(*p), o.BRep_Tool.Surface_s(face))
    return tuple(proj.LowerDistanceParameters()) if proj.NbPoints() else (0.0, 0.0)


def _normal(face, uv) -> np.ndarray:
    P, V = o.gp_Pnt(), o.gp_Vec()
    o.BRepGProp_Face(face).Normal(uv[0], uv[1], P, V)  # outward: the face's orientation applied
    n = _xyz(V)
    return n / max(np.linalg.norm(n), 1e-300)


def _open_side(solids: _Solids, face, p: np.ndarray, n: np.ndarray, t: np.ndarray) -> bool:
    across = np.cross(n, t)
    if np.linalg.norm(across) < 1e-9:  # the seam runs along the face's normal: it does not lie in it
        return False
    across /= np.linalg.norm(across)
    for side in (1.0, -1.0):
        r = p + side * PROBE * across
        if _on_face(face, r)[0] < 0.1 * PROBE and not solids.inside(r + PROBE * n):
            return True
    return False


def _samples(edge, step: float):
    ad = o.BRepAdaptor_Curve(edge)
    u0, u1 = ad.FirstParameter(), ad.LastParameter()
    length = float(o.GCPnts_AbscissaPoint.Length_s(ad, u0, u1))
    k = max(1, int(np.ceil(length / step - 1e-9)))
    inset = min(END_INSET, length / 4)
    for s in [inset] + [(i + 0.5) / k * length for i in range(k)] + [length - inset]:
        u = o.GCPnts_AbscissaPoint(ad, s, u0).Parameter()
        P, V = o.gp_Pnt(), o.gp_Vec()
        ad.D1(u, P, V)
        t = _xyz(V)
        yield _xyz(P), t / max(np.linalg.norm(t), 1e-300)


def seam_contacts(seams: list[tuple[str, list]], owners: list[tuple[str, object]], step: float
                  ) -> tuple[SeamContacts, ...]:
    """Per seam (its node path and its free edges): the faces of ``owners`` (leaf path, located shape)
    its points lie on, on their open side, with their outward normals."""
    if not seams:
        return ()
    solids = _Solids(owners)
    out = []
    for path, edges in seams:
        samples = []
        for e in edges:
            for p, t in _samples(e, step):
                gp = o.gp_Pnt(*p)
                found, normals = [], []
                for owner, face, box in solids.faces:
                    if box.IsOut(gp):
                        continue
                    d, uv = _on_face(face, p)
                    if d > ON_FACE:
                        continue
                    n = _normal(face, uv)
                    if _open_side(solids, face, p, n, t):
                        found.append(owner)
                        normals.append(n)
                samples.append(SeamSample(ro(p), ro(t), ro(np.reshape(normals, (-1, 3))), tuple(found)))
        out.append(SeamContacts(path, tuple(samples)))
    return tuple(out)
