"""Failsafe state machine (PX4 commander failsafe semantics, simplified), pure on explicit time.

Each tick the vehicle passes the current failure conditions (`FailsafeFlags`) and whether the
user changed mode; `Failsafe.update` returns the `FailsafeState` to apply. Rules, as PX4:
- Every cause owns one entry with an action, a clear condition and a takeover rule. The most
  severe action of all entries wins (None < Warn < Hold < Return < Land < Disarm < Terminate),
  so a critical landing is never cancelled by a later, weaker failsafe.
- Hold delay: a new non-warning action whose takeover rule is "auto" starts a delay of
  COM_FAIL_ACT_T seconds during which the vehicle holds; then the action runs. The delay budget
  is consumed while holding and refills slowly (1/4 rate), so an escalation right after a
  delayed failsafe acts at once.
- Clearing: "when the condition clears" entries go away with their condition; "on mode change
  or disarm" entries stay after the condition clears until the user changes mode or the vehicle
  disarms/arms; "never" stays (Terminate is final).
- User takeover: a user mode change while an action runs (and the cause allows it) hands
  control back (the action becomes Warn) until a new Hold-or-worse failsafe triggers.
Offboard loss is a mode fallback (the user's mode is replaced), see `offboard_loss_action`.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

from fcsitl.vehicle.events import Severity, StatusEvent
from fcsitl.vehicle.interface import FlightMode
from fcsitl.vehicle.params import param


class Action(enum.IntEnum):
    """Failsafe actions by increasing severity (PX4 order, without manual fallbacks)."""

    NONE = 0
    WARN = 1
    HOLD = 2
    RTL = 3
    LAND = 4
    DISARM = 5
    TERMINATE = 6


class Clear(enum.Enum):
    WHEN_CONDITION_CLEARS = 0
    ON_MODE_CHANGE_OR_DISARM = 1
    NEVER = 2


class Takeover(enum.IntEnum):
    """How the user may take over (ordered from permissive to restrictive)."""

    ALWAYS = 0
    MODE_SWITCH_ONLY = 1
    AUTO = 2  # delayed by COM_FAIL_ACT_T, then ALWAYS
    NEVER = 3


class Cause(enum.Enum):
    DATALINK_LOSS = "datalink lost"
    GEOFENCE = "geofence breached"
    BATTERY_LOW = "battery low"
    BATTERY_CRITICAL = "battery critical"
    BATTERY_EMERGENCY = "battery emergency"
    GPS_LOSS = "GPS lost"
    ACTUATOR_FAILURE = "actuator failure"
    ESTIMATE_INVALID = "estimate invalid"


class BatteryLevel(enum.IntEnum):
    NONE = 0
    LOW = 1
    CRITICAL = 2
    EMERGENCY = 3


ACTION_MODE: dict[Action, FlightMode] = {
    Action.HOLD: FlightMode.HOLD,
    Action.RTL: FlightMode.RETURN,
    Action.LAND: FlightMode.LAND,
}

_ACTION_NAME = {
    Action.HOLD: "Hold",
    Action.RTL: "Return",
    Action.LAND: "Land",
    Action.DISARM: "Disarm",
    Action.TERMINATE: "Terminate",
}


class FailsafeFlags(NamedTuple):
    """Failure conditions at one instant (computed by the vehicle from its inputs)."""

    armed: bool
    user_mode: FlightMode
    datalink_lost: bool = False
    geofence_breached: bool = False
    battery_level: BatteryLevel = BatteryLevel.NONE
    gps_lost: bool = False
    actuator_failure: bool = False
    estimate_invalid: bool = False


class FailsafeState(NamedTuple):
    """What to apply now. delayed_action is the action that follows the current Hold delay."""

    action: Action = Action.NONE
    delayed_action: Action = Action.NONE
    cause: Cause | None = None
    delay_remaining_s: float = 0.0

    @property
    def active(self) -> bool:
        """True while a failsafe overrides the user's mode (Hold or worse)."""
        return self.action >= Action.HOLD


@dataclass(frozen=True, slots=True)
class _Options:
    action: Action
    clear: Clear = Clear.WHEN_CONDITION_CLEARS
    takeover: Takeover = Takeover.AUTO


@dataclass(slots=True)
class _Entry:
    action: Action
    clear: Clear
    takeover: Takeover
    failing: bool


# --- condition helpers (pure functions of the inputs and parameters) --------------------------


def datalink_lost(
    t_s: float, last_gcs_heartbeat_t_s: float | None, params: Mapping[str, float]
) -> bool:
    """GCS lost after COM_DL_LOSS_T s without heartbeat; never lost if no GCS was ever seen."""
    if last_gcs_heartbeat_t_s is None:
        return False
    return t_s - last_gcs_heartbeat_t_s > param(params, "COM_DL_LOSS_T")


def battery_level(remaining_fraction: float, params: Mapping[str, float]) -> BatteryLevel:
    """Warning level of a battery at `remaining_fraction` (0..1, NaN = unknown -> NONE)."""
    if not math.isfinite(remaining_fraction):
        return BatteryLevel.NONE
    if remaining_fraction <= param(params, "BAT_EMERGEN_THR"):
        return BatteryLevel.EMERGENCY
    if remaining_fraction <= param(params, "BAT_CRIT_THR"):
        return BatteryLevel.CRITICAL
    if remaining_fraction <= param(params, "BAT_LOW_THR"):
        return BatteryLevel.LOW
    return BatteryLevel.NONE


def geofence_breached(
    position_ned_m: tuple[float, float, float],
    home_ned_m: tuple[float, float, float],
    params: Mapping[str, float],
) -> bool:
    """Outside the home cylinder: GF_MAX_HOR_DIST (m) / GF_MAX_VER_DIST (m above home); 0 = off."""
    hor_max = param(params, "GF_MAX_HOR_DIST")
    ver_max = param(params, "GF_MAX_VER_DIST")
    if hor_max > 0.0:
        dn = position_ned_m[0] - home_ned_m[0]
        de = position_ned_m[1] - home_ned_m[1]
        if math.hypot(dn, de) > hor_max:
            return True
    return ver_max > 0.0 and home_ned_m[2] - position_ned_m[2] > ver_max


def offboard_loss_action(params: Mapping[str, float]) -> Action:
    """COM_OBL_RC_ACT without RC: Position/Altitude/Stabilized fall back to Hold (as PX4)."""
    value = int(param(params, "COM_OBL_RC_ACT"))
    actions = {3: Action.RTL, 4: Action.LAND, 6: Action.TERMINATE, 7: Action.DISARM}
    return actions.get(value, Action.HOLD)


# --- per-cause options from the PX4 parameters ------------------------------------------------


def _datalink_options(value: int) -> _Options | None:
    omc = Clear.ON_MODE_CHANGE_OR_DISARM
    return {
        1: _Options(Action.HOLD, omc),
        2: _Options(Action.RTL, omc),
        3: _Options(Action.LAND, omc),
        5: _Options(Action.TERMINATE, Clear.NEVER, Takeover.NEVER),
        6: _Options(Action.DISARM, Clear.WHEN_CONDITION_CLEARS, Takeover.NEVER),
    }.get(value)


def _geofence_options(value: int) -> _Options | None:
    omc = Clear.ON_MODE_CHANGE_OR_DISARM
    return {
        1: _Options(Action.WARN),
        2: _Options(Action.HOLD, omc, Takeover.MODE_SWITCH_ONLY),
        3: _Options(Action.RTL, omc),
        4: _Options(Action.TERMINATE, Clear.NEVER, Takeover.NEVER),
        5: _Options(Action.LAND, omc),
    }.get(value)


def _battery_options(level: BatteryLevel, value: int) -> _Options:
    if level == BatteryLevel.LOW or value == 0:
        return _Options(Action.WARN)
    if level == BatteryLevel.CRITICAL:
        return _Options(Action.LAND if value == 2 else Action.RTL)
    return _Options(Action.RTL if value == 1 else Action.LAND)


def _actuator_options(value: int) -> _Options:
    omc = Clear.ON_MODE_CHANGE_OR_DISARM
    return {
        1: _Options(Action.HOLD),
        2: _Options(Action.LAND, omc),
        3: _Options(Action.RTL, omc),
        4: _Options(Action.TERMINATE, Clear.NEVER),
    }.get(value, _Options(Action.WARN))


_BATTERY_CAUSE = {
    BatteryLevel.LOW: Cause.BATTERY_LOW,
    BatteryLevel.CRITICAL: Cause.BATTERY_CRITICAL,
    BatteryLevel.EMERGENCY: Cause.BATTERY_EMERGENCY,
}

_WARN_TEXT = {
    Cause.BATTERY_LOW: (Severity.WARNING, "Low battery level, return advised"),
    Cause.BATTERY_CRITICAL: (Severity.CRITICAL, "Critical battery level, land now"),
    Cause.BATTERY_EMERGENCY: (Severity.EMERGENCY, "Emergency battery level, land immediately"),
}


def _conditions(flags: FailsafeFlags, params: Mapping[str, float]) -> dict[Cause, _Options]:
    """Active causes and their options for the current flags (only while armed)."""
    out: dict[Cause, _Options] = {}
    if not flags.armed:
        return out
    if flags.datalink_lost and flags.user_mode != FlightMode.LAND:
        options = _datalink_options(int(param(params, "NAV_DLL_ACT")))
        if options is not None:
            out[Cause.DATALINK_LOSS] = options
    if flags.geofence_breached:
        options = _geofence_options(int(param(params, "GF_ACTION")))
        if options is not None:
            out[Cause.GEOFENCE] = options
    if flags.battery_level != BatteryLevel.NONE:
        out[_BATTERY_CAUSE[flags.battery_level]] = _battery_options(
            flags.battery_level, int(param(params, "COM_LOW_BAT_ACT"))
        )
    if flags.gps_lost and flags.user_mode != FlightMode.LAND:
        out[Cause.GPS_LOSS] = _Options(Action.LAND, Clear.WHEN_CONDITION_CLEARS, Takeover.ALWAYS)
    if flags.actuator_failure:
        out[Cause.ACTUATOR_FAILURE] = _actuator_options(int(param(params, "COM_ACT_FAIL_ACT")))
    if flags.estimate_invalid:
        out[Cause.ESTIMATE_INVALID] = _Options(
            Action.LAND, Clear.ON_MODE_CHANGE_OR_DISARM, Takeover.MODE_SWITCH_ONLY
        )
    return out


class Failsafe:
    """The failsafe state machine. Call `update` once per tick; drain `events` for STATUSTEXT."""

    def __init__(self) -> None:
        self._entries: dict[Cause, _Entry] = {}
        self._last_t_s: float | None = None
        self._last_armed = False
        self._delay_s = 0.0
        self._start_delay_s: float | None = None
        self._selected = Action.NONE
        self._takeover = False
        self.state = FailsafeState()
        self.events: list[StatusEvent] = []

    def update(
        self, t_s: float, flags: FailsafeFlags, params: Mapping[str, float], user_mode_changed: bool
    ) -> FailsafeState:
        """Advance to time `t_s` (s) with the current flags; returns the state to apply."""
        configured_delay_s = max(0.0, param(params, "COM_FAIL_ACT_T"))
        if self._start_delay_s is None:
            self._start_delay_s = configured_delay_s
        self._start_delay_s = min(self._start_delay_s, configured_delay_s)
        dt_s = 0.0 if self._last_t_s is None else max(0.0, t_s - self._last_t_s)
        self._last_t_s = t_s

        if flags.armed != self._last_armed:
            self._remove_cleared(Clear.ON_MODE_CHANGE_OR_DISARM)
            self._takeover = False
        self._last_armed = flags.armed
        if user_mode_changed or self._takeover:
            self._remove_cleared(Clear.ON_MODE_CHANGE_OR_DISARM)
        self._delay_s = max(0.0, self._delay_s - dt_s)

        self._check_conditions(_conditions(flags, params), configured_delay_s)
        state = self._select(flags.armed, user_mode_changed)

        if state.delayed_action != Action.NONE:
            self._start_delay_s = max(0.0, self._start_delay_s - dt_s)
        else:
            self._start_delay_s = min(configured_delay_s, self._start_delay_s + dt_s / 4.0)
        self._notify(state)
        self._selected = state.action
        self.state = state
        return state

    def _remove_cleared(self, clear: Clear) -> None:
        for cause in [c for c, e in self._entries.items() if e.clear == clear and not e.failing]:
            del self._entries[cause]

    def _check_conditions(self, active: dict[Cause, _Options], configured_delay_s: float) -> None:
        for cause, options in active.items():
            entry = self._entries.get(cause)
            if entry is not None:
                entry.failing = True
                entry.action = options.action
                continue
            takeover = options.takeover
            if takeover == Takeover.AUTO:
                if configured_delay_s > 0.1:
                    if options.action != Action.WARN and self._delay_s == 0.0:
                        self._delay_s = self._start_delay_s or 0.0
                    takeover = Takeover.ALWAYS
                else:
                    takeover = Takeover.MODE_SWITCH_ONLY
            self._entries[cause] = _Entry(options.action, options.clear, takeover, True)
            if options.action >= Action.HOLD:
                self._takeover = False
            if cause in _WARN_TEXT and options.action == Action.WARN:
                self.events.append(StatusEvent(*_WARN_TEXT[cause]))
            else:
                self.events.append(StatusEvent(Severity.CRITICAL, f"Failsafe: {cause.value}"))
        for cause in [c for c in self._entries if c not in active]:
            entry = self._entries[cause]
            if entry.clear == Clear.WHEN_CONDITION_CLEARS:
                del self._entries[cause]
            else:
                entry.failing = False

    def _select(self, armed: bool, user_mode_changed: bool) -> FailsafeState:
        if self._selected == Action.TERMINATE:
            return FailsafeState(Action.TERMINATE, cause=self.state.cause)
        if not armed:
            return FailsafeState()
        action, cause, takeover = Action.NONE, None, Takeover.ALWAYS
        for entry_cause, entry in self._entries.items():
            takeover = max(takeover, entry.takeover)
            if entry.action > action:
                action, cause = entry.action, entry_cause
        delayed = Action.NONE
        if (
            self._delay_s > 0.0
            and not self._takeover
            and takeover <= Takeover.MODE_SWITCH_ONLY
            and Action.WARN < action < Action.DISARM
        ):
            delayed, action, takeover = action, Action.HOLD, Takeover.MODE_SWITCH_ONLY
        wants_takeover = user_mode_changed and self._selected == action
        if (
            Action.HOLD <= action <= Action.LAND
            and takeover <= Takeover.MODE_SWITCH_ONLY
            and (self._takeover or wants_takeover)
        ):
            if not self._takeover:
                self.events.append(StatusEvent(Severity.INFO, "Failsafe: user took over"))
            self._takeover = True
            return FailsafeState(Action.WARN, cause=cause)
        return FailsafeState(action, delayed, cause, self._delay_s if delayed else 0.0)

    def _notify(self, state: FailsafeState) -> None:
        if state.action > self._selected and state.action >= Action.HOLD:
            if state.delayed_action != Action.NONE:
                text = (
                    f"Failsafe: Hold, then {_ACTION_NAME[state.delayed_action]}"
                    f" in {state.delay_remaining_s:.0f} s"
                )
            else:
                text = f"Failsafe activated: {_ACTION_NAME[state.action]}"
            self.events.append(StatusEvent(Severity.CRITICAL, text))
        elif self._selected >= Action.HOLD and state.action < Action.HOLD and not self._takeover:
            self.events.append(StatusEvent(Severity.INFO, "Failsafe cleared"))
