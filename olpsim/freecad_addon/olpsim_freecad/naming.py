"""Tag: name a document object by olpsim's naming rules (README, "CAD naming rules"), checked as
olpsim's scene reader checks them, before the label is changed."""

from __future__ import annotations

import re

#: The roles and how a name of each is made.
ROLES = ("step", "path", "via", "orient", "frame", "risk", "part", "robot_base")
_OPS = re.compile(r"[A-Z]*")
_NUMBER = re.compile(r"[0-9]+")
_SUFFIX = re.compile(r"[A-Za-z0-9_\-. ]+")


def rule_name(role: str, number: int | str | None = None, ops: str = "", name: str | None = None,
              k: int | str | None = None) -> str:
    """The name of a component of ``role``: ``step_<n>[ops]``, ``path_<n>[ops]``, ``via_<n>_<k>``,
    ``orient_<name>`` (also frame_, risk_, part_) or ``robot_base``; a value the rules refuse is a
    ValueError saying which."""
    if role not in ROLES:
        raise ValueError(f"{role!r}: not a role; the roles are {', '.join(ROLES)}")
    if role == "robot_base":
        return "robot_base"
    if role in ("step", "path", "via"):
        if number is None or not _NUMBER.fullmatch(str(number)):
            raise ValueError(f"{role}: needs a number written in the digits 0-9, got {number!r}")
        if role == "via":
            if k is None or not _NUMBER.fullmatch(str(k)):
                raise ValueError(f"via_{number}: needs k, the via's place before step {number} (digits 0-9)")
            return f"via_{number}_{k}"
        if not _OPS.fullmatch(ops or ""):
            raise ValueError(f"{role}_{number}: operation letters are A-Z, got {ops!r}")
        return f"{role}_{number}{ops or ''}"
    if not name or not _SUFFIX.fullmatch(name):
        raise ValueError(f"{role}_: a name of ASCII letters, digits, _, -, . and spaces, got {name!r}")
    return f"{role}_{name}"


_NUMBERED = re.compile(r"(step|path)_([0-9]+)([A-Z]*)", re.I)


def _copy_of(label: str, other: str) -> str | None:
    """``other`` when ``label`` is its FreeCAD copy's name (``step_3001`` of ``step_3``: its number
    followed by three digits) or the other way round."""
    a, b = _NUMBERED.fullmatch(label), _NUMBERED.fullmatch(other)
    if a is None or b is None or a.group(1).lower() != b.group(1).lower():
        return None
    na, nb = a.group(2), b.group(2)
    if len(na) == len(nb) + 3 and na.startswith(nb):
        return other
    if len(nb) == len(na) + 3 and nb.startswith(na):
        return other
    return None


def tag(obj, role: str, number: int | str | None = None, ops: str = "", name: str | None = None,
        k: int | str | None = None) -> str:
    """Label ``obj`` (a FreeCAD object) as a component of ``role`` (:func:`rule_name`); another object of
    the document already labelled so is a ValueError naming it (FreeCAD would label this one
    ``step_3001``, which olpsim refuses as a copy)."""
    label = rule_name(role, number, ops, name, k)
    for other in obj.Document.Objects:
        if other is obj:
            continue
        if other.Label.lower() == label.lower():
            raise ValueError(f"{label}: {other.Name} is labelled so already")
        copy = _copy_of(label, other.Label)
        if copy:
            raise ValueError(f"{label}: it reads as FreeCAD's copy of {copy} ({other.Name}), which olpsim refuses; "
                             "choose another number")
    obj.Label = label
    return label
