"""The configuration a read program states, held to; and its findings placed on its lines.

* :func:`pins`: per joint move whose configuration the controller takes from the program
  (RAPID ``ConfJ \\On``, INFORM always), an IK pin (:mod:`olpsim.ik.select`) that accepts
  only solutions with that configuration, as the language's post encodes and matches it
  (:meth:`olpsim.codegen.base.PostProcessor.config_of`, ``config_matches``). A position the stated configuration cannot
  reach is then a finding even when another branch could (:func:`restate` names it).
* :func:`restate`: the IK stage's findings on pinned moves said as the program's, and a
  ``stated_configuration`` finding for every Cartesian move (``ConfL \\On``, INFORM) that
  arrives in another configuration than the one stated.
* :func:`annotate`: every finding and every move row of a report carries its ``file:line``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from ..codegen import post_for
from ..findings import Cause, Finding, Kind
from ..ik.select import Pin
from ..ik.types import IkSolution

if TYPE_CHECKING:
    from ..codegen.base import PostProcessor
    from ..ik.program import SolvedProgram
    from ..robot.spec import RobotSpec
    from ..verify.report import Report
    from .build import Built


def _pin(post: PostProcessor, spec: RobotSpec, want: tuple[int, ...]) -> Pin:
    def ok(sol: IkSolution) -> bool:
        return sol.branch is not None and post.config_matches(spec, sol.joints, sol.branch, want)

    return ok


def pins(built: Built, spec: RobotSpec) -> dict[int, Pin]:
    """A pin per joint move that the controller runs in its stated configuration."""
    if spec.opw is None:
        return {}
    from ..plan import ir

    post = post_for(built.language)
    joint_moves = {i.n for i in ir.flatten(built.program.instructions) if isinstance(i, ir.MoveJ)}
    return {n: _pin(post, spec, cfg) for n, cfg, check in built.stated if check and n in joint_moves}


def restate(solved: SolvedProgram, built: Built, spec: RobotSpec) -> SolvedProgram:
    """``solved`` with its findings said in the program's terms (see the module docstring)."""
    stated = {n: (cfg, check) for n, cfg, check in built.stated}
    pinned = set(pins(built, spec))
    found: list[Finding] = []
    for f in solved.findings:
        if f.cause.code == "pinned_configuration" and f.motion in pinned:
            others = f.cause.get("other_solutions", 0) or 0
            f = replace(f, kind=Kind.UNREACHABLE, cause=Cause.of(
                "stated_configuration", stated=stated[f.motion][0], other_solutions=others))
        found.append(f)
    if spec.opw is not None:
        post = post_for(built.language)
        for m in solved.motions:
            st = stated.get(m.number)
            if st is None or not st[1] or m.number in pinned or m.joints is None or m.branch is None:
                continue
            got = post.config_of(spec, m.joints, m.branch)
            if got is not None and not post.config_matches(spec, m.joints, m.branch, st[0]):
                ins = m.instruction
                found.append(Finding(Kind.CONFIG_FLIP, m.number, ins.source, type(ins).__name__, fraction=1.0,
                                     cause=Cause.of("stated_configuration", stated=st[0], arrives=got)))
    return replace(solved, findings=tuple(found))


def _place(f: Finding, built: Built) -> Finding:
    where = built.where(f.motion)
    explains = tuple(_place(g, built) for g in f.cause.explains)
    cause = replace(f.cause, explains=explains) if explains else f.cause
    return replace(f, program_line=str(where) if where is not None else "", cause=cause)


def annotate(report: Report, built: Built) -> Report:
    """``report`` with the file and line of every finding and move row."""
    moves = tuple(replace(m, line=str(w)) if (w := built.where(m.number)) is not None else m for m in report.moves)
    return replace(report, findings=tuple(_place(f, built) for f in report.findings), moves=moves)
