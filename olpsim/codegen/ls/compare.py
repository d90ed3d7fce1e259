"""The ``.LS`` round trip: a rendered program read back (:func:`.read.read_ls`) and compared with the
verified plan.

Cartesian positions within :data:`~olpsim.codegen.readback.TOL_MM` / ``TOL_DEG`` in the user frame of
their target (``UF``, with the ``UFRAME_NUM`` in force equal to it), with the CONFIG of the verified
branch; home as joint values equal to the verified joints in controller values (0.001 deg); speeds;
every zone FINE; and the instruction sequence against the IR.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

from ... import conventions as cv
from ...plan import ir
from ..job import Job
from ..readback import TOL_DEG, StepSyntax, check_pose, check_step, motions, numbered, one_file
from .read import read_ls

#: The program's lines of the plan's I/O and wait steps (WAIT x.xx(sec)); its loops are R[]/LBL and
#: R[]+1/IF JMP pairs, read by :func:`compare_job` itself.
STEPS = StepSyntax(out="DO", wait_in="WAITDI", wait="WAIT", tol_s=5e-3, brackets=True, show_args=False)

if TYPE_CHECKING:
    from ...ik.program import Branch, SolvedMotion


class _Post(Protocol):
    """What the comparison uses of an :class:`.post.LsPost` (a protocol: the post imports this module)."""

    frame_numbers: dict[str, int]
    home_frame: str
    first_uf: int

    @property
    def language(self) -> str: ...

    def begin(self, job: Job) -> None: ...

    def home_joints(self, m: SolvedMotion) -> np.ndarray: ...

    def config_text(self, m: SolvedMotion, joints: np.ndarray | None, branch: Branch | None) -> str: ...


def compare_job(post: _Post, job: Job, files: dict[str, str]) -> list[str]:
    """Every difference between a rendered program and the verified plan (empty: they agree)."""
    _, text = one_file(files, post.language)
    prog = read_ls(text)
    out: list[str] = []
    post = type(post)()
    post.begin(job)  # for the frame numbers olpsim uses
    sts = [s for s in prog.statements if s.op != "COMMENT"]
    uf_now: int | None = None
    k = 0
    # the program's start: UFRAME_NUM, UTOOL_NUM
    if [s.op for s in sts[:2]] != ["UFRAME", "UTOOL"]:
        out.append("the program does not start with UFRAME_NUM and UTOOL_NUM")
    else:
        uf_now = sts[0].args["n"]
        k = 2

    def next_statement():
        nonlocal k, uf_now
        while k < len(sts) and sts[k].op in ("UFRAME", "UTOOL"):
            if sts[k].op == "UFRAME":
                uf_now = sts[k].args["n"]
            k += 1
        if k >= len(sts):
            return None
        k += 1
        return sts[k - 1]

    def check_target(st, p_index, tgt_T, frame, config, what):
        p = prog.positions[p_index]
        want_uf = post.frame_numbers.get(frame)
        if p.uf != want_uf:
            out.append(f"line {p.line}: P[{p.index}] is in UF {p.uf}, the plan's target is in {frame} (UF {want_uf})")
        if uf_now != p.uf:
            out.append(f"line {st.line}: UFRAME_NUM={uf_now} in force, P[{p.index}] says UF {p.uf}")
        if p.xyzwpr is None:
            out.append(f"line {p.line}: P[{p.index}] ({what}) is joint data; olpsim writes a Cartesian target")
            return
        T = cv.pose_from_fanuc(p.xyzwpr[:3], p.xyzwpr[3:])
        check_pose(out, f"line {p.line}: P[{p.index}] ({what})", T, tgt_T, TOL_DEG)
        if p.config != config:
            out.append(f"line {p.line}: P[{p.index}] CONFIG '{p.config}' differs from the verified branch '{config}'")

    def check_term(st, what):
        if st.args.get("term") != "FINE":
            out.append(f"line {st.line}: {st.args.get('term')} at {what}; olpsim verified FINE")

    by_number = motions(job)
    for number, ev in numbered(job):
        if isinstance(ev, tuple):
            if ev[0] == "loop":
                got = [next_statement(), next_statement()]
                if [g.op if g else None for g in got] != ["RSET", "LBL"]:
                    out.append(f"{[g.op if g else None for g in got]} where the plan has a loop of {ev[1]}")
            else:
                got = [next_statement(), next_statement()]
                ok = [g.op if g else None for g in got] == ["RINC", "IFJMP"]
                if not ok or got[1] is None or got[1].args["count"] != ev[1]:
                    out.append(f"{[g.op if g else None for g in got]} where the plan ends a loop of {ev[1]}")
            continue
        st = next_statement()
        if st is None:
            out.append(f"the program ends before instruction #{number} of the plan")
            return out
        where = f"line {st.line}"
        if check_step(out, where, ev, st, STEPS):
            continue
        assert isinstance(ev, (ir.MoveJ, ir.MoveL, ir.MoveC))  # check_step took every other step
        assert number is not None  # numbered() numbers every instruction but the loop markers
        m = by_number[number]
        if isinstance(ev, ir.MoveJ):
            if st.op != "J":
                out.append(f"{where}: {st.op} where the plan has MoveJ {m.name}")
                continue
            check_term(st, m.name)
            if ev.target is None:
                p = prog.positions[st.args["p"]]
                if p.joints is None:
                    out.append(f"line {p.line}: P[{p.index}] (home) is Cartesian; olpsim writes home as joints")
                else:
                    want = np.degrees(post.home_joints(m))
                    err = float(np.abs(np.asarray(p.joints) - want).max())
                    if err > TOL_DEG:
                        out.append(f"line {p.line}: P[{p.index}] home joints {list(p.joints)} are {err:.4f} deg "
                                   f"from the verified {want.round(3).tolist()} (controller values)")
            else:
                check_target(st, st.args["p"], ev.target.T_B_T, ev.target.frame,
                             post.config_text(m, m.joints, m.branch), m.name)
            if abs(st.args["pct"] - ev.speed.joint_pct) > 1e-9:
                out.append(f"{where}: {st.args['pct']}% where the plan has {ev.speed.joint_pct} %")
        elif isinstance(ev, (ir.MoveL, ir.MoveC)):
            op = "L" if isinstance(ev, ir.MoveL) else "C"
            if st.op != op:
                out.append(f"{where}: {st.op} where the plan has {type(ev).__name__} {m.name}")
                continue
            check_term(st, m.name)
            assert ev.target is not None
            if isinstance(ev, ir.MoveC):
                check_target(st, st.args["via"], ev.via.T_B_T, ev.via.frame,
                             post.config_text(m, m.via_joints, m.via_branch), m.name + " circle point")
            check_target(st, st.args["p"], ev.target.T_B_T, ev.target.frame,
                         post.config_text(m, m.joints, m.branch), m.name)
            if abs(st.args["mm"] - ev.speed.tcp * 1000) > 1e-6:
                out.append(f"{where}: {st.args['mm']}mm/sec where the plan has {ev.speed.tcp * 1000} mm/s")
    rest = next_statement()
    if rest is not None:
        out.append(f"line {rest.line}: instructions beyond the plan's ({rest.op})")
    return out
