"""``olpsim robots import``: OPW parameters fitted to any URDF of an OPW arm (docs/robots_import.md).

The library's own URDFs must give back their robot.toml's OPW parameters; the same arms written
with other joint-frame conventions (rpy on every joint, flipped axes, extra fixed links, meshes)
must give the same flange FK and equivalent parameters; non-OPW arms (example-robot-data's UR5, a
tilted axis 3, an offset wrist) are refused naming the condition; and an imported robot runs the
whole pipeline from the user robot folder.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from olpsim import spatial as sp
from olpsim.ik import opw
from olpsim.robot import importer as im
from olpsim.robot import load_robot
from olpsim.robot.opw import OpwParams
from olpsim.robot.pin_model import Kinematics
from olpsim.robot.spec import user_robot_names, user_robots_dir

from _cells import DOWN, EPOCH, check_error, run, tool, write_cell
from _robots import OPW

LENGTHS = ("a1", "a2", "b", "c1", "c2", "c3", "c4")


@pytest.fixture
def user_dir(tmp_path, monkeypatch):
    d = tmp_path / "user_robots"
    monkeypatch.setenv("OLPSIM_ROBOTS", str(d))
    return d


# --- a small URDF writer: the same arm in other joint-frame conventions -------------------------


def _chain_of(name: str) -> im.Chain:
    return im.read_chain(im.load_urdf(load_robot(name).urdf_path), name)


def _v(xs) -> str:
    return " ".join(repr(float(x)) for x in xs)


def write_urdf(path: Path, chain: im.Chain, *, frames=None, flip=(), fixed_between=(), mesh=None,
               root="base_link") -> Path:
    """``chain`` as a URDF: joint frame i turned by ``frames[i]`` (a rotation; the joint's origin
    rpy and axis change, the arm does not), the axes in ``flip`` reversed (limits mirrored), a fixed
    link inserted before the joints in ``fixed_between``, ``mesh`` (a file) as joint 3's child's
    collision geometry."""
    frames = frames or [np.eye(3)] * 6
    F = [sp.pose(R) for R in frames]
    links, joints = [f'<link name="{root}"/>'], []
    prev, F_prev = root, np.eye(4)
    for i, j in enumerate(chain.joints):
        T = sp.inv(F_prev) @ j.T_origin @ F[i]
        axis = F[i][:3, :3].T @ j.axis * (-1 if i in flip else 1)
        lo, hi = (-j.upper, -j.lower) if i in flip else (j.lower, j.upper)
        if i in fixed_between:  # split the origin: a fixed joint to an extra link, then the revolute
            mid = sp.pose(sp.rot_z(0.3) @ sp.rot_x(-0.2), [0.011, -0.007, 0.005])
            links.append(f'<link name="extra_{i}"/>')
            joints.append(f'<joint name="fix_{i}" type="fixed"><parent link="{prev}"/><child link="extra_{i}"/>'
                          f'<origin xyz="{_v(mid[:3, 3])}" rpy="{_v(sp.matrix_to_rpy(mid[:3, :3]))}"/></joint>')
            prev, T = f"extra_{i}", sp.inv(mid) @ T
        geom = ""
        if mesh is not None and i == 2:
            geom = (f'<collision><origin xyz="0 0 0.1" rpy="0 0.2 0"/><geometry><mesh filename="{mesh}"/>'
                    "</geometry></collision>")
        links.append(f'<link name="{j.child}">{geom}</link>')
        joints.append(
            f'<joint name="{j.name}" type="revolute"><parent link="{prev}"/><child link="{j.child}"/>'
            f'<origin xyz="{_v(T[:3, 3])}" rpy="{_v(sp.matrix_to_rpy(T[:3, :3]))}"/><axis xyz="{_v(axis)}"/>'
            f'<limit lower="{lo!r}" upper="{hi!r}" velocity="{j.velocity!r}" effort="100"/></joint>')
        prev, F_prev = j.child, F[i]
    if chain.has_tool0:
        T = sp.inv(F_prev) @ chain.T_last_F
        links.append('<link name="tool0"/>')
        joints.append(f'<joint name="to_tool0" type="fixed"><parent link="{prev}"/><child link="tool0"/>'
                      f'<origin xyz="{_v(T[:3, 3])}" rpy="{_v(sp.matrix_to_rpy(T[:3, :3]))}"/></joint>')
    path.write_text('<?xml version="1.0"?>\n<robot name="variant">\n' + "\n".join(links + joints) + "\n</robot>\n")
    return path


def _random_frames(seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [sp.rpy_to_matrix(*rng.uniform(-math.pi, math.pi, 3)) for _ in range(6)]


def _fit(path: Path) -> tuple[im.Chain, im.Fit, tuple[float, float]]:
    urdf = im.load_urdf(path)
    chain = im.read_chain(urdf, str(path))
    fit = im.fit_opw(chain, str(path))
    return chain, fit, im.check_fit(urdf, chain, fit, str(path), opw.fk)


def _same_lengths(a, b) -> None:
    for k in LENGTHS:
        assert getattr(a, k) == pytest.approx(getattr(b, k), abs=1e-12), k


def _same_angles(a, b) -> bool:
    return all(abs(math.remainder(x - y, 2 * math.pi)) < 1e-9 for x, y in zip(a, b, strict=True))


# --- the library's own URDFs -------------------------------------------------------------------


@pytest.mark.parametrize("name", OPW)
def test_library_urdf_gives_its_robot_toml_parameters(name):
    spec = load_robot(name)
    chain, fit, (ep, er) = _fit(spec.urdf_path)
    _same_lengths(fit.opw, spec.opw)
    assert fit.opw.signs == spec.opw.signs
    assert _same_angles(fit.opw.offsets, spec.opw.offsets), (fit.opw.offsets, spec.opw.offsets)
    assert ep <= 1e-9 and er <= 1e-9
    assert np.allclose(fit.T_last_F, spec.T_parent_F, atol=1e-12)


@pytest.mark.parametrize("name", OPW)
def test_other_joint_frame_conventions_give_the_same_arm(name, tmp_path):
    """rpy on every joint, flipped axes and extra fixed links: the same FK, equivalent parameters."""
    spec = load_robot(name)
    chain = _chain_of(name)
    flip = (1, 3, 5)
    path = write_urdf(tmp_path / "variant.urdf", chain, frames=_random_frames(len(name)), flip=flip,
                      fixed_between=(2, 4))
    vchain, fit, (ep, er) = _fit(path)
    assert ep <= 1e-9 and er <= 1e-9
    _same_lengths(fit.opw, spec.opw)
    # a reversed axis reverses the joint's sign; the offsets (in OPW angles) stay
    assert fit.opw.signs == tuple(-s if i in flip else s for i, s in enumerate(spec.opw.signs))
    assert _same_angles(fit.opw.offsets, spec.opw.offsets)
    # the same flange at the same arm pose, and through OPW: q_variant = q with the flipped joints negated
    kin = Kinematics(spec)
    rng = np.random.default_rng(3)
    for q in rng.uniform(spec.lower, spec.upper, size=(20, 6)):
        qv = np.array([-x if i in flip else x for i, x in enumerate(q)])
        assert np.allclose(im.chain_fk(vchain, qv) @ sp.inv(vchain.T_last_F) @ fit.T_last_F, kin.fk_M(q), atol=1e-9)
        assert np.allclose(opw.fk(fit.opw, qv), kin.fk_M(q), atol=1e-9)


def test_no_tool0_the_flange_is_on_axis_6(tmp_path):
    """Without tool0 the flange is the chain's end turned so that z runs out along axis 6."""
    chain = _chain_of("abb_irb120")
    bare = im.Chain(chain.root, chain.joints, np.eye(4), chain.joints[-1].child, False, chain.bodies)
    path = write_urdf(tmp_path / "bare.urdf", bare, frames=_random_frames(5))
    vchain, fit, (ep, _) = _fit(path)
    assert not vchain.has_tool0 and ep <= 1e-9
    _same_lengths(fit.opw, load_robot("abb_irb120").opw)
    T0 = opw.fk(fit.opw, np.zeros(6))
    assert np.allclose(T0[:3, 2], [1, 0, 0], atol=1e-12)  # IRB 120 at zero: the flange faces +x
    # ``c4`` is 0 on the bare chain's end: link_6's origin is the wrist centre on the IRB 120
    assert fit.opw.c4 == pytest.approx(0.0, abs=1e-12) or fit.opw.c4 > 0


# --- refusals --------------------------------------------------------------------------------


def test_ur5_is_refused_as_not_opw(user_dir, capsys):
    ur = load_robot("ur5").urdf_path
    rc, out, err = run(["robots", "import", str(ur), "--name", "my_ur5", "--vendor", "UR", "--language", "urscript"],
                       capsys)
    line = check_error(rc, out, err, ["not an OPW arm", "offset wrist", "axis 4"])
    assert "parallel" in line
    assert not (user_dir / "my_ur5").exists()


def _modified(tmp_path, name, edit) -> Path:
    chain = _chain_of(name)
    joints = list(chain.joints)
    edit(joints)
    return write_urdf(tmp_path / f"{name}_bad.urdf",
                      im.Chain(chain.root, tuple(joints), chain.T_last_F, chain.flange_link, True, chain.bodies))


def _replace(joints, i, **kw):
    import dataclasses

    joints[i] = dataclasses.replace(joints[i], **kw)


@pytest.mark.parametrize(("edit", "says"), [
    (lambda js: _replace(js, 2, axis=np.array([0.0, -math.cos(0.01), math.sin(0.01)])),
     "axes 2 and 3 are not parallel"),
    (lambda js: _replace(js, 1, axis=np.array([0.0, math.cos(0.02), math.sin(0.02)])),
     "axes 1 and 2 are not perpendicular"),
    (lambda js: _replace(js, 4, T_origin=sp.pose(None, [0.305, 0, 0.01])), "axes 4 and 5 do not meet"),
    (lambda js: _replace(js, 5, T_origin=sp.pose(None, [0.08, 0, 0.01])), "axis 6 misses the wrist centre"),
    (lambda js: _replace(js, 0, T_origin=sp.pose(None, [0.02, 0, 0.33])), "axis 1 does not pass through"),
])
def test_non_opw_arms_are_refused_naming_the_condition(tmp_path, user_dir, capsys, edit, says):
    path = _modified(tmp_path, "motoman_mh5", edit)
    rc, out, err = run(["robots", "import", str(path), "--name", "bad_arm", "--vendor", "Yaskawa"], capsys)
    check_error(rc, out, err, ["not an OPW arm", says])
    assert not user_dir.exists() or not any(user_dir.iterdir())


def test_five_joints_and_prismatic_are_refused(tmp_path, user_dir, capsys):
    p = tmp_path / "five.urdf"
    text = (load_robot("abb_irb120").urdf_path).read_text()
    p.write_text(text.replace('<joint name="joint_6" type="revolute">', '<joint name="joint_6" type="fixed">'))
    rc, out, err = run(["robots", "import", str(p), "--name", "five", "--vendor", "ABB"], capsys)
    check_error(rc, out, err, ["5 revolute joints", "6"])
    p.write_text(text.replace('<joint name="joint_3" type="revolute">', '<joint name="joint_3" type="prismatic">'))
    rc, out, err = run(["robots", "import", str(p), "--name", "five", "--vendor", "ABB"], capsys)
    check_error(rc, out, err, ["joint_3", "prismatic"])


def test_bad_names_and_clashes(user_dir, capsys):
    src = str(load_robot("motoman_gp7").urdf_path)
    for name, says in (("motoman_gp7", "built-in"), ("Bad-Name", "lower-case")):
        rc, out, err = run(["robots", "import", src, "--name", name, "--vendor", "Yaskawa"], capsys)
        check_error(rc, out, err, [says])
    assert run(["robots", "import", src, "--name", "gp7_copy", "--vendor", "Yaskawa"], capsys)[0] == 0
    rc, out, err = run(["robots", "import", src, "--name", "gp7_copy", "--vendor", "Yaskawa"], capsys)
    check_error(rc, out, err, ["exists", "--force"])
    assert run(["robots", "import", src, "--name", "gp7_copy", "--vendor", "Yaskawa", "--force"], capsys)[0] == 0
    rc, out, err = run(["robots", "import", src, "--name", "gp7_f", "--vendor", "Acme"], capsys)
    check_error(rc, out, err, ["Acme", "--language"])


# --- the written folder, the user library, the pipeline ------------------------------------------


def test_imported_folder_is_like_a_built_in_one(tmp_path, user_dir, capsys):
    import trimesh

    mesh = tmp_path / "meshes" / "forearm.stl"
    mesh.parent.mkdir()
    trimesh.creation.capsule(height=0.3, radius=0.05).export(mesh)
    chain = _chain_of("motoman_gp7")
    path = write_urdf(tmp_path / "gp7_rpy.urdf", chain, frames=_random_frames(11), flip=(0,),
                      mesh="package://meshes/forearm.stl")
    rc, out, err = run(["robots", "import", str(path), "--name", "gp7_rpy", "--vendor", "yaskawa", "--json"], capsys)
    assert rc == 0, err
    info = json.loads(out)
    assert info["fit_error_m"] <= 1e-9
    assert any("forearm.stl" in n and "convex hull" in n for n in info["notes"])
    folder = user_dir / "gp7_rpy"
    assert sorted(p.name for p in folder.iterdir()) == ["README.md", "robot.toml", "robot.urdf"]
    readme = (folder / "README.md").read_text()
    assert str(path.resolve()) in readme and "## Sources" in readme and "## Unverified" in readme
    spec = load_robot("gp7_rpy")
    assert spec.folder == folder and spec.controller == "YRC1000" and spec.language == "inform"
    assert spec.T_M_R[2, 3] == pytest.approx(0.33)  # Motoman robot frame at the L-axis height
    assert bool(spec.within_limits(spec.home))
    # the generated URDF (Pinocchio) reproduces the source URDF (our FK of its joint table)
    vchain = im.read_chain(im.load_urdf(path), "v")
    kin = Kinematics(spec)
    for q in np.random.default_rng(1).uniform(spec.lower, spec.upper, size=(20, 6)):
        assert np.allclose(kin.fk_M(q), im.chain_fk(vchain, q), atol=1e-9)
    # the mesh link's cylinder holds every vertex of the mesh
    pts = trimesh.load(mesh).vertices @ sp.rot_y(0.2).T + [0, 0, 0.1]
    import tomllib

    prims = {lk["name"]: lk["collision"] for lk in tomllib.loads((folder / "robot.toml").read_text())["link"]}
    seg = prims[chain.joints[2].child][0]
    a, b, r = np.array(seg["from_mm"]) / 1000, np.array(seg["to_mm"]) / 1000, seg["radius_mm"] / 1000
    u = (b - a) / np.linalg.norm(b - a)
    t = (pts - a) @ u
    assert t.min() >= -1e-9 and t.max() <= np.linalg.norm(b - a) + 1e-9
    assert np.linalg.norm((pts - a) - np.outer(t, u), axis=1).max() <= r + 1e-9
    # listed as a user robot, after the built-in ones
    assert user_robot_names() == ["gp7_rpy"] and user_robots_dir() == user_dir
    rc, out, _ = run(["robots"], capsys)
    rows = [ln.split() for ln in out.splitlines()[1:]]
    assert rows[-1][0] == "gp7_rpy" and rows[-1][-1] == "user"
    assert {r[-1] for r in rows[:-1]} == {"built-in"}
    rc, out, _ = run(["robots", "gp7_rpy", "--json"], capsys)
    assert rc == 0 and json.loads(out)["folder"] == str(folder) and json.loads(out)["library"] == "user"


def test_a_user_folder_never_shadows_a_built_in_robot(user_dir):
    (user_dir / "abb_irb120").mkdir(parents=True)
    (user_dir / "abb_irb120" / "robot.toml").write_text("garbage")
    assert user_robot_names() == []
    assert load_robot("abb_irb120").folder.parent != user_dir


def _cell(w) -> None:
    t = tool(w)
    w.add("step_1", t, sp.pose(DOWN, (450, -120, 200)))
    w.add("step_2C", t, sp.pose(DOWN, (450, 120, 200)))


def test_an_imported_robot_runs_the_whole_pipeline(tmp_path, user_dir, capsys, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH)
    path = write_urdf(tmp_path / "kr6.urdf", _chain_of("kuka_kr6_r900"), frames=_random_frames(2), flip=(2, 4))
    assert run(["robots", "import", str(path), "--name", "my_kr6", "--vendor", "KUKA"], capsys)[0] == 0
    cell = write_cell(tmp_path / "cell", _cell, 'robot = "my_kr6"\n[program]\nname = "MYKR6"\n'
                                                '[operations.C]\ndo = 3\nwait_s = 0.5\n')
    out = tmp_path / "out"
    rc, stdout, err = run(["verify", str(cell)], capsys)
    assert rc == 0, stdout + err
    rc, stdout, err = run(["emit", str(cell), "--out", str(out)], capsys)
    assert rc == 0, stdout + err
    assert "PASS" in stdout and "my_kr6" in stdout
    assert "my_kr6 is a user robot" in stdout and "compare with the pendant" in stdout  # its URDF's joint zeros
    assert "jog each axis" in (user_dir / "my_kr6" / "README.md").read_text().lower()
    src = (out / "MYKR6.src").read_text()
    assert "PTP" in src and "$OUT[3]" in src


def test_rounded_right_angles_are_refused_unless_snapped(tmp_path, user_dir, capsys):
    """ROS-Industrial's GP7 writes tool0's rpy as 3.1415926 -1.570796 0 (robots/motoman_gp7/README.md)."""
    src = load_robot("motoman_gp7").urdf_path.read_text()
    exact = 'rpy="3.14159265359 -1.570796326795 0"'
    assert exact in src
    path = tmp_path / "gp7_rosi.urdf"
    path.write_text(src.replace(exact, 'rpy="3.1415926 -1.570796 0"'))
    argv = ["robots", "import", str(path), "--name", "gp7_rosi", "--vendor", "Yaskawa"]
    rc, out, err = run(argv, capsys)
    check_error(rc, out, err, ["not an OPW arm", "tool0", "--snap"])
    assert not user_dir.exists() or not any(user_dir.iterdir())
    rc, out, err = run(argv + ["--snap", "--json"], capsys)
    assert rc == 0, err
    info = json.loads(out)
    assert any("--snap" in n for n in info["notes"])
    spec, ref = load_robot("gp7_rosi"), load_robot("motoman_gp7")
    _same_lengths(spec.opw, ref.opw)
    assert spec.opw.signs == ref.opw.signs and _same_angles(spec.opw.offsets, ref.opw.offsets)
    assert np.allclose(Kinematics(spec).fk_M(np.full(6, 0.3)), Kinematics(ref).fk_M(np.full(6, 0.3)), atol=1e-12)
    assert "--snap" in (user_dir / "gp7_rosi" / "README.md").read_text()


def test_a_third_party_urdf_with_meshes(user_dir, capsys):
    """example-robot-data's Kinova Jaco 2 (j2s6s200: six axes, spherical wrist, DAE meshes, every
    joint with its own rpy) is an OPW arm with a 9.8 mm lateral offset b; the written robot's FK
    equals Pinocchio's on the original URDF."""
    import pinocchio as pin

    from olpsim.robot.spec import example_robot_data_dir

    src = example_robot_data_dir() / "robots" / "kinova_description" / "robots" / "kinova.urdf"
    rc, out, err = run(["robots", "import", str(src), "--name", "jaco2", "--vendor", "ABB", "--json"], capsys)
    assert rc == 0, err
    info = json.loads(out)
    assert info["fit_error_m"] <= 1e-9 and info["fit_error_rad"] <= 1e-9
    assert info["opw"]["b"] == pytest.approx(9.8, abs=1e-6)
    assert sum("convex hull" in n for n in info["notes"]) >= 6  # one cylinder per meshed link
    spec = load_robot("jaco2")
    model = pin.buildModelFromUrdf(str(src))
    data = model.createData()
    fid = model.getFrameId(spec.flange_parent)
    idx = [model.getJointId(n) for n in spec.joint_names]
    kin = Kinematics(spec)
    for q in np.random.default_rng(4).uniform(spec.lower, spec.upper, size=(20, 6)):
        qp = pin.neutral(model)
        for i, qi in zip(idx, q, strict=True):  # continuous joints are (cos, sin) in Pinocchio
            j = model.joints[i]
            qp[j.idx_q:j.idx_q + j.nq] = [math.cos(qi), math.sin(qi)] if j.nq == 2 else [qi]
        pin.framesForwardKinematics(model, data, qp)
        T_src = data.oMf[fid].homogeneous @ spec.T_parent_F
        assert np.allclose(kin.fk_M(q), T_src, atol=1e-9)
        assert np.allclose(opw.fk(spec.opw, q), T_src, atol=1e-9)


def _opw_chain(p: OpwParams) -> im.Chain:
    """The OPW model's own arm as a joint table: canonical frames (z up, axis 2 along y), the
    URDF's zero at the model's theta = -offsets, axes reversed where a sign is -1."""
    pts = [(0, 0, 0), (p.a1, 0, p.c1), (p.a1, 0, p.c1 + p.c2), (p.a1 + p.a2, p.b, p.c1 + p.c2),
           (p.a1 + p.a2, p.b, p.c1 + p.c2 + p.c3), (p.a1 + p.a2, p.b, p.c1 + p.c2 + p.c3)]
    axes = [np.array(a, dtype=float) for a in ([0, 0, 1], [0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 1, 0], [0, 0, 1])]
    joints, prev = [], np.zeros(3)
    for i in range(6):  # every link frame is world-aligned at theta = 0: the origins are translations
        T = sp.pose(None, np.asarray(pts[i], float) - prev) @ im._rot(axes[i], -p.offsets[i])
        joints.append(im.ChainJoint(f"j{i + 1}", f"l{i + 1}", T, axes[i] * p.signs[i], -math.pi, math.pi, 3.0))
        prev = np.asarray(pts[i], float)
    T_last_F = sp.pose(None, [0, 0, p.c4])  # the flange c4 out along axis 6, OPW's frame
    bodies = {n: [] for n in ["base"] + [j.child for j in joints]}
    return im.Chain("base", tuple(joints), T_last_F, "tool0", True, bodies)


_len = st.floats(0.05, 0.8)
_off = st.floats(0.0, 0.2) | st.just(0.0)


@settings(max_examples=40, phases=(Phase.explicit, Phase.reuse, Phase.generate))
@given(a1=_off, a2=st.floats(-0.2, 0.2), b=st.floats(-0.1, 0.1) | st.just(0.0), c1=_len, c2=_len, c3=_len,
       c4=st.floats(0.0, 0.2), offsets=st.lists(st.sampled_from([0.0, 0.5, -1.2, math.pi / 2, math.pi]),
                                                 min_size=6, max_size=6),
       signs=st.lists(st.sampled_from([1, -1]), min_size=6, max_size=6), seed=st.integers(0, 1000))
def test_any_opw_arm_in_any_convention_fits(tmp_path_factory, a1, a2, b, c1, c2, c3, c4, offsets, signs, seed):
    """Property: an arm built from OPW parameters, written with random joint-frame rotations, is
    fitted back to the same FK (and the same c1, c2, c3, c4, |b|; the rest up to the model's twins)."""
    p = OpwParams(a1, a2, b, c1, c2, c3, c4, tuple(offsets), tuple(signs))
    path = write_urdf(tmp_path_factory.mktemp("opw") / "arm.urdf", _opw_chain(p), frames=_random_frames(seed))
    _, fit, (ep, er) = _fit(path)
    assert ep <= 1e-9 and er <= 1e-9
    for k in ("c1", "c2", "c3", "c4"):
        assert getattr(fit.opw, k) == pytest.approx(getattr(p, k), abs=1e-9), k
    assert abs(fit.opw.b) == pytest.approx(abs(p.b), abs=1e-9)
    qs = np.random.default_rng(seed).uniform(-math.pi, math.pi, size=(10, 6))
    assert np.allclose(opw.fk(fit.opw, qs), opw.fk(p, qs), atol=1e-9)
