"""MAVSDK (PyPI `mavsdk`, native v4 API) flies `fcsitl run` exactly as it flies PX4 SITL.

connect -> health all OK -> takeoff/RTL altitudes -> arm -> takeoff -> goto_location ->
offboard position NED, then velocity NED -> return to launch -> land -> disarmed, with the
telemetry (position, attitude, in_air, armed, flight_mode, battery) checked for plausibility
and against the plant's ground truth in the run's signal log.

The vehicle runs at speedup 5 rather than lockstep: MAVSDK streams offboard setpoints at 20 Hz
of wall time, and COM_OF_LOSS_T (1 s) is sim time, so an unbounded speedup would starve the
offboard stream by construction.
"""

from __future__ import annotations

import asyncio
import csv
import math
import time

import mavsdk
import pytest
from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.action import ActionAsync
from mavsdk.asyncio.plugins.offboard import OffboardAsync
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync
from mavsdk.plugins.offboard import PositionNedYaw, VelocityNedYaw
from mavsdk.plugins.telemetry import FlightMode

from service.harness import RunningVehicle

pytestmark = pytest.mark.slow
M_PER_DEG_LAT = 111_195.0


async def until(probe, condition, timeout_s: float, what: str):
    """Poll `probe()` until `condition(value)`; bounded by `timeout_s` of wall time."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = await probe()
        if condition(value):
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}; last value {value}")
        await asyncio.sleep(0.05)


async def fly(port: int) -> dict:
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    async with Mavsdk(config) as sdk:
        await sdk.add_any_connection(f"udpout://127.0.0.1:{port}")
        system = await sdk.first_autopilot(timeout_s=10.0)
        assert system is not None
        assert await system.autopilot_type() == mavsdk.Autopilot.PX4
        telemetry, action, offboard = TelemetryAsync(system), ActionAsync(system), OffboardAsync(system)

        health = await until(
            telemetry.health,
            lambda h: h.is_global_position_ok and h.is_local_position_ok and h.is_home_position_ok
            and h.is_armable and h.is_gyrometer_calibration_ok and h.is_accelerometer_calibration_ok
            and h.is_magnetometer_calibration_ok,
            20, "health all OK",
        )
        assert health.is_armable
        assert await action.get_takeoff_altitude() == pytest.approx(2.5)
        assert await action.get_return_to_launch_altitude() == pytest.approx(30.0)
        home = await telemetry.home()

        await action.arm()
        assert await until(telemetry.armed, bool, 5, "armed")
        await action.takeoff()
        await until(telemetry.in_air, bool, 20, "in air")
        await until(telemetry.position, lambda p: abs(p.relative_altitude_m - 2.5) < 0.2, 30,
                    "takeoff altitude")
        await until(telemetry.flight_mode, lambda m: m == FlightMode.HOLD, 10, "Hold after takeoff")
        euler = await telemetry.attitude_euler()
        assert abs(euler.roll_deg) < 5 and abs(euler.pitch_deg) < 5
        battery = await telemetry.battery()
        assert 13.0 < battery.voltage_v < 17.5 and 0.5 < battery.remaining_percent <= 100.0

        target_lat = home.latitude_deg + 8.0 / M_PER_DEG_LAT
        await action.goto_location(target_lat, home.longitude_deg, home.absolute_altitude_m + 5.0, 0.0)
        await until(
            telemetry.position,
            lambda p: abs((p.latitude_deg - target_lat) * M_PER_DEG_LAT) < 0.4
            and abs(p.relative_altitude_m - 5.0) < 0.4,
            40, "goto target",
        )

        await offboard.set_position_ned(PositionNedYaw(8.0, 6.0, -5.0, 90.0))
        await offboard.start()
        await until(telemetry.flight_mode, lambda m: m == FlightMode.OFFBOARD, 5, "Offboard")
        await until(telemetry.position_velocity_ned,
                    lambda pv: math.dist((pv.position.north_m, pv.position.east_m, pv.position.down_m),
                                         (8.0, 6.0, -5.0)) < 0.4,
                    40, "offboard position")
        heading = await telemetry.heading()
        assert abs(heading.heading_deg - 90.0) < 5.0
        await offboard.set_velocity_ned(VelocityNedYaw(0.0, -1.0, 0.0, 90.0))
        await until(telemetry.velocity_ned,
                    lambda v: abs(v.east_m_s + 1.0) < 0.15 and abs(v.north_m_s) < 0.15, 20,
                    "offboard velocity")
        await offboard.stop()

        await action.return_to_launch()
        await until(telemetry.flight_mode, lambda m: m == FlightMode.RETURN_TO_LAUNCH, 5, "RTL")
        await until(telemetry.position,
                    lambda p: abs((p.latitude_deg - home.latitude_deg) * M_PER_DEG_LAT) < 1.0
                    and p.relative_altitude_m > 8.0,
                    60, "back over home")
        await action.land()
        await until(telemetry.flight_mode, lambda m: m == FlightMode.LAND, 5, "Land")
        await until(telemetry.in_air, lambda v: not v, 90, "landed")
        await until(telemetry.armed, lambda v: not v, 30, "auto-disarmed")
        final = await telemetry.position_velocity_ned()
        return {"final_ned": (final.position.north_m, final.position.east_m, final.position.down_m)}


@pytest.mark.timeout(240)
def test_mavsdk_flies_the_px4_api_sequence(tmp_path):
    with RunningVehicle(tmp_path, "--speedup", "5", lockstep=False) as vehicle:
        result = asyncio.run(asyncio.wait_for(fly(vehicle.api_port), timeout=200.0))
        assert vehicle.stop() == 0
    north, east, down = result["final_ned"]
    assert math.hypot(north, east) < 1.5 and abs(down) < 0.3
    signals = next(vehicle.log_dir.glob("instance-0/*/signals.csv"))
    rows = list(csv.DictReader(signals.open()))
    last = rows[-1]
    truth = (float(last["truth_pn_m"]), float(last["truth_pe_m"]), float(last["truth_pd_m"]))
    assert math.dist(truth, result["final_ned"]) < 0.5
