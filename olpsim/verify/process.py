"""The contact a process makes by design: a seam's torch tip on the faces of its joint (docs/cad-step.md §7).

While the torch runs a seam (from the start of its entry to the end of its retract), the tool's tip
(``tool/tip``: its pieces within cell.toml ``[process] tip_mm`` of the TCP, :func:`.geometry.tool_split`)
may touch the components whose faces meet along that seam; only a penetration deeper than the
numerical slack of an allowance (:data:`.collide.TOUCH`) is reported there. Every other contact (the
rest of the tool, the tip against anything else, the tip outside its seam) is checked as always. What
was allowed is said in a note of the report.
"""

from __future__ import annotations

from ..findings import Note
from . import geometry as g
from .collide import Allowance


def _bodies(cell, owners: tuple[str, ...]) -> list[str]:
    """The collision bodies of the components at instance paths ``owners``."""
    by_path = {b.instance_path: g.obstacle_body(b.name) for b in cell.obstacles}
    if cell.robot_base is not None:
        by_path |= {b.instance_path: g.pedestal_body(b.name) for b in cell.robot_base.pedestal}
    out = []
    for o in owners:
        name = by_path.get(o) or next((g.part_body(b.name) for b in cell.parts
                                       if o == b.instance_path or o.startswith(b.instance_path + "/")), "")
        if name and name not in out:
            out.append(name)
    return out


def seam_allowances(cell, geo, solved, traj) -> tuple[list[Allowance], list[Note]]:
    """The tip's allowances along every seam, and a note per seam saying what was allowed."""
    tips = [p for p in geo.tool if p.body == g.TOOL_TIP]
    labels = {m.number: m.instruction.label for m in solved.motions}
    allow: list[Allowance] = []
    notes: list[Note] = []
    tip_mm = cell.config.process.tip_mm
    for p in cell.paths:
        if not p.process:
            continue
        mv = [m for m in traj.moves if m.source == p.name and labels.get(m.number) != "approach"
              and m.kind in ("MoveL", "MoveC")]
        if not mv:
            continue
        if not tips:
            if tip_mm > 0 and p.faces:
                notes.append(Note("process", f"{p.name}: no piece of the tool lies within [process] tip_mm = "
                                  f"{tip_mm:g} mm of the TCP, so nothing may touch its faces", p.name))
            continue
        t0, t1 = min(m.t0 for m in mv), max(m.t1 for m in mv)
        bodies = _bodies(cell, p.faces)
        if not bodies:  # a CL path: no faces of its own
            continue
        allow += [Allowance(g.TOOL_TIP, b, t0, t1) for b in bodies]
        names = " and ".join(b.split("/", 1)[1] for b in bodies)
        notes.append(Note("process", f"{p.name}: the tool's tip ({len(tips)} of {len(geo.tool)} tool piece(s), "
                          f"within {tip_mm:g} mm of the TCP) may touch {names} from {t0:.2f} s to {t1:.2f} s (its "
                          "entry, the seam and its retract); every other contact is checked", p.name))
    return allow, notes
