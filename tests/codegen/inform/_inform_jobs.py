"""A synthetic INFORM job with what the examples lack (a user frame, arcs, a loop, outputs, a wait
with a time-out, a dwell), for the post's tests (tests/codegen/inform/)."""

from __future__ import annotations

import dataclasses
import datetime as dt

import numpy as np

from olpsim import spatial as sp
from olpsim.codegen import Job, ToolLoad
from olpsim.ik.program import solve_program
from olpsim.plan import ir
from olpsim.robot import load_robot

DOWN = sp.quat_to_matrix([0.0, 0.0, 1.0, 0.0])


def synthetic_job(frame=None, cycles=3, dialect=None, name="SYNTH"):
    spec = load_robot("motoman_mh5")
    if dialect:
        spec = dataclasses.replace(spec, dialect=dialect)
    tool = sp.pose(None, [0, 0, 0.1])
    fname, T_R_B = frame or ("base", np.eye(4))
    B = sp.inv(T_R_B)
    c = np.array([0.40, 0.0, 0.0])

    def tgt(dx, dy, dz=0.0):
        return ir.Target(fname, B @ sp.pose(DOWN, c + np.array([dx, dy, dz]) / 1000.0))

    s = ir.Speed(joint_pct=20.0, tcp=0.1)
    body = (
        ir.MoveJ("step_1", tgt(50, 0, 50), s, label="approach"),
        ir.MoveL("step_1", tgt(50, 0), s, label="target"),
        ir.MoveC("path_2", tgt(0, 50), tgt(-50, 0), s, label="arc"),
        ir.MoveC("path_2", tgt(0, -50), tgt(50, 0), s, label="arc"),
        ir.SetDO("step_1", 3, True, "A"),
        ir.WaitDI("step_1", 4, True, 2.0),
        ir.Wait("step_1", 0.25),
        ir.SetDO("step_1", 3, False, "B"),
    )
    home = tuple(spec.home)
    mid = (ir.Loop(cycles, body),) if cycles > 1 else body
    prog = ir.Program(name, spec.name, ir.ro(tool), ((fname, ir.ro(T_R_B)),),
                      (ir.MoveJ("home", None, s, joints=home, label="home"), *mid,
                       ir.MoveJ("home", None, s, joints=home, label="home")), home)
    solved = solve_program(prog, spec)
    assert all(m.joints is not None for m in solved.motions)
    return Job(solved, spec, ToolLoad("torch", tool, 1.0, (0.0, 0.0, 40.0)),
               dt.datetime(2024, 1, 2, 3, 4, tzinfo=dt.timezone.utc),
               {m.number: 1.0 for m in solved.motions}, "synthetic", "olpsim test")
