"""Controller programs from a verified program: post-processors by language name.

``render(job)`` is pure and returns ``{filename: text}``; :func:`write_programs`
(separate, atomic) puts them on disk. ``olpsim emit`` is the command that runs
verify and then both. A post (:class:`PostProcessor`, one package per language:
:mod:`olpsim.codegen.rapid`, :mod:`olpsim.codegen.inform`, ...) owns everything about
its controller, including its language's one reader (the neutral program model:
:mod:`.model`), which reads an emitted program back to compare it with the verified
plan (:func:`compare`, :mod:`.roundtrip`) and reads existing programs for
``olpsim verify --program``. Posts are found by language name in :mod:`olpsim.codegen.registry`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

from .base import GENERATED_MARK, CodegenError, PostProcessor
from .inform import InformPost
from .job import Job, ToolLoad, creation_time, job_from_report
from .rapid import RapidPost
from .registry import languages, post_for, posts, register, unregister
from .write import is_generated, write_programs

if TYPE_CHECKING:
    from ..robot.spec import RobotSpec
    from ..scene.cell import Cell
    from ..verify.report import Report
    from .roundtrip import Difference


def render(job: Job, language: str | None = None) -> dict[str, str]:
    """``{filename: text}`` of the job in ``language`` (default: the robot's own)."""
    return post_for(language or job.spec.language).render(job)


def render_program(report: Report, cell: Cell | None = None, spec: RobotSpec | None = None,
                   language: str | None = None, environ: Mapping[str, str] | None = None) -> dict[str, str]:
    """``{filename: text}`` of a passing verification report (:func:`job_from_report`, then :func:`render`)."""
    return render(job_from_report(report, cell, spec=spec, environ=environ), language)


def compare(job: Job, files: dict[str, str], language: str | None = None) -> list[Difference]:
    """Every difference between rendered ``files`` and the verified job, read back by the post of
    ``language`` (default: the robot's): :func:`olpsim.codegen.roundtrip.compare`."""
    return post_for(language or job.spec.language).compare(job, files)


__all__ = ["GENERATED_MARK", "CodegenError", "InformPost", "Job", "PostProcessor", "RapidPost",
           "ToolLoad", "compare", "creation_time", "is_generated", "job_from_report", "languages", "post_for",
           "posts", "register", "render", "render_program", "unregister", "write_programs"]
