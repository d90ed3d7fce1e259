"""Configuration data: the vendor encodings (olpsim.conventions) and the branch geometry
(olpsim.ik.config) against an independent computation on the Pinocchio model, on
thousands of random configurations; the OPW slot mapping as a cross-check."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from olpsim import conventions as cv
from olpsim.codegen import CodegenError, post_for
from olpsim.codegen.inform.dialects import DIALECTS, dialect
from olpsim.ik import arm_sides, elbow_boundary_q3, fk, solve, solve_opw_batch_M
from olpsim.robot import load_robot
from olpsim.robot.pin_model import Kinematics

from _robots import OPW, OPW_INFORM, OPW_RAPID

D = np.radians


# --- pure encodings -------------------------------------------------------------------

@pytest.mark.parametrize("deg, cf", [(0, 0), (45, 0), (89.999, 0), (90, 1), (179.9, 1), (180, 2), (359, 3),
                                     (-0.001, -1), (-90, -1), (-90.001, -2), (-180, -2), (-400, -5), (400, 4)])
def test_abb_quadrant_is_floor_of_angle_over_90(deg, cf):
    assert cv.abb_quadrant(D(deg)) == cf
    lo, hi = cv.abb_quadrant_range(cf)
    assert lo <= D(deg) < hi + 1e-15


def test_abb_cfx_round_trip_and_table():
    # the ABB table: 0 front/front/+, 1 front/front/-, ..., 7 behind/behind/-
    table = {0: (0, 0, 0), 1: (0, 0, 1), 2: (0, 1, 0), 3: (0, 1, 1), 4: (1, 0, 0), 5: (1, 0, 1),
             6: (1, 1, 0), 7: (1, 1, 1)}
    for cfx, bits in table.items():
        assert cv.abb_cfx(*bits) == cfx
        assert cv.abb_cfx_bits(cfx) == tuple(map(bool, bits))
    with pytest.raises(ValueError):
        cv.abb_cfx_bits(8)


def test_abb_confdata_uses_axes_1_4_6_and_axis_5_sign():
    q = D([100, 10, -50, 200, -20, -300])  # axis 3 in quadrant -1, axis 4 in 2: catches cf4 = axis 3
    assert cv.abb_confdata(q, True, False) == (1, 2, -4, 5)
    assert cv.abb_confdata(D([0, 0, 0, 0, 30, 0]), False, False) == (0, 0, 0, 0)


@pytest.mark.parametrize("r, flip", [(0, 0), (90, 0), (90.001, 1), (-89.999, 0), (-90, 1), (180, 1), (270, 1),
                                     (270.001, 0), (360, 0), (-270, 0), (-270.001, 0), (-269.999, 1), (-360, 0),
                                     (-180, 1), (-100, 1), (300, 0), (-300, 0)])
def test_motoman_flip_follows_the_nx100_r_axis_table(r, flip):
    # Flip (0): -90 < R <= 90, 270 < R <= 360, -360 < R <= -270; No flip (1): 90 < R <= 270, -270 < R <= -90
    # (-360 itself is outside the table's (-360, -270]; by periodicity it is R = 0: Flip)
    assert cv.motoman_flip(D(r)) == flip


def test_motoman_rconf_field_order_and_counts():
    q = D([190, 10, 20, 200, -30, 185])
    f = cv.motoman_rconf(q, rear=True, lower_arm=False, fields=DIALECTS["NX100"].rconf_fields)
    # l flip (R = 200: No flip = 1), m upper(0), n rear(1), o R>=180, p T>=180, q S>=180
    assert f == (1, 0, 1, 1, 1, 1)
    f = cv.motoman_rconf(D([0, 0, 0, 10, 30, -200]), rear=False, lower_arm=True,
                         fields=DIALECTS["DX100"].rconf_fields)
    assert f[:6] == (0, 1, 0, 0, 0, 0) and len(f) == 24 and set(f[6:]) == {0}
    assert len(cv.motoman_rconf(q, True, False, DIALECTS["YRC1000"].rconf_fields)) == 24
    assert DIALECTS["NX100"].rconf_fields == 6
    assert cv.motoman_rconf(q, True, False) == (1, 0, 1, 1, 1, 1)  # by default the six fields l..q
    with pytest.raises(CodegenError, match="dialect"):
        dialect("XRC")
    with pytest.raises(ValueError, match="6 fields or more"):
        cv.motoman_rconf(q, True, False, 5)
    with pytest.raises(ValueError, match="6 fields or more"):
        cv.motoman_rconf(q, True, False, "DX100")


def test_motoman_rconf_is_not_robodk_order():
    # RoboDK writes REAR, LOWER, FLIP first: a front, upper-arm, R = 180 (No flip) pose differs
    f = cv.motoman_rconf(D([0, 0, 0, 180, 30, 0]), rear=False, lower_arm=False,
                         fields=DIALECTS["NX100"].rconf_fields)
    assert f[0] == 1 and f[2] == 0


def test_motoman_rconf_parse_round_trip():
    for bits in range(64):
        rear, lower = bool(bits & 1), bool(bits & 2)
        q = D([200 if bits & 4 else 0, 0, 0, 200 if bits & 8 else 0, 10, 200 if bits & 16 else 0])
        f = cv.motoman_rconf(q, rear, lower, DIALECTS["DX200"].rconf_fields)
        d = cv.parse_motoman_rconf(f)
        assert (d["rear"], d["lower_arm"]) == (rear, lower)
        assert (d["s_ge_180"], d["r_ge_180"], d["t_ge_180"]) == (bool(bits & 4), bool(bits & 8), bool(bits & 16))
        assert d["flip"] == (cv.motoman_flip(q[3]) == 0)
    with pytest.raises(ValueError):
        cv.parse_motoman_rconf([0, 0, 0, 0, 0, 0, 1])


# --- geometry against Pinocchio -------------------------------------------------------

def pin_sides(kin, q):
    """The definitions, evaluated on the URDF model's joint frames (independent of OPW)."""
    model, data = kin.model, kin.data
    pin.forwardKinematics(model, data, q)
    x1 = data.oMi[1].rotation[:, 0]
    y1 = data.oMi[1].rotation[:, 1]
    P2, P3, C = (data.oMi[i].translation for i in (2, 3, 5))  # joint-5 origin = wrist centre
    u = (P3 - P2) / np.linalg.norm(P3 - P2)
    n = np.cross(y1, u)
    return float(C @ x1), float((C - P2) @ n)


def _reaches_behind_the_lower_arm(spec) -> bool:
    """Whether axis 3's range crosses the stretched-arm boundary (the IRB 2400's -60..65 deg does not)."""
    b = elbow_boundary_q3(spec.opw)
    return bool(spec.lower[2] < b if spec.opw.signs[2] > 0 else spec.upper[2] > b)


@pytest.mark.parametrize("name", OPW)
def test_branch_bits_match_the_geometric_definitions_on_random_configurations(name):
    spec = load_robot(name)
    kin = Kinematics(spec)
    q = np.random.default_rng(11).uniform(spec.lower, spec.upper, size=(2500, 6))
    s = arm_sides(spec.opw, q)
    along, across = np.array([pin_sides(kin, qi) for qi in q]).T
    assert np.abs(s.along_x1 - along).max() < 1e-12
    assert np.abs(s.across_lower_arm - across).max() < 1e-12
    assert np.array_equal(s.rear, along < 0) and np.array_equal(s.elbow_down, across < 0)
    assert np.array_equal(s.axis5_negative, q[:, 4] < 0)
    assert s.rear.any() and (~s.elbow_down).any()
    # the IRB 2400's axis 3 (-60..65 deg) never reaches its boundary (-79.86 deg)
    assert s.elbow_down.any() == _reaches_behind_the_lower_arm(spec)


def test_irb120_lower_arm_boundary_depends_on_a2():
    spec = load_robot("abb_irb120")
    assert np.degrees(elbow_boundary_q3(spec.opw)) == pytest.approx(-90 + np.degrees(np.arctan2(0.070, 0.302)))
    assert np.degrees(elbow_boundary_q3(spec.opw)) == pytest.approx(-76.95, abs=0.005)
    kin = Kinematics(spec)
    q = np.random.default_rng(12).uniform(spec.lower, spec.upper, size=(5000, 6))
    s = arm_sides(spec.opw, q)
    truth = np.array([pin_sides(kin, qi)[1] < 0 for qi in q])
    assert np.array_equal(s.elbow_down, truth)
    cead = q[:, 2] + np.pi / 2 < 0  # a fixed -90 deg boundary, as in CEAD's code
    assert (cead != truth).sum() > 100  # about 7 % of in-limit configurations differ
    q = D([0, 0, -80, 0, 30, 0])  # between -90 and -76.95: behind the lower arm
    assert bool(arm_sides(spec.opw, q).elbow_down)
    assert bool(arm_sides(spec.opw, D([0, 0, -75, 0, 30, 0])).elbow_down) is False


@pytest.mark.parametrize("name", OPW_RAPID)
def test_abb_cfx_matches_opw_slot_mapping(name):
    """docs/kinematics.md §2.1: cfx = 4*shoulder + 2*elbow + wrist_flip on the ABB sign set."""
    spec = load_robot(name)
    q = np.random.default_rng(13).uniform(spec.lower, spec.upper, size=(3000, 6))
    b = solve_opw_batch_M(spec, fk(spec.opw, q))
    cfx = 4 * b.rear + 2 * b.elbow_down + b.axis5_negative
    slot = b.slot
    assert np.array_equal(cfx, 4 * ((slot >> 1) & 1) + 2 * (slot & 1) + (slot >> 2))
    assert len(np.unique(cfx)) == (8 if _reaches_behind_the_lower_arm(spec) else 4)  # IRB 2400: 4


@pytest.mark.parametrize("name", OPW_INFORM)
def test_motoman_bits_match_opw_slots_with_the_axis5_sign_flip(name):
    spec = load_robot(name)
    q = np.random.default_rng(14).uniform(spec.lower, spec.upper, size=(3000, 6))
    b = solve_opw_batch_M(spec, fk(spec.opw, q))
    assert np.array_equal(b.rear, (b.slot >> 1) & 1 == 1)
    assert np.array_equal(b.elbow_down, b.slot & 1 == 1)
    assert np.array_equal(b.axis5_negative, (b.slot >> 2) == 0)  # robot B = -theta5


def test_configuration_data_per_language():
    """Each language's post encodes the branch bits (what emit writes and ``olpsim ik`` prints); its
    config_of (what its reader hands on, and verify's loop check) agrees on the meaningful fields."""
    spec = load_robot("abb_irb120")
    kin = Kinematics(spec)
    post = post_for(spec.language)
    q = D([10, 20, -30, 40, 50, 60])
    sol = next(s for s in solve(spec, kin.fk(q)) if np.abs(s.joints - q).max() < 1e-9)
    assert post.configuration(spec, sol.joints, sol.branch) == {"confdata": [0, 0, 0, 0]}
    assert post.config_of(spec, sol.joints, sol.branch) == (0, 0, 0, 0)
    q = D([-100, 20, -85, -100, -50, 200])
    sol = next(s for s in solve(spec, kin.fk(q)) if np.abs(s.joints - q).max() < 1e-9)
    assert post.configuration(spec, sol.joints, sol.branch) == {"confdata": [-2, -2, 2, 3]}
    assert post.config_of(spec, sol.joints, sol.branch) == (-2, -2, 2, 3)
    assert post.configuration(spec, sol.joints, None) == {}
    for name in OPW_INFORM:
        spec = load_robot(name)
        kin = Kinematics(spec)
        post = post_for(spec.language)
        q = D([10, 20, -30, 40, 50, 200])
        sol = next(s for s in solve(spec, kin.fk(q)) if np.abs(s.joints - q).max() < 1e-9)
        rc = post.configuration(spec, sol.joints, sol.branch)["rconf"]
        assert len(rc) == dialect(spec.dialect).rconf_fields
        assert tuple(rc[:6]) == (0, 0, 0, 0, 1, 0) == post.config_of(spec, sol.joints, sol.branch)


def test_margins_are_the_geometric_distances():
    spec = load_robot("abb_irb120")
    q = D([10, 20, -60, 40, 7, 50])
    s = arm_sides(spec.opw, q)
    assert np.degrees(s.wrist) == pytest.approx(7)
    assert np.degrees(s.elbow) == pytest.approx(-60 - np.degrees(elbow_boundary_q3(spec.opw)))
    kin = Kinematics(spec)
    pin.forwardKinematics(kin.model, kin.data, q)
    wc = kin.data.oMi[5].translation  # wrist centre from the URDF
    assert float(s.shoulder) == pytest.approx(np.hypot(wc[0], wc[1]), abs=1e-12)
