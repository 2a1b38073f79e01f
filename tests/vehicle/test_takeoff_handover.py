"""Takeoff -> Hold hand-over in the full in-process service (default config, lockstep, no sockets).

The hold continues the takeoff reference toward the takeoff target: consecutive position-loop
setpoints follow their own velocity (no position step) and change velocity by at most the
acceleration limit times the loop period, and the vehicle stays nearly level afterwards.
"""

from __future__ import annotations

import asyncio
import math
from pathlib import Path

import pytest

from fcsitl.control.types import TrajectorySetpoint
from fcsitl.service.flight_script import FlightScript, ScriptAction
from fcsitl.vehicle.interface import FlightMode
from fcsitl.vehicle.params import VEHICLE_PARAM_DEFAULTS
from fcsitl.vehicle.reference import SmoothReference
from fcsitl.vehicle.rotations import euler_zyx_rad
from service.inprocess import in_process_runtime, new_setpoints, ticks_until

TAKEOFF_ALT_M = VEHICLE_PARAM_DEFAULTS["MIS_TAKEOFF_ALT"]
ACC_MAX_M_S2 = max(
    VEHICLE_PARAM_DEFAULTS[name] for name in ("MPC_ACC_HOR", "MPC_ACC_UP_MAX", "MPC_ACC_DOWN_MAX")
)
POSITION_STEP_MAX_M = 1e-3  # beyond the trapezoidal integral of the setpoint velocity
TILT_MAX_DEG = 5.0
WINDOW_S = 0.5  # setpoints checked this long either side of the hand-over
Flight = tuple[list[TrajectorySetpoint], list[tuple[float, float]], float]  # see _fly_takeoff


def _fly_takeoff(tmp_path: Path, duration_s: float) -> Flight:
    """Arm at 1 s, take off at 1.5 s; returns the position-loop setpoints, (t s, tilt deg) per
    tick and the sim time of the first HOLD tick after TAKEOFF (s)."""
    script = FlightScript([ScriptAction(at_s=1.0, do="arm"), ScriptAction(at_s=1.5, do="takeoff")])
    rt = in_process_runtime(tmp_path, script)
    setpoints: list[TrajectorySetpoint] = []
    tilts: list[tuple[float, float]] = []
    hold_t_s = math.inf
    took_off = False
    try:
        for t_s in ticks_until(rt, duration_s):
            new_setpoints(rt, setpoints)
            mode = rt.vehicle.effective_mode()
            took_off = took_off or mode == FlightMode.TAKEOFF
            if took_off and mode == FlightMode.HOLD and not math.isfinite(hold_t_s):
                hold_t_s = t_s
            roll, pitch, _ = euler_zyx_rad(rt.plant.truth.quaternion_wxyz)
            tilts.append((t_s, math.degrees(max(abs(roll), abs(pitch)))))
    finally:
        asyncio.run(rt.close())
    return setpoints, tilts, hold_t_s


def test_takeoff_hands_over_to_hold_continuously_and_level(tmp_path: Path) -> None:
    setpoints, tilts, hold_t_s = _fly_takeoff(tmp_path, 8.0)
    assert 3.0 < hold_t_s < 5.0
    near = [
        (a, b) for a, b in zip(setpoints, setpoints[1:]) if abs(b.t_s - hold_t_s) <= WINDOW_S
    ]
    assert len(near) > 40
    for a, b in near:
        dt_s = b.t_s - a.t_s
        for axis in range(3):
            moved = b.position_ned_m[axis] - a.position_ned_m[axis]
            integral = 0.5 * (a.velocity_ned_m_s[axis] + b.velocity_ned_m_s[axis]) * dt_s
            assert abs(moved - integral) <= POSITION_STEP_MAX_M, (b.t_s, axis)
            dv = b.velocity_ned_m_s[axis] - a.velocity_ned_m_s[axis]
            assert abs(dv) <= ACC_MAX_M_S2 * dt_s + 1e-6, (b.t_s, axis)
    # the climb ends at the takeoff target without overshooting it, and holds it
    held_down_m = setpoints[-1].position_ned_m[2]
    assert min(sp.position_ned_m[2] for sp in setpoints) >= held_down_m - POSITION_STEP_MAX_M
    assert all(sp.velocity_ned_m_s == pytest.approx((0.0, 0.0, 0.0), abs=1e-6)
               for sp in setpoints if sp.t_s > hold_t_s + 1.0)
    assert max(tilt for t_s, tilt in tilts if t_s >= 3.0) < TILT_MAX_DEG


@pytest.mark.parametrize("dt_s", [0.004, 0.02])
def test_reference_climb_stops_at_the_target(dt_s: float) -> None:
    ref = SmoothReference((0.0, 0.0, 0.0))
    ref.target_ned_m = (0.0, 0.0, -TAKEOFF_ALT_M)
    highest_down_m = 0.0
    for _ in range(round(4.0 / dt_s)):
        ref.step(dt_s, 5.0, 1.5, 1.5, 3.0, 3.0, 4.0)
        highest_down_m = min(highest_down_m, ref.position_ned_m[2])
    assert ref.at_target()
    assert highest_down_m >= -TAKEOFF_ALT_M - 1e-4
