"""``olpsim robots import``: an OPW robot folder from any URDF (docs/robots_import.md).

The URDF is read with yourdfpy; the chain is the six revolute joints from the root link to the
flange (``tool0`` if the URDF has one, else the end of the longest chain), fixed joints folded
into the next joint's origin. The OPW parameters are fitted from the joint frames at zero joints,
whatever ``origin rpy`` and axis signs the URDF uses: every condition of the OPW model (axis 1
the base z axis, axes 2 and 3 parallel and perpendicular to it, axis 4 perpendicular to them, a
spherical wrist, the flange on axis 6) is checked and a failing one is named
(:class:`NotOpw`). The fit is then checked by forward kinematics against the URDF itself on
random configurations (:data:`FIT_TOL_M`, :data:`FIT_TOL_RAD`).

The folder written is like the built-in ones: ``robot.toml`` (joint table, limits and speeds from
the URDF, OPW parameters, collision primitives) and the ``robot.urdf`` generated from it
(:mod:`.urdfgen`), and a README naming the source.
"""

from __future__ import annotations

import hashlib
import math
import re
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import spatial as sp
from ..errors import InputError
from .opw import OpwParams

#: A condition of the OPW model holds when it holds to these (rad, m) ...
COND_TOL_RAD = 1e-7
COND_TOL_M = 1e-7
#: ... and the fitted model must reproduce the URDF's flange to these on random configurations.
FIT_TOL_M = 1e-9
FIT_TOL_RAD = 1e-9
FIT_SAMPLES = 200

#: Per vendor: (controller, dialect, language) when the command line does not say.
VENDOR_DEFAULTS = {
    "ABB": ("IRC5", "IRC5", "rapid"),
    "Yaskawa": ("YRC1000", "YRC1000", "inform"),
    "KUKA": ("KR C4", "KR C4", "krl"),
    "Fanuc": ("R-30iB", "R-30iB", "ls"),
}
#: The J2/J3 linkage factor a Fanuc URDF in the ROS convention gets: the ROS-Industrial Fanuc driver's
#: ``J23_factor`` (``fanuc_driver`` ``linkage_transform``; 1 in its support packages' launch files),
#: docs/fanuc-ls.md §2 and docs/robots_import.md.
ROS_J23_FACTOR = 1.0
_VENDOR_ALIASES = {"abb": "ABB", "yaskawa": "Yaskawa", "motoman": "Yaskawa", "kuka": "KUKA", "fanuc": "Fanuc"}
_NAME = re.compile(r"[a-z][a-z0-9_]{0,63}")
#: URDF link and joint names the written robot.toml and robot.urdf can carry as they are.
_URDF_NAME = re.compile(r"[A-Za-z0-9_.:/+-]{1,128}")


class NotOpw(InputError):
    """The URDF's arm is not an OPW arm (or not a 6R chain); the message names the condition."""


@dataclass(frozen=True)
class ChainJoint:
    name: str
    child: str
    T_origin: np.ndarray  # parent body -> joint frame (fixed joints before it folded in)
    axis: np.ndarray  # unit, in the joint frame
    lower: float  # rad
    upper: float
    velocity: float  # rad/s


@dataclass(frozen=True)
class Chain:
    root: str
    joints: tuple[ChainJoint, ...]
    T_last_F: np.ndarray  # last revolute child -> flange
    flange_link: str  # the URDF link the flange is (tool0 or the chain's end)
    has_tool0: bool
    #: per body (root, then each joint's child): [(T_body_link, link object)] rigidly attached links
    bodies: dict


def _rot(axis: np.ndarray, q: float) -> np.ndarray:
    k = np.asarray(axis, dtype=float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + math.sin(q) * K + (1 - math.cos(q)) * (K @ K)
    return T


def chain_fk(chain: Chain, q) -> np.ndarray:
    """Flange pose in the root link frame (our own FK over the folded joint table)."""
    T = np.eye(4)
    for j, qi in zip(chain.joints, q, strict=True):
        T = T @ j.T_origin @ _rot(j.axis, float(qi))
    return T @ chain.T_last_F


def _origin(j) -> np.ndarray:
    return np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)


def load_urdf(path: Path):
    import yourdfpy

    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
    except Exception as e:  # yourdfpy raises many kinds on a broken file
        raise InputError(f"{path}: not a readable URDF ({type(e).__name__}: {e})") from None


def read_chain(urdf, where: str, flange: str | None = None) -> Chain:
    """The six revolute joints from the root to the flange, fixed joints folded in.

    The flange is ``flange`` if given, else ``tool0``, else the link that joint 6 moves (of the
    deepest leaf with six revolute joints above it), else the end of the leaf with the most moving
    joints above it (the error then says how many)."""
    robot = urdf.robot
    by_child = {j.child: j for j in robot.joints}
    links = {lk.name: lk for lk in robot.links}
    roots = [n for n in links if n not in by_child]
    if len(roots) != 1:
        raise InputError(f"{where}: the URDF must have one root link, it has {len(roots)} ({', '.join(roots)})")
    root = roots[0]

    def path_to(link: str) -> list:
        out = []
        while link in by_child:
            j = by_child[link]
            out.append(j)
            link = j.parent
        return out[::-1]

    def moving(js) -> list:
        return [j for j in js if j.type != "fixed"]

    if flange is not None:
        if flange not in links:
            raise InputError(f"{where}: the URDF has no link {flange!r} (--flange)")
        has_tool0 = True  # a named flange frame is taken as it is, like tool0
    elif "tool0" in links:
        flange, has_tool0 = "tool0", True
    else:
        leaves = sorted(n for n in links if not any(j.parent == n for j in robot.joints))
        arm = [n for n in leaves if len(moving(path_to(n))) == 6
               and all(j.type in ("revolute", "continuous") for j in moving(path_to(n)))]
        if arm:  # the flange is the link axis 6 turns (fingers and markers hang off it through fixed joints)
            flange = moving(path_to(max(arm, key=lambda n: len(path_to(n)))))[-1].child
        else:
            flange = max(leaves, key=lambda n: (len(moving(path_to(n))), len(path_to(n))))
        has_tool0 = False
    js = path_to(flange)
    for j in js:
        if j.type not in ("fixed", "revolute", "continuous"):
            raise NotOpw(f"{where}: joint {j.name!r} is {j.type}: an OPW arm has six revolute joints")
        if j.mimic is not None:
            raise NotOpw(f"{where}: joint {j.name!r} mimics another: an OPW arm has six independent joints")
    for n in [root] + [j.child for j in js] + [j.name for j in js]:
        if not _URDF_NAME.fullmatch(n):
            raise InputError(f"{where}: link or joint name {n!r}: olpsim takes letters, digits and _ . : / + - only")
    rev = moving(js)
    if len(rev) != 6:
        raise NotOpw(f"{where}: {len(rev)} revolute joints from {root!r} to {flange!r}, an OPW arm has 6")
    joints, T_acc = [], np.eye(4)
    for j in js:
        if j.type == "fixed":
            T_acc = T_acc @ _origin(j)
            continue
        axis = np.asarray(j.axis if j.axis is not None else [1.0, 0.0, 0.0], dtype=float)
        n = float(np.linalg.norm(axis))
        if not n > 0:
            raise InputError(f"{where}: joint {j.name!r} has a zero axis")
        lim = j.limit
        if j.type == "continuous":
            lo, hi = -2 * math.pi, 2 * math.pi
        elif lim is None or lim.lower is None or lim.upper is None or not lim.lower < lim.upper:
            raise InputError(f"{where}: joint {j.name!r} has no joint range (<limit lower upper>)")
        else:
            lo, hi = float(lim.lower), float(lim.upper)
        vel = float(lim.velocity) if lim is not None and lim.velocity else 0.0
        if not vel > 0:
            raise InputError(f"{where}: joint {j.name!r} has no speed (<limit velocity>): olpsim needs the "
                             f"maximum joint speed to time and verify the moves")
        joints.append(ChainJoint(j.name, j.child, T_acc @ _origin(j), axis / n, lo, hi, vel))
        T_acc = np.eye(4)
    # every link rigidly attached (through fixed joints, in any branch) to a body of the chain
    body_of = {root: root} | {cj.child: cj.child for cj in joints}
    bodies: dict = {b: [] for b in body_of}

    def attach(link: str, body: str, T: np.ndarray) -> None:
        bodies[body].append((T, links[link]))
        for k in robot.joints:
            if k.parent == link and k.type == "fixed" and k.child not in body_of:
                attach(k.child, body, T @ _origin(k))

    for b in list(body_of):
        attach(b, b, np.eye(4))
    return Chain(root, tuple(joints), T_acc, flange, has_tool0, bodies)


# --- the fit ---------------------------------------------------------------------------------


def _wrap(a: float) -> float:
    a = math.remainder(a, 2 * math.pi)
    if a <= -math.pi + 1e-12:
        a = math.pi
    return 0.0 if abs(a) < 1e-12 else a


def _line_distance(p1, u1, p2, u2) -> float:
    n = np.cross(u1, u2)
    if np.linalg.norm(n) < 1e-12:
        d = p2 - p1
        return float(np.linalg.norm(d - (d @ u1) * u1))
    return float(abs((p2 - p1) @ n) / np.linalg.norm(n))


def _closest_point(p1, u1, p2, u2) -> np.ndarray:
    """The midpoint of the common perpendicular of two non-parallel lines."""
    w = p1 - p2
    a, b, c, d, e = u1 @ u1, u1 @ u2, u2 @ u2, u1 @ w, u2 @ w
    den = a * c - b * b
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return (p1 + s * u1 + p2 + t * u2) / 2.0


def _deg(a: float) -> str:
    return f"{math.degrees(a):.4g} deg"


@dataclass(frozen=True)
class Fit:
    opw: OpwParams
    T_last_F: np.ndarray  # the flange (tool0's, or the one chosen on axis 6)
    wrist_centre: np.ndarray  # at zero joints, in the root frame
    #: the arm's direction at zero joints is determined (a1 or the wrist centre off axis 1); when not
    #: (the arm on axis 1), theta1's zero follows the sign of axis 2 alone and says nothing of {R}
    arm_x_known: bool = True


def fit_opw(chain: Chain, where: str) -> Fit:
    """OPW parameters of the chain, or :class:`NotOpw` naming the first condition that fails."""
    T = np.eye(4)
    P, U = [], []
    for j in chain.joints:
        T = T @ j.T_origin
        P.append(T[:3, 3].copy())
        U.append(T[:3, :3] @ j.axis)
    T_F0 = T @ chain.T_last_F
    z = np.array([0.0, 0.0, 1.0])
    ang = lambda a, b: math.acos(min(1.0, abs(float(a @ b))))  # noqa: E731  angle between lines
    perp = lambda a, b: abs(math.pi / 2 - ang(a, b))  # noqa: E731

    def need(ok: bool, msg: str) -> None:
        if not ok:
            raise NotOpw(f"{where}: not an OPW arm: {msg}")

    need(ang(U[0], z) <= COND_TOL_RAD, f"axis 1 is not the base frame's z axis ({_deg(ang(U[0], z))} off)")
    need(math.hypot(P[0][0], P[0][1]) <= COND_TOL_M,
         f"axis 1 does not pass through the base frame origin ({math.hypot(P[0][0], P[0][1]) * 1000:.4g} mm off)")
    need(perp(U[0], U[1]) <= COND_TOL_RAD, f"axes 1 and 2 are not perpendicular ({_deg(ang(U[0], U[1]))})")
    need(ang(U[1], U[2]) <= COND_TOL_RAD,
         f"axes 2 and 3 are not parallel ({_deg(ang(U[1], U[2]))}): not an ortho-parallel arm")
    need(ang(U[2], U[3]) > COND_TOL_RAD,
         "axis 4 is parallel to axes 2 and 3, not perpendicular to them: an offset wrist (as on a UR arm)")
    need(perp(U[2], U[3]) <= COND_TOL_RAD,
         f"axis 4 is not perpendicular to axes 2 and 3 ({_deg(ang(U[2], U[3]))} between them)")
    need(perp(U[3], U[4]) <= COND_TOL_RAD,
         f"axes 4 and 5 are not perpendicular ({_deg(ang(U[3], U[4]))}): not a spherical wrist")
    need(perp(U[4], U[5]) <= COND_TOL_RAD,
         f"axes 5 and 6 are not perpendicular ({_deg(ang(U[4], U[5]))}): not a spherical wrist")
    d45 = _line_distance(P[3], U[3], P[4], U[4])
    need(d45 <= COND_TOL_M,
         f"axes 4 and 5 do not meet ({d45 * 1000:.4g} mm apart): an offset wrist, not a spherical one")
    C = _closest_point(P[3], U[3], P[4], U[4])
    d6 = float(np.linalg.norm(np.cross(C - P[5], U[5])))
    need(d6 <= COND_TOL_M,
         f"axis 6 misses the wrist centre by {d6 * 1000:.4g} mm: an offset wrist, not a spherical one")
    pF = T_F0[:3, 3]
    dF = float(np.linalg.norm(np.cross(pF - C, U[5])))
    need(dF <= COND_TOL_M, f"the flange {chain.flange_link!r} is {dF * 1000:.4g} mm off axis 6")
    if chain.has_tool0:
        zF = T_F0[:3, 2]
        need(ang(zF, U[5]) <= COND_TOL_RAD, f"tool0's z axis is not along axis 6 ({_deg(ang(zF, U[5]))} off)")
    else:  # no tool0: the flange z points out of the wrist along axis 6
        out = pF - C
        zF = U[5] if np.linalg.norm(out) < COND_TOL_M or out @ U[5] > 0 else -U[5]

    # the arm plane at zero joints: x forward (towards the wrist), y along axis 2, z up
    s1 = 1 if U[0] @ z > 0 else -1
    ex = np.cross(U[1], z)
    ex /= np.linalg.norm(ex)
    h = C.copy()
    h[2] = 0.0
    arm_x_known = abs(h @ ex) > COND_TOL_M or abs(P[1] @ ex) > COND_TOL_M
    if abs(h @ ex) > COND_TOL_M:
        ex = ex if h @ ex > 0 else -ex
    elif abs(P[1] @ ex) > COND_TOL_M:
        ex = ex if P[1] @ ex > 0 else -ex
    ey = np.cross(z, ex)
    t1 = math.atan2(ex[1], ex[0])
    X = lambda v: float(v @ ex)  # noqa: E731
    Z = lambda v: float(v @ z)  # noqa: E731
    a1, c1 = X(P[1]), Z(P[1])
    d23 = P[2] - P[1]
    c2 = math.hypot(X(d23), Z(d23))
    need(c2 > COND_TOL_M, "axes 2 and 3 coincide")
    t2 = math.atan2(X(d23), Z(d23))
    s2 = 1 if U[1] @ ey > 0 else -1
    s3 = 1 if U[2] @ ey > 0 else -1
    w = C - P[2]
    f = U[3] if U[3] @ w >= 0 else -U[3]
    t23 = math.atan2(X(f), Z(f))
    c3 = X(w) * X(f) + Z(w) * Z(f)
    a2 = X(w) * math.cos(t23) - Z(w) * math.sin(t23)
    b = float(C @ ey)
    s4 = 1 if U[3] @ f > 0 else -1
    R_arm = np.column_stack([ex, ey, z])
    Rc = R_arm @ sp.rot_y(t23)
    v = U[4]
    t4 = math.atan2(-(v @ Rc[:, 0]), v @ Rc[:, 1])
    s5 = 1
    if abs(t4) > math.pi / 2 + 1e-9:
        s5, t4 = -1, _wrap(t4 + math.pi)
    R4 = Rc @ sp.rot_z(t4)
    t5 = math.atan2(zF @ R4[:, 0], zF @ R4[:, 2])
    s6 = 1 if U[5] @ zF > 0 else -1
    R5 = R4 @ sp.rot_y(t5)
    c4 = float((pF - C) @ zF)
    if chain.has_tool0:
        M = R5.T @ T_F0[:3, :3]
        t6 = math.atan2(M[1, 0], M[0, 0])
        T_last_F = chain.T_last_F
    else:  # the flange frame is OPW's own at the chain's end, x where OPW puts it at joint 6 = 0
        t6 = 0.0
        T_last = T_F0 @ sp.inv(chain.T_last_F)
        T_last_F = sp.inv(T_last) @ sp.pose(R5, pF)
    thetas0 = (t1, t2, t23 - t2, t4, t5, t6)
    opw = OpwParams(a1=a1, a2=a2, b=b, c1=c1, c2=c2, c3=c3, c4=c4,
                    offsets=tuple(_wrap(-t) for t in thetas0), signs=(s1, s2, s3, s4, s5, s6))
    return Fit(opw, T_last_F, C, arm_x_known)


def _worst(fk_ref, chain: Chain, fit: Fit, opw_fk, seed: int = 20261216) -> tuple[float, float]:
    """Worst (position m, angle rad) of OPW FK against ``fk_ref(q)`` (the flange link's pose) at
    zero and on random configurations inside the limits."""
    rng = np.random.default_rng(seed)
    lo = np.array([j.lower for j in chain.joints])
    hi = np.array([j.upper for j in chain.joints])
    qs = np.vstack([np.zeros(6), rng.uniform(lo, hi, size=(FIT_SAMPLES, 6))])
    T_opw = opw_fk(fit.opw, qs)
    T_fl = sp.inv(chain.T_last_F) @ fit.T_last_F  # the URDF flange link -> the fitted flange
    worst_p = worst_r = 0.0
    for q, To in zip(qs, T_opw, strict=True):
        Tu = fk_ref(q) @ T_fl
        worst_p = max(worst_p, float(np.abs(Tu[:3, 3] - To[:3, 3]).max()))
        worst_r = max(worst_r, sp.angle_between(Tu[:3, :3], To[:3, :3]))
    return worst_p, worst_r


def _refuse_loose(where: str, worst: tuple[float, float]) -> None:
    if worst[0] > FIT_TOL_M or worst[1] > FIT_TOL_RAD:
        raise NotOpw(f"{where}: the fitted OPW model misses the URDF's flange by {worst[0]:.3g} m and "
                     f"{worst[1]:.3g} rad on random configurations (allowed {FIT_TOL_M:g} m, {FIT_TOL_RAD:g} rad): "
                     f"the arm is OPW only approximately")


def check_fit(urdf, chain: Chain, fit: Fit, where: str, opw_fk) -> tuple[float, float]:
    """Worst (position m, angle rad) of OPW FK (``opw_fk(params, q)``, :func:`olpsim.ik.opw.fk`)
    against the URDF's own FK (yourdfpy); :class:`NotOpw` when either is over the tolerance."""
    import yourdfpy

    model = yourdfpy.URDF(robot=urdf.robot, build_scene_graph=True, load_meshes=False)
    names = [j.name for j in chain.joints]

    def fk_ref(q):
        model.update_cfg(dict(zip(names, q, strict=True)))
        return model.get_transform(chain.flange_link, chain.root)

    worst = _worst(fk_ref, chain, fit, opw_fk)
    _refuse_loose(where, worst)
    return worst


# --- snapping rounded right angles (--snap) -----------------------------------------------------

#: ``--snap``: rotation entries and axis components this close to 0 or +-1 are made exact, when the
#: whole rotation (or axis) then is a right-angle one; other rotations are kept as they are.
SNAP_TOL = 1e-5


def _snap_values(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    out = np.where(np.abs(a) < SNAP_TOL, 0.0, a)
    return np.where(np.abs(np.abs(out) - 1.0) < SNAP_TOL, np.sign(out), out)


def _snap_pose(T: np.ndarray) -> np.ndarray:
    R = _snap_values(T[:3, :3])
    if not (np.isin(R, (-1.0, 0.0, 1.0)).all() and np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) > 0):
        return T
    out = T.copy()
    out[:3, :3] = R
    return out


def _snap_axis(a: np.ndarray) -> np.ndarray:
    s = _snap_values(a)
    return s if np.isin(s, (-1.0, 0.0, 1.0)).all() and np.linalg.norm(s) == 1.0 else a


def snapped(chain: Chain) -> Chain:
    """The chain with its nearly right-angle rotations and axes made exact."""
    import dataclasses

    joints = tuple(dataclasses.replace(j, T_origin=_snap_pose(j.T_origin), axis=_snap_axis(j.axis))
                   for j in chain.joints)
    return dataclasses.replace(chain, joints=joints, T_last_F=_snap_pose(chain.T_last_F))


def snap_deviation(chain: Chain, snapped_chain: Chain) -> tuple[float, float]:
    """Worst (m, rad) between the flange of the chain and of its snapped twin on random configurations."""
    rng = np.random.default_rng(5)
    lo = np.array([j.lower for j in chain.joints])
    hi = np.array([j.upper for j in chain.joints])
    wp = wr = 0.0
    for q in np.vstack([np.zeros(6), rng.uniform(lo, hi, size=(FIT_SAMPLES, 6))]):
        A, B = chain_fk(chain, q), chain_fk(snapped_chain, q)
        wp, wr = max(wp, float(np.abs(A[:3, 3] - B[:3, 3]).max())), max(wr, sp.angle_between(A[:3, :3], B[:3, :3]))
    return wp, wr


def fit_checked(urdf, where: str, opw_fk, snap: bool = False,
                flange: str | None = None) -> tuple[Chain, Fit, tuple[float, float], tuple | None]:
    """(chain, fit, fit error, snap deviation or None): the URDF's chain fitted and checked.

    Without ``snap`` a URDF whose right angles are rounded is refused, the message saying how far
    ``--snap`` would move the flange; with it the snapped chain is fitted (and checked against our
    FK of it; the written URDF is checked again through Pinocchio)."""
    chain0 = read_chain(urdf, where, flange)
    if snap:
        chain = snapped(chain0)
        fit = fit_opw(chain, where)
        worst = _worst(lambda q: chain_fk(chain, q), chain, fit, opw_fk)
        _refuse_loose(where, worst)
        return chain, fit, worst, snap_deviation(chain0, chain)
    try:
        fit = fit_opw(chain0, where)
        return chain0, fit, check_fit(urdf, chain0, fit, where, opw_fk), None
    except NotOpw as e:
        try:
            chain = snapped(chain0)
            fit = fit_opw(chain, where)
            _refuse_loose(where, _worst(lambda q: chain_fk(chain, q), chain, fit, opw_fk))
        except NotOpw:
            raise e from None
        dp, dr = snap_deviation(chain0, chain)
        raise NotOpw(f"{e}; its right angles are rounded: --snap makes them exact (the flange then moves by "
                     f"at most {dp:.2g} m and {dr:.2g} rad)") from None


# --- collision primitives --------------------------------------------------------------------


def _mm(v) -> list[float]:
    return [float(x) * 1000.0 for x in v]


def _segment(a, b, r) -> dict:
    return {"type": "segment", "from_mm": _mm(a), "to_mm": _mm(b), "radius_mm": float(r) * 1000.0}


def _cylinder_around(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float] | None:
    """The cylinder along the points' principal axis holding them all (a, b, radius)."""
    if len(points) < 2:
        return None
    c = points.mean(0)
    _, _, vt = np.linalg.svd(points - c, full_matrices=False)
    u = vt[0]
    t = (points - c) @ u
    radial = np.linalg.norm((points - c) - np.outer(t, u), axis=1)
    a, b = c + t.min() * u, c + t.max() * u
    if np.linalg.norm(b - a) < 1e-6:
        return None
    return a, b, float(max(radial.max(), 1e-3))


def _resolve_mesh(filename: str, urdf_dir: Path) -> Path | None:
    if filename.startswith("package://"):
        pkg, _, rest = filename[len("package://"):].partition("/")
        for d in (urdf_dir, *urdf_dir.parents):
            for cand in (d / pkg / rest, d / rest) if d.name != pkg else (d / rest,):
                if cand.is_file():
                    return cand
        return None
    if filename.startswith("file://"):
        filename = filename[len("file://"):]
    p = Path(filename)
    p = p if p.is_absolute() else urdf_dir / p
    return p if p.is_file() else None


def _geometry_primitives(geom, T: np.ndarray, urdf_dir: Path, notes: list) -> list[dict]:
    """Primitives (robot.toml ``collision`` entries, body frame) for one URDF collision geometry."""
    if geom.box is not None:
        rpy = np.degrees(sp.matrix_to_rpy(T[:3, :3]))
        return [{"type": "box", "size_mm": _mm(geom.box.size), "xyz_mm": _mm(T[:3, 3]),
                 "rpy_deg": [float(x) for x in rpy]}]
    if geom.sphere is not None:
        return [{"type": "sphere", "radius_mm": float(geom.sphere.radius) * 1000.0, "xyz_mm": _mm(T[:3, 3])}]
    if geom.cylinder is not None:
        h = float(geom.cylinder.length) / 2.0
        a, b = (T @ [0, 0, -h, 1])[:3], (T @ [0, 0, h, 1])[:3]
        return [_segment(a, b, geom.cylinder.radius)]
    if geom.mesh is not None:
        path = _resolve_mesh(geom.mesh.filename, urdf_dir)
        if path is None:
            notes.append(f"mesh {geom.mesh.filename} not found: the link's primitive is fitted to the joint table")
            return []
        import trimesh

        try:
            mesh: Any = trimesh.load(str(path), force="mesh")
            pts = np.array(mesh.convex_hull.vertices, dtype=float)
        except Exception as e:  # a mesh trimesh cannot read
            notes.append(f"mesh {path.name} unreadable ({type(e).__name__}): fitted to the joint table instead")
            return []
        scale = np.asarray(geom.mesh.scale if geom.mesh.scale is not None else [1, 1, 1], dtype=float)
        pts = (pts * scale) @ T[:3, :3].T + T[:3, 3]
        cyl = _cylinder_around(pts)
        if cyl is None:
            return []
        notes.append(f"mesh {path.name}: a cylinder around its convex hull")
        return [_segment(*cyl)]
    return []


def collision_primitives(chain: Chain, urdf_dir: Path, notes: list) -> dict[str, list[dict]]:
    """Per body: the URDF's collision geometry as primitives; a body without any gets a cylinder
    from its joint to the next joint (radius a tenth of the length, at least 30 mm)."""
    out: dict[str, list[dict]] = {}
    names = [chain.root] + [j.child for j in chain.joints]
    for i, body in enumerate(names):
        prims: list[dict] = []
        for T_body_link, link in chain.bodies[body]:
            for col in link.collisions:
                T = T_body_link @ (np.eye(4) if col.origin is None else np.asarray(col.origin, dtype=float))
                prims += _geometry_primitives(col.geometry, T, urdf_dir, notes)
        if not prims:
            nxt = chain.joints[i].T_origin[:3, 3] if i < len(chain.joints) else chain.T_last_F[:3, 3]
            length = float(np.linalg.norm(nxt))
            r = max(0.1 * length, 0.03)
            if length > 2 * r + 0.01:  # from joint to joint, its ends a radius short of them
                u = nxt / length
                prims = [_segment(r * u, nxt - r * u, r)]
            else:
                prims = [{"type": "sphere", "radius_mm": 30.0, "xyz_mm": [0.0, 0.0, 0.0]}]
            notes.append(f"{body}: no collision geometry in the URDF, a primitive from the joint table")
        out[body] = prims
    return out


def _seg_seg(p1, q1, p2, q2) -> float:
    """Distance between segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    if a <= 1e-18 and e <= 1e-18:
        return float(np.linalg.norm(r))
    if a <= 1e-18:
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    else:
        c = d1 @ r
        if e <= 1e-18:
            s, t = min(max(-c / a, 0.0), 1.0), 0.0
        else:
            b = d1 @ d2
            den = a * e - b * b
            s = min(max((b * f - c * e) / den, 0.0), 1.0) if den > 1e-18 else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                s, t = min(max(-c / a, 0.0), 1.0), 0.0
            elif t > 1.0:
                s, t = min(max((b - c) / a, 0.0), 1.0), 1.0
    return float(np.linalg.norm((p1 + s * d1) - (p2 + t * d2)))


def _capsules(prims: list[dict]) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """Capsules holding the primitives (a box by its circumscribed ball)."""
    out = []
    for p in prims:
        if p["type"] == "segment":
            out.append((np.array(p["from_mm"]) / 1000, np.array(p["to_mm"]) / 1000, p["radius_mm"] / 1000))
        elif p["type"] == "sphere":
            c = np.array(p["xyz_mm"]) / 1000
            out.append((c, c, p["radius_mm"] / 1000))
        else:
            c = np.array(p["xyz_mm"]) / 1000
            out.append((c, c, float(np.linalg.norm(p["size_mm"])) / 2000))
    return out


def touching_at(chain: Chain, prims: dict[str, list[dict]], qs) -> list[tuple[str, str]]:
    """Body pairs (not joined by a joint) whose primitives' capsules overlap at one of ``qs``:
    they touch by construction (fitted outlines overlap at the joints), as MoveIt's setup assistant
    finds the pairs "in collision by default"; the collision check ignores them."""
    names = [chain.root] + [j.child for j in chain.joints]
    caps = [_capsules(prims[n]) for n in names]
    out: set[tuple[str, str]] = set()
    for q in qs:
        T, poses = np.eye(4), [np.eye(4)]
        for j, qi in zip(chain.joints, q, strict=True):
            T = T @ j.T_origin @ _rot(j.axis, float(qi))
            poses.append(T)
        world = [[(P[:3, :3] @ a + P[:3, 3], P[:3, :3] @ b + P[:3, 3], r) for a, b, r in cs]
                 for P, cs in zip(poses, caps, strict=True)]
        for i in range(len(names)):
            for k in range(i + 2, len(names)):
                if any(_seg_seg(a1, b1, a2, b2) < r1 + r2 for a1, b1, r1 in world[i] for a2, b2, r2 in world[k]):
                    out.add((names[i], names[k]))
    return sorted(out)


# --- the robot folder ------------------------------------------------------------------------


def _toml_str(s: str) -> str:
    """A TOML basic string (JSON's escaping is TOML's for these characters)."""
    import json

    return json.dumps(s, ensure_ascii=True)


def _num(x: float, digits: int = 9) -> str:
    x = round(float(x), digits)
    s = repr(0.0 if x == 0 else x)
    return s[:-2] if s.endswith(".0") else s


def _vec(v, digits: int = 9) -> str:
    return "[" + ", ".join(_num(x, digits) for x in v) + "]"


def _prim_toml(p: dict) -> str:
    parts = [f'type = "{p["type"]}"']
    for k, v in p.items():
        if k != "type":
            parts.append(f"{k} = {_vec(v) if isinstance(v, list) else _num(v)}")
    return "{ " + ", ".join(parts) + " }"


def _home(chain: Chain, opw: OpwParams) -> np.ndarray:
    """Zero joints, joint 5 turned 30 deg off the wrist singularity when zero is on it."""
    lo = np.array([j.lower for j in chain.joints])
    hi = np.array([j.upper for j in chain.joints])
    q = np.clip(np.zeros(6), lo, hi)
    t5 = opw.to_opw(q)[4]
    if abs(math.sin(t5)) < math.sin(math.radians(10)):
        for d in (math.radians(30), -math.radians(30)):
            if lo[4] <= q[4] + d <= hi[4]:
                q[4] += d
                break
    return q


@dataclass(frozen=True)
class Imported:
    name: str
    folder: Path
    opw: OpwParams
    fit_error_m: float
    fit_error_rad: float
    notes: tuple[str, ...]


def robot_toml(name: str, model: str, vendor: str, controller: str, dialect: str, language: str, source: Path,
               chain: Chain, fit: Fit, prims: dict[str, list[dict]], ignore: list[tuple[str, str]],
               j23_factor: float = 0.0) -> str:
    p = fit.opw
    reach = abs(p.a1) + p.c2 + math.hypot(p.a2, p.c3)  # to the wrist centre, as data sheets state it
    # Motoman's robot frame and Fanuc's World are at the height of axis 2, on axis 1 (docs/kinematics.md §1.1,
    # docs/fanuc-ls.md §2)
    R_base = p.c1 if vendor in ("Yaskawa", "Fanuc") else 0.0
    # The URDF's joint values are taken as the controller's, and a controller's base frame has its x axis
    # where the arm points at J1 = 0: {R} is base_link turned about z by the arm's angle at zero joints
    # (OPW theta1 at q = 0, -offsets[0]; 0 for every URDF of the library).
    R_yaw = math.degrees(_wrap(-p.offsets[0])) if fit.arm_x_known else 0.0  # arm on axis 1: base_link's
    home = _home(chain, p)
    rpyF = np.degrees(sp.matrix_to_rpy(fit.T_last_F[:3, :3]))
    out = [
        f"# Imported by `olpsim robots import` from {source.name!r}. Sources: README.md here.",
        f"name = {_toml_str(name)}",
        f"vendor = {_toml_str(vendor)}",
        f"model = {_toml_str(model)}",
        f"controller = {_toml_str(controller)}",
        f"dialect = {_toml_str(dialect)}",
        f"language = {_toml_str(language)}",
        f"reach_mm = {_num(reach * 1000)}",
        'urdf = "robot.urdf"',
        f"base_link = {_toml_str(chain.root)}",
        "# body pairs whose fitted outlines overlap at zero joints or at home (never checked against each other)",
        "self_collision_ignore = [" + ", ".join(f"[{_toml_str(a)}, {_toml_str(b)}]" for a, b in ignore) + "]",
        "",
        "[flange]",
        f"parent = {_toml_str(chain.joints[-1].child)}",
        f"xyz_mm = {_vec(_mm(fit.T_last_F[:3, 3]))}",
        f"rpy_deg = {_vec(rpyF, 12)}",
        "",
        "[vendor_base]",
        f"xyz_mm = [0, 0, {_num(R_base * 1000)}]",
        f"rpy_deg = [0, 0, {_num(R_yaw, 12)}]",
        "",
        *(["# the URDF's joints are kinematic (ROS convention): controller J3 = j3 - j23_factor * j2; the limits",
            "# and home below are the controller's (docs/fanuc-ls.md §2)",
            "[coupling]", f"j23_factor = {_num(j23_factor)}", ""] if j23_factor else []),
        "[home]",
        f"joints_deg = {_vec(np.degrees(home))}",
        "",
        "[singularity]",
        "wrist_deg = 5.0",
        "elbow_deg = 5.0",
        "shoulder_mm = 50.0",
        "",
        "[opw]",
        *(f"{k}_mm = {_num(getattr(p, k) * 1000)}" for k in ("a1", "a2", "b", "c1", "c2", "c3", "c4")),
        f"offsets_deg = {_vec(np.degrees(p.offsets), 12)}",
        f"signs = {_vec(p.signs)}",
    ]
    parent = chain.root
    for j in chain.joints:
        rpy = np.degrees(sp.matrix_to_rpy(j.T_origin[:3, :3]))
        out += [
            "",
            "[[joint]]",
            f"name = {_toml_str(j.name)}",
            f"parent = {_toml_str(parent)}",
            f"child = {_toml_str(j.child)}",
            f"xyz_mm = {_vec(_mm(j.T_origin[:3, 3]))}",
            f"rpy_deg = {_vec(rpy, 12)}",
            f"axis = {_vec(j.axis, 13)}",
            f"min_deg = {_num(math.degrees(j.lower))}",
            f"max_deg = {_num(math.degrees(j.upper))}",
            f"max_speed_deg_s = {_num(math.degrees(j.velocity))}",
        ]
        parent = j.child
    for body, ps in prims.items():
        out += ["", "[[link]]", f"name = {_toml_str(body)}", "mass_kg = 1.0", "collision = ["]
        out += [f"  {_prim_toml(pr)}," for pr in ps]
        out.append("]")
    return "\n".join(out) + "\n"


def readme(name: str, source: Path, digest: str, chain: Chain, imp_err: tuple[float, float], notes: list) -> str:
    lines = [
        f"# {name} (imported)",
        "",
        f"Written by `olpsim robots import` from `{source}` (sha256 `{digest}`); see the olpsim",
        "documentation `docs/robots_import.md`. Files: `robot.toml`, `robot.urdf` generated from it.",
        "",
        "## Sources",
        "| data | source |",
        "|---|---|",
        "| joint table (origins, axes), limits and speeds | the URDF's joints "
        f"{', '.join(j.name for j in chain.joints)} |",
        f"| OPW parameters | fitted to the URDF's joint frames; FK against the URDF on {FIT_SAMPLES + 1} "
        f"configurations within {imp_err[0]:.2g} m and {imp_err[1]:.2g} rad |",
        "| flange | " + ("the URDF's tool0" if chain.has_tool0 else
                         "the end of the chain, z along axis 6 (the URDF has no tool0; its x axis is olpsim's "
                         "choice, UNVERIFIED against the vendor's flange: a TCP offset in x or y needs checking)")
        + " |",
        "",
        "## Unverified",
        "- Everything the URDF says is taken as the controller's: check limits and speeds against the data sheet.",
        "- The joint directions and zeros are the URDF's: a controller that counts an axis the other way, or from "
        "another zero, reads every joint value olpsim writes (home, joint targets) differently. Jog each axis "
        "and compare with the pendant before running a program.",
        "- The vendor base frame is `base_link` (Yaskawa: at the L-axis height, as on the library's Motomans; "
        "Fanuc: World at the J2 height), "
        "turned about z so that its x axis is where the arm points at zero joints; "
        "the home position is zero joints with axis 5 turned off the wrist singularity.",
        "- Collision primitives are fitted (below) and masses are 1 kg per link; neither is the vendor's.",
    ]
    lines += [f"- {n}" for n in dict.fromkeys(notes)]
    return "\n".join(lines) + "\n"


def _vendor(vendor: str | None) -> str:
    if not vendor:
        return "unknown"
    return _VENDOR_ALIASES.get(vendor.lower(), vendor)


def import_robot(urdf_path: Path, name: str, dest_root: Path, opw_fk, vendor: str | None = None,
                 controller: str | None = None, language: str | None = None, force: bool = False,
                 snap: bool = False, flange: str | None = None, controller_joints: bool = False) -> Imported:
    """Fit, check and write robot ``name`` under ``dest_root``; nothing is written unless every check passes.

    A Fanuc arm (``vendor`` Fanuc or ``language`` ls) gets the ROS-Industrial J2/J3 coupling
    (:data:`ROS_J23_FACTOR`) unless ``controller_joints`` says its URDF's joints are the controller's.

    ``opw_fk(params, q)`` is the OPW forward kinematics (:func:`olpsim.ik.opw.fk`, a later stage,
    so the caller passes it)."""
    from .. import _toml
    from .spec import LANGUAGES, read_robot_folder, robot_names
    from .urdfgen import render_urdf

    where = str(urdf_path)
    if not _NAME.fullmatch(name):
        raise InputError(f"robot name {name!r}: use lower-case letters, digits and '_', starting with a letter")
    if name in robot_names():
        raise InputError(f"robot name {name!r} is a built-in robot: choose another name")
    if not urdf_path.is_file():
        raise InputError(f"{urdf_path}: no such file")
    if urdf_path.suffix.lower() == ".xacro":
        raise InputError(f"{urdf_path}: a xacro macro file, not a URDF: expand it first (xacro FILE > robot.urdf)")
    urdf = load_urdf(urdf_path)
    chain, fit, err, dev = fit_checked(urdf, where, opw_fk, snap, flange)
    v = _vendor(vendor)
    dc, dd, dl = VENDOR_DEFAULTS.get(v, ("", "", ""))
    lang = language or dl
    if not lang:
        raise InputError(f"vendor {v!r}: give --language ({', '.join(LANGUAGES)})")
    if lang not in LANGUAGES:
        raise InputError(f"language {lang!r} is not one of {', '.join(LANGUAGES)}")
    j23 = 0.0 if controller_joints or (v != "Fanuc" and lang != "ls") else _ros_fanuc_coupling(fit.opw, where)
    ctrl = controller or dc or "unknown"
    dialect = controller or dd or ctrl
    target = dest_root / name
    if target.exists() and not force:
        raise InputError(f"{target} exists: remove it or pass --force")

    notes: list[str] = []
    if j23:
        notes.append(f"J2/J3 coupled as the ROS-Industrial Fanuc driver couples them (controller J3 = j3 - "
                     f"{_num(j23)} * j2, docs/fanuc-ls.md §2): the URDF's joints are taken as ROS's and its limits "
                     "as the controller's; UNVERIFIED for this arm (--controller-joints if its joints are the "
                     "controller's)")
    if dev is not None:
        notes.append(f"--snap: right angles rounded in the URDF made exact; the flange moves by at most "
                     f"{dev[0]:.2g} m and {dev[1]:.2g} rad against the URDF as written")
    prims = collision_primitives(chain, urdf_path.parent, notes)
    ignore = touching_at(chain, prims, [np.zeros(6), _home(chain, fit.opw)])
    if ignore:
        notes.append("never checked against each other (their fitted outlines overlap at zero joints or at home): "
                     + ", ".join(f"{a}/{b}" for a, b in ignore))
    model = str(getattr(urdf.robot, "name", "") or name)
    text = robot_toml(name, model, v, ctrl, dialect, lang, urdf_path, chain, fit, prims, ignore, j23)
    digest = hashlib.sha256(urdf_path.read_bytes()).hexdigest()
    dest_root.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=dest_root))
    try:
        stage = tmp / name
        stage.mkdir()
        (stage / "robot.toml").write_text(text, encoding="utf-8")
        (stage / "robot.urdf").write_text(render_urdf(_toml.load(stage / "robot.toml")), encoding="utf-8")
        (stage / "README.md").write_text(readme(name, urdf_path.resolve(), digest, chain, err, notes), encoding="utf-8")
        spec = read_robot_folder(stage)  # the folder as every command will read it
        _check_generated(spec, where, opw_fk)
        if target.exists():
            shutil.rmtree(target)
        stage.rename(target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return Imported(name, target, fit.opw, err[0], err[1], tuple(dict.fromkeys(notes)))


def _ros_fanuc_coupling(p: OpwParams, where: str) -> float:
    """The J2/J3 factor of a Fanuc URDF in the ROS-Industrial convention, whose axis 3 turns against axis 2
    (J2 about +y, J3 about -y: the forearm's elevation is j3 - j2); an arm drawn otherwise is refused."""
    if p.signs[1] * p.signs[2] != -1:
        raise InputError(f"{where}: axes 2 and 3 turn the same way, not as in the ROS-Industrial Fanuc URDFs "
                         "(J3 against J2), so the driver's J2/J3 coupling does not apply; pass --controller-joints "
                         "if the URDF's joint values are the controller's (docs/robots_import.md)")
    return ROS_J23_FACTOR


def _check_generated(spec, where: str, opw_fk) -> None:
    """The written URDF (Pinocchio) against the written OPW parameters: the folder is consistent."""
    from .pin_model import Kinematics

    kin = Kinematics(spec)
    rng = np.random.default_rng(7)
    qs = rng.uniform(spec.lower, spec.upper, size=(50, 6))
    for q, To in zip(qs, opw_fk(spec.opw, qs), strict=True):
        Tp = kin.fk_M(q)
        if np.abs(Tp[:3, 3] - To[:3, 3]).max() > FIT_TOL_M or sp.angle_between(Tp[:3, :3], To[:3, :3]) > FIT_TOL_RAD:
            raise NotOpw(f"{where}: the written robot.urdf and OPW parameters disagree "
                         "(an olpsim bug: please report it)")
