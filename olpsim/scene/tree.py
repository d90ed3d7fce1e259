"""The instance tree a STEP file holds, as plain values (no OCP): what the reader's child sends back.

Kept apart from :mod:`.step_reader` so that the process that builds the cell never
imports OCP: the CAD kernel is loaded, and may crash, only in the reader's child.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .geometry import Mesh, Segment


@dataclass(frozen=True, eq=False)
class Node:
    """One instance in the assembly tree: its placement in {U} and, for a part, its geometry in {U}."""

    raw_names: tuple[str, ...]  # instance names from the root down to this node, as read
    product: str
    T_U_N: np.ndarray  # placement composed from the root, metres
    children: tuple[Node, ...]
    mesh: Mesh  # the part's own solids (empty for an assembly)
    edges: tuple[Segment, ...]  # the part's free edges (not bounding a face)
    vertices: np.ndarray  # the part's free vertices, (k, 3)

    @property
    def raw_name(self) -> str:
        return self.raw_names[-1]

    @property
    def path(self) -> str:
        """The full instance path, e.g. ``cell/fixture_1/step_2A``."""
        return "/".join(n or "<unnamed>" for n in self.raw_names)

    def walk(self):
        """This node and every node below it, depth first, in file order."""
        yield self
        for c in self.children:
            yield from c.walk()


@dataclass(frozen=True, eq=False)
class SeamSample:
    """A point of a ``seam_*`` edge, its tangent (the edge's direction) and the faces of the joint there:
    the outward ``normals`` (k, 3) of the faces it lies on, on their open side, and the instance path of
    the component owning each (:mod:`.occ_seams`)."""

    point: np.ndarray
    tangent: np.ndarray
    normals: np.ndarray
    owners: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class SeamContacts:
    """The samples of one ``seam_*`` component (``path``: its node's instance path)."""

    path: str
    samples: tuple[SeamSample, ...]


#: A length unit as OCCT reports a file's (``INCH``, ``millimetre``, ``METRE``, ``metre`` ...) -> its one
#: spelling in olpsim (docs/cad-step.md §3).
_UNITS = {
    "mm": ("mm", "millimetre", "millimeter", "milli metre"),
    "cm": ("cm", "centimetre", "centimeter", "centi metre"),
    "m": ("m", "metre", "meter"),
    "km": ("km", "kilometre", "kilometer", "kilo metre"),
    "um": ("um", "micrometre", "micrometer", "micro metre", "micron"),
    "inch": ("inch", "in", "inches"),
    "ft": ("ft", "foot", "feet"),
    "mile": ("mile", "miles"),
}
_UNIT_OF = {alias: unit for unit, aliases in _UNITS.items() for alias in aliases}


def canonical_unit(declared: str) -> str:
    """The one spelling of a declared length unit: ``mm``, ``cm``, ``m``, ``km``, ``um``, ``inch``, ``ft``,
    ``mile``; another name in lower case (``unknown`` when the file declares none)."""
    low = " ".join((declared or "").replace(".", " ").split()).lower()
    return _UNIT_OF.get(low, low or "unknown")


@dataclass(frozen=True, eq=False)
class StepFile:
    path: Path
    unit: str  # the declared length unit, in its one spelling (:func:`canonical_unit`: "inch", "mm", "m")
    roots: tuple[Node, ...]
    #: the system that wrote the file, as its header names it (FILE_NAME's originating system, else its
    #: FILE_DESCRIPTION): "FreeCAD", "Open CASCADE 8.0", "" when the header says nothing
    writer: str = ""
    seams: tuple[SeamContacts, ...] = ()  # the faces along every seam_* (:mod:`.occ_seams`)

    def walk(self):
        for r in self.roots:
            yield from r.walk()

    def leaves(self):
        return [n for n in self.walk() if not n.children]
