"""One vehicle as an asyncio task: plant, sensors, navigator, vehicle logic, MAVLink endpoint.

The simulated clock is the only clock inside the loop. Each control tick (the controller's
attitude-loop period) does, in this order:
    1. wait for the tick's wall deadline (`Pacer`; lockstep only yields to the event loop)
    2. apply due flight-script actions (sim-time stamped, so results do not depend on speed)
    3. sensors -> SensorMonitor -> VehicleInputs; plant truth -> NoisyTruthNavigator -> estimate
    4. command = vehicle.update(t, estimate, inputs); plant.step_many(command, n)
    5. vehicle events -> STATUSTEXT; endpoint.on_tick(t) emits the streams due; signal log row;
       Zenoh telemetry due
MAVLink input arrives between ticks (the endpoint's datagram callbacks call the VehicleApi) and
takes effect at the next tick. HEARTBEAT runs on wall time inside the endpoint.
"""

from __future__ import annotations

import asyncio
import dataclasses
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fcsitl.control.registry import (
    CONTROLLER_CONFIG_DIR,
    build_controller,
    controller_names,
    gains_path_for,
)
from fcsitl.control.types import StateEstimate
from fcsitl.mavlink.endpoint import MavlinkEndpoint
from fcsitl.mavlink.event_streams import EventStreamConfig
from fcsitl.mavlink.fault_commands import register_fault_commands
from fcsitl.mavlink.link import LinkKind, LinkSpec
from fcsitl.mavlink.signing import SigningState
from fcsitl.mavlink.signing_keys import KEY_FILE_NAME, KeyStore, SigningKeyError, initial_signing_state
from fcsitl.model_from_airframe import vehicle_model_from_airframe
from fcsitl.params import ParamStore
from fcsitl.params.definitions import default_definitions
from fcsitl.service.actuator_monitor import ActuatorFailureDetector
from fcsitl.service.command_guard import CommandGuard
from fcsitl.service.config import ServiceConfig, parse_host_port
from fcsitl.service.fault_injector import FaultStatus, PlantFaultInjector
from fcsitl.service.flight_script import FlightScript
from fcsitl.service.pacing import Pacer, RealTimeStats
from fcsitl.service.sensor_monitor import SensorMonitor
from fcsitl.service.signal_log import SignalLog
from fcsitl.service.sim_params import SimParamApplier
from fcsitl.vehicle.interface import HomePosition, LandedState
from fcsitl.vehicle.vehicle import Vehicle, VehicleInputs
from fcsitl.zenoh.attach import attach_telemetry
from sim.airframe import load_airframe
from sim.config_io import ConfigError
from sim.navigator import NavigatorNoise, NoisyTruthNavigator
from sim.plant import InitialState, Plant
from sim.sensors import (
    BaroConfig,
    GpsConfig,
    HomeConfig,
    ImuConfig,
    MagConfig,
    SensorsConfig,
    SensorSuite,
)
from sim.types import MotorCommand, WrenchCommand

NAN3 = (math.nan, math.nan, math.nan)
ACTUATOR_CHECK_PERIOD_S = 0.02  # actuator-failure detection at 50 Hz (its filter has tau 0.3 s)


@dataclass(frozen=True, slots=True)
class RunPaths:
    """Where a run writes: its folder, the tlog, the signal log; params persist per instance."""

    run_dir: Path
    tlog: Path
    signals: Path
    params_dir: Path


def run_paths(config: ServiceConfig, stamp: str | None = None) -> RunPaths:
    """<log_dir>/instance-<I>/<UTC stamp>/ for logs, <log_dir>/instance-<I>/ for parameters."""
    base = Path(config.log_dir) / f"instance-{config.instance}"
    stamp = stamp or time.strftime("%Y%m%d-%H%M%S", time.gmtime())
    run_dir = base / stamp
    n = 1
    while run_dir.exists():
        n += 1
        run_dir = base / f"{stamp}-{n}"
    run_dir.mkdir(parents=True)
    params_dir = Path(config.params_file).parent if config.params_file else base
    return RunPaths(run_dir, run_dir / "mavlink.tlog", run_dir / "signals.csv", params_dir)


def sensors_config(config: ServiceConfig) -> SensorsConfig:
    """Sensor set-up of a SITL vehicle: PX4-SIH-like rates, realistic noise when enabled."""
    home = HomeConfig(
        latitude_deg=config.home.latitude_deg,
        longitude_deg=config.home.longitude_deg,
        altitude_m=config.home.altitude_amsl_m,
    )
    if not config.plant.sensor_noise:
        return SensorsConfig(home=home)
    return SensorsConfig(
        home=home,
        imu=ImuConfig(accel_noise_m_s2=0.05, gyro_noise_rad_s=0.003),
        gps=GpsConfig(position_noise_m=0.3, velocity_noise_m_s=0.05),
        baro=BaroConfig(altitude_noise_m=0.1),
        mag=MagConfig(noise_gauss=0.005),
    )


def navigator_noise(config: ServiceConfig) -> NavigatorNoise:
    """Noise of the controller's estimate: an EKF-like error (2 cm, 1 cm/s, 1 mrad wandering
    with a 0.5 s correlation time) plus gyro-like white noise on the body rates."""
    if not config.plant.sensor_noise:
        return NavigatorNoise()
    return NavigatorNoise(position_m=0.02, velocity_m_s=0.01, attitude_rad=0.001,
                          angular_velocity_rad_s=0.001, correlation_time_s=0.5)


def signing_from_config(config: ServiceConfig, store: KeyStore) -> SigningState:
    """The endpoint's signing state from `[mavlink]` signing options (bad key: ConfigError)."""
    mavlink_config = config.mavlink
    secret = mavlink_config.signing_key
    try:
        return initial_signing_state(
            mavlink_config.signing, secret.get_secret_value() if secret is not None else None,
            mavlink_config.signing_key_file, store,
        )
    except SigningKeyError as exc:
        raise ConfigError(f"[mavlink] signing: {exc}") from None


class VehicleRuntime:
    """Builds and runs one vehicle; see the module docstring."""

    def __init__(
        self,
        config: ServiceConfig,
        paths: RunPaths,
        script: FlightScript | None = None,
        wall_clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.config = config
        self.paths = paths
        self.script = script
        self._wall = wall_clock
        names = controller_names()
        self.params = ParamStore(
            default_definitions(names, config.controller if config.controller in names else names[0]),
            storage_dir=paths.params_dir,
        )
        self.params.set("MAV_SYS_ID", config.sysid)
        self.controller_name = config.controller
        self.params.set("FC_CTRL", names.index(config.controller))
        self.airframe = load_airframe(config.airframe)
        self.model = vehicle_model_from_airframe(self.airframe)
        self.gains_path = gains_path_for(self.controller_name, self.airframe.controller_gains,
                                         f"airframe {config.airframe}")
        self.controller = build_controller(self.controller_name, self.model, self.gains_path)
        seq = np.random.SeedSequence(config.plant.seed + 1000 * config.instance)
        plant_rng, sensor_rng, nav_rng = (np.random.default_rng(s) for s in seq.spawn(3))
        # The plant steps each controller tick in equal parts no longer than plant.dt_s.
        self.tick_dt_s = self.controller.tick_dt_s
        self.steps_per_tick = max(1, math.ceil(self.tick_dt_s / config.plant.dt_s - 1e-9))
        self.plant_dt_s = self.tick_dt_s / self.steps_per_tick
        self.plant = Plant(self.airframe, plant_rng, dt_s=self.plant_dt_s, initial=InitialState())
        self.sensors = SensorSuite(self.plant, sensors_config(config), sensor_rng)
        self.navigator = NoisyTruthNavigator(navigator_noise(config), nav_rng)
        self.monitor = SensorMonitor()
        home = HomePosition(
            config.home.latitude_deg, config.home.longitude_deg, config.home.altitude_amsl_m,
            (0.0, 0.0, 0.0),
        )
        self.vehicle = Vehicle(self.controller, self.params, home, self.model)
        gcs_host, gcs_port = parse_host_port(config.mavlink.gcs_remote, "mavlink.gcs_remote")
        api_host, api_port = parse_host_port(config.mavlink.api_remote, "mavlink.api_remote")
        offset = config.instance
        bind = config.mavlink.bind_host

        def local(port: int) -> int:
            return port + offset if port else 0

        key_store = KeyStore(paths.params_dir / KEY_FILE_NAME)
        self.endpoint = MavlinkEndpoint(
            self.vehicle,
            self.params,
            config.sysid,
            [
                LinkSpec("gcs", LinkKind.GCS, bind, local(config.mavlink.gcs_local_port),
                         gcs_host, gcs_port),
                LinkSpec("api", LinkKind.ONBOARD, bind, local(config.mavlink.api_local_port),
                         api_host, api_port + offset),
            ],
            tlog_path=paths.tlog,
            wall_clock=wall_clock,
            signing=signing_from_config(config, key_store),
            key_store=key_store,
        )
        # Faults as data (DESIGN.md seam 4): MAVLink commands and SIM_* parameters -> plant.faults.
        self.faults = PlantFaultInjector(
            self.plant.faults, lambda: self.plant.t_s, self.endpoint.statustext,
            len(self.model.motor_position_frd_m), self.model.motor_thrust_max_N,
        )
        register_fault_commands(self.endpoint.commands, self.faults)
        self.sim_params = SimParamApplier(self.params, self.plant, self.faults)
        self.actuators = ActuatorFailureDetector(self.model)
        self.endpoint.named_values = self.named_values
        self.guard = CommandGuard(
            WrenchCommand(0.0, (0.0, 0.0, 0.0)) if self.model.idealised_actuation
            else MotorCommand((0.0,) * len(self.model.motor_position_frd_m))
        )
        if config.mavlink.event_streams:
            m = config.mavlink
            self.endpoint.enable_event_streams(EventStreamConfig(
                m.event_position_threshold_m, m.event_velocity_threshold_m_s, m.event_keepalive_s))
        self.signals = SignalLog(paths.signals, wall_clock=wall_clock, decimation=2)  # 125 Hz rows
        self.pacer = Pacer(config.speedup)
        self.ticks = 0
        self._last_hb_wall: float | None = None
        self._last_hb_sim: float | None = None
        self._inputs_key: tuple | None = None
        self._inputs: VehicleInputs | None = None
        self._next_actuator_check_s = 0.0
        # Zenoh telemetry (fcsitl/zenoh/): None when off or unavailable (warned).
        self.telemetry, self.zenoh_endpoints = attach_telemetry(self)

    @property
    def sim_time_s(self) -> float:
        return self.ticks * self.tick_dt_s

    def ready_line(self) -> str:
        """`ready sysid=N gcs=HOST:PORT api=HOST:PORT controller=NAME gains=FILE zenoh=... log=DIR`
        with the bound local addresses."""
        addresses = self.endpoint.local_addresses()
        parts = [f"ready sysid={self.config.sysid}"]
        for name in ("gcs", "api"):
            host, port = addresses[name]
            parts.append(f"{name}={host}:{port}")
        parts.append(f"controller={self.controller_name}")
        parts.append(f"gains={self.gains_name}")
        parts.append(f"zenoh={','.join(self.zenoh_endpoints) or 'off'}")
        parts.append(f"log={self.paths.run_dir}")
        return " ".join(parts)

    @property
    def gains_name(self) -> str:
        """The gains file flown: its stem when in configs/controllers/, else its path."""
        path = self.gains_path
        return path.stem if path.parent == CONTROLLER_CONFIG_DIR else str(path)

    def realtime_stats(self) -> RealTimeStats:
        return self.pacer.stats(fresh=True)

    def active_faults(self) -> list[FaultStatus]:
        """Every fault record with its state now (pending / active / ended), as data."""
        return self.faults.status()

    def named_values(self) -> tuple[tuple[str, float], ...]:
        """NAMED_VALUE_FLOAT pairs besides the controller internals: the faults in force
        (FLT_*), the observer's estimate of each motor's thrust deviation (EST_DT1..4, N) and
        the real-time quality of the loop (RT_LATE50 / RT_LATE99 / RT_LATEMX: tick lateness
        in ms over the last 20000 ticks, RT_MISSES: ticks later than 10 ms; 0 in lockstep)."""
        rt = self.pacer.stats()
        realtime = (
            ("RT_LATE50", rt.lateness_p50_ms), ("RT_LATE99", rt.lateness_p99_ms),
            ("RT_LATEMX", rt.lateness_max_ms), ("RT_MISSES", float(rt.deadline_misses)),
        )
        return self.faults.named_values() + self.actuators.named_values() + realtime

    def tick(self) -> None:
        """One control tick at sim time `self.sim_time_s` (no waiting)."""
        t = self.sim_time_s
        if self.script is not None:
            self.script.apply_due(t, self.vehicle)
        self.monitor.update(t, self.sensors.poll())
        truth = self.plant.truth
        nav = self.navigator.estimate(truth)
        estimate = StateEstimate(
            t, nav.position_ned_m, nav.velocity_ned_m_s, nav.quaternion_wxyz,
            nav.angular_velocity_frd_rad_s,
        )
        hb = self.endpoint.last_gcs_heartbeat_wall_s
        if hb is not None and hb != self._last_hb_wall:
            self._last_hb_wall, self._last_hb_sim = hb, t
        if t + 1e-9 >= self._next_actuator_check_s:
            self._next_actuator_check_s = t + ACTUATOR_CHECK_PERIOD_S
            self.actuators.update(
                t, self.vehicle.armed, self.vehicle.landed_state() is LandedState.IN_AIR,
                nav.quaternion_wxyz,
                self.controller.internals(), float(self.params["FC_ACT_FAIL_THR"]),
                float(self.params["FC_ACT_FAIL_T"]),
            )
        actuator_failed = self.actuators.failed
        key = (self.monitor.version, self._last_hb_sim, actuator_failed)
        if key != self._inputs_key:  # rebuilt only when a sensor reading or the link changed
            self._inputs_key = key
            self._inputs = VehicleInputs(
                health=self.monitor.health(t)._replace(motors=not actuator_failed),
                gps=self.monitor.gps_fix(t),
                battery=self.monitor.battery(t),
                last_gcs_heartbeat_t_s=self._last_hb_sim,
                actuator_failure=actuator_failed,
            )
        inputs = self._inputs
        command = self.guard.check(self.vehicle.update(t, estimate, inputs))
        self.plant.step_many(command, self.steps_per_tick)
        for event in self.vehicle.drain_events():
            self.endpoint.statustext(int(event.severity), event.text)
        self.endpoint.on_tick(t)
        if self.signals.row_due():
            self.signals.write(
                truth, estimate.position_ned_m,
                sp.position_ned_m if (sp := self.vehicle.last_setpoint) is not None else NAN3,
                self.controller.applied(), command, self.controller.internals(),
            )
        if self.telemetry is not None and self.telemetry.wants_tick(t):
            self.telemetry.on_tick(t, truth)
        self.ticks += 1

    async def run(self, stop: asyncio.Event, duration_s: float | None = None,
                  on_ready: Callable[[str], None] | None = None) -> None:
        """Run until `stop` is set (or `duration_s` of sim time); always closes cleanly."""
        await self.endpoint.start()
        try:
            if on_ready is not None:
                on_ready(self.ready_line())
            end_tick = math.inf if duration_s is None else round(duration_s / self.tick_dt_s)
            pacer = self.pacer
            while not stop.is_set() and self.ticks < end_tick:
                if pacer.must_wait():
                    await pacer.wait_for(self.sim_time_s)
                self.tick()
        finally:
            await self.close()

    def write_final_state(self) -> None:
        """final_state.json: sim time and plant truth at stop, floats in full precision."""
        truth = self.plant.truth
        state = {
            "t_s": self.sim_time_s,
            "position_ned_m": truth.position_ned_m,
            "velocity_ned_m_s": truth.velocity_ned_m_s,
            "quaternion_wxyz": truth.quaternion_wxyz,
            "angular_velocity_frd_rad_s": truth.angular_velocity_frd_rad_s,
            "realtime": dataclasses.asdict(self.pacer.stats(fresh=True)),
            "event_streams": self.endpoint.event_stream_counts(),
            "link_counters": self.endpoint.counters(),
        }
        (self.paths.run_dir / "final_state.json").write_text(json.dumps(state, indent=1))

    async def close(self) -> None:
        if self.telemetry is not None:
            self.telemetry.close()
        await self.endpoint.close()
        self.sim_params.close()
        self.signals.close()
        self.params.save()
        self.write_final_state()
