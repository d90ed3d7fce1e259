"""``olpsim robots import --vendor Fanuc`` (issue 29 item 5): a URDF in ROS-Industrial's convention gets
the J2/J3 coupling of ROS-Industrial's Fanuc driver (docs/fanuc-ls.md §2, docs/robots_import.md).

The cross-check: an LR Mate 200iD URDF written from ROS-Industrial's joint table, imported, writes the
same ``.LS`` program as the library's ``fanuc_lrmate200id`` on the same cell, and its verified joints in
controller values are the library robot's; imported as if its joints were the controller's
(``--controller-joints``), J3 differs by J2, as it must.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from olpsim.pipeline import check
from olpsim.robot import load_robot
from olpsim.scene import load_cell

from _cells import EPOCH, check_error, run

ROOT = Path(__file__).resolve().parents[1]
LRMATE_CELL = ROOT / "examples" / "lrmate_cell"

#: ``ros-industrial/fanuc:fanuc_lrmate200id_support/urdf/lrmate200id_macro.xacro`` (as
#: robots/fanuc_lrmate200id/README.md cites it): joint origin (m), axis, limits (deg), speed (deg/s).
ROS_LRMATE = [
    ("0 0 0.330", "0 0 1", -170, 170, 450),
    ("0.050 0 0", "0 1 0", -100, 145, 380),
    ("0 0 0.330", "0 -1 0", -70, 205, 520),
    ("0 0 0.035", "-1 0 0", -190, 190, 550),
    ("0.335 0 0", "0 -1 0", -125, 125, 545),
    ("0.080 0 0", "-1 0 0", -360, 360, 1000),
]
#: A home with J2 and J3 off zero, so that the coupling shows in the program's joint values.
HOME = [10, 20, -15, 0, -70, 0]


def write_ros_urdf(path: Path, table=ROS_LRMATE) -> Path:
    """The URDF xacro expands ROS-Industrial's macro to (without meshes): base_link, link_1..6, tool0
    (rpy pi, -pi/2, 0 on link_6) and the ``base`` link of Fanuc World, 330 mm above base_link."""
    links = ['<link name="base_link"/>', *(f'<link name="link_{i}"/>' for i in range(1, 7)),
             '<link name="tool0"/>', '<link name="base"/>']
    joints = []
    for i, (xyz, axis, lo, hi, v) in enumerate(table, 1):
        parent = "base_link" if i == 1 else f"link_{i - 1}"
        joints.append(f'<joint name="joint_{i}" type="revolute"><origin xyz="{xyz}" rpy="0 0 0"/>'
                      f'<parent link="{parent}"/><child link="link_{i}"/><axis xyz="{axis}"/>'
                      f'<limit effort="0" lower="{math.radians(lo)!r}" upper="{math.radians(hi)!r}" '
                      f'velocity="{math.radians(v)!r}"/></joint>')
    joints.append(f'<joint name="joint_6-tool0" type="fixed"><origin xyz="0 0 0" rpy="{math.pi!r} {-math.pi / 2!r} 0"/>'
                  '<parent link="link_6"/><child link="tool0"/></joint>')
    joints.append('<joint name="base_link-base" type="fixed"><origin xyz="0 0 0.330" rpy="0 0 0"/>'
                  '<parent link="base_link"/><child link="base"/></joint>')
    path.write_text('<?xml version="1.0"?>\n<robot name="fanuc_lrmate200id">\n' + "\n".join(links + joints)
                    + "\n</robot>\n")
    return path


@pytest.fixture
def user_dir(tmp_path, monkeypatch):
    d = tmp_path / "user_robots"
    monkeypatch.setenv("OLPSIM_ROBOTS", str(d))
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    return d


def _cell(tmp_path: Path) -> Path:
    """examples/lrmate_cell with a home where J2 and J3 are not zero."""
    d = tmp_path / "lrmate_cell"
    d.mkdir()
    shutil.copy(LRMATE_CELL / "cell.step", d / "cell.step")
    toml = (LRMATE_CELL / "cell.toml").read_text(encoding="utf-8")
    toml = toml.replace("[motion]\n", f"[motion]\nhome_deg = {HOME}\n", 1)
    (d / "cell.toml").write_text(toml, encoding="utf-8")
    return d


def _controller_joints(cell: Path, robot: str) -> np.ndarray:
    spec = load_robot(robot)
    r = check(load_cell(cell, robot=robot), spec, replay=False)
    assert r.ok, r.text()
    return np.array([spec.to_controller(m.joints) for m in r.solved.motions])


def test_an_imported_ros_lrmate_writes_the_library_robots_program(tmp_path, user_dir, capsys):
    urdf = write_ros_urdf(tmp_path / "lrmate200id.urdf")
    rc, out, err = run(["robots", "import", str(urdf), "--name", "ros_lrmate", "--vendor", "Fanuc"], capsys)
    assert rc == 0, err
    assert "J2/J3 coupled as the ROS-Industrial Fanuc driver" in out
    spec, lib = load_robot("ros_lrmate"), load_robot("fanuc_lrmate200id")
    assert (spec.vendor, spec.controller, spec.language, spec.j23_factor) == ("Fanuc", "R-30iB", "ls", 1.0)
    assert np.allclose(spec.T_M_R, lib.T_M_R)  # World 330 mm up, as the URDF's base link
    assert np.allclose(spec.controller_lower, lib.controller_lower) and np.allclose(spec.lower, lib.lower)
    assert "j23_factor = 1" in (user_dir / "ros_lrmate" / "robot.toml").read_text()
    assert "ROS-Industrial" in (user_dir / "ros_lrmate" / "README.md").read_text()

    cell = _cell(tmp_path)
    programs = {}
    for robot in ("fanuc_lrmate200id", "ros_lrmate"):
        rc, stdout, err = run(["emit", str(cell), "--robot", robot, "--out", str(tmp_path / robot), "--no-replay"],
                              capsys)
        assert rc == 0, stdout + err
        programs[robot] = (tmp_path / robot / "LRMATE.LS").read_text()
    lib_ls, imp_ls = programs["fanuc_lrmate200id"], programs["ros_lrmate"]
    assert re.search(r"J1=\s+10\.000 deg,\tJ2=\s+20\.000 deg,\tJ3=\s+-15\.000 deg", lib_ls)  # the home, as set
    assert lib_ls.count("CONFIG :") >= 10
    # the same program but for the comment naming the robot
    assert imp_ls.replace("!robot ros_lrmate ;", "!robot fanuc_lrmate200id ;") == lib_ls

    ours, theirs = _controller_joints(cell, "ros_lrmate"), _controller_joints(cell, "fanuc_lrmate200id")
    assert np.abs(ours - theirs).max() < 1e-9
    assert np.abs(theirs[:, 1]).max() > math.radians(5)  # J2 moves, so the coupling is exercised


def test_controller_joints_take_the_urdf_as_the_pendant_does(tmp_path, user_dir, capsys):
    """--controller-joints: no coupling; the same poses then read J3 = j3, J2 larger than the library's."""
    urdf = write_ros_urdf(tmp_path / "lrmate200id.urdf")
    rc, out, err = run(["robots", "import", str(urdf), "--name", "raw_lrmate", "--vendor", "fanuc",
                        "--controller-joints"], capsys)
    assert rc == 0, err
    spec, lib = load_robot("raw_lrmate"), load_robot("fanuc_lrmate200id")
    assert not spec.coupled and "[coupling]" not in (user_dir / "raw_lrmate" / "robot.toml").read_text()
    q = np.radians([10, 30, 20, 5, -60, 15])  # kinematic (URDF) joints: the same arm pose for both
    assert np.allclose(spec.to_controller(q)[2] - lib.to_controller(q)[2], q[1])


def test_a_fanuc_urdf_outside_the_ros_convention_is_refused(tmp_path, user_dir, capsys):
    """Axis 3 turning with axis 2 (not against it, as in every ROS-Industrial Fanuc URDF): the driver's
    coupling would give J3 the wrong sign, so the import says so (exit 2) unless --controller-joints."""
    table = list(ROS_LRMATE)
    table[2] = ("0 0 0.330", "0 1 0", -205, 70, 520)
    urdf = write_ros_urdf(tmp_path / "flipped.urdf", table)
    rc, out, err = run(["robots", "import", str(urdf), "--name", "flipped", "--vendor", "Fanuc"], capsys)
    check_error(rc, out, err, ["axes 2 and 3 turn the same way", "--controller-joints"])
    assert not (user_dir / "flipped").exists()
    rc, out, err = run(["robots", "import", str(urdf), "--name", "flipped", "--language", "ls", "--vendor", "Acme"],
                       capsys)
    check_error(rc, out, err, ["axes 2 and 3 turn the same way"])
    rc, out, err = run(["robots", "import", str(urdf), "--name", "flipped", "--vendor", "Fanuc",
                        "--controller-joints"], capsys)
    assert rc == 0, err
