"""Write a cell's STEP assembly again with its ``robot_base`` moved (``olpsim place``, docs/place.md).

The original file is read into an XCAF document and written back as it is (names, colours and
layers kept, as :mod:`.via_writer` does); then the placement of the ``robot_base`` component alone
is changed in the written file, so that its global placement is the new mounting ``T_U_M``: the
pedestal inside it moves with it and nothing else in the assembly changes (the targets never
move). OCCT's own ``XCAFDoc_ShapeTool.SetLocation`` (and removing and adding the component again)
leaves the written assembly at the old placement and without the instance's name, so the change
is made in the STEP entities themselves (ISO 10303-42/-203): the component's
``NEXT_ASSEMBLY_USAGE_OCCURRENCE`` (by its name) -> its ``PRODUCT_DEFINITION_SHAPE`` -> the
``CONTEXT_DEPENDENT_SHAPE_REPRESENTATION`` -> the ``ITEM_DEFINED_TRANSFORMATION`` from the parent's
axis placement to the child's, whose second axis is replaced by a new ``AXIS2_PLACEMENT_3D``.
The header's time stamp is the one given (``SOURCE_DATE_EPOCH``): the same study, the same bytes.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from .occ_geometry import trsf_matrix
from .via_writer import find_component, read_document, write_document

_ENTITY = re.compile(r"#(\d+)\s*=\s*(.*)", re.S)
_REF = re.compile(r"#(\d+)")
_NUM = r"([-+0-9.eE]+)"


def _entities(data: str) -> list[tuple[int, int, str]]:
    """(start, end, text) of each ``#n = ...;`` of a DATA section, split at ``;`` outside strings."""
    out, start, quoted = [], 0, False
    for i, ch in enumerate(data):
        if ch == "'":
            quoted = not quoted
        elif ch == ";" and not quoted:
            out.append((start, i + 1, data[start:i]))
            start = i + 1
    return out


def _strings(body: str) -> list[str]:
    return re.findall(r"'((?:[^']|'')*)'", body)


def _vec(body: str) -> np.ndarray:
    m = re.search(r"\(\s*" + _NUM + r"\s*,\s*" + _NUM + r"\s*,\s*" + _NUM + r"\s*\)", body)
    if not m:
        raise InputError(f"STEP writer: cannot read the coordinates of {body.strip()[:60]!r}")
    return np.array([float(m.group(k)) for k in (1, 2, 3)])


def _axis(ents: dict[int, str], n: int) -> np.ndarray:
    """The 4x4 (mm) of ``AXIS2_PLACEMENT_3D`` #n."""
    refs = [int(r) for r in _REF.findall(ents[n])]
    p = _vec(ents[refs[0]])
    z = _vec(ents[refs[1]]) if len(refs) > 1 else np.array([0.0, 0.0, 1.0])
    x = _vec(ents[refs[2]]) if len(refs) > 2 else np.array([1.0, 0.0, 0.0])
    z = z / np.linalg.norm(z)
    x = x - z * (x @ z)
    x = x / np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, p
    return T


def _f(v: float) -> str:
    s = repr(float(round(v, 12)))
    return "0." if s in ("0.0", "-0.0") else s.rstrip("0") if "." in s and "e" not in s else s


def move_component(text: str, name: str, T_local_mm: np.ndarray, where: str) -> str:
    """STEP ``text`` with the component named ``name`` placed at ``T_local_mm`` in its parent."""
    head, sep, rest = text.partition("DATA;")
    data, sep2, tail = rest.partition("ENDSEC;")
    if not sep or not sep2:
        raise InputError(f"{where}: no DATA section in the written STEP file")
    spans = _entities(data)
    ents: dict[int, str] = {}
    where_of: dict[int, tuple[int, int]] = {}
    for a, b, body in spans:
        m = _ENTITY.match(body.strip())
        if m:
            ents[int(m.group(1))] = m.group(2)
            where_of[int(m.group(1))] = (a, b)

    def find(kind: str, pred) -> list[int]:
        return [n for n, b in ents.items() if b.lstrip().startswith(kind) and pred(b)]

    nauo = find("NEXT_ASSEMBLY_USAGE_OCCURRENCE", lambda b: _strings(b)[1:2] == [name])
    if len(nauo) != 1:
        raise InputError(f"{where}: {len(nauo)} assembly usages named {name!r} in the STEP file; expected one")
    pds = find("PRODUCT_DEFINITION_SHAPE", lambda b: f"#{nauo[0]})" in b.replace(" ", ""))
    cdsr = [n for n in ents if "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION" in ents[n]
            and pds and f"#{pds[0]})" in ents[n].replace(" ", "")]
    if len(pds) != 1 or len(cdsr) != 1:
        raise InputError(f"{where}: the placement of {name!r} is not where a STEP assembly keeps it")
    rr = int(_REF.findall(ents[cdsr[0]])[0])
    idt_ref = re.search(r"REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION\s*\(\s*#(\d+)", ents[rr])
    if idt_ref is None or "ITEM_DEFINED_TRANSFORMATION" not in ents[int(idt_ref.group(1))]:
        raise InputError(f"{where}: the placement of {name!r} is no ITEM_DEFINED_TRANSFORMATION")
    idt = int(idt_ref.group(1))
    a1, _ = (int(r) for r in _REF.findall(ents[idt])[:2])
    A2 = _axis(ents, a1) @ np.asarray(T_local_mm, dtype=float)
    k = max(ents) + 1
    new = (f"#{k} = CARTESIAN_POINT('',({_f(A2[0, 3])},{_f(A2[1, 3])},{_f(A2[2, 3])}));\n"
           f"#{k + 1} = DIRECTION('',({_f(A2[0, 2])},{_f(A2[1, 2])},{_f(A2[2, 2])}));\n"
           f"#{k + 2} = DIRECTION('',({_f(A2[0, 0])},{_f(A2[1, 0])},{_f(A2[2, 0])}));\n"
           f"#{k + 3} = AXIS2_PLACEMENT_3D('',#{k},#{k + 1},#{k + 2});\n")
    a, b = where_of[idt]
    lead = data[a:b][: len(data[a:b]) - len(data[a:b].lstrip())]
    data = data[:a] + f"{lead}#{idt} = ITEM_DEFINED_TRANSFORMATION('','',#{a1},#{k + 3});" + data[b:]
    return head + sep + data.rstrip("\n") + "\n" + new + sep2 + tail


def write_with_base(src: str | Path, dst: str | Path, base_path: str, T_U_M: np.ndarray, time_stamp: str) -> Path:
    """``dst``: the assembly of ``src`` with the component at instance path ``base_path`` placed at
    ``T_U_M`` (metres, in the assembly's frame)."""
    from . import _occ as o

    doc, tool, roots = read_document(src, "to move the robot_base")
    comp, loc = find_component(tool, roots, base_path, "robot_base")
    if base_path.count("/") < 1 or not o.XCAFDoc_ShapeTool.IsComponent_s(comp):
        raise InputError(f"{src}: robot_base is the top shape, not a component of an assembly; it cannot be moved")
    name = o.label_name(comp)
    mm = np.diag([1000.0, 1000.0, 1000.0, 1.0])
    T_U_N = trsf_matrix(loc.Transformation())  # the component's global placement, mm
    T_P_N = trsf_matrix(o.XCAFDoc_ShapeTool.GetLocation_s(comp).Transformation())  # its own, in its parent
    T_U_P = T_U_N @ np.linalg.inv(T_P_N)
    T_local = np.linalg.inv(T_U_P) @ (mm @ np.asarray(T_U_M, dtype=float) @ np.linalg.inv(mm))
    dst = write_document(doc, tool, dst, time_stamp)
    text = Path(dst).read_text(encoding="latin-1")
    Path(dst).write_text(move_component(text, name, T_local, str(src)), encoding="latin-1", newline="")
    return Path(dst)
