"""6-DOF rigid-body dynamics in NED/FRD with a unit quaternion, and one fixed-step RK4 step.

State (13 values; a tuple of floats, or of NumPy arrays of shape (N,) for N vehicles):
    pn, pe, pd          position NED, m
    vn, ve, vd          velocity NED, m/s
    qw, qx, qy, qz      attitude quaternion, rotates body FRD vectors into world NED
    p, q, r             body angular velocity FRD, rad/s
Inputs, held constant over one step (zero-order hold, as PX4 SIH and most SITL plants do), as
the tuple built by `body_inputs`:
    thrust_N            rotor thrust along body -z
    tx, ty, tz          body torque FRD, N m (rotors + disturbances)
    fn, fe, fd          extra world force NED, N (disturbances)
    wn, we, wd          wind velocity NED, m/s (drag acts on the air-relative velocity)
    hz                  rotor angular momentum along body +z, kg m^2/s (gyroscopic term)

Equations (Newton-Euler; e.g. Beard & McLain, "Small Unmanned Aircraft", ch. 3):
    m v'     = R(q) (0, 0, -T) + F_drag + F_ext + m g e_down
    F_drag,i = -(c1_i + c2_i |v_rel,i|) v_rel,i       per world axis  (seed 001: c1 = k1..k3)
    q'       = 1/2 q (x) (0, w)
    J w'     = tau - w x (J w + hz e_z) + tau_drag,    full symmetric inertia tensor J
    tau_drag,i = -(d1_i + d2_i |w_i|) w_i              per body axis  (seed 001: k4 l, k5 l, k6)
Positions use RK4's exact combination for p' = v. After each step the quaternion is
renormalised (one sqrt). The derivative uses only + - * / and abs(), so the same source runs
on floats and on arrays; for floats it is `specialise`d (zero terms folded away).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from sim.specialise import specialise

State = tuple
Inputs = tuple
_ZERO10 = (0.0,) * 10


@dataclass(frozen=True, slots=True)
class RigidBodyParams:
    """Constants of the body.

    inertia_kg_m2: entries (xx, yy, zz, xy, xz, yz) of the symmetric inertia matrix (the matrix
    entries themselves, so a product of inertia enters with the sign it has in the matrix).
    Drag: linear N s/m and quadratic N s^2/m^2 per NED axis on the air-relative velocity;
    angular linear N m s/rad and quadratic N m s^2/rad^2 per FRD body axis.
    """

    mass_kg: float
    gravity_m_s2: float
    inertia_kg_m2: tuple[float, float, float, float, float, float]
    drag_linear_N_s_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    drag_quadratic_N_s2_m2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angular_drag_linear_Nm_s_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angular_drag_quadratic_Nm_s2_rad2: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def inertia_matrix(self) -> np.ndarray:
        """The 3x3 inertia tensor (kg m^2)."""
        xx, yy, zz, xy, xz, yz = self.inertia_kg_m2
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)


def body_inputs(
    params: RigidBodyParams,
    thrust_N: float,
    torque_frd_Nm: tuple,
    force_ned_N: tuple,
    wind_ned_m_s: tuple,
    rotor_momentum_z: float,
) -> Inputs:
    """Pack the held inputs in the (mass-scaled) layout the derivative expects."""
    inv_m = 1.0 / params.mass_kg
    fn, fe, fd = force_ned_N
    return (
        -2.0 * thrust_N * inv_m,
        torque_frd_Nm[0],
        torque_frd_Nm[1],
        torque_frd_Nm[2],
        fn * inv_m,
        fe * inv_m,
        fd * inv_m + params.gravity_m_s2,
        wind_ned_m_s[0],
        wind_ned_m_s[1],
        wind_ned_m_s[2],
        rotor_momentum_z,
    )


def make_derivative(params: RigidBodyParams, c: float) -> Callable[[tuple, tuple, Inputs], tuple]:
    """Return f(y, k, u): the derivative of y = (v, q, w) (10 values) evaluated at y + c*k.

    Fusing the RK4 stage combination into the derivative avoids building stage tuples; c is
    the stage's step fraction (0, dt/2 or dt), a constant that specialise() folds in.
    `u` is the tuple from `body_inputs`: thrust and external force already divided by mass
    (t2 = -2 T/m), gravity folded into the down force.
    """
    inv_m = 1.0 / params.mass_kg
    jxx, jyy, jzz, jxy, jxz, jyz = (float(v) for v in params.inertia_kg_m2)
    inv = np.linalg.inv(params.inertia_matrix())
    ixx, iyy, izz = float(inv[0, 0]), float(inv[1, 1]), float(inv[2, 2])
    ixy, ixz, iyz = float(inv[0, 1]), float(inv[0, 2]), float(inv[1, 2])
    cn, ce, cd = (float(v) * inv_m for v in params.drag_linear_N_s_m)
    qn, qe, qd = (float(v) * inv_m for v in params.drag_quadratic_N_s2_m2)
    cp, cq, cr = (float(v) for v in params.angular_drag_linear_Nm_s_rad)
    dp, dq, dr = (float(v) for v in params.angular_drag_quadratic_Nm_s2_rad2)

    c = float(c)

    def derivative(y, k, u):
        vn, ve, vd, qw, qx, qy, qz, p, q, r = y
        kvn, kve, kvd, kqw, kqx, kqy, kqz, kp, kq, kr = k
        vn = vn + c * kvn
        ve = ve + c * kve
        vd = vd + c * kvd
        qw = qw + c * kqw
        qx = qx + c * kqx
        qy = qy + c * kqy
        qz = qz + c * kqz
        p = p + c * kp
        q = q + c * kq
        r = r + c * kr
        t2, tx, ty, tz, fn, fe, fd, wn, we, wd, hz = u
        rn = vn - wn
        re = ve - we
        rd = vd - wd
        hx = jxx * p + jxy * q + jxz * r
        hy = jxy * p + jyy * q + jyz * r
        hzt = jxz * p + jyz * q + jzz * r + hz
        mx = tx - q * hzt + r * hy - (cp + dp * abs(p)) * p
        my = ty - r * hx + p * hzt - (cq + dq * abs(q)) * q
        mz = tz - p * hy + q * hx - (cr + dr * abs(r)) * r
        p = 0.5 * p
        q = 0.5 * q
        r = 0.5 * r
        return (
            t2 * (qx * qz + qw * qy) + fn - (cn + qn * abs(rn)) * rn,
            t2 * (qy * qz - qw * qx) + fe - (ce + qe * abs(re)) * re,
            0.5 * t2 - t2 * (qx * qx + qy * qy) + fd - (cd + qd * abs(rd)) * rd,
            -qx * p - qy * q - qz * r,
            qw * p + qy * r - qz * q,
            qw * q + qz * p - qx * r,
            qw * r + qx * q - qy * p,
            ixx * mx + ixy * my + ixz * mz,
            ixy * mx + iyy * my + iyz * mz,
            ixz * mx + iyz * my + izz * mz,
        )

    return derivative


def make_rk4_step(params: RigidBodyParams, ops: SimpleNamespace, dt_s: float) -> Callable[[State, Inputs], State]:
    """Return step(state, inputs) -> state after one classical RK4 step of dt_s.

    ops: FLOAT_OPS (one vehicle, floats; derivatives specialised per stage) or ARRAY_OPS
    (N vehicles, (N,) arrays; plain closures).
    """
    h = float(dt_s)
    f0, f_half, f_full = (make_derivative(params, c) for c in (0.0, 0.5 * h, h))
    sqrt = ops.sqrt
    h6 = h / 6.0
    hhh = h * h6

    def step(s, u):
        pn, pe, pd, vn, ve, vd, qw, qx, qy, qz, p, q, r = s
        a1, a2, a3, a4, a5, a6, a7, a8, a9, a10 = f0(
            (vn, ve, vd, qw, qx, qy, qz, p, q, r), _ZERO10, u)
        b1, b2, b3, b4, b5, b6, b7, b8, b9, b10 = f_half(
            (vn, ve, vd, qw, qx, qy, qz, p, q, r), (a1, a2, a3, a4, a5, a6, a7, a8, a9, a10), u)
        c1, c2, c3, c4, c5, c6, c7, c8, c9, c10 = f_half(
            (vn, ve, vd, qw, qx, qy, qz, p, q, r), (b1, b2, b3, b4, b5, b6, b7, b8, b9, b10), u)
        d1, d2, d3, d4, d5, d6, d7, d8, d9, d10 = f_full(
            (vn, ve, vd, qw, qx, qy, qz, p, q, r), (c1, c2, c3, c4, c5, c6, c7, c8, c9, c10), u)
        pn = pn + h * vn + hhh * (a1 + b1 + c1)
        pe = pe + h * ve + hhh * (a2 + b2 + c2)
        pd = pd + h * vd + hhh * (a3 + b3 + c3)
        vn = vn + h6 * (a1 + d1 + 2.0 * (b1 + c1))
        ve = ve + h6 * (a2 + d2 + 2.0 * (b2 + c2))
        vd = vd + h6 * (a3 + d3 + 2.0 * (b3 + c3))
        qw = qw + h6 * (a4 + d4 + 2.0 * (b4 + c4))
        qx = qx + h6 * (a5 + d5 + 2.0 * (b5 + c5))
        qy = qy + h6 * (a6 + d6 + 2.0 * (b6 + c6))
        qz = qz + h6 * (a7 + d7 + 2.0 * (b7 + c7))
        p = p + h6 * (a8 + d8 + 2.0 * (b8 + c8))
        q = q + h6 * (a9 + d9 + 2.0 * (b9 + c9))
        r = r + h6 * (a10 + d10 + 2.0 * (b10 + c10))
        norm = 1.0 / sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        return (pn, pe, pd, vn, ve, vd, qw * norm, qx * norm, qy * norm, qz * norm, p, q, r)

    if ops.fold_constants:
        return specialise(step)  # one straight-line function: the four stages inlined
    return step
