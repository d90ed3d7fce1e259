"""Read a STEP assembly (AP203/214/242) with OCP's XCAF reader into a plain instance tree.

Lengths are converted once, here, to metres (the document's length unit is set
to 1 m before the transfer, so OCCT scales INCH, MILLIMETRE and METRE files
alike); the unit the file declares is reported, in one spelling (``inch``, ``mm``, ``m``), and so is the
system that wrote the file (its header's originating system). Placements are composed from
the root. Instance names are kept raw (cleaning is :mod:`.naming`'s job) and
every node keeps its full instance path for messages, because leaf names repeat.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from . import _occ as o
from .geometry import Mesh, ro
from .naming import display_name, role_of
from .occ_geometry import classify_edge, free_edges, free_vertices, has_solid, tessellate, trsf_matrix
from .occ_seams import seam_contacts
from .step_check import check_step_text, header_writer
from .tree import Node, StepFile, canonical_unit

#: Mesh defaults (m, rad) when the caller gives none.
MESH_DEVIATION = 0.5e-3
MESH_ANGLE = 0.35
CHORD_TOL = 0.1e-3
SEAM_STEP = 5e-3


def _declared_unit(reader) -> str:
    lengths, angles, solid = o.AsciiStringSequence(), o.AsciiStringSequence(), o.AsciiStringSequence()
    try:
        reader.ChangeReader().FileUnits(lengths, angles, solid)
    except Exception:  # pragma: no cover - older bindings
        return "unknown"
    names = [lengths.Value(i).ToCString() for i in range(1, lengths.Length() + 1)]
    return names[0] if names else "unknown"


class _Builder:
    def __init__(self, deviation: float, angle: float, chord_tol: float):
        self.deviation, self.angle, self.chord_tol = deviation, angle, chord_tol
        self._meshes: dict[str, Mesh] = {}  # product label entry -> its solids' mesh in the product's frame
        self.shapes: dict[int, object] = {}  # id(leaf node) -> its located shape (for the seams' faces)

    def _mesh(self, ref, T) -> Mesh:
        """The product's solids in {U}: tessellated once per product, then placed (a tool model repeated
        at every target is meshed and read out of OCCT once, not once per instance)."""
        key = o.label_entry(ref)
        local = self._meshes.get(key)
        if local is None:
            shape = o.XCAFDoc_ShapeTool.GetShape_s(ref)
            local = tessellate(shape, self.deviation, self.angle) if has_solid(shape) else Mesh.empty()
            self._meshes[key] = local
        return local if local.is_empty else local.transformed(T)

    def node(self, label, loc, names: tuple[str, ...]) -> Node:
        ref = label
        if o.XCAFDoc_ShapeTool.IsReference_s(label):
            from OCP.TDF import TDF_Label

            ref = TDF_Label()
            o.XCAFDoc_ShapeTool.GetReferredShape_s(label, ref)
            loc = loc.Multiplied(o.XCAFDoc_ShapeTool.GetLocation_s(label))
        T = trsf_matrix(loc.Transformation())
        product = o.label_name(ref)
        if o.XCAFDoc_ShapeTool.IsAssembly_s(ref):
            comps = o.LabelSequence()
            o.XCAFDoc_ShapeTool.GetComponents_s(ref, comps, False)
            kids = tuple(self.node(comps.Value(i), loc, names + (o.label_name(comps.Value(i)),))
                         for i in range(1, comps.Length() + 1))
            return Node(names, product, ro(T), kids, Mesh.empty(), (), ro(np.zeros((0, 3))))
        shape = o.XCAFDoc_ShapeTool.GetShape_s(ref).Moved(loc)
        where = "/".join(names)
        try:
            mesh = self._mesh(ref, T)
            edges = tuple(classify_edge(e, self.chord_tol) for e in free_edges(shape))
            verts = free_vertices(shape)
        except InputError:
            raise
        except Exception as e:  # OCCT raises Standard_Failure subclasses on broken geometry
            raise InputError(f"{where}: its geometry cannot be read ({type(e).__name__}: {e})") from None
        leaf = Node(names, product, ro(T), (), mesh, edges, ro(verts))
        self.shapes[id(leaf)] = shape
        return leaf

    def seams(self, roots, step: float):
        """The faces along every ``seam_*`` (and under every ``surface_*``) component
        (:func:`.occ_seams.seam_contacts`): its edges against the solids of every leaf outside it."""
        seams, inside = [], set()
        for r in roots:
            for n in r.walk():
                try:
                    kind = role_of(display_name(n.raw_name, n.product), n.path).kind
                except InputError:
                    continue  # the cell's builder reports the name
                if kind in ("seam", "surface") and id(n) not in inside:
                    leaves = [d for d in n.walk() if not d.children]
                    inside |= {id(d) for d in n.walk()}
                    seams.append((n.path, [e for d in leaves if d.edges for e in free_edges(self.shapes[id(d)])]))
        if not seams:
            return ()
        owners = [(n.path, self.shapes[id(n)]) for r in roots for n in r.walk()
                  if not n.children and id(n) not in inside and not n.mesh.is_empty]
        try:
            return seam_contacts(seams, owners, step)
        except Exception as e:  # OCCT raises Standard_Failure subclasses on broken geometry
            raise InputError(f"{seams[0][0]}: the faces along the seam cannot be found ({type(e).__name__}: "
                             f"{e})") from None


def read_step(path, deviation: float = MESH_DEVIATION, angle: float = MESH_ANGLE,
              chord_tol: float = CHORD_TOL, check: bool = True, seam_step: float = SEAM_STEP) -> StepFile:
    """The instance tree of a STEP file, in metres.

    ``deviation`` (m) and ``angle`` (rad) bound the tessellation of solids;
    ``chord_tol`` (m) bounds the polyline of every free edge. A missing,
    truncated or unreadable file, or one without shapes, is an :class:`InputError`.
    Placements are expected rigid (build_cell refuses scaled and mirrored ones): a product's
    mesh is made once in its own frame and moved to each instance.
    ``seam_step`` (m): how far apart the faces along a ``seam_*`` are looked for.
    ``check=False`` skips :func:`check_step_text`, for a caller that runs it itself
    (:func:`olpsim.scene.read_cell` runs it beside the reader's child, in parallel).
    """
    path = Path(path)
    if check:
        check_step_text(path)
    o.quiet()
    doc = o.new_document()
    o.XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 1.0)
    reader = o.STEPCAFControl_Reader()
    reader.SetNameMode(True)
    try:
        status = reader.ReadFile(str(path))
    except Exception as e:  # Standard_Failure from the parser
        raise InputError(f"{path}: not a readable STEP file ({type(e).__name__}: {e})") from None
    if status != o.IFSelect_RetDone:
        raise InputError(f"{path}: not a readable STEP file (OCCT could not parse it)")
    unit = _declared_unit(reader)
    try:
        ok = reader.Transfer(doc)
    except Exception as e:
        raise InputError(f"{path}: OCCT could not translate the STEP file ({type(e).__name__}: {e})") from None
    if not ok:
        raise InputError(f"{path}: OCCT could not translate the STEP file's shapes")
    tool = o.XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    free = o.LabelSequence()
    tool.GetFreeShapes(free)
    b = _Builder(deviation, angle, chord_tol)
    roots = tuple(b.node(free.Value(i), o.TopLoc_Location(), (o.label_name(free.Value(i)),))
                  for i in range(1, free.Length() + 1))
    sf = StepFile(path, canonical_unit(unit), roots, header_writer(path), b.seams(roots, seam_step))
    if not any(n.mesh.n_triangles or n.edges or len(n.vertices) for n in sf.walk()):
        raise InputError(f"{path}: the STEP file holds no shapes (an empty assembly?)")
    return sf
