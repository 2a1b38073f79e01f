"""CascadeController: position law -> attitude law -> actuator stage (base.FlightController).

`update` runs at the tick rate (the attitude-loop rate, tick_dt_s); the position law runs
every `position_divider` ticks with dt = position_divider * tick_dt_s. The wrench actually
applied (after allocation and saturation) is remembered and passed to both laws on their next
update, so their observers see the applied input (nptsm.md 9.4).

Safety: if a law returns a non-finite value, the command is replaced by a safe one (level
attitude at the current heading and hover thrust, or zero torques), the law is reset and the
event is counted in internals().extra["nonfinite_events"]. NaN never reaches the plant.
"""

from __future__ import annotations

import math

from fcsitl.control.allocation import ActuatorStage
from fcsitl.control.base import AttitudeLaw, PositionLaw, VehicleModel
from fcsitl.control.heading import yaw_of
from fcsitl.control.types import (
    AppliedWrench,
    AttitudeCommand,
    ControllerInternals,
    StateEstimate,
    TrajectorySetpoint,
    estimate_finite,
)
from sim.types import PlantCommand

_isfinite = math.isfinite


def _advanced(command: AttitudeCommand, dt_s: float) -> AttitudeCommand:
    """The position law's last command moved `dt_s` (s) along its own reference Euler rates:
    between position-loop samples the attitude reference keeps moving as its rate feed-forward
    says, instead of a held value that contradicts it."""
    roll_rate, pitch_rate, yaw_rate = command.euler_rate_rad_s
    if roll_rate == 0.0 and pitch_rate == 0.0 and yaw_rate == 0.0:
        return command
    return command._replace(roll_rad=command.roll_rad + roll_rate * dt_s,
                            pitch_rad=command.pitch_rad + pitch_rate * dt_s,
                            yaw_rad=command.yaw_rad + yaw_rate * dt_s)


class CascadeController:
    """FlightController composed of (PositionLaw, AttitudeLaw, actuator stage)."""

    def __init__(
        self,
        name: str,
        position_law: PositionLaw,
        attitude_law: AttitudeLaw,
        actuator: ActuatorStage,
        model: VehicleModel,
        tick_dt_s: float,
        position_divider: int,
    ) -> None:
        if tick_dt_s <= 0.0 or position_divider < 1:
            raise ValueError("need tick_dt_s > 0 and position_divider >= 1")
        self.name = name
        self.tick_dt_s = tick_dt_s
        self.position_divider = position_divider
        self.position_law = position_law
        self.attitude_law = attitude_law
        self.actuator = actuator
        self._hover_N = model.mass_kg * model.gravity_m_s2
        self._applied = AppliedWrench(thrust_N=self._hover_N, torque_frd_Nm=(0.0, 0.0, 0.0))
        self._command = AttitudeCommand(self._hover_N, 0.0, 0.0, 0.0)
        self._tick = 0
        self._position_idle = False  # attitude-only ticks since the last position update
        self._nonfinite_events = 0
        self._internals: ControllerInternals | None = None  # built once per tick, on demand

    def reset(self, estimate: StateEstimate) -> None:
        """Re-arm both laws at the estimate; the next tick runs the position law."""
        self.position_law.reset(estimate)
        self.attitude_law.reset(estimate)
        self._applied = AppliedWrench(thrust_N=self._hover_N, torque_frd_Nm=(0.0, 0.0, 0.0))
        heading = yaw_of(estimate.quaternion_wxyz)
        self._command = AttitudeCommand(self._hover_N, 0.0, 0.0, heading if _isfinite(heading) else 0.0)
        self._tick = 0
        self._position_idle = False
        self._internals = None

    def _safe_command(self, estimate: StateEstimate) -> AttitudeCommand:
        self._nonfinite_events += 1
        self.position_law.reset(estimate)
        heading = yaw_of(estimate.quaternion_wxyz)
        return AttitudeCommand(self._hover_N, 0.0, 0.0, heading if _isfinite(heading) else 0.0)

    def update(self, estimate: StateEstimate, setpoint: TrajectorySetpoint) -> PlantCommand:
        """One tick: position law on its divider, attitude law, allocation -> plant command.
        After attitude-only ticks the position law restarts at the estimate (its observers and
        differentiators hold nothing from before the bypass) and runs at once."""
        self._internals = None
        if not estimate_finite(estimate):
            return self._hover_tick()
        if self._position_idle:
            self._position_idle = False
            self.position_law.reset(estimate)
            self._tick = 0
        phase = self._tick % self.position_divider
        if phase == 0:
            cmd = self.position_law.update(
                self.tick_dt_s * self.position_divider, estimate, setpoint, self._applied
            )
            if not (
                _isfinite(cmd.thrust_N) and _isfinite(cmd.roll_rad)
                and _isfinite(cmd.pitch_rad) and _isfinite(cmd.yaw_rad)
            ):
                cmd = self._safe_command(estimate)
            self._command = command = cmd
        else:
            command = _advanced(self._command, phase * self.tick_dt_s)
        self._tick += 1
        return self._attitude_tick(estimate, command)

    def update_attitude(self, estimate: StateEstimate, command: AttitudeCommand) -> PlantCommand:
        """Attitude-only tick (offboard attitude targets): bypasses the position law."""
        self._internals = None
        self._position_idle = True
        if not estimate_finite(estimate):
            return self._hover_tick()
        if not (
            _isfinite(command.thrust_N) and _isfinite(command.roll_rad)
            and _isfinite(command.pitch_rad) and _isfinite(command.yaw_rad)
        ):
            command = self._safe_command(estimate)
        self._command = command
        return self._attitude_tick(estimate, command)

    def _hover_tick(self) -> PlantCommand:
        """Non-finite estimate: hover thrust, zero torques, laws untouched."""
        self._nonfinite_events += 1
        plant_command, self._applied = self.actuator.apply(self._hover_N, 0.0, 0.0, 0.0)
        return plant_command

    def _attitude_tick(self, estimate: StateEstimate, command: AttitudeCommand) -> PlantCommand:
        tx, ty, tz = self.attitude_law.update(self.tick_dt_s, estimate, command, self._applied)
        thrust = command.thrust_N
        if not (_isfinite(tx) and _isfinite(ty) and _isfinite(tz)):
            self._nonfinite_events += 1
            self.attitude_law.reset(estimate)
            tx = ty = tz = 0.0
        plant_command, self._applied = self.actuator.apply(thrust, tx, ty, tz)
        return plant_command

    @property
    def observer_predefined_time_s(self) -> float | None:
        """Largest observer predefined time T0 of the two loops (s); None without PT observers."""
        times = [
            t for law in (self.position_law, self.attitude_law)
            if (t := getattr(law, "observer_predefined_time_s", None)) is not None
        ]
        return max(times) if times else None

    def applied(self) -> AppliedWrench:
        """The wrench applied by the last tick."""
        return self._applied

    def internals(self) -> ControllerInternals:
        """Merged disturbance estimates, sliding variables (x, y, z, roll, pitch, yaw) and the
        laws' own "extra" figures (e.g. event counts), next to the cascade's; built once per tick
        (callers must not modify it)."""
        if self._internals is not None:
            return self._internals
        pos = self.position_law.internals()
        att = self.attitude_law.internals()
        self._internals = ControllerInternals(
            disturbance_estimate={
                **pos.get("disturbance_estimate", {}), **att.get("disturbance_estimate", {})
            },
            sliding={**pos.get("sliding", {}), **att.get("sliding", {})},
            extra={
                **pos.get("extra", {}),
                **att.get("extra", {}),
                "nonfinite_events": float(self._nonfinite_events),
                "thrust_cmd_N": self._command.thrust_N,
                "roll_cmd_rad": self._command.roll_rad,
                "pitch_cmd_rad": self._command.pitch_rad,
                "yaw_cmd_rad": self._command.yaw_rad,
            },
        )
        return self._internals
