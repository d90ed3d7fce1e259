"""Issue 33: ``seam_<n>``: the torch on the bisector of the two faces that meet along an edge chain,
the TCP on the CAD edge, the tip allowed to touch its seam's faces, and the refusals."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from olpsim import spatial as sp
from olpsim.errors import InputError
from olpsim.pipeline import check
from olpsim.plan import ir
from olpsim.scene import load_cell
from olpsim.scene import step_writer as sw

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "tjoint_weld"
TOOL = '[tool]\nxyz_mm = [0, 0, 120]\n'


def _example(tmp: Path, process: str = "[process]\ntip_mm = 15\n") -> Path:
    """The example's STEP file (FreeCAD's) with a cell.toml of the test's own."""
    d = tmp / "tjoint"
    d.mkdir()
    shutil.copy(EXAMPLE / "cell.step", d / "cell.step")
    (d / "cell.toml").write_text('robot = "abb_irb120"\n[motion]\napproach_mm = 60\nretract_mm = 60\n'
                                 f'{TOOL}{process}')
    return d


def _plates(tmp: Path, seam, web: bool = True, base_at=(300, -60, 150), web_at=(300, -4, 158),
            base=(160, 120, 8), web_size=(160, 8, 60)) -> Path:
    """A T-joint written by OCCT: a base plate, a web on it (unless ``web`` is False), one seam_1."""
    d = tmp / "cell"
    d.mkdir()
    w = sw.StepWriter("plates")
    w.add("base_plate", w.part("base", sw.box(*base, base_at)))
    if web:
        w.add("web_plate", w.part("web", sw.box(*web_size, web_at)))
    w.add("seam_1", w.part("joint", sw.compound(sw.line(*seam))))
    w.write(d / "cell.step")
    (d / "cell.toml").write_text(f'robot = "abb_irb120"\n{TOOL}')
    return d


def _olpsim(*args: str) -> subprocess.CompletedProcess:
    """The command line in a process of its own (its exit status and its two streams)."""
    return subprocess.run([sys.executable, "-m", "olpsim", *args], capture_output=True, text=True, cwd=ROOT,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})


def _axis(n1, n2) -> np.ndarray:
    b = np.asarray(n1, float) + np.asarray(n2, float)
    return -b / np.linalg.norm(b)


def _deg(a, b) -> float:
    return float(np.degrees(np.arccos(np.clip(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))))


def _on_line(p, a, b) -> float:
    a, b, p = (np.asarray(v, float) for v in (a, b, p))
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return float(np.linalg.norm(a + t * (b - a) - p))


# the example's joint lines (m) and the outward normals of the faces that meet along them
SEAM_1 = ((0.300, -0.004, 0.158), (0.460, -0.004, 0.158), (0, 0, 1), (0, -1, 0))
SEAM_3 = ((0.460, 0.004, 0.158), (0.300, 0.004, 0.158), (0, 0, 1), (0, 1, 0))


def test_torch_axis_on_the_bisector_and_targets_on_the_edge(tmp_path):
    cell = load_cell(_example(tmp_path))
    seams = {p.name: p for p in cell.paths if p.kind == "seam"}
    assert sorted(seams) == ["seam_1", "seam_3"]
    from olpsim.pipeline import plan

    program = plan(cell)
    for name, (a, b, n1, n2) in (("seam_1", SEAM_1), ("seam_3", SEAM_3)):
        moves = [m for m in ir.flatten(program.instructions)
                 if isinstance(m, ir.MOTIONS) and m.source == name and m.label in ("path entry", "path")]
        assert moves, name
        for m in moves:
            T_U_T = m.target.T_B_T  # the base frame is {U}: the robot stands at the origin
            assert _on_line(T_U_T[:3, 3], a, b) < 1e-5, name  # within 0.01 mm of the edge
            assert _deg(T_U_T[:3, 2], _axis(n1, n2)) < 0.1, name
            assert _deg(T_U_T[:3, 0], np.subtract(b, a)) < 0.1, name  # x along the travel direction
        assert moves[-1].target.T_B_T[:3, 3] == pytest.approx(b, abs=1e-8)  # run as drawn, to its end
        assert {Path(f).name for f in seams[name].faces} == {"base_plate", "web_plate"}


def test_work_and_travel_angles_turn_the_torch(tmp_path):
    cell = load_cell(_example(tmp_path, "[process]\nwork_angle_deg = 15\ntravel_angle_deg = -10\n"))
    seam = next(p for p in cell.paths if p.name == "seam_1")
    a, b, n1, n2 = SEAM_1
    z = seam.orients[0].T_U_T[:3, 2]
    travel = np.subtract(b, a) / np.linalg.norm(np.subtract(b, a))
    # drag: the tip trails the travel direction by 10 deg
    assert float(np.degrees(np.arcsin(z @ travel))) == pytest.approx(-10.0, abs=1e-6)
    # the work angle: 15 deg about the travel direction, right-handed, from the bisector
    z0 = _axis(n1, n2)
    in_plane = z - (z @ travel) * travel
    turned = np.degrees(np.arctan2(np.cross(z0, in_plane) @ travel, z0 @ in_plane))
    assert turned == pytest.approx(15.0, abs=1e-6)


def test_verified_tcp_and_axis_against_the_cad_edge(tmp_path):
    cell = load_cell(_example(tmp_path))
    report = check(cell, replay=False)
    assert report.ok, report.text()
    seams = {p.name: p for p in report.paths}
    for name in ("seam_1", "seam_3"):
        p = seams[name]
        assert p.kind == "seam"
        assert p.deviation < 1e-5  # the TCP within 0.01 mm of the CAD edge over the verified samples
        assert np.degrees(p.axis_error) < 0.1
    text = report.text()
    assert "seam_1: the tool's tip" in text and "may touch base_plate and web_plate" in text
    js = report.to_json()
    assert {p["name"]: p.get("kind") for p in js["paths"]} == {"seam_1": "seam", "seam_3": "seam"}


def test_without_the_tip_allowance_the_wire_collides(tmp_path):
    """The wire touches the plates by design; with tip_mm = 0 nothing may touch, and that contact fails."""
    cell = load_cell(_example(tmp_path, ""))
    report = check(cell, replay=False)
    assert not report.ok
    hits = [f for f in report.findings if f.kind.value == "collision"]
    assert hits and all(f.source in ("seam_1", "seam_3") for f in hits)
    assert {b for f in hits for b in f.bodies} >= {"tool", "obstacle/base_plate"}


def test_the_tip_may_touch_only_its_seams_faces(tmp_path):
    """A little block in the wire's way, 8 mm from the joint: not a face of the seam, so a collision."""
    d = tmp_path / "post"
    d.mkdir()
    w = sw.StepWriter("plates")
    w.add("base_plate", w.part("base", sw.box(160, 120, 8, (300, -60, 150))))
    w.add("web_plate", w.part("web", sw.box(160, 8, 60, (300, -4, 158))))
    w.add("seam_1", w.part("joint", sw.compound(sw.line((300, -4, 158), (460, -4, 158)))))
    w.add("post", w.part("post", sw.box(2, 2, 2, (379, -12, 164))))  # the wire's axis passes (380, -11, 165)
    torch = w.part("torch", sw.compound(sw.cylinder(12, 100), sw.cylinder(0.5, 20, (0, 0, 100)),
                                        sw.vertex((0, 0, 0))))
    w.add("step_2", torch, sp.pose(sp.rot_y(np.pi), (380, 0, 420)))
    w.write(d / "cell.step")
    (d / "cell.toml").write_text('robot = "abb_irb120"\n[motion]\napproach_mm = 60\nretract_mm = 60\n'
                                 f'{TOOL}[process]\ntip_mm = 20\n')
    report = check(load_cell(d / "cell.step"), replay=False)
    assert not report.ok
    posts = [f for f in report.findings if "obstacle/post" in f.bodies]
    assert posts and all(f.source == "seam_1" for f in posts)
    assert not [f for f in report.findings if "obstacle/web_plate" in f.bodies]


def test_unreachable_torch_axis_fails_naming_the_seam(tmp_path):
    """A wall facing away from the robot near the end of its reach: the joint's position is in reach,
    but the torch must point back at the robot from beyond it."""
    seam = ((480, -60, 158), (480, 60, 158))
    d = _plates(tmp_path, seam, base_at=(472, -60, 150), base=(100, 120, 8), web_at=(472, -60, 158),
                web_size=(8, 120, 60))
    cell = load_cell(d / "cell.step")
    z = next(p for p in cell.paths if p.name == "seam_1").orients[0].T_U_T[:3, 2]
    assert _deg(z, _axis((0, 0, 1), (1, 0, 0))) < 0.1
    report = check(cell, replay=False)
    assert not report.ok
    assert any(f.source == "seam_1" and f.kind.value == "unreachable" for f in report.findings)
    assert "seam_1" in report.text()


@pytest.mark.parametrize("seam,web,why", [
    (((320, 0, 158), (440, 0, 158)), False, "no two faces"),  # on the base plate's top: one face
    (((320, -30, 170), (440, -30, 170)), True, "no two faces"),  # in the air beside the web
])
def test_a_seam_without_two_faces_is_refused(tmp_path, seam, web, why):
    d = _plates(tmp_path, seam, web=web)
    with pytest.raises(InputError) as e:
        load_cell(d / "cell.step")
    assert "seam_1" in str(e.value) and why in str(e.value)
    r = _olpsim("plan", str(d))
    assert r.returncode == 2, r.stderr
    assert "seam_1" in r.stderr and r.stdout == ""


def test_where_the_faces_change_the_orientation_is_interpolated(tmp_path):
    """A seam around a block's corner (two edges, each along another side face): the torch turns from
    one bisector to the other between the two last samples, by SLERP, refined by the risk rule."""
    d = tmp_path / "corner"
    d.mkdir()
    w = sw.StepWriter("corner")
    w.add("base_plate", w.part("base", sw.box(160, 120, 8, (300, -60, 150))))
    w.add("block", w.part("block", sw.box(80, 40, 40, (340, -20, 158))))
    w.add("seam_1", w.part("joint", sw.compound(sw.line((340, -20, 158), (420, -20, 158)),
                                                 sw.line((420, -20, 158), (420, 20, 158)))))
    w.write(d / "cell.step")
    (d / "cell.toml").write_text(f'robot = "abb_irb120"\n{TOOL}')
    cell = load_cell(d / "cell.step")
    seam = cell.paths[0]
    first, last = seam.orients[0].T_U_T, seam.orients[-1].T_U_T
    assert _deg(first[:3, 2], _axis((0, 0, 1), (0, -1, 0))) < 0.1
    assert _deg(last[:3, 2], _axis((0, 0, 1), (1, 0, 0))) < 0.1
    assert len(seam.orients) == 4  # held on each side, turning between the samples beside the corner
    from olpsim.pipeline import plan

    moves = [m for m in ir.flatten(plan(cell).instructions)
             if isinstance(m, ir.MOTIONS) and m.source == "seam_1" and m.label not in ("approach", "retract")]
    for m in moves:
        assert min(_on_line(m.target.T_B_T[:3, 3], (0.340, -0.020, 0.158), (0.420, -0.020, 0.158)),
                   _on_line(m.target.T_B_T[:3, 3], (0.420, -0.020, 0.158), (0.420, 0.020, 0.158))) < 1e-5
    turns = [np.degrees(sp.angle_between(a.target.T_B_T[:3, :3], b.target.T_B_T[:3, :3]))
             for a, b in zip(moves, moves[1:], strict=False)]
    assert max(turns) <= cell.config.risk.step_deg + 1e-6  # no jump: the turn is interpolated finely
    assert sum(turns) > 80.0


#: per language the cells are emitted in: an arm of it and the files it writes (the languages are tested)
ARMS = {"rapid": ("abb_irb120", ["{}.mod"]), "krl": ("kuka_kr6_r900", ["{}.dat", "{}.src"])}


@pytest.mark.parametrize("language", sorted(ARMS))
def test_the_example_verifies_and_emits(language):
    robot, files = ARMS[language][0], [f.format("TJOINT") for f in ARMS[language][1]]
    from olpsim import pipeline

    cell = pipeline.read(EXAMPLE, robot)
    report = pipeline.check(cell, replay=False)
    assert report.ok, report.text()
    out = pipeline.emit(report, cell)
    assert sorted(out) == files
    text = "".join(out.values())
    assert "seam_1" in text and "seam_3" in text  # the moves name their CAD source


# surface_<n>: a curve on one face, the tool along its normal at the stand-off
DRUM = ROOT / "examples" / "drum_glue"
DRUM_AXIS, DRUM_R = np.array([0.380, 0.0, 0.200]), 0.060


def test_surface_tool_along_the_normal_at_the_standoff(tmp_path):
    from olpsim.pipeline import plan

    cell = load_cell(DRUM)
    surf = next(p for p in cell.paths if p.name == "surface_1")
    assert surf.kind == "surface" and surf.standoff == pytest.approx(0.010)
    moves = [m for m in ir.flatten(plan(cell).instructions)
             if isinstance(m, ir.MOTIONS) and m.source == "surface_1" and m.label in ("path entry", "path")]
    assert len(moves) > 3
    for m in moves:
        for T in [m.target.T_B_T] + ([m.via.T_B_T] if isinstance(m, ir.MoveC) else []):
            z = T[:3, 2]
            work = T[:3, 3] + 0.010 * z  # the stand-off ahead of the TCP, along the tool axis
            radial = work - DRUM_AXIS
            radial[0] = 0.0  # the drum's axis runs along X
            assert abs(np.linalg.norm(radial) - DRUM_R) < 1e-5  # on the drum's face within 0.01 mm
            assert work[0] == pytest.approx(DRUM_AXIS[0], abs=1e-5)  # on the drawn arc's plane
            assert _deg(z, -radial) < 0.1  # the tool axis along the face's inward normal


def test_surface_verifies_with_the_work_point_on_the_curve():
    report = check(load_cell(DRUM), replay=False)
    assert report.ok, report.text()
    p = next(p for p in report.paths if p.name == "surface_1")
    assert p.kind == "surface" and p.deviation < 1e-4 and np.degrees(p.axis_error) < 0.1
    assert "the tool axis within" in report.text()


@pytest.mark.parametrize("seam,why", [
    (((320, -4, 158), (440, -4, 158)), "lies on 2 faces"),  # the joint line: a seam_*, not a surface
    (((320, -30, 170), (440, -30, 170)), "lies on no face"),  # in the air
])
def test_a_surface_not_on_one_face_is_refused(tmp_path, seam, why):
    d = _plates(tmp_path, seam)
    text = (d / "cell.step").read_bytes().replace(b"'seam_1'", b"'surface_1'")
    (d / "cell.step").write_bytes(text)
    with pytest.raises(InputError) as e:
        load_cell(d / "cell.step")
    assert "surface_1" in str(e.value) and why in str(e.value)


def test_seam_names_follow_the_numbered_rules():
    from olpsim.scene.naming import near_miss, role_of

    r = role_of("seam_2A", "x")
    assert (r.kind, r.number, r.ops) == ("seam", 2, "A")
    assert role_of("Surface_3:1".split(":")[0], "x").kind == "surface"
    with pytest.raises(InputError, match="not a valid seam name"):
        role_of("seam_left", "cell/seam_left")
    assert near_miss("seam 1") == "seam_1"


def test_inspect_json_names_the_seams_faces():
    r = _olpsim("inspect", str(EXAMPLE), "--json")
    assert r.returncode == 0, r.stderr
    paths = {p["name"]: p for p in json.loads(r.stdout)["paths"]}
    assert paths["seam_1"]["kind"] == "seam"
    assert sorted(Path(f).name for f in paths["seam_1"]["faces"]) == ["base_plate", "web_plate"]


# import-cl: a 5-axis CL as a verified path of the cell
BEAD = DRUM / "bead.apt"


def test_cl_reads_apt_and_gcode_alike(tmp_path):
    from olpsim.scene.cl import read_cl

    apt = read_cl(BEAD)
    assert len(apt.points) == 13 and apt.lines[0] == 6
    g = ["G21 G90", "N10 G1 X380 Y35 Z260.6218 I0 J0.5 K0.866025 F3000 (first)",
         "G1 Y0 Z270 A0 B0 C0 ; straight up", "M30"]
    (tmp_path / "a.nc").write_text("\n".join(g) + "\n")
    gc = read_cl(tmp_path / "a.nc")
    assert gc.points[1] == pytest.approx([0.380, 0.0, 0.270])
    assert gc.axes[0] == pytest.approx(np.array([0, 0.5, 0.866025]) / np.linalg.norm([0, 0.5, 0.866025]))
    assert gc.axes[1] == pytest.approx([0, 0, 1])
    (tmp_path / "b.nc").write_text("G1 X0 Y0 Z100 A90\nG1 X10\n")
    assert read_cl(tmp_path / "b.nc").axes[0] == pytest.approx([0, -1, 0], abs=1e-12)  # Rx(90) (0, 0, 1)


@pytest.mark.parametrize("text,line,what", [
    ("GOTO / 1, 2, 3\nCIRCLE / 1, 2, 3, 4\n", 2, "CIRCLE"),
    ("GOTO / 1, 2\n", 1, "3 or 6 numbers"),
    ("UNITS / INCHES\nGOTO / 1, 2, 3\n", 1, "UNITS / MM"),
    ("G1 X1 Y2 Z3\nG2 X3 Y4 I1 J0\n", 2, "not on one circle"),
    ("G18\nG1 X1 Y2 Z3\n", 1, "G18"),
    ("G1 X1 Y2 Z3\nG1 X2 Q5\n", 2, "Q5"),
    ("G20\nG1 X1 Y2 Z3\n", 1, "G20"),
    ("G1 X1 Y2 Z3 I0 J0 K0\n", 1, "no direction"),
])
def test_cl_refuses_what_it_does_not_read_naming_the_line(tmp_path, text, line, what):
    f = tmp_path / ("x.apt" if "GOTO" in text or "UNITS" in text else "x.nc")
    f.write_text(text)
    r = _olpsim("import-cl", str(f), "--cell", str(DRUM))
    assert r.returncode == 2, r.stderr
    assert f"{f}:{line}" in r.stderr and what in r.stderr and r.stdout == ""


def test_cl_verifies_as_a_path_and_emits(tmp_path, capsys):
    from olpsim.cli import main

    out = tmp_path / "out"
    assert main(["import-cl", str(BEAD), "--cell", str(DRUM), "--no-replay", "--json", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["DRUMGLUE.mod"]
    notes = json.loads(capsys.readouterr().out)["notes"]
    assert any(n["code"] == "cl_rotation" and n["where"] == "cl_3" and "13 tool positions" in n["text"]
               and "joint margin" in n["text"] for n in notes)
    from olpsim.pipeline import check, plan
    from olpsim.scene.cl import cl_path, read_cl

    cell = load_cell(DRUM)
    path = cl_path(read_cl(BEAD), np.eye(4), "", 9, str(BEAD), cell.config.tool.T_F_T)
    from dataclasses import replace

    cell = replace(cell, paths=(*cell.paths, path))
    moves = [m for m in ir.flatten(plan(cell).instructions)
             if isinstance(m, ir.MOTIONS) and m.source == "cl_9" and m.label in ("path entry", "path")]
    cl = read_cl(BEAD)
    assert len(moves) == 13
    for m, p, a in zip(moves, cl.points, cl.axes, strict=True):
        assert np.linalg.norm(m.target.T_B_T[:3, 3] - p) < 1e-9
        assert _deg(m.target.T_B_T[:3, 2], -a) < 1e-6
    xs = [m.target.T_B_T[:3, 0] for m in moves]
    assert all(abs(x[0]) > 0.999 for x in xs)  # the axis turns about X: x stays along X (continuity)
    report = check(cell, replay=False)
    dev = next(p for p in report.paths if p.name == "cl_9")
    assert report.ok and dev.kind == "cl" and np.degrees(dev.axis_error) < 0.1


CAM = ROOT / "examples" / "cam_profile"


def test_cl_arcs_become_chords_on_their_circle(tmp_path):
    from olpsim.scene.cl import read_cl

    (tmp_path / "arc.nc").write_text("G17 G21 G90\nG0 Z26\nG1 X20 Y0 Z5\nG2 X0 Y-20 I-20 J0\nG3 X20 Y0 Z7 I0 J20\n")
    cl = read_cl(tmp_path / "arc.nc")
    assert cl.points[0] == pytest.approx([0.020, 0.0, 0.005])  # the first G0 Z26 starts from anywhere
    r = np.linalg.norm(cl.points[:, :2], axis=1)
    assert np.abs(r - 0.020).max() < 1e-9 and len(cl.points) > 20
    cw = cl.points[1:cl.lines.index(5)]  # G2: clockwise, through the fourth quadrant
    assert (cw[:, 0] >= -1e-12).all() and (cw[:, 1] <= 1e-12).all()
    assert cl.points[-1] == pytest.approx([0.020, 0.0, 0.007])
    mid = np.diff(cl.points, axis=0)  # chords within 0.01 mm of the circle
    sag = 0.020 - np.linalg.norm((cl.points[1:, :2] + cl.points[:-1, :2]) / 2, axis=1)
    assert sag.max() < 1.01e-5 and np.linalg.norm(mid, axis=1).max() < 0.002


@pytest.mark.parametrize("language", sorted(ARMS))
def test_a_freecad_path_profile_verifies_and_emits(tmp_path, capsys, language):
    robot, files = ARMS[language][0], [f.format("CAMPROFILE") for f in ARMS[language][1]]
    from olpsim.cli import main

    out = tmp_path / "out"
    rc = main(["import-cl", str(CAM / "profile.ngc"), "--cell", str(CAM), "--frame", "frame_block",
               "--robot", robot, "--no-replay", "--out", str(out)])
    assert rc == 0, capsys.readouterr()
    assert sorted(p.name for p in out.iterdir()) == files
    assert "note: cl_2: 109 tool positions" in capsys.readouterr().out
