"""The jerk-limited SmoothReference: limits, exact arrival, target changes, in-flight effect.

Unit tests step the reference alone at the navigator's period; the flight tests run the whole
in-process service (default config, lockstep, no sockets) and look at the position-loop
setpoints and the true attitude.
"""

from __future__ import annotations

import asyncio
import itertools
import math
from collections.abc import Sequence
from pathlib import Path

import pytest

from fcsitl.control.types import TrajectorySetpoint
from fcsitl.service.flight_script import FlightScript, ScriptAction
from fcsitl.vehicle.params import VEHICLE_PARAM_DEFAULTS
from fcsitl.vehicle.reference import SmoothReference, stopping_point
from fcsitl.vehicle.rotations import euler_zyx_rad
from service.inprocess import in_process_runtime, new_setpoints, ticks_until

P = VEHICLE_PARAM_DEFAULTS
V_XY, UP, DOWN = P["MPC_XY_CRUISE"], P["MPC_Z_VEL_MAX_UP"], P["MPC_Z_VEL_MAX_DN"]
A_XY, A_Z = P["MPC_ACC_HOR"], min(P["MPC_ACC_UP_MAX"], P["MPC_ACC_DOWN_MAX"])
JERK = P["MPC_JERK_AUTO"]
LIMITS = (V_XY, UP, DOWN, A_XY, A_Z, JERK)
DT_S = 0.02  # navigator period at the default FC_POS_RATE_HZ
ROUNDING = 1e-9  # relative allowance for floating-point rounding in the bounds
State = tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]  # p, v, a


def _run(ref: SmoothReference, seconds: float, dt_s: float = DT_S) -> list[State]:
    """Step `ref` for `seconds`; returns the state before the first and after every step."""
    history = [(ref.position_ned_m, ref.velocity_ned_m_s, ref.acceleration_ned_m_s2)]
    for _ in range(round(seconds / dt_s)):
        ref.step(dt_s, *LIMITS)
        history.append((ref.position_ned_m, ref.velocity_ned_m_s, ref.acceleration_ned_m_s2))
    return history


def _assert_limits(history: Sequence[State], dt_s: float, speed_slack: float = 1.0) -> None:
    """Jerk, acceleration and speed bounds, and p, v, a integrating one another."""
    dacc = JERK * dt_s * (1.0 + ROUNDING)
    for (p0, v0, a0), (p1, v1, a1) in itertools.pairwise(history):
        for i in range(3):
            assert abs(a1[i] - a0[i]) <= dacc
            # exact integration with |jerk| <= J: trapezoid defects of O(J dt^3), O(J dt^2)
            assert abs(p1[i] - p0[i] - 0.5 * (v0[i] + v1[i]) * dt_s) <= JERK * dt_s**3
            assert abs(v1[i] - v0[i] - 0.5 * (a0[i] + a1[i]) * dt_s) <= JERK * dt_s**2
        assert math.hypot(a1[0] - a0[0], a1[1] - a0[1]) <= dacc
        assert math.hypot(a1[0], a1[1]) <= A_XY * (1.0 + ROUNDING)
        assert abs(a1[2]) <= A_Z * (1.0 + ROUNDING)
        assert math.hypot(v1[0], v1[1]) <= V_XY * speed_slack * (1.0 + ROUNDING)
        assert -UP * (1.0 + ROUNDING) <= v1[2] <= DOWN * (1.0 + ROUNDING)


def _min_move_time_s(distance_m: float, v_max: float, acc: float, jerk: float) -> float:
    """Shortest rest-to-rest time (s) over `distance_m` under speed, acceleration and jerk
    limits: accelerate to a peak speed and brake symmetrically, cruising if V is reached."""

    def accelerate(v: float) -> tuple[float, float]:  # (s, m) from rest to v at a = 0
        t = 2.0 * math.sqrt(v / jerk) if v * jerk <= acc * acc else v / acc + acc / jerk
        return t, 0.5 * v * t

    t, s = accelerate(v_max)
    if 2.0 * s <= distance_m:
        return 2.0 * t + (distance_m - 2.0 * s) / v_max
    lo, hi = 0.0, v_max
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if 2.0 * accelerate(mid)[1] < distance_m else (lo, mid)
    return 2.0 * accelerate(lo)[0]


@pytest.mark.parametrize("dt_s", [0.004, 0.02])
def test_reference_honours_jerk_acceleration_and_speed_limits(dt_s: float) -> None:
    ref = SmoothReference((0.0, 0.0, 0.0))
    history: list[State] = []
    for target in [(60.0, 80.0, -12.0), (60.0, 79.0, -12.5), (0.0, 0.0, 0.0), (-0.3, 0.2, 0.4)]:
        ref.target_ned_m = target
        history += _run(ref, 30.0, dt_s)
        assert ref.at_target(1e-9, 1e-12)
    _assert_limits(history, dt_s)
    accs = [abs(a[i]) for _, _, a in history for i in range(3)]
    speeds = [math.hypot(v[0], v[1]) for _, v, _ in history]
    assert max(accs) == pytest.approx(A_XY, abs=1e-9)  # the limits are used, not just kept
    assert max(speeds) == pytest.approx(V_XY, abs=1e-9)


@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("axis", [0, 1, 2])
@pytest.mark.parametrize("distance_m", [0.05, 0.4, 1.0, 2.5, 8.0, 30.0])
def test_reference_arrives_at_rest_without_overshoot(
    distance_m: float, axis: int, sign: float
) -> None:
    target = [0.0, 0.0, -5.0]
    target[axis] += sign * distance_m
    ref = SmoothReference((0.0, 0.0, -5.0))
    ref.target_ned_m = (target[0], target[1], target[2])
    history = _run(ref, 25.0)
    _assert_limits(history, DT_S)
    start = (0.0, 0.0, -5.0)[axis]
    progress = [sign * (p[axis] - start) for p, _, _ in history]
    assert max(progress) <= distance_m + 1e-9
    arrived = next(
        k for k, (p, v, a) in enumerate(history)
        if abs(p[axis] - target[axis]) <= 1e-9 and max(map(abs, v + a)) == 0.0
    )
    assert all(state == history[arrived] for state in history[arrived:])  # and stays there
    v_max = V_XY if axis < 2 else (DOWN if sign > 0.0 else UP)
    acc = A_XY if axis < 2 else A_Z
    shortest_s = _min_move_time_s(distance_m, v_max, acc, JERK)
    assert shortest_s - 1e-9 <= arrived * DT_S <= shortest_s + 2.0 * DT_S


@pytest.mark.parametrize(
    ("new_target", "no_overshoot"),
    [
        ((40.0, 0.0, -5.0), True),  # further along the track
        ((13.0, 0.0, -5.0), True),  # nearer, just beyond the stopping point (12.1 m)
        ((9.0, 0.0, -5.0), False),  # before the stopping point: overshoots, comes back
        ((-10.0, 0.0, -5.0), False),  # reversed
        ((8.0, 15.0, -5.0), False),  # off the track
        ((12.0, -6.0, -9.0), False),  # off the track and climbing
    ],
)
def test_target_change_mid_move_is_continuous(
    new_target: tuple[float, float, float], no_overshoot: bool
) -> None:
    ref = SmoothReference((0.0, 0.0, -5.0))
    ref.target_ned_m = (20.0, 0.0, -5.0)
    history = _run(ref, 2.0)  # 2 s into the move: still accelerating (v < V)
    ref.target_ned_m = new_target
    history += _run(ref, 25.0)[1:]
    _assert_limits(history, DT_S, speed_slack=1.01)
    assert ref.at_target(1e-9, 1e-12)
    if no_overshoot:
        assert max(p[0] for p, _, _ in history) <= new_target[0] + 1e-9


def test_braking_to_the_stopping_point_never_reverses() -> None:
    ref = SmoothReference((1.0, 2.0, -8.0), (3.0, -2.25, 1.2))
    ref.acceleration_ned_m_s2 = (0.6, -0.45, -0.5)
    ref.target_ned_m = stopping_point(
        ref.position_ned_m, ref.velocity_ned_m_s, A_XY, A_Z, JERK, ref.acceleration_ned_m_s2
    )
    history = _run(ref, 6.0)
    _assert_limits(history, DT_S)
    assert ref.at_target(1e-9, 1e-12)
    for _, v, _ in history:
        assert v[0] >= 0.0 and v[1] <= 0.0 and v[2] >= -1e-12


def _fly(tmp_path: Path, actions: list[ScriptAction], duration_s: float) -> tuple[
    list[TrajectorySetpoint], list[tuple[float, float, tuple[float, float, float]]], bool
]:
    """Fly `actions` in the in-process service; returns the position-loop setpoints, per tick
    (t s, true tilt deg, true position m NED relative to home) and whether it ended disarmed."""
    rt = in_process_runtime(tmp_path, FlightScript(actions))
    setpoints: list[TrajectorySetpoint] = []
    samples: list[tuple[float, float, tuple[float, float, float]]] = []
    try:
        for t_s in ticks_until(rt, duration_s):
            new_setpoints(rt, setpoints)
            roll, pitch, _ = euler_zyx_rad(rt.plant.truth.quaternion_wxyz)
            tilt_deg = math.degrees(math.acos(min(1.0, math.cos(roll) * math.cos(pitch))))
            n, e, d = rt.plant.truth.position_ned_m
            samples.append((t_s, tilt_deg, (n, e, d)))
            if t_s > actions[-1].at_s and not rt.vehicle.armed:
                break
        disarmed = not rt.vehicle.armed
    finally:
        asyncio.run(rt.close())
    return setpoints, samples, disarmed


def test_goto_and_land_setpoints_are_jerk_limited(tmp_path: Path) -> None:
    goto_s, land_s = 8.0, 18.0
    setpoints, samples, disarmed = _fly(tmp_path, [
        ScriptAction(at_s=1.0, do="arm"),
        ScriptAction(at_s=1.5, do="takeoff"),
        ScriptAction(at_s=goto_s, do="goto", north_m=20.0, altitude_rel_m=2.5),
        ScriptAction(at_s=land_s, do="land"),
    ], 40.0)
    assert disarmed
    assert len(setpoints) > 1000
    for a, b in itertools.pairwise(setpoints):
        for i in range(3):
            change = b.acceleration_ned_m_s2[i] - a.acceleration_ned_m_s2[i]
            assert abs(change) <= JERK * (b.t_s - a.t_s) * (1.0 + ROUNDING), (b.t_s, i)
    reached_s = next(
        t for t, _, p in samples if t > goto_s and math.dist(p, (20.0, 0.0, -2.5)) <= 0.2
    )
    assert reached_s - goto_s < 7.0  # 6.4 s for the reference itself
    assert all(math.dist(p, (20.0, 0.0, -2.5)) <= 0.2 for t, _, p in samples
               if reached_s + 1.0 < t < land_s)


def test_short_reposition_stays_below_15_deg_tilt(tmp_path: Path) -> None:
    """A 0.5 m reposition peaks at 1.6 m/s^2 on the jerk-limited reference; the acceleration
    step of a trapezoidal profile tilted the vehicle by about 35 deg. (A long goto keeps
    MPC_ACC_HOR for seconds, which alone needs atan(3/9.81) = 17 deg.)"""
    goto_s = 8.0
    _, samples, _ = _fly(tmp_path, [
        ScriptAction(at_s=1.0, do="arm"),
        ScriptAction(at_s=1.5, do="takeoff"),
        ScriptAction(at_s=goto_s, do="goto", north_m=-0.5, altitude_rel_m=2.5),
    ], 11.0)
    assert max(tilt for t, tilt, _ in samples if t >= goto_s) < 15.0
    assert math.dist(samples[-1][2], (-0.5, 0.0, -2.5)) < 0.2


def test_a_non_finite_target_is_refused_and_the_reference_keeps_its_target() -> None:
    ref = SmoothReference((0.0, 0.0, -2.0))
    ref.target_ned_m = (1.0, 0.0, -2.0)
    for bad in ((math.nan, 0.0, -2.0), (0.0, 0.0, math.inf)):
        with pytest.raises(ValueError, match="finite"):
            ref.target_ned_m = bad
    assert ref.target_ned_m == (1.0, 0.0, -2.0)
