"""The plant facade: one quadrotor stepped at a fixed dt with faults, wind and disturbances.

In: `MotorCommand` (normalised per motor, NaN = stopped) or `WrenchCommand` (idealised
thrust + body torques, clipped to optional `WrenchLimits`). Out: `truth` (TruthState, for
telemetry/logs/tests only), the battery, and the pieces sensors need. Per step (dt_s):
    1. motor faults (FaultSet) -> effective setpoints / effectiveness / bias (cached until
       the next fault edge), motor lag solved exactly (sim/rotors.py)
    2. actuator disturbances (seed 003: through the motor time constant) added to the rotor
       wrench; disturbances (sim/disturbance.py) and wind (+ seeded gusts) evaluated at the
       step start
    3. ground-contact rule (sim/ground.py), then one RK4 step of sim/rigid_body.py
Time is k * dt_s with an integer step counter k. Same airframe, configuration, commands
and seed give bit-identical trajectories. No I/O, no wall clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.airframe import Airframe
from sim.battery import Battery, rotor_shaft_power_W
from sim.disturbance import (
    ActuatorDisturbance,
    ActuatorDisturbanceState,
    Disturbance,
    DisturbanceField,
    GustState,
    Wind,
)
from sim.faults import FaultSet
from sim.ground import GroundConfig, level_keep_heading
from sim.ops import FLOAT_OPS
from sim.rigid_body import make_rk4_step
from sim.rotors import make_rotor_stage, make_setpoint_stage
from sim.types import MotorCommand, PlantCommand, TruthState, Vec3, WrenchCommand

ZERO3: Vec3 = (0.0, 0.0, 0.0)

NAN = math.nan


@dataclass(frozen=True, slots=True)
class InitialState:
    """Initial rigid-body state. rotor_speed_rad_s None: hover speed when airborne, else 0."""

    position_ned_m: Vec3 = (0.0, 0.0, 0.0)
    velocity_ned_m_s: Vec3 = (0.0, 0.0, 0.0)
    quaternion_wxyz: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    angular_velocity_frd_rad_s: Vec3 = (0.0, 0.0, 0.0)
    rotor_speed_rad_s: tuple[float, float, float, float] | None = None


@dataclass(frozen=True, slots=True)
class WrenchLimits:
    """Saturation of idealised actuation: thrust range (N) and |torque| per body axis (N m)."""

    thrust_min_N: float
    thrust_max_N: float
    torque_max_frd_Nm: Vec3


class Plant:
    """One simulated quadrotor (module docstring)."""

    def __init__(
        self,
        airframe: Airframe,
        rng: np.random.Generator,
        *,
        dt_s: float = 0.001,
        initial: InitialState = InitialState(),
        faults: FaultSet | None = None,
        disturbances: list[Disturbance] | tuple[Disturbance, ...] = (),
        wind: Wind = Wind(),
        ground: GroundConfig = GroundConfig(),
        wrench_limits: WrenchLimits | None = None,
        battery_period_s: float = 0.01,
        actuator_disturbances: list[ActuatorDisturbance] | tuple[ActuatorDisturbance, ...] = (),
    ) -> None:
        if not dt_s > 0.0:
            raise ValueError(f"dt_s must be > 0 (got {dt_s})")
        self.airframe = airframe
        self.dt_s = dt_s
        self.ground = ground
        self.wrench_limits = wrench_limits
        self.faults = faults if faults is not None else FaultSet()
        self._rng = rng
        self._body = airframe.rigid_body_params()
        self._rotor = airframe.rotor_params()
        self._inv_m = 1.0 / airframe.mass_kg
        self._neg2_inv_m = -2.0 / airframe.mass_kg
        self._ground_z = ground.z_ned_m if ground.enabled else math.inf
        self._g = airframe.gravity_m_s2
        self._rk4 = make_rk4_step(self._body, FLOAT_OPS, dt_s)
        self._rotor_stage = make_rotor_stage(self._rotor, dt_s, FLOAT_OPS)
        self._setpoints = make_setpoint_stage(self._rotor, FLOAT_OPS)
        self._disturbance = DisturbanceField(list(disturbances), airframe.mass_kg, self._body.inertia_matrix())
        self._actuator_disturbance = ActuatorDisturbanceState(
            list(actuator_disturbances), self._rotor.time_constant_s, dt_s
        )
        self.set_wind(wind)
        self.battery = Battery(airframe.battery)
        self._battery_every = max(1, round(battery_period_s / dt_s))

        s = (
            *initial.position_ned_m,
            *initial.velocity_ned_m_s,
            *_unit(initial.quaternion_wxyz),
            *initial.angular_velocity_frd_rad_s,
        )
        self._on_ground = ground.enabled and s[2] >= ground.z_ned_m - 1.0e-9
        if self._on_ground:
            s = (s[0], s[1], ground.z_ned_m, 0.0, 0.0, 0.0, *s[6:10], 0.0, 0.0, 0.0)
        self._s: tuple = tuple(float(v) for v in s)
        if initial.rotor_speed_rad_s is not None:
            self._w = tuple(float(w) for w in initial.rotor_speed_rad_s)
        else:
            w0 = 0.0 if self._on_ground else airframe.hover_rotor_speed_rad_s()
            self._w = (w0,) * self._rotor.count
        self._k = 0
        self._touchdown_speed = NAN
        self._s_prev = self._s
        self._thrusts: tuple = (0.0,) * self._rotor.count
        self._wrench: tuple = (0.0, 0.0, 0.0, 0.0)
        self._dist_force: Vec3 = (0.0, 0.0, 0.0)
        self._dist_torque: Vec3 = (0.0, 0.0, 0.0)
        self._wind_now: Vec3 = self._wind_const
        self._truth: TruthState | None = None
        # Command / fault caches.
        self._command: PlantCommand | None = None
        self._motor_mode = True
        self._u: tuple = (NAN,) * self._rotor.count
        self._captured: dict[int, float] = {}
        self._effects = self.faults.motor_effects(0.0, self._rotor.count)
        self._overrides = False
        self._fault_version = -1
        self._fault_next_s = -math.inf
        self._sp: tuple = (0.0,) * self._rotor.count
        self._rho: tuple | None = None
        self._bias: tuple | None = None
        self._w_fixed: tuple | None = None

    # ------------------------------------------------------------------ run-time changes
    def set_wind(self, wind: Wind) -> None:
        """Replace the wind model (constant + turbulence, seeded from the plant's rng)."""
        self.wind = wind
        self._wind_const = tuple(float(v) for v in wind.constant_ned_m_s)
        turb = wind.turbulence
        active = turb is not None and any(s > 0.0 for s in turb.sigma_ned_m_s)
        self._gust = GustState(turb, self.dt_s, self._rng) if active else None

    def set_disturbances(self, disturbances: list[Disturbance]) -> None:
        """Replace the external disturbances."""
        self._disturbance.set(disturbances)

    def set_actuator_disturbances(self, disturbances: list[ActuatorDisturbance]) -> None:
        """Replace the actuator disturbances (their filter state restarts at 0)."""
        self._actuator_disturbance = ActuatorDisturbanceState(
            list(disturbances), self._rotor.time_constant_s, self.dt_s
        )

    @property
    def disturbances(self) -> list[Disturbance]:
        """The disturbances in force."""
        return list(self._disturbance.disturbances)

    # ------------------------------------------------------------------ state access
    @property
    def t_s(self) -> float:
        """Simulated time, s (k * dt_s)."""
        return self._k * self.dt_s

    @property
    def state(self) -> tuple:
        """Raw 13-value rigid-body state (sim/rigid_body.py layout)."""
        return self._s

    @property
    def on_ground(self) -> bool:
        """True while held by the ground."""
        return self._on_ground

    @property
    def rotor_speed_rad_s(self) -> tuple:
        """Rotor speeds, rad/s."""
        return tuple(self._w)

    @property
    def acceleration_ned_m_s2(self) -> Vec3:
        """Mean acceleration over the last step, (v_k - v_{k-1}) / dt (0 while landed)."""
        new, old = self._s, self._s_prev
        inv_dt = 1.0 / self.dt_s
        return ((new[3] - old[3]) * inv_dt, (new[4] - old[4]) * inv_dt, (new[5] - old[5]) * inv_dt)

    @property
    def truth(self) -> TruthState:
        """Ground truth after the last step (built on demand)."""
        if self._truth is None:
            s = self._s
            thrust, tx, ty, tz = self._wrench
            rotor_speed = tuple(self._w) if self._motor_mode else (NAN,) * 4
            motor_thrust = tuple(self._thrusts) if self._motor_mode else (NAN,) * 4
            self._truth = TruthState(  # positional, in TruthState's field order
                self._k * self.dt_s,
                (s[0], s[1], s[2]),
                (s[3], s[4], s[5]),
                (s[6], s[7], s[8], s[9]),
                (s[10], s[11], s[12]),
                self.acceleration_ned_m_s2,
                rotor_speed,
                motor_thrust,
                thrust,
                (tx, ty, tz),
                self._dist_force,
                self._dist_torque,
                self._wind_now,
                self._on_ground,
                self._touchdown_speed,
            )
        return self._truth

    # ------------------------------------------------------------------ stepping
    def step(self, command: PlantCommand) -> None:
        """Advance one dt_s holding `command`."""
        self.step_many(command, 1)

    def step_many(self, command: PlantCommand, n: int) -> None:
        """Advance n steps of dt_s holding `command` (module docstring, 1-3 each step); the
        per-step state lives in locals and is stored back before anything else reads it."""
        if command is not self._command:
            self._set_command(command)
        if n <= 0:
            return
        dt = self.dt_s
        faults = self.faults
        rk4, rotor_stage = self._rk4, self._rotor_stage
        actuator = self._actuator_disturbance if self._actuator_disturbance.disturbances else None
        field = self._disturbance if self._disturbance.disturbances else None
        gust, wind_const = self._gust, self._wind_const
        motor_mode, battery_every = self._motor_mode, self._battery_every
        inv_m, g, neg2_inv_m, ground_z = self._inv_m, self._g, self._neg2_inv_m, self._ground_z
        k, s, w, thrusts = self._k, self._s, self._w, self._thrusts
        on_ground = self._on_ground
        fault_version, fault_next_s = self._fault_version, self._fault_next_s
        sp, rho, bias, w_fixed = self._sp, self._rho, self._bias, self._w_fixed
        dist_force, dist_torque = (self._dist_force, self._dist_torque) if field is not None else (ZERO3, ZERO3)
        fn = fe = 0.0
        fd = g
        for _ in range(n):
            t = k * dt
            if motor_mode:
                if faults.version != fault_version or t >= fault_next_s:
                    self._w = w  # stuck-speed faults capture the current rotor speed
                    self._refresh_faults(t)
                    fault_version, fault_next_s = self._fault_version, self._fault_next_s
                    sp, rho, bias, w_fixed = self._sp, self._rho, self._bias, self._w_fixed
                w, thrusts, thrust, tx, ty, tz, hz = rotor_stage(w, sp, rho, bias, w_fixed)
            else:
                thrust, tx, ty, tz = self._wrench_cmd
                hz = 0.0
            if actuator is not None:
                d_thrust, dx, dy, dz = actuator.step(t)
                thrust, tx, ty, tz = thrust + d_thrust, tx + dx, ty + dy, tz + dz
            wrench = (thrust, tx, ty, tz)
            if field is not None:
                dist_force, dist_torque = field.evaluate(t)
                tx, ty, tz = tx + dist_torque[0], ty + dist_torque[1], tz + dist_torque[2]
                fn, fe, fd = dist_force
                fn, fe, fd = fn * inv_m, fe * inv_m, fd * inv_m + g
            if gust is None:
                wn, we, wd = wind = wind_const
            else:
                gn, ge, gd = gust.step()
                cn, ce, cd = wind_const
                wn, we, wd = wind = (cn + gn, ce + ge, cd + gd)
            t2 = neg2_inv_m * thrust
            s_prev = s
            if on_ground:
                qx, qy = s[7], s[8]
                if 0.5 * t2 * (1.0 - 2.0 * (qx * qx + qy * qy)) + fd < 0.0:
                    on_ground = False
            if not on_ground:
                new = rk4(s, (t2, tx, ty, tz, fn, fe, fd, wn, we, wd, hz))
                if new[2] >= ground_z:
                    self._touchdown_speed = new[5]
                    new = (new[0], new[1], ground_z, 0.0, 0.0, 0.0, *level_keep_heading(*new[6:10]),
                           0.0, 0.0, 0.0)
                    on_ground = True
                s = new
            k += 1
            if k % battery_every == 0:
                self._w, self._wrench = w, wrench  # what the shaft power is computed from
                self.battery.update(battery_every * dt, self._shaft_power_W())
        self._k, self._s, self._s_prev, self._w, self._thrusts = k, s, s_prev, w, thrusts
        self._wrench, self._wind_now, self._on_ground = wrench, wind, on_ground
        self._dist_force, self._dist_torque = dist_force, dist_torque
        self._truth = None

    # ------------------------------------------------------------------ internals
    def _set_command(self, command: PlantCommand) -> None:
        self._command = command
        if isinstance(command, MotorCommand):
            if len(command.normalised) != self._rotor.count:
                raise ValueError(f"MotorCommand needs {self._rotor.count} values")
            self._motor_mode = True
            self._u = command.normalised
            if self._overrides:
                self._apply_motor_overrides()
            else:
                self._sp = self._setpoints(self._u)
        elif isinstance(command, WrenchCommand):
            self._motor_mode = False
            thrust = float(command.thrust_N)
            torque = tuple(float(v) for v in command.torque_frd_Nm)
            if not all(math.isfinite(v) for v in (thrust, *torque)):
                raise ValueError("WrenchCommand must be finite")
            limits = self.wrench_limits
            if limits is not None:
                thrust = min(limits.thrust_max_N, max(limits.thrust_min_N, thrust))
                torque = tuple(min(m, max(-m, v)) for v, m in zip(torque, limits.torque_max_frd_Nm))
            self._wrench_cmd = (max(0.0, thrust), *torque)
        else:
            raise TypeError(f"unsupported plant command {type(command).__name__}")

    def _refresh_faults(self, t: float) -> None:
        """Evaluate motor faults at t: effectiveness and bias, then the command overrides."""
        effects = self._effects = self.faults.motor_effects(t, self._rotor.count)
        self._fault_version = self.faults.version
        self._fault_next_s = self.faults.next_change_s(t)
        live_ids = {i for i in effects.stuck_id if i}
        self._captured = {k: v for k, v in self._captured.items() if k in live_ids}
        self._overrides = any(effects.off) or bool(live_ids)
        if all(r == 1.0 for r in effects.rho) and all(b == 0.0 for b in effects.bias_N):
            self._rho = self._bias = None
        else:
            self._rho, self._bias = effects.rho, effects.bias_N
        self._apply_motor_overrides()

    def _apply_motor_overrides(self) -> None:
        """Setpoints from the command with off / stuck faults applied (stuck onset captured)."""
        effects = self._effects
        n = self._rotor.count
        u = list(self._u)
        fixed = [NAN] * n
        for i in range(n):
            fid = effects.stuck_id[i]
            if effects.off[i]:
                u[i] = NAN
            elif not math.isnan(effects.stuck_command[i]):
                u[i] = effects.stuck_command[i]
            elif not math.isnan(effects.stuck_speed_rad_s[i]):
                fixed[i] = effects.stuck_speed_rad_s[i]
            elif fid:
                is_speed = self._stuck_is_speed(fid)
                value = self._captured.setdefault(fid, self._w[i] if is_speed else self._u[i])
                if is_speed:
                    fixed[i] = value
                else:
                    u[i] = value
        self._sp = self._setpoints(u)
        self._w_fixed = tuple(fixed) if any(not math.isnan(v) for v in fixed) else None

    def _stuck_is_speed(self, fault_id: int) -> bool:
        for fid, fault in self.faults.items():
            if fid == fault_id:
                return fault.type.value == "stuck_speed"
        return False

    def _shaft_power_W(self) -> float:
        cm = self._rotor.moment_coefficient_Nm_s2
        if self._motor_mode:
            return rotor_shaft_power_W(cm, self._w)
        n = self._rotor.count
        w = math.sqrt(max(0.0, self._wrench[0]) / (n * self._rotor.thrust_coefficient_N_s2))
        return rotor_shaft_power_W(cm, (w,) * n)


def _unit(q: tuple) -> tuple:
    norm = math.sqrt(sum(v * v for v in q))
    if not norm > 0.0:
        raise ValueError("initial quaternion must be non-zero")
    return tuple(v / norm for v in q)
