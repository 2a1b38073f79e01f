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
from fcsitl.service.config import ServiceConfig
from fcsitl.service.flight_script import FlightScript, ScriptAction
from fcsitl.service.runtime import VehicleRuntime, run_paths
from fcsitl.vehicle.interface import FlightMode
from fcsitl.vehicle.params import VEHICLE_PARAM_DEFAULTS
from fcsitl.vehicle.reference import SmoothReference
from fcsitl.vehicle.rotations import euler_zyx_rad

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
    config = ServiceConfig.model_validate({
        "speedup": 0.0,
        "log_dir": str(tmp_path),
        "zenoh": {"enabled": False},
        "mavlink": {"gcs_local_port": 0, "api_local_port": 0,
                    "gcs_remote": "127.0.0.1:9", "api_remote": "127.0.0.1:9"},
    })
    script = FlightScript([ScriptAction(at_s=1.0, do="arm"), ScriptAction(at_s=1.5, do="takeoff")])
    rt = VehicleRuntime(config, run_paths(config), script=script)
    setpoints: list[TrajectorySetpoint] = []
    tilts: list[tuple[float, float]] = []
    hold_t_s = math.inf
    took_off = False
    try:
        while rt.sim_time_s < duration_s:
            t_s = rt.sim_time_s
            rt.tick()
            sp = rt.vehicle.last_setpoint
            if sp is not None and (not setpoints or sp is not setpoints[-1]):
                setpoints.append(sp)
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
        ref.step(dt_s, 5.0, 1.5, 1.5, 3.0, 3.0)
        highest_down_m = min(highest_down_m, ref.position_ned_m[2])
    assert ref.at_target()
    assert highest_down_m >= -TAKEOFF_ALT_M - 1e-4
