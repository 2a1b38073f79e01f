"""The failsafe state machine alone, stepped on synthetic time (PX4 failsafe_test style)."""

from __future__ import annotations

import math

import pytest

from fcsitl.vehicle.failsafe import (
    Action,
    BatteryLevel,
    Cause,
    Failsafe,
    FailsafeFlags,
    battery_level,
    datalink_lost,
    geofence_breached,
    offboard_loss_action,
)
from fcsitl.vehicle.interface import FlightMode
from fcsitl.vehicle.params import VEHICLE_PARAM_DEFAULTS

DT = 0.01


def params(**overrides: float) -> dict[str, float]:
    out = dict(VEHICLE_PARAM_DEFAULTS)
    out.update(overrides)
    return out


class Stepper:
    def __init__(self, **overrides: float) -> None:
        self.fs = Failsafe()
        self.params = params(**overrides)
        self.t = 0.0
        self.flags = FailsafeFlags(armed=True, user_mode=FlightMode.HOLD)

    def step(self, seconds: float = DT, mode_changed: bool = False, **flags: object):
        self.flags = FailsafeFlags(**{**_asdict(self.flags), **flags})
        state = self.fs.update(self.t, self.flags, self.params, mode_changed)
        for _ in range(int(round(seconds / DT)) - 1):
            self.t += DT
            state = self.fs.update(self.t, self.flags, self.params, False)
        self.t += DT
        return state


def _asdict(flags: FailsafeFlags) -> dict[str, object]:
    return flags._asdict()


def test_hold_delay_then_action() -> None:
    s = Stepper(NAV_DLL_ACT=2)
    s.step(1.0)
    state = s.step(datalink_lost=True)
    assert state.action == Action.HOLD and state.delayed_action == Action.RTL
    assert state.cause == Cause.DATALINK_LOSS and state.active
    state = s.step(4.8)
    assert state.action == Action.HOLD
    state = s.step(0.3)
    assert state.action == Action.RTL and state.delayed_action == Action.NONE


def test_zero_delay_acts_at_once() -> None:
    s = Stepper(NAV_DLL_ACT=3, COM_FAIL_ACT_T=0.0)
    assert s.step(datalink_lost=True).action == Action.LAND


def test_condition_cleared_keeps_action_until_user_mode_change() -> None:
    s = Stepper(NAV_DLL_ACT=2, COM_FAIL_ACT_T=0.0)
    assert s.step(datalink_lost=True).action == Action.RTL
    assert s.step(1.0, datalink_lost=False).action == Action.RTL
    state = s.step(mode_changed=True)
    assert state.action == Action.NONE and not state.active
    assert any(e.text == "Failsafe cleared" for e in s.fs.events)


def test_user_takeover_while_condition_persists_until_new_failsafe() -> None:
    s = Stepper(NAV_DLL_ACT=2, COM_LOW_BAT_ACT=2)
    s.step(datalink_lost=True)
    state = s.step(1.0, mode_changed=True)  # the user switches mode during the hold delay
    assert state.action == Action.WARN and not state.active
    assert s.step(10.0).action == Action.WARN  # takeover sticks while the condition persists
    state = s.step(battery_level=BatteryLevel.CRITICAL)  # a new Hold-or-worse failsafe
    assert state.active


def test_battery_escalation_low_critical_emergency() -> None:
    s = Stepper(COM_LOW_BAT_ACT=3)
    state = s.step(battery_level=BatteryLevel.LOW)
    assert state.action == Action.WARN
    assert s.fs.events[-1].text == "Low battery level, return advised"
    state = s.step(battery_level=BatteryLevel.CRITICAL)
    assert state.action == Action.HOLD and state.delayed_action == Action.RTL
    assert s.step(5.1).action == Action.RTL
    state = s.step(battery_level=BatteryLevel.EMERGENCY)
    # the hold budget was spent by the first delay: no second 5 s hold
    assert state.delay_remaining_s < 0.1
    assert s.step(0.1).action == Action.LAND


def test_critical_landing_not_cancelled_by_weaker_failsafe() -> None:
    s = Stepper(COM_LOW_BAT_ACT=2, NAV_DLL_ACT=2, COM_FAIL_ACT_T=0.0)
    assert s.step(battery_level=BatteryLevel.CRITICAL).action == Action.LAND
    state = s.step(2.0, datalink_lost=True)
    assert state.action == Action.LAND and state.cause == Cause.BATTERY_CRITICAL


def test_terminate_is_final() -> None:
    s = Stepper(GF_ACTION=4)
    assert s.step(geofence_breached=True).action == Action.TERMINATE
    state = s.step(1.0, geofence_breached=False, armed=False, mode_changed=True)
    assert state.action == Action.TERMINATE


def test_geofence_hold_is_immediate_and_mode_switch_escapes() -> None:
    s = Stepper(GF_ACTION=2)
    state = s.step(geofence_breached=True)
    assert state.action == Action.HOLD and state.delayed_action == Action.NONE
    assert s.step(mode_changed=True).action == Action.WARN


def test_disarmed_has_no_failsafe_and_disarm_clears() -> None:
    s = Stepper(NAV_DLL_ACT=2, COM_FAIL_ACT_T=0.0)
    assert s.step(armed=False, datalink_lost=True).action == Action.NONE
    assert s.step(armed=True).action == Action.RTL
    s.step(datalink_lost=False)
    assert s.step(armed=False).action == Action.NONE
    assert s.step(armed=True).action == Action.NONE


def test_datalink_loss_ignored_in_land_mode() -> None:
    s = Stepper(NAV_DLL_ACT=2)
    assert s.step(datalink_lost=True, user_mode=FlightMode.LAND).action == Action.NONE


@pytest.mark.parametrize(
    ("flag", "value", "overrides", "expected"),
    [
        ("datalink_lost", True, {"NAV_DLL_ACT": 1}, Action.HOLD),
        ("datalink_lost", True, {"NAV_DLL_ACT": 3}, Action.LAND),
        ("datalink_lost", True, {"NAV_DLL_ACT": 6}, Action.DISARM),
        ("datalink_lost", True, {"NAV_DLL_ACT": 0}, Action.NONE),
        ("geofence_breached", True, {"GF_ACTION": 0}, Action.NONE),
        ("geofence_breached", True, {"GF_ACTION": 1}, Action.WARN),
        ("geofence_breached", True, {"GF_ACTION": 3}, Action.RTL),
        ("geofence_breached", True, {"GF_ACTION": 5}, Action.LAND),
        ("battery_level", BatteryLevel.CRITICAL, {"COM_LOW_BAT_ACT": 0}, Action.WARN),
        ("battery_level", BatteryLevel.EMERGENCY, {"COM_LOW_BAT_ACT": 3}, Action.LAND),
        ("gps_lost", True, {}, Action.LAND),
        ("actuator_failure", True, {"COM_ACT_FAIL_ACT": 0}, Action.WARN),
        ("actuator_failure", True, {"COM_ACT_FAIL_ACT": 1}, Action.HOLD),
        ("actuator_failure", True, {"COM_ACT_FAIL_ACT": 2}, Action.LAND),
        ("actuator_failure", True, {"COM_ACT_FAIL_ACT": 3}, Action.RTL),
        ("actuator_failure", True, {"COM_ACT_FAIL_ACT": 4}, Action.TERMINATE),
        ("estimate_invalid", True, {}, Action.LAND),
    ],
)
def test_trigger_to_action_mapping(flag: str, value: object, overrides: dict, expected: Action) -> None:
    s = Stepper(COM_FAIL_ACT_T=0.0, **overrides)
    assert s.step(**{flag: value}).action == expected


def test_condition_helpers() -> None:
    p = params(GF_MAX_HOR_DIST=100.0, GF_MAX_VER_DIST=50.0)
    assert not datalink_lost(100.0, None, p)
    assert not datalink_lost(10.0, 0.5, p) and datalink_lost(10.6, 0.5, p)
    assert battery_level(math.nan, p) == BatteryLevel.NONE
    assert battery_level(0.5, p) == BatteryLevel.NONE
    assert battery_level(0.15, p) == BatteryLevel.LOW
    assert battery_level(0.06, p) == BatteryLevel.CRITICAL
    assert battery_level(0.05, p) == BatteryLevel.EMERGENCY
    home = (0.0, 0.0, 0.0)
    assert not geofence_breached((60.0, 70.0, -49.0), home, p)
    assert geofence_breached((80.0, 70.0, -10.0), home, p)
    assert geofence_breached((0.0, 0.0, -51.0), home, p)
    assert not geofence_breached((1e4, 0.0, -1e4), home, params())


@pytest.mark.parametrize(
    ("value", "expected"),
    [(0, Action.HOLD), (1, Action.HOLD), (2, Action.HOLD), (3, Action.RTL), (4, Action.LAND),
     (5, Action.HOLD), (6, Action.TERMINATE), (7, Action.DISARM)],
)
def test_offboard_loss_action_without_rc(value: int, expected: Action) -> None:
    assert offboard_loss_action(params(COM_OBL_RC_ACT=value)) == expected
