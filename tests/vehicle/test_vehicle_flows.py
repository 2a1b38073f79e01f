"""The whole vehicle logic against a fake controller + point mass, on synthetic time."""

from __future__ import annotations

import math
import time

import pytest

from fcsitl.control.types import NAN, StateEstimate
from fcsitl.vehicle.interface import (
    BatteryState,
    FlightMode,
    LandedState,
    MavResult,
    OffboardAttitudeTarget,
    OffboardPositionTarget,
    SensorHealth,
)
from fcsitl.vehicle.navigator import ReturnPhase
from sim.types import MotorCommand

from .harness import HOME, MODEL, Sim, gps_fix, healthy_inputs

NAN3 = (NAN, NAN, NAN)
LEVEL = (1.0, 0.0, 0.0, 0.0)
ZERO3 = (0.0, 0.0, 0.0)


def mode(sim: Sim) -> FlightMode:
    return sim.vehicle.effective_mode()


def texts(sim: Sim) -> list[str]:
    return [e.text for e in sim.vehicle.drain_events()]


def test_boot_state_and_motors_stopped_when_disarmed() -> None:
    sim = Sim()
    snap = sim.vehicle.snapshot()
    assert not snap.armed and snap.mode == FlightMode.HOLD
    assert snap.landed_state == LandedState.ON_GROUND and snap.health.prearm_ok
    assert sim.command == MotorCommand((0.0, 0.0, 0.0, 0.0))
    assert snap.latitude_deg == pytest.approx(HOME.latitude_deg)
    assert snap.altitude_amsl_m == pytest.approx(HOME.altitude_amsl_m)


def test_arming_denials_reach_the_outcome_and_prearm_bit() -> None:
    sim = Sim()
    sim.inputs = healthy_inputs(health=SensorHealth(gyro=False))
    sim.tick()
    outcome = sim.vehicle.arm(force=False)
    assert outcome.result == MavResult.DENIED and "gyro" in outcome.reason
    assert not sim.vehicle.snapshot().health.prearm_ok
    sim.inputs = healthy_inputs(battery=BatteryState(14.0, 0.0, 0.03, 2.0))
    sim.tick()
    assert "battery critical" in sim.vehicle.arm(force=False).reason


def test_arming_refused_outside_geofence() -> None:
    sim = Sim(GF_MAX_HOR_DIST=10.0)
    sim.p = [20.0, 0.0, 0.0]
    sim.tick()
    assert sim.vehicle.arm(force=False).reason == "Arming denied: outside geofence"


def test_arming_refused_with_nan_estimate() -> None:
    sim = Sim()
    sim.estimate_override = StateEstimate(0.0, (NAN, 0.0, 0.0), ZERO3, LEVEL, ZERO3)
    sim.tick()
    assert "estimate" in sim.vehicle.arm(force=False).reason


def test_force_arm_bypasses_checks_and_arming_resets_controller() -> None:
    sim = Sim()
    sim.inputs = healthy_inputs(health=SensorHealth(mag=False))
    sim.tick()
    assert sim.vehicle.arm(force=True).accepted
    assert sim.ctrl.resets == 1
    assert sim.vehicle.arm(force=False).accepted and sim.ctrl.resets == 1  # idempotent


def test_auto_disarm_without_takeoff_after_prflt() -> None:
    sim = Sim()
    assert sim.vehicle.arm(force=False).accepted
    sim.run(9.5)
    assert sim.vehicle.armed
    assert sim.ctrl.attitude is not None  # idling on the ground
    sim.run(0.6)
    assert not sim.vehicle.armed
    assert "Disarmed: no takeoff after arming" in texts(sim)


def test_takeoff_to_mis_takeoff_alt_then_hold() -> None:
    sim = Sim()
    sim.ctrl.record = True
    assert sim.vehicle.arm(force=False).accepted
    assert sim.vehicle.takeoff(NAN, NAN).accepted
    sim.run(1.0)
    assert mode(sim) == FlightMode.TAKEOFF
    assert sim.vehicle.snapshot().landed_state == LandedState.TAKEOFF
    sim.run_until(lambda s: mode(s) == FlightMode.HOLD, 10.0)
    assert sim.height_m == pytest.approx(2.5, abs=0.8)
    sim.run(2.0)
    assert sim.height_m == pytest.approx(2.5, abs=0.01)
    assert max(-sp.velocity_ned_m_s[2] for sp in sim.ctrl.setpoints) <= 1.5 + 1e-9
    snap = sim.vehicle.snapshot()
    assert snap.landed_state == LandedState.IN_AIR and snap.armed
    assert snap.altitude_amsl_m == pytest.approx(HOME.altitude_amsl_m + 2.5, abs=0.01)


@pytest.mark.parametrize(("p7", "height"), [(HOME.altitude_amsl_m + 5.0, 5.0), (4.0, 4.0)])
def test_takeoff_amsl_and_relative_forms(p7: float, height: float) -> None:
    sim = Sim()
    assert sim.vehicle.takeoff(p7, NAN).accepted  # accepted while disarmed (QGC order)
    assert mode(sim) == FlightMode.TAKEOFF
    sim.run(0.5)
    assert sim.height_m == 0.0
    assert sim.vehicle.arm(force=False).accepted
    sim.run_until(lambda s: mode(s) == FlightMode.HOLD, 15.0)
    sim.run(2.0)
    assert sim.height_m == pytest.approx(height, abs=0.01)


def test_takeoff_refusals() -> None:
    sim = Sim()
    assert sim.vehicle.takeoff(math.inf, NAN).result == MavResult.DENIED
    assert sim.vehicle.takeoff(-3.0, NAN).result == MavResult.DENIED
    sim.inputs = healthy_inputs(gps=gps_fix(1))
    sim.tick()
    assert sim.vehicle.takeoff(NAN, NAN).result == MavResult.TEMPORARILY_REJECTED


def test_land_then_auto_disarm_after_com_disarm_land() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    assert sim.vehicle.land().accepted
    sim.run(0.5)
    assert sim.vehicle.snapshot().landed_state == LandedState.LANDING
    sim.run_until(lambda s: s.vehicle.landed_state() == LandedState.ON_GROUND, 15.0)
    landed_at = sim.t_s
    assert sim.height_m == 0.0 and sim.vehicle.armed
    sim.tick()
    assert sim.ctrl.attitude is not None and sim.ctrl.attitude.thrust_N == MODEL.thrust_min_N
    sim.run_until(lambda s: not s.vehicle.armed, 5.0)
    assert sim.t_s - landed_at == pytest.approx(2.0, abs=0.05)
    assert "Disarmed after landing" in texts(sim)


def test_return_to_launch_sequence() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    north = 60.0
    lat = HOME.latitude_deg + north / 111_200.0
    assert sim.vehicle.reposition(lat, HOME.longitude_deg, HOME.altitude_amsl_m + 8.0, NAN).accepted
    sim.run_until(lambda s: abs(s.p[0] - north) < 0.3 and abs(s.height_m - 8.0) < 0.1, 40.0)
    assert sim.vehicle.return_to_launch().accepted
    phases, max_height = [], 0.0
    while sim.vehicle.armed:
        sim.tick()
        phase = sim.vehicle._navigator.return_phase
        if not phases or phases[-1][0] != phase:
            phases.append((phase, sim.height_m, math.hypot(sim.p[0], sim.p[1])))
        max_height = max(max_height, sim.height_m)
        assert sim.t_s < 200.0
    assert [p[0] for p in phases] == list(ReturnPhase)
    assert max_height == pytest.approx(30.0, abs=0.05)  # cone height 60 m > RTL_RETURN_ALT
    cruise = phases[1]
    assert cruise[1] == pytest.approx(30.0, abs=1.0) and cruise[2] > 55.0
    descend = phases[2]
    assert descend[2] < 1.0
    assert phases[3][1] == pytest.approx(10.0, abs=1.0)  # RTL_DESCEND_ALT
    assert math.hypot(sim.p[0], sim.p[1]) < 0.05 and sim.height_m == 0.0
    assert mode(sim) == FlightMode.RETURN


def test_goto_respects_cruise_speed_and_holds() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    sim.ctrl.record = True
    lat = HOME.latitude_deg + 100.0 / 111_200.0
    assert sim.vehicle.reposition(lat, HOME.longitude_deg, NAN, NAN).accepted
    assert mode(sim) == FlightMode.HOLD
    sim.run(30.0)
    assert sim.p[0] == pytest.approx(100.0, rel=0.01) and sim.height_m == pytest.approx(2.5, abs=0.01)
    speeds = [math.hypot(sp.velocity_ned_m_s[0], sp.velocity_ned_m_s[1]) for sp in sim.ctrl.setpoints]
    accs = [math.hypot(sp.acceleration_ned_m_s2[0], sp.acceleration_ned_m_s2[1]) for sp in sim.ctrl.setpoints]
    assert max(speeds) == pytest.approx(5.0, abs=1e-6)  # MPC_XY_CRUISE
    assert max(accs) <= 3.0 + 1e-6  # MPC_ACC_HOR
    sim.ctrl.setpoints.clear()
    assert sim.vehicle.change_speed(2.0).accepted
    assert sim.vehicle.reposition(HOME.latitude_deg, HOME.longitude_deg, NAN, NAN).accepted
    sim.run(5.0)
    assert max(math.hypot(*sp.velocity_ned_m_s[:2]) for sp in sim.ctrl.setpoints) == pytest.approx(2.0)


def test_reposition_refusals() -> None:
    sim = Sim()
    assert sim.vehicle.reposition(HOME.latitude_deg, HOME.longitude_deg, NAN, NAN).result == MavResult.DENIED
    sim.arm_and_takeoff()
    assert sim.vehicle.reposition(95.0, 8.0, NAN, NAN).result == MavResult.DENIED
    assert sim.vehicle.reposition(47.0, math.inf, NAN, NAN).result == MavResult.DENIED
    assert sim.vehicle.change_speed(-5.0).result == MavResult.DENIED
    assert sim.vehicle.change_speed(math.inf).result == MavResult.DENIED
    assert sim.vehicle.change_speed(NAN).accepted


def _position_target(north: float, down: float) -> OffboardPositionTarget:
    return OffboardPositionTarget((north, 0.0, down), NAN3, NAN3)


def test_offboard_needs_a_stream_and_tracks_it() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    refused = sim.vehicle.set_mode(FlightMode.OFFBOARD)
    assert refused.result == MavResult.TEMPORARILY_REJECTED and "stream" in refused.reason
    sim.vehicle.offboard_target(_position_target(3.0, -5.0))
    assert sim.vehicle.set_mode(FlightMode.OFFBOARD).accepted
    for _ in range(100):
        sim.vehicle.offboard_target(_position_target(3.0, -5.0))
        sim.run(0.05)
    assert mode(sim) == FlightMode.OFFBOARD
    assert sim.ctrl.setpoint.position_ned_m == (3.0, 0.0, -5.0)
    assert sim.p[0] == pytest.approx(3.0, abs=0.01)


@pytest.mark.parametrize(
    ("action", "expected"), [(0, FlightMode.HOLD), (4, FlightMode.LAND), (3, FlightMode.RETURN)]
)
def test_offboard_loss_applies_com_obl_rc_act(action: int, expected: FlightMode) -> None:
    sim = Sim(COM_OBL_RC_ACT=float(action))
    sim.arm_and_takeoff()
    sim.vehicle.offboard_target(_position_target(0.0, -4.0))
    assert sim.vehicle.set_mode(FlightMode.OFFBOARD).accepted
    sim.run(0.95)
    assert mode(sim) == FlightMode.OFFBOARD
    sim.run(0.1)
    assert mode(sim) == expected
    assert any(t.startswith("Offboard lost") for t in texts(sim))
    sim.vehicle.offboard_target(_position_target(0.0, -4.0))  # a late setpoint does not return
    sim.run(0.2)
    assert mode(sim) == expected


def test_offboard_attitude_target_goes_to_update_attitude() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    q = (math.cos(0.05), math.sin(0.05), 0.0, 0.0)  # 0.1 rad roll
    target = OffboardAttitudeTarget(q, (0.0, 0.0, 0.0), 0.5)
    sim.vehicle.offboard_target(target)
    assert sim.vehicle.set_mode(FlightMode.OFFBOARD).accepted
    sim.vehicle.offboard_target(target)
    sim.tick()
    command = sim.ctrl.attitude
    assert command.thrust_N == pytest.approx(0.5 * MODEL.thrust_max_N)
    assert command.roll_rad == pytest.approx(0.1) and command.pitch_rad == pytest.approx(0.0)
    sim.vehicle.offboard_target(OffboardAttitudeTarget(q, (0.0, 0.0, 0.0), math.inf))
    sim.run(1.1)  # the bad target was dropped: the stream counts as lost
    assert mode(sim) == FlightMode.HOLD


def test_datalink_loss_hold_delay_then_return_and_clearing() -> None:
    sim = Sim(NAV_DLL_ACT=2.0)
    sim.arm_and_takeoff()
    sim.inputs = healthy_inputs(last_gcs_heartbeat_t_s=sim.t_s)
    sim.run(10.05)
    assert mode(sim) == FlightMode.HOLD and sim.vehicle.snapshot().failsafe_active
    assert "Failsafe: datalink lost" in texts(sim)
    sim.run(4.8)
    assert mode(sim) == FlightMode.HOLD
    sim.run(0.3)
    assert mode(sim) == FlightMode.RETURN
    sim.inputs = healthy_inputs(last_gcs_heartbeat_t_s=sim.t_s)  # GCS back: RTL continues
    sim.run(1.0)
    assert mode(sim) == FlightMode.RETURN
    assert sim.vehicle.set_mode(FlightMode.HOLD).accepted  # a user mode change clears it
    sim.tick()
    assert mode(sim) == FlightMode.HOLD and not sim.vehicle.snapshot().failsafe_active


def test_never_seen_gcs_gives_no_datalink_failsafe() -> None:
    sim = Sim(NAV_DLL_ACT=2.0)
    sim.arm_and_takeoff()
    sim.run(20.0)
    assert mode(sim) == FlightMode.HOLD and not sim.vehicle.snapshot().failsafe_active


def _battery(fraction: float) -> BatteryState:
    return BatteryState(14.0, 10.0, fraction, 1.0)


def test_battery_escalation_and_emergency_landing_kept() -> None:
    sim = Sim(COM_LOW_BAT_ACT=3.0, NAV_DLL_ACT=2.0)
    sim.arm_and_takeoff()
    sim.inputs = healthy_inputs(battery=_battery(0.12))
    sim.tick()
    assert "Low battery level, return advised" in texts(sim) and mode(sim) == FlightMode.HOLD
    sim.inputs = healthy_inputs(battery=_battery(0.06))
    sim.tick()
    assert mode(sim) == FlightMode.HOLD and sim.vehicle.failsafe_state.delayed_action.name == "RTL"
    sim.run(5.1)
    assert mode(sim) == FlightMode.RETURN
    sim.inputs = healthy_inputs(battery=_battery(0.04), last_gcs_heartbeat_t_s=sim.t_s)
    sim.run(0.2)
    assert mode(sim) == FlightMode.LAND
    # a reading that recovers and a later datalink loss do not cancel the emergency landing
    sim.inputs = healthy_inputs(battery=_battery(0.5), last_gcs_heartbeat_t_s=sim.t_s - 11.0)
    sim.run(1.0)
    assert mode(sim) == FlightMode.LAND and sim.vehicle.snapshot().failsafe_active


def test_gps_loss_in_flight_lands() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    sim.inputs = healthy_inputs(gps=None)
    sim.tick()
    assert mode(sim) == FlightMode.LAND
    sim.run_until(lambda s: not s.vehicle.armed, 20.0)


def test_actuator_failure_triggers_com_act_fail_act() -> None:
    sim = Sim(COM_ACT_FAIL_ACT=3.0)
    sim.arm_and_takeoff()
    sim.inputs = healthy_inputs(actuator_failure=True)
    sim.tick()
    assert mode(sim) == FlightMode.HOLD
    sim.run(5.1)
    assert mode(sim) == FlightMode.RETURN


def test_geofence_breach_holds_and_terminate_is_final() -> None:
    sim = Sim(GF_MAX_VER_DIST=10.0)
    sim.arm_and_takeoff()
    assert sim.vehicle.reposition(NAN, NAN, HOME.altitude_amsl_m + 20.0, NAN).accepted
    sim.run_until(lambda s: s.vehicle.failsafe_state.active, 10.0)
    assert mode(sim) == FlightMode.HOLD and sim.height_m == pytest.approx(10.0, abs=0.3)
    sim.params["GF_ACTION"] = 4.0
    sim.vehicle.set_mode(FlightMode.HOLD)
    sim.params["GF_MAX_VER_DIST"] = 5.0
    sim.run(0.1)
    assert sim.command == MotorCommand((0.0, 0.0, 0.0, 0.0)) and not sim.vehicle.armed
    assert sim.vehicle.arm(force=True).result == MavResult.DENIED


def test_nan_estimate_never_reaches_the_plant_and_lands_after() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    sim.estimate_override = StateEstimate(sim.t_s, NAN3, ZERO3, LEVEL, ZERO3)
    for _ in range(20):
        sim.tick()
        assert isinstance(sim.command, MotorCommand)
        assert all(math.isfinite(u) and 0.0 < u < 1.0 for u in sim.command.normalised)
    sim.estimate_override = None
    sim.tick()
    assert mode(sim) == FlightMode.LAND and sim.vehicle.snapshot().failsafe_active


def test_nan_controller_output_is_replaced() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    sim.ctrl.output = NAN
    sim.tick()
    assert all(math.isfinite(u) for u in sim.command.normalised)
    assert "Non-finite control output" in texts(sim)


def test_idempotent_repeats() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    assert sim.vehicle.set_mode(FlightMode.HOLD).accepted
    hold_before = sim.vehicle._navigator.target_ned_m
    for _ in range(3):
        assert sim.vehicle.set_mode(FlightMode.HOLD).accepted
        sim.tick()
    assert sim.vehicle._navigator.target_ned_m == hold_before
    assert sim.vehicle.land().accepted
    sim.run(0.5)
    speed = sim.v[2]
    assert sim.vehicle.land().accepted
    sim.tick()
    assert sim.v[2] >= speed  # the descent was not restarted
    assert sim.vehicle.disarm(force=False).result == MavResult.DENIED  # in the air


def test_manual_and_mission_modes_refused() -> None:
    sim = Sim()
    manual = (FlightMode.POSCTL, FlightMode.ALTCTL, FlightMode.MANUAL, FlightMode.STABILIZED)
    for refused in (*manual, FlightMode.MISSION):
        outcome = sim.vehicle.set_mode(refused)
        assert outcome.result == MavResult.TEMPORARILY_REJECTED and outcome.reason
        assert mode(sim) == FlightMode.HOLD


def test_cost_per_update_with_fake_controller() -> None:
    sim = Sim(dt_s=0.004)
    sim.arm_and_takeoff()
    lat = HOME.latitude_deg + 200.0 / 111_200.0
    sim.vehicle.reposition(lat, HOME.longitude_deg, NAN, NAN)
    vehicle, inputs, n = sim.vehicle, sim.inputs, 2500
    estimates = [
        StateEstimate(sim.t_s + i * 0.004, (i * 0.01, 0.0, -2.5), (2.0, 0.0, 0.0), LEVEL, ZERO3)
        for i in range(n)
    ]
    start = time.perf_counter()
    for est in estimates:
        vehicle.update(est.t_s, est, inputs)
    per_update_us = (time.perf_counter() - start) / n * 1e6
    print(f"vehicle.update: {per_update_us:.1f} us per tick")
    assert per_update_us < 200.0
