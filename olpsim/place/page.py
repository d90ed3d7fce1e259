"""A study as data (``--json``, ``place.json``) and as a page (``report.html``: a map of the region).

The map is a plain SVG of the region's x-y plane, one square per grid point (the best of its
heights and turns when the region has several): grey where no target is reachable, red to
yellow by the share of targets reachable, blue where every target is reachable but the point was
not verified, purple where verification failed, green where it passed, darker for a shorter
cycle time. A ring marks the best placement, a cross where the robot is drawn. Deterministic:
the same study gives the same bytes.
"""

from __future__ import annotations

import math
from html import escape
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .run import PlaceResult, Ranked

#: Candidates listed in the JSON's ``candidates`` and the page's table (the ranking's head).
LISTED = 50


def _num(x: float | None, nd: int = 3) -> float | None:
    return None if x is None or not math.isfinite(x) else round(float(x), nd)


def candidate_json(rank: int, r: Ranked) -> dict:
    c = r.check
    return {"rank": rank, "index": r.candidate.index, "pose": r.candidate.pose(), "reach": round(r.reach, 4),
            "unreachable": r.missing or None, "estimated_joint_time_s": _num(r.joint_time_s),
            "margin_deg": _num(r.margin_deg, 2), "checked": c is not None, "verified": r.verified,
            "cycle_time_s": c["cycle_time_s"] if c else None, "clearance_mm": c["clearance_mm"] if c else None,
            "limit_margin_deg": c["limit_margin_deg"] if c else None, "findings": c["findings"] if c else []}


def drawn_pose(result: PlaceResult) -> dict:
    T = np.asarray(result.drawn_T_U_M)
    return {"x_mm": round(float(T[0, 3]) * 1000, 3), "y_mm": round(float(T[1, 3]) * 1000, 3),
            "z_mm": round(float(T[2, 3]) * 1000, 3), "yaw_deg": 0.0}


def to_json(result: PlaceResult, written: str | None = None, timings: bool = False) -> dict:
    """The study (``timings``: also the engine's seconds, which vary from run to run)."""
    checked = [r for r in result.ranked if r.check is not None]
    d = {"ok": result.ok, "cell": result.cell, "robot": result.robot, "region": result.region.text(),
         "step_mm": result.step_mm, "yaw_step_deg": result.yaw_step_deg, "objective": result.objective,
         "top": result.top, "drawn": drawn_pose(result), "count": len(result.ranked),
         "reachable": result.reachable, "checked": len(checked), "verified": sum(r.verified for r in checked),
         "best": candidate_json(1, result.ranked[0]) if result.ok else None, "written": written,
         "candidates": [candidate_json(i + 1, r) for i, r in enumerate(result.ranked[:LISTED])]}
    if timings and result.run is not None:
        run = result.run
        d["verify_s"] = {str(r.candidate.index): r.check["seconds"] for r in checked if r.check}
        d["timings"] = {"stage1_s": round(result.stage1_s, 3), "engine": run.engine, "workers": run.workers,
                        "startup_s": round(run.startup_s, 3), "stage2_s": round(run.wall_s, 3),
                        "verify_s": round(run.task_s, 3)}
    return d


def _colour(r: Ranked, fastest: float, slowest: float) -> str:
    if r.verified:
        assert r.check is not None
        t = r.check["cycle_time_s"] or 0.0
        f = 0.0 if slowest <= fastest else (t - fastest) / (slowest - fastest)
        g = int(round(110 + 90 * f))  # darker green for a shorter cycle
        return f"#2c{g:02x}3c"
    if r.check is not None:
        return "#9467bd"
    if r.reach >= 1.0:
        return "#7fb3e6"
    if r.reach <= 0.0:
        return "#bbbbbb"
    a, b = (214, 39, 40), (235, 215, 60)  # red (little reach) to yellow (almost all)
    return "#" + "".join(f"{int(round(x + (y - x) * r.reach)):02x}" for x, y in zip(a, b, strict=True))


def map_svg(result: PlaceResult, size: int = 520) -> str:
    """The region's map (see the module docstring)."""
    order = {id(r): i for i, r in enumerate(result.ranked)}
    cells: dict[tuple[float, float], Ranked] = {}
    for r in result.ranked:  # the best-ranked candidate at each (x, y)
        key = (r.candidate.x_mm, r.candidate.y_mm)
        if key not in cells or order[id(r)] < order[id(cells[key])]:
            cells[key] = r
    xs = sorted({k[0] for k in cells})
    ys = sorted({k[1] for k in cells})
    dx = min((b - a for a, b in zip(xs, xs[1:], strict=False)), default=result.step_mm)
    dy = min((b - a for a, b in zip(ys, ys[1:], strict=False)), default=result.step_mm)
    x0, x1, y0, y1 = xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2
    drawn = drawn_pose(result)
    x0, x1 = min(x0, drawn["x_mm"] - dx / 2), max(x1, drawn["x_mm"] + dx / 2)
    y0, y1 = min(y0, drawn["y_mm"] - dy / 2), max(y1, drawn["y_mm"] + dy / 2)
    s = size / max(x1 - x0, y1 - y0)
    m = 40
    w, h = int(round((x1 - x0) * s)) + 2 * m, int(round((y1 - y0) * s)) + 2 * m

    def px(x: float, y: float) -> tuple[str, str]:  # {U}'s y up on the page
        return f"{m + (x - x0) * s:.1f}", f"{m + (y1 - y) * s:.1f}"

    times = [r.check["cycle_time_s"] for r in result.ranked if r.verified and r.check]
    fast, slow = (min(times), max(times)) if times else (0.0, 0.0)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
           'font-family="sans-serif" font-size="11" id="place-map">']
    for (x, y), r in sorted(cells.items()):
        a, b = px(x - dx / 2, y + dy / 2)
        tip = f"x {x:g} y {y:g} mm: reach {r.reach:.0%}" + (
            f", cycle {r.check['cycle_time_s']} s" if r.verified and r.check else
            ", verification failed" if r.check else "")
        out.append(f'<rect x="{a}" y="{b}" width="{dx * s:.1f}" height="{dy * s:.1f}" fill="{_colour(r, fast, slow)}" '
                   f'stroke="#fff" data-index="{r.candidate.index}"><title>{escape(tip)}</title></rect>')
    if result.ok:
        c = result.ranked[0].candidate
        a, b = px(c.x_mm, c.y_mm)
        out.append(f'<circle cx="{a}" cy="{b}" r="{max(4.0, min(dx, dy) * s / 3):.1f}" fill="none" stroke="#000" '
                   'stroke-width="2" id="place-best"/>')
    a, b = px(drawn["x_mm"], drawn["y_mm"])
    out.append(f'<path d="M{float(a) - 6:.1f},{float(b) - 6:.1f}L{float(a) + 6:.1f},{float(b) + 6:.1f}'
               f'M{float(a) - 6:.1f},{float(b) + 6:.1f}L{float(a) + 6:.1f},{float(b) - 6:.1f}" stroke="#000" '
               'stroke-width="2" id="place-drawn"/>')
    lx, ly = px(x0, y0)
    out.append(f'<text x="{lx}" y="{float(ly) + 16:.1f}">x {x0:g}..{x1:g} mm</text>')
    out.append(f'<text x="4" y="{m - 8}">y {y0:g}..{y1:g} mm (up)</text>')
    out.append("</svg>")
    return "".join(out)


_CSS = ("body{font-family:sans-serif;margin:24px;color:#222;max-width:1100px}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px;text-align:right}"
        ".pass{color:#2c7a3c}.fail{color:#c33}")


def render_page(result: PlaceResult) -> str:
    """report.html of a study: the summary, the map, the ranking's head."""
    d = to_json(result)
    status = "FOUND" if result.ok else "NONE VERIFIES"
    h = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
         f"<title>olpsim place: {escape(result.cell)} - {status}</title>", f"<style>{_CSS}</style>", "</head>",
         "<body>", f'<h1>{escape(result.cell)}: <span class="{"pass" if result.ok else "fail"}" id="status">'
         f"{status}</span></h1>",
         f"<p>{escape(result.robot)}, region {escape(d['region'])}, step {result.step_mm:g} mm, yaw step "
         f"{result.yaw_step_deg:g} deg, objective {escape(result.objective)}: {d['count']} candidates, "
         f"{d['reachable']} reach every target, {d['checked']} verified fully, {d['verified']} pass.</p>",
         map_svg(result),
         "<p>Grey: no target reachable; red to yellow: some; blue: all, not verified; purple: verification failed; "
         "green: passes (darker: shorter cycle). Ring: the best placement; cross: where the robot is drawn.</p>",
         "<h2>Ranking</h2>", "<table><tr><th>rank</th><th>x mm</th><th>y mm</th><th>z mm</th><th>yaw deg</th>"
         "<th>reach</th><th>verified</th><th>cycle s</th><th>clearance mm</th><th>limit margin deg</th>"
         "<th>why not</th></tr>"]
    for c in d["candidates"]:
        p = c["pose"]
        why = "; ".join(c["findings"][:3]) if c["findings"] else (f"cannot reach {c['unreachable']}"
                                                                  if c["unreachable"] else "")
        cells = [c["rank"], p["x_mm"], p["y_mm"], p["z_mm"], p["yaw_deg"], f"{c['reach']:.0%}",
                 "yes" if c["verified"] else "failed" if c["checked"] else "-", c["cycle_time_s"],
                 c["clearance_mm"], c["limit_margin_deg"]]
        h.append("<tr>" + "".join(f"<td>{'-' if v is None else escape(str(v))}</td>" for v in cells)
                 + f'<td style="text-align:left">{escape(why)}</td></tr>')
    h += ["</table>", "</body>", "</html>"]
    return "\n".join(h) + "\n"
