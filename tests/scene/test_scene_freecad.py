"""Issue 14: STEP files written by FreeCAD (tools/make_freecad_cells.py, committed) read, plan,
verify and emit: tool models as App::Part + body + vertex, frames with markers and as fixtures, a
robot base with a plate, three levels of sub-assemblies, exporters' decorations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from olpsim.codegen import compare, job_from_report, render
from olpsim.findings import line
from olpsim.pipeline import check as verify
from olpsim.scene import load_cell

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "freecad"


def cell(name: str):
    return load_cell(FIXTURES / f"{name}.step")


def test_parts_with_bodies_a_frame_marker_and_a_base_plate():
    c = cell("parts_and_bodies")
    assert [s.name for s in c.steps] == ["step_1", "step_2"] and all(s.has_work_point for s in c.steps)
    assert [f.name for f in c.frames] == ["frame_B"] and not c.frames[0].marker.is_empty
    assert [b.name for b in c.robot_base.pedestal] == ["robot_base_plate"]
    assert [b.name for b in c.obstacles] == ["wall"]  # neither the marker nor the bodies
    assert np.allclose(c.steps[1].T_U_F[:3, 3], [0.35, 0.1, 0.25])


def test_a_fixture_places_what_it_holds():
    c = cell("fixture")
    (f,) = c.frames
    assert f.name == "frame_fix" and {s.frame for s in c.steps} == {"frame_fix"}
    # step_1 is drawn at (0, -50, 150) in the fixture, which stands at (300, 0, 50) turned 90 deg about Z
    assert np.allclose(c.steps[0].T_U_F[:3, 3], [0.35, 0.0, 0.2])
    assert sorted(b.name for b in c.obstacles) == ["clamp", "floor"]


def test_three_levels_of_sub_assemblies():
    (s,) = cell("nested").steps
    assert np.allclose(s.T_U_F[:3, 3], [0.31, 0.02, 0.2]) and s.frame == ""


def test_inventor_solidworks_and_fusion_decorations():
    c = cell("decorated")
    assert [s.name for s in c.steps] == ["step_1", "step_2", "step_3"]
    assert all(s.has_work_point for s in c.steps) and not c.obstacles


@pytest.mark.parametrize("name", ["parts_and_bodies", "fixture", "nested", "decorated"])
def test_freecad_cells_verify_and_emit(name):
    c = cell(name)
    r = verify(c, replay=False)
    assert r.ok, [line(f) for f in r.findings]
    job = job_from_report(r, c)
    files = render(job)
    assert compare(job, files) == []


def _two_fixtures(tmp_path, robot: str | None = None, frames: str = ""):
    import shutil

    d = tmp_path / "two_fixtures"
    d.mkdir()
    shutil.copy(FIXTURES / "two_fixtures.step", d / "cell.step")
    (d / "cell.toml").write_text(f'[program]\nname = "TWOFIX"\n{frames}')
    return load_cell(d / "cell.step", robot=robot)


def _expected_T_R_T(c, r) -> list[np.ndarray]:
    """Each step's TCP as the CAD put it, in the robot base frame R (the program's targets, in order)."""
    from olpsim import spatial as sp
    from olpsim.robot import load_robot

    T_R_U = sp.inv(c.T_U_M @ load_robot(r.robot).T_M_R)
    return [T_R_U @ np.asarray(s.T_U_T) for s in c.steps]


def test_two_fixtures_rapid_every_target_lands_where_the_cad_put_it(tmp_path):
    from olpsim.codegen.rapid.reader import read_rapid

    c = _two_fixtures(tmp_path)
    assert {s.name: s.frame for s in c.steps} == {"step_1": "frame_left", "step_2": "frame_left",
                                                  "step_3": "frame_right", "step_4": "frame_right"}
    r = verify(c, replay=False)
    assert r.ok, [line(f) for f in r.findings]
    job = job_from_report(r, c)
    files = render(job)
    assert compare(job, files) == []
    prog = read_rapid(next(iter(files.values())))
    assert sorted(f.name for f in prog.frames) == ["frame_left", "frame_right"]  # one work object per frame
    moves = [m for m in prog.moves if m.kind == "MoveJ"]
    assert [m.frame for m in moves] == ["frame_left"] * 2 + ["frame_right"] * 2
    for st, want in zip(moves, _expected_T_R_T(c, r), strict=True):
        got = prog.frame(st.frame).T_R_B @ st.target.T_B_T
        assert np.abs(got[:3, 3] - want[:3, 3]).max() < 1e-6  # 0.001 mm
        assert np.abs(got[:3, :3] - want[:3, :3]).max() < 1e-5


def test_two_fixtures_inform_user_frames_numbered_by_cell_toml(tmp_path):
    from olpsim.codegen.inform.reader import read_inform

    c = _two_fixtures(tmp_path, robot="motoman_gp7", frames="[frames]\nframe_right = 1\n")
    r = verify(c, replay=False)
    assert r.ok, [line(f) for f in r.findings]
    job = job_from_report(r, c)
    files = render(job)
    assert compare(job, files) == []
    text = next(iter(files.values()))
    moves = read_inform(text).moves
    frames = dict(r.solved.program.frames)
    numbers = {"frame_right": 1, "frame_left": 2}  # cell.toml gives 1 to frame_right; frame_left the next
    for name, k in numbers.items():
        assert f"'USER {k} = {name} (base):" in text
    targets = [m for m in moves if m.kind == "MoveJ"][1:-1]  # home at both ends
    assert [m.frame for m in targets] == ["UF#2", "UF#2", "UF#1", "UF#1"]
    by_number = {k: name for name, k in numbers.items()}
    for m, want in zip(targets, _expected_T_R_T(c, r), strict=True):
        got = np.asarray(frames[by_number[int(m.frame[3:])]]) @ m.target.T_B_T
        assert np.abs(got[:3, 3] - want[:3, 3]).max() < 1e-6


@pytest.mark.parametrize("frames, message", [
    ("[frames]\nframe_left = 1\nframe_right = 1\n", "frames.frame_left and frames.frame_right are both user frame 1"),
    ("[frames]\nframe_middle = 3\n", "frames.frame_middle: not a frame of the cell"),
    ("[frames]\nframe_left = 0\n", "frames.frame_left: must be at least 1"),
])
def test_bad_frame_numbers_name_the_keys(tmp_path, capsys, frames, message):
    from olpsim.cli import main

    d = tmp_path / "c"
    d.mkdir()
    import shutil

    shutil.copy(FIXTURES / "two_fixtures.step", d / "cell.step")
    (d / "cell.toml").write_text('robot = "motoman_mh5"\n' + frames)
    assert main(["inspect", str(d)]) == 2
    assert message in capsys.readouterr().err


def test_the_cells_name_is_the_files_stem_or_the_folders_name(tmp_path):
    assert cell("fixture").name == "fixture"  # a STEP file given: its stem
    assert _two_fixtures(tmp_path).name == "two_fixtures"  # a folder's cell.step: the folder


def test_plan_json_names_each_instructions_frame(tmp_path, capsys):
    import json

    from olpsim.cli import main

    assert main(["plan", str(FIXTURES / "two_fixtures.step"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    frames = [i["frame"] for i in d["instructions"] if i["type"] == "MoveJ" and "frame" in i]
    assert frames == ["frame_left", "frame_left", "frame_right", "frame_right"]
    assert {"frame_left", "frame_right"} <= set(d["frames"])
    assert main(["plan", str(FIXTURES / "nested.step"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {i["frame"] for i in d["instructions"] if "frame" in i} == {""}  # the robot base
