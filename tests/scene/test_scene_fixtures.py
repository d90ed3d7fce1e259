"""Files olpsim did not write: names, units and placements read from ../shared/fixtures/step."""

from __future__ import annotations

import re
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from olpsim.scene import read_cell
from olpsim.scene.step_reader import read_step

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from _shared import fixtures_dir  # noqa: E402

FIXTURES = fixtures_dir("step")

pytestmark = pytest.mark.skipif(not FIXTURES.is_dir(), reason="shared STEP fixtures not available")


@pytest.fixture(scope="module")
def pe203():
    return read_step(FIXTURES / "as1_pe_203.stp")


@pytest.fixture(scope="module")
def oc214():
    return read_step(FIXTURES / "as1-oc-214.stp")


@pytest.fixture(scope="module")
def roots3():
    return read_step(FIXTURES / "stp_multiple_shp_at_root.stp")


def _raw_point_range(path: Path, scale: float) -> np.ndarray:
    """Min and max of every CARTESIAN_POINT in the file, times ``scale`` (file unit -> m)."""
    pts = []
    for m in re.finditer(r"CARTESIAN_POINT\(\s*'[^']*'\s*,\s*\(([^)]*)\)", path.read_text(errors="replace")):
        v = [float(x) for x in m.group(1).split(",")]
        if len(v) == 3:
            pts.append(v)
    pts = np.array(pts) * scale
    return np.array([pts.min(axis=0), pts.max(axis=0)])


def _bounds(sf) -> np.ndarray:
    v = np.vstack([n.mesh.vertices for n in sf.walk() if n.mesh.n_triangles])
    return np.array([v.min(axis=0), v.max(axis=0)])


def test_inch_file_unit_and_bolt_axis(pe203):
    assert pe203.unit == "inch"
    lines = [(n.path, e) for n in pe203.walk() for e in n.edges if e.kind == "line"]
    want_a, want_b = np.array([381.0, 330.2, 0.0]), np.array([381.0, -685.8, 0.0])
    hits = [p for p, e in lines if np.allclose(e.start * 1000, want_a, atol=1e-6)
            and np.allclose(e.end * 1000, want_b, atol=1e-6)]
    assert hits and all("BOLT" in p for p in hits)
    assert len(pe203.leaves()) == 36


def test_inch_file_nested_placement_composes(pe203):
    nodes = [n for n in pe203.walk() if n.raw_name == "NUT_BOLT_ASSEMBLY"]
    xyz = sorted(tuple(np.round(n.T_U_N[:3, 3] * 1000, 2)) for n in nodes)
    # L_BRACKET_ASSEMBLY at x = 889 mm holds one at (381, 254, 0) in U: 35 in x 10 in from the root
    assert (381.0, 254.0, 0.0) in xyz and len(nodes) == 6


def test_inch_geometry_converted_once(pe203):
    raw = _raw_point_range(FIXTURES / "as1_pe_203.stp", 0.0254)
    b = _bounds(pe203)
    span = np.ptp(b, axis=0)
    assert span.max() > 1.0  # metres: the AS1 plate is about 4.3 m long in this inch file
    assert np.all(span <= np.ptp(raw, axis=0) * 4 + 1e-6)


def test_inch_obstacles_named_by_their_parts():
    cell = read_cell(FIXTURES / "as1_pe_203.stp")
    names = Counter(o.name for o in cell.obstacles)
    assert names["BOLT"] == 6 and names["NUT"] == 8 and names["PLATE"] == 1
    assert not cell.steps and not cell.paths and cell.robot_base is None
    assert len(cell.ignored) == 18 and all(i.instance_path.endswith("]") for i in cell.ignored)  # the datum axes
    # named as the CAD browser shows them: the part holding the curves, not OCCT's invented label
    assert cell.ignored[0].component == "AS1_PE_ASM/PLATE" and cell.ignored[0].curves == 7
    assert not any("=>[" in i.component for i in cell.ignored) and all(i.points == 0 for i in cell.ignored)
    paths = [o.instance_path for o in cell.obstacles]
    assert len(set(paths)) == len(paths) or all("=>[" in p for p in paths)


def test_repeated_leaf_names_keep_full_paths(oc214):
    assert oc214.unit == "mm"
    leaves = oc214.leaves()
    assert len(leaves) == 18
    bolts = [n for n in leaves if n.raw_name == "bolt_1"]
    assert len(bolts) == 6
    parents = {n.raw_names[-2] + "@" + n.raw_names[-3] for n in bolts}
    assert len(parents) == 6
    nut_1 = next(n for n in leaves if n.raw_name == "nut_1")
    np.testing.assert_allclose(nut_1.T_U_N[:3, 3] * 1000, [175.0, 67.5, 70.0], atol=1e-9)
    assert nut_1.path == "as1/rod-assembly_1/nut_1"


def test_metre_file_with_three_roots(roots3):
    assert roots3.unit == "m"
    assert [r.raw_name for r in roots3.roots] == ["Part 3", "Part 2", "Part 1"]
    assert all(not r.children and r.mesh.n_triangles > 0 for r in roots3.roots)
    raw = _raw_point_range(FIXTURES / "stp_multiple_shp_at_root.stp", 1.0)
    b = _bounds(roots3)
    ratio = np.ptp(b, axis=0).max() / np.ptp(raw, axis=0).max()
    assert 0.5 < ratio < 2.0  # metres in, metres out (a mm mix-up is a factor 1000)
    assert np.ptp(b, axis=0).max() < 1.0
