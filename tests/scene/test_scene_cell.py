"""The naming rules applied to cells written with the XCAF writer and read back with OCP."""

from __future__ import annotations

import numpy as np
import pytest

from olpsim import spatial as sp
from olpsim.scene import load_cell
from olpsim.scene import step_writer as sw
from olpsim.scene.naming import clean_name, display_name, role_of

from scene_cells import DOWN, T, tool, write


@pytest.mark.parametrize("raw, clean", [
    ("step_1:1", "step_1"), ("step_1-1", "step_1"), ("step_1 v1:1", "step_1"), ("step_2A v3", "step_2A"),
    ("=>[0:1:1:4]", ""), ("Open CASCADE STEP translator 8.0 1.9", ""), ("nut-bolt-assembly_1", "nut-bolt-assembly_1"),
])
def test_clean_name(raw, clean):
    assert clean_name(raw) == clean


def test_roles():
    r = role_of("Step_12ab", "w")
    assert (r.kind, r.number, r.ops) == ("step", 12, "AB")
    assert role_of("ROBOT_BASE", "w").kind == "robot_base"
    r = role_of("step_2A_1", "w")  # a translator's instance counter
    assert (r.name, r.number, r.ops) == ("step_2A", 2, "A")
    assert role_of("frame_table", "w").kind == "frame"
    assert role_of("stepper_motor", "w").kind == "other"
    assert display_name("=>[0:1:1:3]", "SOLID") == "" and display_name("10", "bracket") == "bracket"


def _cell(tmp_path, toml=None):
    T_sub = T((1000, 0, 0), sp.rot_z(np.pi / 2))
    T_tool = T((0, 0, 60), sp.rot_x(np.pi / 4))

    def build(w):
        # a tool model whose work point is not its origin
        w.add("step_1A:1", tool(w, work_points=((0, 0, -30),)), T((300, 50, 200), DOWN))
        sub = w.assembly("fixture")
        w.add("step_2B v1:1", tool(w, name="tool2"), T_tool, parent=sub)
        w.add("fixture_sub_1", sub, T_sub)
        w.add("step_4", tool(w, work_points=(), name="bare"), T((250, 0, 300), DOWN))
        base = w.assembly("rb")
        w.add("plinth", w.part("plinth", sw.box(100, 100, 50, (-50, -50, -50))), parent=base)
        w.add("robot_base", base, T((10, 20, 30), sp.rot_z(0.3)))
        w.add("frame_table-1", w.part("marker", sw.box(5, 5, 5)), T((400, -100, 0), sp.rot_z(0.5)))
        w.add("risk_zone_a", w.part("rz", sw.box(50, 50, 50)), T((200, 200, 0)))
        w.add("part_cube", w.part("cube", sw.box(40, 40, 40)), T((300, 50, 0)))
        w.add("wall", w.part("wall", sw.box(10, 500, 300)), T((600, -250, 0)))
        # path_3: three loose edges stored out of order, one reversed
        edges = sw.compound(sw.line((100, 100, 0), (0, 100, 0)), sw.line((0, 0, 0), (100, 0, 0)),
                            sw.line((0, 0, 0), (0, 100, 0)), sw.arc((100, 0, 0), (150, 50, 0), (100, 100, 0)))
        w.add("path_3C", w.part("curve", edges), T((0, 0, 100)))
        w.add("orient_mid", tool(w, name="otool"), T((150, 50, 100), DOWN))

    return load_cell(write(tmp_path, build, toml=toml or ""))


@pytest.fixture(scope="module")
def cell(tmp_path_factory):
    toml = '[tool]\nxyz_mm = [0, 0, 100]\nrpy_deg = [0, 0, 90]\n[operations.C]\nkind = "io"\ndo = 4\n'
    return _cell(tmp_path_factory.mktemp("cell"), toml)


def test_steps_numbers_ops_and_flange_pose(cell):
    assert [(s.name, s.number, s.ops) for s in cell.steps] == [("step_1A", 1, "A"), ("step_2B", 2, "B"),
                                                                ("step_4", 4, "")]
    s1 = cell.steps[0]
    # orientation: the component's; position: the work point (0, 0, -30) of the model, i.e. 30 mm above
    np.testing.assert_allclose(s1.T_U_F[:3, :3], DOWN, atol=1e-12)
    np.testing.assert_allclose(s1.T_U_F[:3, 3], [0.3, 0.05, 0.23], atol=1e-12)
    assert s1.has_work_point and not cell.steps[2].has_work_point
    np.testing.assert_allclose(cell.steps[2].T_U_F[:3, 3], [0.25, 0.0, 0.3], atol=1e-12)


def test_nested_placement_composes(cell):
    s2 = cell.steps[1]
    want = T((1000, 0, 0), sp.rot_z(np.pi / 2)) @ T((0, 0, 60), sp.rot_x(np.pi / 4))
    want[:3, 3] /= 1000.0
    np.testing.assert_allclose(s2.T_U_F, want, atol=1e-12)
    assert s2.instance_path == "cell/fixture_sub_1/step_2B v1:1"


def test_target_is_flange_times_tcp(cell):
    T_F_T = cell.config.tool.T_F_T
    np.testing.assert_allclose(T_F_T[:3, 3], [0, 0, 0.1])
    for s in cell.steps:
        np.testing.assert_allclose(s.T_U_T, s.T_U_F @ T_F_T, atol=1e-15)
    assert not s.T_U_T.flags.writeable


def test_tool_geometry_in_the_flange_frame(cell):
    b = cell.steps[0].tool.bounds()
    # cylinder r 10 from model z 0..50, work point at model z -30: in F it spans z 30..80
    np.testing.assert_allclose(b, [[-0.01, -0.01, 0.03], [0.01, 0.01, 0.08]], atol=2e-4)
    assert cell.tool is cell.steps[0].tool


def test_frames_base_zones_parts_obstacles(cell):
    assert [f.name for f in cell.frames] == ["frame_table"]
    np.testing.assert_allclose(cell.frames[0].T_U_B[:3, :3], sp.rot_z(0.5), atol=1e-12)
    assert cell.frame is cell.frames[0]
    np.testing.assert_allclose(cell.T_U_M[:3, 3], [0.01, 0.02, 0.03])
    assert [b.name for b in cell.robot_base.pedestal] == ["plinth"]
    assert [b.name for b in cell.risk_zones] == ["risk_zone_a"]
    assert [b.name for b in cell.parts] == ["part_cube"]
    # tool models, frames, the pedestal, zones and parts are never obstacles
    assert [b.name for b in cell.obstacles] == ["wall"]
    assert cell.obstacles[0].mesh.n_triangles == 12


def test_path_chained_in_order(cell):
    (p,) = cell.paths
    assert (p.name, p.number, p.ops, p.closed) == ("path_3C", 3, "C", True)
    kinds = [s.kind for s in p.segments]
    assert sorted(kinds) == ["arc", "line", "line", "line"]
    np.testing.assert_allclose(p.start, [0.1, 0.1, 0.1], atol=1e-12)  # the first stored edge's direction
    np.testing.assert_allclose(p.segments[0].end, [0.0, 0.1, 0.1], atol=1e-12)
    for a, b in zip(p.segments, p.segments[1:] + p.segments[:1], strict=True):
        np.testing.assert_allclose(a.end, b.start, atol=1e-9)
    assert p.length == pytest.approx(0.3 + np.pi * 0.05, abs=1e-9)
    arc = next(s for s in p.segments if s.kind == "arc")
    assert arc.arc.radius == pytest.approx(0.05) and arc.arc.angle == pytest.approx(np.pi)
    np.testing.assert_allclose(arc.arc.mid, [0.15, 0.05, 0.1], atol=1e-9)
    # points within the chord tolerance of the circle
    r = np.linalg.norm(arc.points - arc.arc.center, axis=1)
    np.testing.assert_allclose(r, 0.05, atol=1e-12)


def test_orient_attached_with_arc_length(cell):
    (p,) = cell.paths
    (o,) = p.orients
    assert o.name == "orient_mid" and o.distance < 1e-9
    # three 100 mm lines, then a quarter of the half circle of radius 50 mm
    assert o.s == pytest.approx(0.3 + np.pi * 0.025, abs=1e-9)
    rev = p.reversed()
    assert rev.orients[0].s == pytest.approx(p.length - o.s)
    np.testing.assert_allclose(rev.start, p.end)


def test_metre_file_gives_the_same_cell(tmp_path):
    def build(w):
        w.add("step_1", tool(w), T((300, 0, 200), DOWN))
        w.add("wall", w.part("wall", sw.box(10, 500, 300)), T((600, -250, 0)))

    mm = load_cell(write(tmp_path, build, "mm.step", unit="MM"))
    m = load_cell(write(tmp_path, build, "m.step", unit="M"))
    assert m.unit == "m" and mm.unit == "mm"  # one spelling (docs/cad-step.md §3)
    np.testing.assert_allclose(m.steps[0].T_U_F, mm.steps[0].T_U_F, atol=1e-9)
    np.testing.assert_allclose(m.obstacles[0].mesh.bounds(), mm.obstacles[0].mesh.bounds(), atol=1e-9)


def test_tessellation_deviation_is_bounded(tmp_path):
    def build(w):
        w.add("drum", w.part("drum", sw.cylinder(200, 100)))

    for dev_mm in (0.5, 0.05):
        cell = load_cell(write(tmp_path, build, toml=f"[mesh]\ndeviation_mm = {dev_mm}\n"))
        mesh = cell.obstacles[0].mesh
        v = mesh.vertices[mesh.faces]  # (M, 3, 3)
        mids = np.concatenate([(v[:, 0] + v[:, 1]) / 2, (v[:, 1] + v[:, 2]) / 2, (v[:, 2] + v[:, 0]) / 2])
        r = np.linalg.norm(mids[:, :2], axis=1)
        on_side = (mids[:, 2] > 1e-6) & (mids[:, 2] < 0.1 - 1e-6)
        assert np.all(0.2 - r[on_side] <= dev_mm / 1000.0 * 1.01)
        assert np.all(np.abs(np.linalg.norm(mesh.vertices[:, :2], axis=1)[mesh.vertices[:, 2] > 1e-6] - 0.2) < 1e-9)


def test_spline_parameters_are_exact(tmp_path):
    from scipy.interpolate import BSpline

    pts = [(0, 0, 0), (50, 40, 0), (100, 0, 20), (150, -30, 0)]
    cell = load_cell(write(tmp_path, lambda w: w.add("path_1", w.part("c", sw.compound(sw.spline(pts))))))
    (seg,) = cell.paths[0].segments
    assert seg.kind == "spline" and not seg.spline.rational
    sp_ = seg.spline
    curve = BSpline(sp_.knots, sp_.poles, sp_.degree)
    np.testing.assert_allclose(curve(sp_.u_start), seg.start, atol=1e-12)
    np.testing.assert_allclose(curve(sp_.u_end), seg.end, atol=1e-12)
    d = [np.min(np.linalg.norm(curve(np.linspace(sp_.u_start, sp_.u_end, 4001)) - np.array(p) / 1000, axis=1))
         for p in pts]
    assert max(d) < 1e-4


def _arrays(obj, seen=None):
    """Every numpy array reachable from a frozen scene value."""
    import dataclasses

    seen = seen if seen is not None else set()
    if id(obj) in seen:
        return
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        yield obj
    elif dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            yield from _arrays(getattr(obj, f.name), seen)
    elif isinstance(obj, (tuple, list)):
        for x in obj:
            yield from _arrays(x, seen)


def test_cell_is_frozen_and_read_only(cell):
    import dataclasses

    arrays = list(_arrays(cell))
    assert len(arrays) > 30
    assert all(not a.flags.writeable for a in arrays)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cell.steps = ()


def test_work_point_as_a_bare_vertex_component(tmp_path):
    """A lone vertex loses its name when OCCT writes it; inside a tool model it is still the work point."""
    def build(w):
        asm = w.assembly("tool_asm")
        w.add("body", w.part("body", sw.cylinder(10, 50)), parent=asm)
        w.add("wp", w.part("wp", sw.vertex((0, 0, -20))), parent=asm)
        w.add("step_5", asm, T((300, 0, 200), DOWN))

    path = write(tmp_path, build)
    assert "Open CASCADE STEP translator" in path.read_text()  # the vertex's name is gone
    (s,) = load_cell(path).steps
    assert s.has_work_point
    np.testing.assert_allclose(s.T_U_F[:3, 3], [0.3, 0.0, 0.22], atol=1e-12)
