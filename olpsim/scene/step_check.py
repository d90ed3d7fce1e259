"""A raw pass over a STEP file's text for what OCCT would hide: a cut or broken file, broken
component placements, degenerate arcs.

The file is split into its entity instances the way OCCT's lexer reads it: a ``;``, ``#1=``,
``ENDSEC`` or ``/*`` inside a string (a name) is text, a string ends only at a quote followed by
``,`` or ``)`` (so ``''`` and ``\\S\\'`` are quotes inside it), and nothing after
``END-ISO-10303-21;`` is read (blank lines, say). A file OCCT reads is not refused for what its
names say.

OCCT reads a file whose entities refer to entities it does not define (or whose
parentheses do not balance) in part, drops what it cannot resolve and reports
success; :func:`check_structure` refuses such a file.

OCCT silently drops a component whose placement holds NaN or an infinite
coordinate, and silently repairs a zero, degenerate or non-perpendicular axis
direction, so none of them would reach the user as an error. It turns every placement into a
``gp_Trsf``, a rigid motion with a scale, so a mirrored or skewed
CARTESIAN_TRANSFORMATION_OPERATOR_3D silently becomes some other, rigid frame. This pass reads the
ISO 10303-21 entities itself (only the few types it needs), checks every
ITEM_DEFINED_TRANSFORMATION and every transformation operator, and names the instance (the
NEXT_ASSEMBLY_USAGE_OCCURRENCE) that uses a bad one.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import NoReturn

from ..errors import InputError

#: |cos| of the angle between a placement's Z axis and its X reference direction above which the
#: two are not perpendicular (0.0006 deg; a file written with 6 significant digits stays below it).
ORTHO_TOL = 1e-5

#: A STEP string as OCCT's lexer reads it (OCCT 8, ``src/DataExchange/TKDESTEP/StepFile/step.lex``): from a
#: quote to the first quote followed, after spaces and line breaks, by ``,`` or ``)``. Every other quote is
#: text, so ``''`` (ISO 10303-21's quote inside a string), a quote after ``\S\`` and the backslash
#: of a directive (``\X2\...\X0\``) never end one; ``;``, ``#1=``, ``ENDSEC`` and ``/*`` in a name are
#: text. Written unrolled (each repetition starts at a quote), so a string that never ends costs one
#: linear scan, not a backtracking search.
_STRING = re.compile(r"'[^']*(?:'(?![ \x22\n\r]*[,)])[^']*)*'(?=[ \x22\n\r]*[,)])")
#: What the lexer looks for next: a string, a comment, or the end of the file's data (OCCT skips
#: everything after ``END-ISO-10303-21;``, blank lines or not).
_NEXT = re.compile(r"'|/\*|(?i:END-ISO)[0-9-]*;")
_END = re.compile(rb"(?i:END-ISO)[0-9-]*;")
_ENTITY = re.compile(r"\s*#(\d+)\s*=\s*(.*)", re.S)
_REF = re.compile(r"#(\d+)")
_COORDS = re.compile(r"\(\s*''\s*,\s*\(([^)]*)\)")
_DIRECTIVE = re.compile(r"''|\\\\|\\S\\([\s\S])|\\X\\([0-9A-Fa-f]{2})|\\X2\\((?:[0-9A-Fa-f]{4})*)\\X0\\"
                        r"|\\X4\\((?:[0-9A-Fa-f]{8})*)\\X0\\|\\P[A-I]\\")


#: Real numbers at least this large are refused (:func:`check_numbers`).
BIG_NUMBER = 1e100
#: A real literal with a three-digit exponent: the only ones that can reach BIG_NUMBER.
_BIG_EXP = re.compile(r"[-+]?\d+\.\d*E\+?\d{3,}", re.I)


class Entities(dict):
    """The file's entity instances: ``{id: body}``, each body with its strings emptied (``''``) and its
    comments removed, so that no ``;``, ``#12``, ``(`` or ``,`` inside a name is taken for syntax.
    ``strings[id]`` holds the body's strings in order, as written (undecoded, without quotes)."""

    strings: dict[int, list[str]]

    def names(self, eid: int) -> list[str]:
        """The decoded strings of entity ``eid``."""
        return [decode(s) for s in self.strings.get(eid, [])]


def _unclosed(path, text: str, i: int, what: str) -> NoReturn:
    line = text.count("\n", 0, i) + 1
    raise InputError(f"{path}: the STEP file is malformed: {what} that starts on line {line} is never closed "
                     "(a cut or edited file?)")


def _entities(text: str, path="<text>") -> Entities:
    """Every ``#id = body;`` of the file up to its ``END-ISO-10303-21;``, split at the ``;`` that are not
    inside a string or a comment."""
    bare: list[str] = []
    strings: list[str] = []
    pos = 0
    while True:
        m = _NEXT.search(text, pos)
        if m is None:  # the END-ISO-10303-21; _check_file saw is inside a string or a comment
            raise InputError(f"{path}: the STEP file is truncated (no END-ISO-10303-21; at its end)")
        i = m.start()
        bare.append(text[pos:i])
        if text[i] not in "'/":  # END-ISO-10303-21; what follows is not read
            break
        if text[i] == "'":
            s = _STRING.match(text, i)
            if s is None:
                _unclosed(path, text, i, "a string")
            strings.append(text[i + 1:s.end() - 1])
            bare.append("''")
            pos = s.end()
        else:
            j = text.find("*/", i + 2)
            if j < 0:
                _unclosed(path, text, i, "a comment")
            bare.append(" ")
            pos = j + 2
    ents = Entities()
    ents.strings = {}
    k = 0
    for stmt in "".join(bare).split(";"):
        n = stmt.count("''")
        m = _ENTITY.match(stmt)
        if m is not None:
            eid = int(m.group(1))
            ents[eid] = m.group(2).strip()
            if n:
                ents.strings[eid] = strings[k:k + n]
        k += n
    return ents


def _decoded(m: re.Match) -> str:
    t = m.group()
    if t == "''":
        return "'"
    if t == "\\\\":
        return "\\"
    if m.group(1) is not None:
        return chr(ord(m.group(1)) + 128)
    if m.group(2) is not None:
        return chr(int(m.group(2), 16))
    if m.group(3) is not None:
        h = m.group(3)
        return bytes.fromhex(h).decode("utf-16-be", errors="replace")
    if m.group(4) is not None:
        return bytes.fromhex(m.group(4)).decode("utf-32-be", errors="replace")
    return ""  # a code page switch


def decode(s: str) -> str:
    """A STEP string's text (its quotes and directives resolved), as OCCT reads a name."""
    return _DIRECTIVE.sub(_decoded, s) if ("'" in s or "\\" in s) else s


def _coords(body: str) -> list[float] | None:
    m = _COORDS.search(body)
    if not m:
        return None
    try:
        return [float(v) for v in m.group(1).split(",")]
    except ValueError:
        return [math.nan]


def _args(body: str) -> list[str] | None:
    """The top-level arguments of a simple entity ``TYPE(a, b, (c, d))`` (strings are already empty)."""
    i = body.find("(")
    if i < 0 or not body.endswith(")"):
        return None
    out, depth, cur = [], 0, i + 1
    for j in range(i + 1, len(body) - 1):
        c = body[j]
        if c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
        elif c == "," and depth == 0:
            out.append(body[cur:j].strip())
            cur = j + 1
    out.append(body[cur:-1].strip())
    return out


_HEADER = re.compile(rb"HEADER\s*;(.*?)ENDSEC\s*;", re.S)
_PLACEHOLDER = re.compile(r"'(\d+)'")


def header_writer(path) -> str:
    """The system that wrote a STEP file, as its header says: ``FILE_NAME``'s originating system (its
    sixth field, ISO 10303-21 §8.2.2), else ``FILE_DESCRIPTION``'s description; "" when neither says.
    FreeCAD writes ``'FreeCAD'`` there (and ``'FreeCAD Model'`` as the description)."""
    with open(path, "rb") as f:
        m = _HEADER.search(f.read(1 << 16))
    if m is None:
        return ""
    strings: list[str] = []

    def keep(s: re.Match) -> str:
        strings.append(decode(s.group()[1:-1]))
        return f"'{len(strings) - 1}'"

    bare = _STRING.sub(keep, m.group(1).decode("latin-1"))
    fields: dict[str, list[str]] = {}
    for stmt in bare.split(";"):
        args = _args(" ".join(stmt.split()))
        if args is not None:
            fields.setdefault(stmt.split("(", 1)[0].strip().upper(), args)

    def text(arg: str) -> str:
        # a placeholder is one of ours unless a quote the lexer left open made it up: never an IndexError
        return " ".join(strings[int(k)] for k in _PLACEHOLDER.findall(arg) if int(k) < len(strings)).strip()

    name, desc = fields.get("FILE_NAME", []), fields.get("FILE_DESCRIPTION", [])
    return (text(name[5]) if len(name) > 5 else "") or (text(desc[0]) if desc else "")


def _type(body: str) -> str:
    """The entity type of a simple instance; for a complex one, ``( A() B() )``, its types joined by "+"."""
    if body.startswith("("):
        return "complex instance " + "+".join(re.findall(r"([A-Z][A-Z0-9_]*)\s*\(", body))
    return body.split("(", 1)[0].strip()


def _placement_problem(ents: dict[int, str], pid: int) -> str:
    body = ents.get(pid, "")
    if not body.startswith("AXIS2_PLACEMENT_3D"):
        kind = _type(body)
        if not kind or kind == "AXIS2_PLACEMENT_3D":  # no argument list: OCCT's parser refuses it itself
            return ""
        # STEPControl_ActorRead::ComputeSRRWT takes the two items as AXIS2_PLACEMENT_3D; anything else
        # leaves the transformation at the identity, and the component silently at its parent's origin
        return (f"is a {kind} inside an ITEM_DEFINED_TRANSFORMATION, which OCCT ignores (the component would "
                "stand at its parent's origin; write two AXIS2_PLACEMENT_3D)")
    if "(" not in body:  # no argument list at all: OCCT's parser refuses it, with its own message
        return ""
    args = body[body.index("(") + 1:]
    parts = [a.strip() for a in args.rstrip(") ").split(",")][1:4]
    vecs = []
    for a in parts:
        m = _REF.fullmatch(a)
        vecs.append(_coords(ents.get(int(m.group(1)), "")) if m else None)
    point, axis, ref = (vecs + [None, None, None])[:3]
    for v in (point, axis, ref):
        if v is not None and not all(math.isfinite(x) for x in v):
            return "is not finite (NaN or infinite values)"
    for v in (axis, ref):
        if v is not None and math.sqrt(sum(x * x for x in v)) < 1e-12:
            return "is singular (a zero axis direction)"
    if axis and ref and len(axis) == 3 and len(ref) == 3:
        cx = (axis[1] * ref[2] - axis[2] * ref[1], axis[2] * ref[0] - axis[0] * ref[2],
              axis[0] * ref[1] - axis[1] * ref[0])
        na, nr = math.hypot(*axis), math.hypot(*ref)
        if math.hypot(*cx) < 1e-9 * na * nr:
            return "is singular (its Z axis and X reference direction are parallel)"
        cos = sum(a * r for a, r in zip(axis, ref, strict=True)) / (na * nr)
        if abs(cos) > ORTHO_TOL:  # OCCT would silently project the X direction: which axis is wrong?
            off = 90.0 - math.degrees(math.acos(min(1.0, abs(cos))))
            return (f"is not orthonormal (its Z axis and X reference direction are {off:.3g} deg from "
                    "perpendicular)")
    return ""


CTO = "CARTESIAN_TRANSFORMATION_OPERATOR_3D"
#: A transformation operator whose scale differs from 1 by more than this is scaled.
SCALE_TOL = 1e-6


def _operator_problem(ents: dict[int, str], cid: int) -> str:
    """What is wrong with a CARTESIAN_TRANSFORMATION_OPERATOR_3D as a rigid placement ("" if nothing).

    ISO 10303-42 defines the operator as origin + scale * [u1 u2 u3] with u1, u2, u3 derived from
    axis1, axis2 and axis3 (defaults x, y, z), the signs kept: a left-handed triple is a mirror.
    OCCT (StepToGeom::MakeTransformation3d) builds a gp_Ax3 from axis3 and axis1 only: axis2 is
    dropped, axis1 is projected to be perpendicular to axis3, the frame is made right-handed, and the
    scale is applied inverted. So a mirrored, skewed or scaled operator silently becomes another,
    rigid frame; here it is refused, as a skewed AXIS2_PLACEMENT_3D is."""
    args = _args(ents.get(cid, ""))
    if args is None or len(args) != 8:  # name, name, description, axis1, axis2, local_origin, scale, axis3
        n = "no" if args is None else len(args)
        return f"is a malformed {CTO} ({n} arguments; ISO 10303-42 and OCCT read 8)"

    def vector(a: str, kind: str, default: list[float] | None) -> tuple[list[float], str]:
        if a == "$":
            return (default, "") if default is not None else ([], f"is a malformed {CTO} (it has no local origin)")
        m = _REF.fullmatch(a)
        body = ents.get(int(m.group(1)), "") if m else ""
        if not body.startswith(kind):
            return [], f"is a malformed {CTO} (an argument {a!r} where a {kind} belongs)"
        v = _coords(body)
        if v is None or len(v) != 3:
            return [], f"is a malformed {CTO} ({a} is not a 3D {kind})"
        return v, ""

    vecs = []
    for arg, kind, default in ((args[3], "DIRECTION", [1.0, 0.0, 0.0]), (args[4], "DIRECTION", [0.0, 1.0, 0.0]),
                               (args[7], "DIRECTION", [0.0, 0.0, 1.0]), (args[5], "CARTESIAN_POINT", None)):
        v, why = vector(arg, kind, default)
        if why:
            return why
        vecs.append(v)
    try:
        scale = 1.0 if args[6] == "$" else float(args[6])
    except ValueError:
        return f"is a malformed {CTO} (its scale {args[6]!r} is not a number)"
    if not all(math.isfinite(x) for v in vecs for x in v) or not math.isfinite(scale):
        return "is not finite (NaN or infinite values)"
    norms = [math.sqrt(sum(x * x for x in v)) for v in vecs[:3]]
    if min(norms) < 1e-12:
        return "is singular (a zero axis direction)"
    u1, u2, u3 = ([x / n for x in v] for v, n in zip(vecs[:3], norms, strict=True))
    worst, pair = 0.0, ""
    for (p, q), name in (((u1, u2), "axis1 and axis2"), ((u1, u3), "axis1 and axis3"), ((u2, u3), "axis2 and axis3")):
        c = abs(sum(x * y for x, y in zip(p, q, strict=True)))
        if c > worst:
            worst, pair = c, name
    if worst > ORTHO_TOL:
        off = 90.0 - math.degrees(math.acos(min(1.0, worst)))
        return (f"is not orthonormal (its {CTO}'s {pair} are {off:.3g} deg from perpendicular; OCCT would "
                "silently make another, rigid frame of it)")
    det = (u1[0] * (u2[1] * u3[2] - u2[2] * u3[1]) - u1[1] * (u2[0] * u3[2] - u2[2] * u3[0])
           + u1[2] * (u2[0] * u3[1] - u2[1] * u3[0]))
    if det < 0 and args[7] == "$":  # ISO 10303-42 takes z for an omitted axis3, OCCT axis1 x axis2
        return (f"is ambiguous (its {CTO} omits axis3: ISO 10303-42 takes z, a mirror of what axis1 and axis2 "
                "give, and OCCT takes axis1 x axis2; write axis3)")
    if det < 0:
        return (f"is mirrored (a left-handed {CTO}: its axis3 is opposite to axis1 x axis2; OCCT would read it "
                "as a different, right-handed frame)")
    if abs(scale - 1.0) > SCALE_TOL:
        inv = f"{1 / scale:.6g}" if scale else "undefined"
        return (f"is scaled by {scale:.6g} (a placement must be a rigid motion; OCCT would apply the scale "
                f"inverted, {inv})")
    return ""


def _nauo_name(ents: Entities, nauo: int) -> str:
    """An instance's name as OCCT reads it: the NAUO's description, else its name, else its id."""
    s = ents.names(nauo)
    return next((x for x in (s[2:3] + s[1:2] + s[:1]) if x), "?")


def _instance_names(ents: Entities, users: dict[int, list[int]], idt: int) -> list[str]:
    names = []
    for rel in users.get(idt, []):
        for cdsr in users.get(rel, []):
            if not ents[cdsr].startswith("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION"):
                continue
            refs = [int(r) for r in _REF.findall(ents[cdsr])]
            for pds in refs[1:2]:
                for nauo in (int(r) for r in _REF.findall(ents.get(pds, ""))):
                    if ents.get(nauo, "").startswith("NEXT_ASSEMBLY_USAGE_OCCURRENCE"):
                        names.append(_nauo_name(ents, nauo))
    return names


def check_structure(path: Path, ents: dict[int, str]) -> None:
    """Raise :class:`InputError` for an entity whose parentheses do not balance or that refers to an
    entity the file does not define: a cut or hand-edited file, which OCCT would read in part
    (dropping what it cannot resolve) and call a success."""
    for eid, body in ents.items():
        if body.count("(") != body.count(")"):
            raise InputError(f"{path}: the STEP file is malformed: entity #{eid} has unbalanced parentheses "
                             "(a cut or edited file?)")
        for r in _REF.findall(body):
            if int(r) not in ents:
                raise InputError(f"{path}: the STEP file is malformed: entity #{eid} refers to #{r}, which the "
                                 "file does not define (a cut or edited file?)")


def check_numbers(path: Path, ents: dict[int, str]) -> None:
    """Raise :class:`InputError` for a real number of magnitude 1e100 or more anywhere in the file.

    ``1.E+400`` is infinity as a double, and OCCT can loop on it for ever (found by the mutation
    run, in a face's 2D curve); ``1.E+300`` is finite but overflows the first squared distance.
    No cell, in any unit, has such a coordinate, knot or parameter. Placements are checked first,
    by component name; this catches every other entity."""
    for eid, body in ents.items():
        for lit in _BIG_EXP.findall(body):
            if not abs(float(lit)) < BIG_NUMBER:
                raise InputError(f"{path}: the STEP file is malformed: entity #{eid} holds the number {lit}, "
                                 "beyond any coordinate or parameter a cell can have (a corrupted or edited file?)")


def _all_users(ents: dict[int, str]) -> dict[int, list[int]]:
    users: dict[int, list[int]] = {}
    for eid, body in ents.items():
        for r in _REF.findall(body):
            users.setdefault(int(r), []).append(eid)
    return users


_RRWT = re.compile(r"REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION\(\s*#(\d+)\s*\)")


def check_placements(path: Path) -> None:
    """Raise :class:`InputError` naming the instance whose placement is NaN, infinite, singular, not
    orthonormal, mirrored or scaled, or that OCCT would not read as a placement at all, or whose curve
    is a degenerate arc (:func:`check_curves`).

    A placement is an ITEM_DEFINED_TRANSFORMATION of two AXIS2_PLACEMENT_3D (what every exporter
    writes), or a CARTESIAN_TRANSFORMATION_OPERATOR_3D, which a
    REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION or a MAPPED_ITEM may use instead. Every operator
    in the file is checked, whatever carries it: OCCT turns each into a gp_Trsf, which holds no
    mirror and no skew (:func:`_operator_problem`)."""
    try:
        text = Path(path).read_text(encoding="utf-8", errors="replace")
    except OSError as e:
        raise InputError(f"{path}: cannot read the file ({e.strerror})") from None
    ents = _entities(text, path)
    check_structure(path, ents)
    users: dict[int, list[int]] = {}
    idts, ctos, rrwts = [], [], []
    for eid, body in ents.items():
        if body.startswith("ITEM_DEFINED_TRANSFORMATION"):
            idts.append(eid)
        elif body.startswith(CTO):
            ctos.append(eid)
        if "ITEM_DEFINED_TRANSFORMATION" in body or "REPRESENTATION_RELATIONSHIP" in body \
                or body.startswith(("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION", "PRODUCT_DEFINITION_SHAPE")):
            for r in _REF.findall(body):
                users.setdefault(int(r), []).append(eid)
            m = _RRWT.search(body)
            if m:
                rrwts.append(int(m.group(1)))

    def refuse(carrier: int, problem: str, eid: int):
        names, what = _instance_names(ents, users, carrier), "its placement"
        if not names:  # a MAPPED_ITEM (or a replica) inside a component's shape
            names, what = _owners(ents, _all_users(ents), carrier), "a placement inside its shape"
        raise InputError(f"{path}: component {(names or [f'#{carrier}'])[0]!r}: {what} {problem} "
                         f"(STEP entity #{eid})")

    for idt in idts:
        for pid in (int(r) for r in _REF.findall(ents[idt])):
            problem = _placement_problem(ents, pid)
            if problem:
                refuse(idt, problem, pid)
    for op in rrwts:  # OCCT reads an item-defined transformation or a 3D operator, nothing else: another
        kind = _type(ents[op])  # kind, or an operator written as a complex instance, leaves the component at
        if kind and kind not in ("ITEM_DEFINED_TRANSFORMATION", CTO):  # its parent's origin, or drops its name
            refuse(op, f"is a {kind}, which OCCT does not read as a placement (the component would stand at its "
                       "parent's origin)", op)
    for cid in ctos:
        problem = _operator_problem(ents, cid)
        if problem:
            refuse(cid, problem, cid)
    check_curves(path, ents)
    check_numbers(path, ents)


_TRIM = re.compile(r"PARAMETER_VALUE\(\s*([-+0-9.eE]+)\s*\)")
#: Two trim parameters of a circle or ellipse closer than this (radians or degrees) are one parameter.
SAME_PARAMETER = 1e-6


def _owners(ents: Entities, users: dict[int, list[int]], eid: int) -> list[str]:
    """Instance (else product) names of the components whose shape holds entity ``eid``."""
    seen, todo, reps = {eid}, [eid], []
    while todo and len(seen) < 200:
        for u in users.get(todo.pop(), []):
            if u in seen:
                continue
            seen.add(u)
            if "SHAPE_REPRESENTATION" in ents[u].split("(", 1)[0] and "RELATIONSHIP" not in ents[u]:
                reps.append(u)
            else:
                todo.append(u)
    names = []
    for rep in reps:
        for sdr in users.get(rep, []):
            if not ents[sdr].startswith("SHAPE_DEFINITION_REPRESENTATION"):
                continue
            for pds in (int(r) for r in _REF.findall(ents[sdr])[:1]):
                for pd in (int(r) for r in _REF.findall(ents.get(pds, ""))):
                    for nauo in users.get(pd, []):
                        body = ents[nauo]
                        if body.startswith("NEXT_ASSEMBLY_USAGE_OCCURRENCE") and \
                                [int(r) for r in _REF.findall(body)][1:2] == [pd]:
                            names.append(_nauo_name(ents, nauo))
    return names


def check_curves(path: Path, ents: Entities) -> None:
    """Raise :class:`InputError` for a circular or elliptic arc whose two trim parameters are equal.

    OCCT reads such an arc (zero length as written) as the whole circle, so a
    path drawn as a degenerate arc would silently become a full turn.
    """
    trimmed = [(eid, body) for eid, body in ents.items() if body.startswith("TRIMMED_CURVE")]
    if not trimmed:
        return
    users = _all_users(ents)
    for eid, body in trimmed:
        refs = _REF.findall(body)
        basis = ents.get(int(refs[0]), "") if refs else ""
        if not basis.startswith(("CIRCLE", "ELLIPSE")):
            continue
        trims = _TRIM.findall(body)
        try:
            t = [float(v) for v in trims]
        except ValueError:
            continue
        if len(t) == 2 and abs(t[1] - t[0]) < SAME_PARAMETER:
            names = _owners(ents, users, eid) or [f"#{eid}"]
            kind = "circular" if basis.startswith("CIRCLE") else "elliptic"
            raise InputError(f"{path}: component {names[0]!r}: a degenerate {kind} arc (its two trim parameters "
                             f"are equal, {t[0]:g}: zero length, or a full turn?) (STEP entity #{eid})")


def _check_file(path: Path) -> None:
    if not path.exists():
        raise InputError(f"{path}: file not found")
    if not path.is_file():
        raise InputError(f"{path}: not a file")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise InputError(f"{path}: cannot read the file ({e.strerror})") from None
    if not data[:64].lstrip().startswith(b"ISO-10303-21"):
        raise InputError(f"{path}: not a STEP file (it does not start with ISO-10303-21;)")
    if not _END.search(data):  # what follows it (blank lines, anything) OCCT does not read
        raise InputError(f"{path}: the STEP file is truncated (no END-ISO-10303-21; at its end)")


def check_step_text(path) -> None:
    """The checks of the file as text that come before OCCT reads it: a STEP file, whole, with its
    references defined, its placements finite, orthonormal and right-handed, its arcs not degenerate."""
    path = Path(path)
    _check_file(path)
    check_placements(path)
