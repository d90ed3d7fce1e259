"""The region of a placement study and its candidates (``--region x=A..B,y=A..B[,z=A..B][,yaw=A..B]``).

The region is in the assembly's frame {U}, millimetres and degrees, as the command line takes them;
a candidate is one grid point: the robot's mounting ``T_U_M`` with the drawn placement's
orientation turned by ``yaw`` about {U}'s z axis and its origin at (x, y, z). An axis the region
leaves out keeps the drawn value (z: the drawn height, yaw: 0). Candidates are numbered in one
fixed order (x, then y, then z, then yaw, each ascending), so a study is the same on every run.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from .. import spatial as sp
from ..errors import InputError

AXES = ("x", "y", "z", "yaw")
_PART = re.compile(r"^\s*(x|y|z|yaw)\s*=\s*([-+]?[0-9.eE+-]+)\s*\.\.\s*([-+]?[0-9.eE+-]+)\s*$")
#: A study larger than this is refused (a typo in --step, not a study): exit 2 with the count.
MAX_CANDIDATES = 1_000_000


@dataclass(frozen=True)
class Region:
    """Ranges per axis: mm for x, y, z; degrees for yaw. A missing axis keeps the drawn value."""

    ranges: tuple[tuple[str, float, float], ...]

    def get(self, axis: str) -> tuple[float, float] | None:
        return next(((a, b) for n, a, b in self.ranges if n == axis), None)

    def text(self) -> str:
        return ",".join(f"{n}={a:g}..{b:g}" for n, a, b in self.ranges)


def parse_region(text: str) -> Region:
    """``x=A..B,y=A..B[,z=A..B][,yaw=A..B]`` -> :class:`Region`; x and y are required."""
    out: dict[str, tuple[float, float]] = {}
    for part in text.split(","):
        m = _PART.match(part)
        if not m:
            raise InputError(f"--region {text!r}: {part.strip()!r} is not axis=A..B (axes x, y, z in mm, yaw in deg)")
        name = m.group(1)
        try:
            a, b = float(m.group(2)), float(m.group(3))
        except ValueError:
            raise InputError(f"--region {text!r}: {part.strip()!r}: A and B must be numbers") from None
        if not (math.isfinite(a) and math.isfinite(b)) or a > b:
            raise InputError(f"--region {text!r}: {name}={m.group(2)}..{m.group(3)}: expected finite A <= B")
        if name in out:
            raise InputError(f"--region {text!r}: {name} is given twice")
        out[name] = (a, b)
    for need in ("x", "y"):
        if need not in out:
            raise InputError(f"--region {text!r}: {need}=A..B is required (x and y, optionally z and yaw)")
    return Region(tuple((n, *out[n]) for n in AXES if n in out))


def _values(lo: float, hi: float, step: float) -> np.ndarray:
    """lo, lo + step, ... up to hi (hi itself included when the steps meet it within a micrometre)."""
    n = int(math.floor((hi - lo) / step + 1e-9))
    return lo + step * np.arange(n + 1)


@dataclass(frozen=True)
class Candidate:
    """One placement: grid index, (x, y, z) mm and yaw deg in {U}, and the mounting ``T_U_M`` (m)."""

    index: int
    x_mm: float
    y_mm: float
    z_mm: float
    yaw_deg: float

    def T_U_M(self, drawn_T_U_M: np.ndarray) -> np.ndarray:
        """The mounting: the drawn orientation turned by yaw about {U}'s z, the origin at (x, y, z)."""
        R = sp.rot_z(math.radians(self.yaw_deg)) @ np.asarray(drawn_T_U_M, dtype=float)[:3, :3]
        return sp.pose(R, np.array([self.x_mm, self.y_mm, self.z_mm]) / 1000.0)

    def pose(self) -> dict:
        return {"x_mm": round(self.x_mm, 3), "y_mm": round(self.y_mm, 3), "z_mm": round(self.z_mm, 3),
                "yaw_deg": round(self.yaw_deg, 3)}


def candidates(region: Region, drawn_T_U_M: np.ndarray, step_mm: float, yaw_step_deg: float) -> tuple[Candidate, ...]:
    """Every grid point of ``region`` (``step_mm`` apart in x, y, z; ``yaw_step_deg`` in yaw)."""
    if not (step_mm > 0 and math.isfinite(step_mm)):
        raise InputError(f"--step {step_mm}: expected millimetres greater than 0")
    if not (yaw_step_deg > 0 and math.isfinite(yaw_step_deg)):
        raise InputError(f"--yaw-step {yaw_step_deg}: expected degrees greater than 0")
    drawn_z = float(np.asarray(drawn_T_U_M)[2, 3]) * 1000.0
    axes = []
    for name in AXES:
        r = region.get(name)
        if r is None:
            axes.append(np.array([drawn_z if name == "z" else 0.0]))
        else:
            axes.append(_values(*r, yaw_step_deg if name == "yaw" else step_mm))
    n = math.prod(len(a) for a in axes)
    if n > MAX_CANDIDATES:
        raise InputError(f"--region {region.text()} with --step {step_mm:g} mm / --yaw-step {yaw_step_deg:g} deg: "
                         f"{n} candidates, more than {MAX_CANDIDATES}; take a coarser step or a smaller region")
    out = []
    for i, (x, y, z, yaw) in enumerate((x, y, z, w) for x in axes[0] for y in axes[1] for z in axes[2]
                                       for w in axes[3]):
        out.append(Candidate(i, float(x), float(y), float(z), float(yaw)))
    return tuple(out)
