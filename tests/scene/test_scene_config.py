"""cell.toml: defaults, strict types, errors naming the key, and the documented schema."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import tomllib

from olpsim import spatial as sp
from olpsim.errors import InputError
from olpsim.scene.config import config_from_dict, default_config, load_config

DOCS = Path(__file__).resolve().parents[2] / "docs" / "cell_toml.md"


def cfg(text: str, robot=None):
    return config_from_dict(tomllib.loads(text), "cell.toml", robot=robot)


def test_defaults():
    c = default_config()
    assert c.robot == "abb_irb120" and c.languages == ("rapid",) and c.expect == "pass"
    assert c.motion.zone_mm is None and c.motion.step_motion == "joint"
    assert (c.motion.approach_motion, c.motion.retract_motion) == ("linear", "linear")
    assert c.motion.home_deg == (0.0, 0.0, 0.0, 0.0, 30.0, 0.0)  # the robot's home
    assert c.verify.clearance_mm == 5.0 and c.path.chord_tol_mm == 0.1
    a, b = c.operation("A"), c.operation("b")
    assert (a.kind, a.do, a.value, a.wait_s) == ("grasp", 1, True, 0.5)
    assert (b.kind, b.value) == ("release", False)
    np.testing.assert_array_equal(c.tool.T_F_T, np.eye(4))
    assert not c.tool.T_F_T.flags.writeable


def test_robot_sets_defaults_and_override_wins():
    c = cfg('robot = "abb_irb120"', robot="motoman_mh5")
    assert c.robot == "motoman_mh5" and c.languages == ("inform",)
    assert c.motion.home_deg == (0.0, 0.0, 0.0, 0.0, -30.0, 0.0)


def test_tool_rpy_and_quat():
    c = cfg("[tool]\nxyz_mm = [10, 0, 100]\nrpy_deg = [0, 0, 90]\n")
    np.testing.assert_allclose(c.tool.T_F_T, sp.pose(sp.rot_z(np.pi / 2), [0.01, 0, 0.1]), atol=1e-12)
    q = cfg("[tool]\nquat_wxyz = [0.7071067811865476, 0, 0, 0.7071067811865476]\n")
    np.testing.assert_allclose(q.tool.T_F_T[:3, :3], sp.rot_z(np.pi / 2), atol=1e-12)


def test_operations_and_per_step_motion():
    c = cfg('[operations.C]\nkind = "io"\ndo = 7\nwait_di = 3\n[operations.A]\ndo = 2\n'
            '[motion]\nzone = 5\nstep = "linear"\n[motion.steps]\n3 = "joint"\n')
    assert c.op_letters == ("A", "B", "C")
    assert c.operation("A").do == 2 and c.operation("A").kind == "grasp"
    assert c.operation("C").wait_di == 3 and c.operation("A").wait_di is None
    assert c.motion.zone_mm == 5.0
    assert c.motion.motion_for(3) == "joint" and c.motion.motion_for(4) == "linear"


@pytest.mark.parametrize("text, key", [
    ("speed = 3", "speed: unknown key"),
    ("[motion]\njoint_speed_pct = 0", "motion.joint_speed_pct: must be at least 0.01"),
    ("[motion]\njoint_speed_pct = 120", "motion.joint_speed_pct: must be at most 100"),
    ("[motion]\nlinear_speed_mm_s = -1", "motion.linear_speed_mm_s: must be at least 0.1"),
    ("[motion]\napproach_mm = -5", "motion.approach_mm: must be at least 0"),
    ("[motion]\nretract_mm = \"far\"", "motion.retract_mm: expected a finite number"),
    ("[motion]\nzone = \"z10\"", "motion.zone: expected \"fine\" or a blend radius"),
    ("[motion]\nzone = -1", "motion.zone: must be at least 0"),
    ("[motion]\nhome_deg = [0, 0, 0, 0, 0, 500]", "motion.home_deg: [0.0, 0.0, 0.0, 0.0, 0.0, 500.0] is outside"),
    ("[motion]\nhome_deg = [0, 0]", "motion.home_deg: expected 6 finite numbers"),
    ("[motion]\nstep = \"circular\"", "motion.step: 'circular' is not one of joint, linear"),
    ("[motion.steps]\nx = \"linear\"", "motion.steps.x: keys are step numbers"),
    ("[motion]\nfoo = 1", "motion.foo: unknown key"),
    ("robot = \"kuka\"", "robot: unknown robot 'kuka'"),
    ("robot = 5", "robot: expected a string"),
    ("expect = \"maybe\"", "expect: expected \"pass\""),
    ("[program]\nname = \"9lives\"", "program.name: '9lives' must start with a letter"),
    ("[program]\nlanguages = [\"val3\"]", "program.languages: 'val3' is not one of"),
    ("[program]\ncycles = 0", "program.cycles: must be at least 1"),
    ("[program]\ncycles = 1.5", "program.cycles: expected an integer"),
    ("[operations.A]\ndo = -1", "operations.A.do: must be at least 0"),
    ("[operations.A]\nvalue = 1", "operations.A.value: expected true or false"),
    ("[operations.A]\nkind = \"weld\"", "operations.A.kind: 'weld' is not one of grasp, release, io"),
    ("[operations.A]\nwait_s = -0.1", "operations.A.wait_s: must be at least 0"),
    ("[operations.A]\nport = 1", "operations.A.port: unknown key"),
    ("[operations.AB]\ndo = 1", "[operations.AB]: operation names are single capital letters"),
    ("[tool]\nxyz_mm = [0, 0]", "tool.xyz_mm: expected 3 finite numbers"),
    ("[tool]\nrpy_deg = [0, 0, 0]\nquat_wxyz = [1, 0, 0, 0]", "[tool]: give rpy_deg or quat_wxyz, not both"),
    ("[tool]\nquat_wxyz = [0, 0, 0, 0]", "tool.quat_wxyz: the quaternion is zero"),
    ("[tool]\nmass_kg = -1", "tool.mass_kg: must be at least 0"),  # a RAPID cell's 0 kg: RapidPost.check_cell
    ("[tool]\nname = \"my tool\"", "tool.name: 'my tool' must start with a letter"),
    ("[verify]\nclearance_mm = -1", "verify.clearance_mm: must be at least 0"),
    ("[verify]\ntracking_mm = 0", "verify.tracking_mm: must be greater than 0"),
    ("[verify.singularity]\nwrist_deg = true", "verify.singularity.wrist_deg: expected a finite number"),
    ("[path]\nchord_tol_mm = 0", "path.chord_tol_mm: must be at least 0.001"),
    ("[risk]\nmax_deg_per_mm = -2", "risk.max_deg_per_mm: must be greater than 0"),
    ("[mesh]\nangle_deg = 100", "mesh.angle_deg: must be at most 90"),
    ("motion = 3", "motion must be a table"),
])
def test_errors_name_the_key(text, key):
    with pytest.raises(InputError) as e:
        cfg(text)
    assert key in str(e.value)
    assert str(e.value).startswith("cell.toml")


def test_file_errors(tmp_path):
    p = tmp_path / "cell.toml"
    p.write_text("[motion\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_config(p)
    assert load_config(tmp_path / "absent.toml").source is None


def _schema_keys(c) -> set[str]:
    """Every key cell.toml accepts, dotted, found by parsing an empty file and asking the tables."""
    from olpsim.scene import _tables

    seen: set[str] = set()
    orig = _tables.Table.consume

    def spy(self, k):
        seen.add(f"{self.prefix}.{k}" if self.prefix else k)
        return orig(self, k)

    _tables.Table.consume = spy
    try:
        config_from_dict(tomllib.loads('[operations.A]\n[tool]\nquat_wxyz = [1, 0, 0, 0]\n[motion.steps]\n'), "x")
        config_from_dict({}, "x")
    finally:
        _tables.Table.consume = orig
    return {k.replace("operations.A", "operations.<letter>") for k in seen}


def test_every_key_is_documented():
    text = DOCS.read_text()
    keys = _schema_keys(default_config())
    assert len(keys) > 40
    missing = []
    for k in sorted(keys):
        if any(o.startswith(k + ".") for o in keys) or k == "motion.steps":  # a table: its own heading
            if f"[{k}]" not in text and f"[{k}." not in text:
                missing.append(k)
        elif not re.search(rf"`{re.escape(k.rsplit('.', 1)[-1])}`", text):
            missing.append(k)
    assert not missing, f"docs/cell_toml.md does not document {missing}"
