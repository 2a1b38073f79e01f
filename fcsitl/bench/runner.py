"""Offline closed-loop flights (no sockets): scenario + controller -> FlightRecord.

Loop per controller tick (tick_dt = the controller's attitude-loop period):
    estimate = navigator(plant truth)          # the controller never reads truth itself
    command  = controller.update(estimate, reference(t))
    plant.step(command) for tick_dt / plant dt steps (zero-order hold)
Recorded per tick: reference and actual position/attitude, applied wrench, the observers'
lumped-disturbance estimates, and the true lumped disturbance of the nominal channel models:
    position  D = a_truth - g e_d - R(q) (0, 0, -T_applied / m)                  (m/s^2, NED)
    attitude  D = w'_truth - J^-1 (tau_applied - w x J w)                       (rad/s^2, FRD)
with the controller's nominal m and J, so D holds model error + disturbances + faults, the
quantity the observers estimate (seed 000's lumped disturbance). w'_truth is the finite
difference of the true body rates over the tick. A flight is `diverged` when the position
error exceeds 50 m or the tilt exceeds 90 deg; it then stops early.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from fcsitl.bench.bench_gains import gains_path_for_flight
from fcsitl.bench.record import CHANNELS, INPUTS, FlightRecord
from fcsitl.control.heading import thrust_acceleration_ned
from fcsitl.control.registry import build_controller, gains_path_for
from fcsitl.control.types import StateEstimate, TrajectorySetpoint
from fcsitl.model_from_airframe import vehicle_model_from_airframe
from sim.airframe import load_airframe
from sim.scenario import Scenario, build_navigator, build_plant, load_scenario

DIVERGED_POSITION_ERROR_M = 50.0
# controller internals().extra figures copied into FlightRecord.extra at the end of a flight
REPORTED_EXTRA_KEYS = ("nonfinite_events", "transmissions", "transmission_reduction_pct")
Progress = Callable[[float], None]


def euler_zyx_rad(q: tuple[float, float, float, float]) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of a body FRD -> NED quaternion (w, x, y, z)."""
    w, x, y, z = q
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def fault_onsets_s(scenario: Scenario) -> list[float]:
    """Sorted distinct start times of the scenario's faults."""
    return sorted({f.start_s for f in scenario.faults})


def run_flight(
    scenario: Scenario | str | Path,
    controller_name: str,
    progress: Progress | None = None,
    gains_path: str | Path | None = None,
) -> FlightRecord:
    """Fly `controller_name` through `scenario`; returns the recorded signals."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    airframe = load_airframe(scenario.airframe)
    model = vehicle_model_from_airframe(airframe, scenario.actuation)
    if gains_path is None:  # per-scenario bench override (configs/bench/, bench_gains.py)
        gains_path = gains_path_for_flight(scenario.name, controller_name)
    if gains_path is None:  # else the airframe's own choice, else the controller's default
        gains_path = gains_path_for(controller_name, airframe.controller_gains, scenario.airframe)
    controller = build_controller(controller_name, model, gains_path)
    plant = build_plant(scenario, airframe)
    navigator = build_navigator(scenario)
    reference = scenario.reference
    tick_dt = controller.tick_dt_s
    steps_per_tick = max(1, round(tick_dt / scenario.dt_s))
    tick_dt = steps_per_tick * scenario.dt_s
    n_ticks = int(round(scenario.duration_s / tick_dt)) + 1
    mass = model.mass_kg
    jx, jy, jz = model.inertia_diag_kg_m2
    g = model.gravity_m_s2

    t = np.full(n_ticks, np.nan)
    ref = {c: np.zeros(n_ticks) for c in CHANNELS}
    act = {c: np.zeros(n_ticks) for c in CHANNELS}
    inp = {u: np.zeros(n_ticks) for u in INPUTS}
    est = {c: np.zeros(n_ticks) for c in CHANNELS}
    tru = {c: np.zeros(n_ticks) for c in CHANNELS}
    has_estimate: set[str] = set()

    truth = plant.truth
    estimate = StateEstimate._make(navigator.estimate(truth))  # same fields, same order
    controller.reset(estimate)
    diverged = nan = False
    k_end = n_ticks
    report_every = max(1, n_ticks // 100)
    for k in range(n_ticks):
        t_s = k * tick_dt
        setpoint = TrajectorySetpoint._make(reference.at(t_s))  # same fields, same order
        command = controller.update(estimate, setpoint)
        applied = controller.applied()
        internals = controller.internals()
        w0 = truth.angular_velocity_frd_rad_s
        plant.step_many(command, steps_per_tick)
        truth = plant.truth
        # record the tick: reference vs the truth at its start, inputs applied over it
        t[k] = t_s
        roll, pitch, yaw = euler_zyx_rad(truth.quaternion_wxyz)
        px, py, pz = truth.position_ned_m
        for name, value in zip(CHANNELS, (px, py, pz, roll, pitch, yaw)):
            act[name][k] = value
        ref["x"][k], ref["y"][k], ref["z"][k] = setpoint.position_ned_m
        ref["roll"][k] = internals.extra.get("roll_cmd_rad", 0.0)
        ref["pitch"][k] = internals.extra.get("pitch_cmd_rad", 0.0)
        ref["yaw"][k] = setpoint.yaw_rad
        tx, ty, tz = applied.torque_frd_Nm
        inp["thrust"][k], inp["tau_x"][k], inp["tau_y"][k], inp["tau_z"][k] = (
            applied.thrust_N, tx, ty, tz,
        )
        for name, value in internals.disturbance_estimate.items():
            if name in est:
                est[name][k] = value
                has_estimate.add(name)
        ax, ay, az = truth.acceleration_ned_m_s2
        bx, by, bz = thrust_acceleration_ned(truth.quaternion_wxyz, applied.thrust_N, mass)
        tru["x"][k], tru["y"][k], tru["z"][k] = ax - bx, ay - by, az - g - bz
        w1 = truth.angular_velocity_frd_rad_s
        p, q, r = w0
        hx, hy, hz = jx * p, jy * q, jz * r
        tru["roll"][k] = (w1[0] - p) / tick_dt - (tx - (q * hz - r * hy)) / jx
        tru["pitch"][k] = (w1[1] - q) / tick_dt - (ty - (r * hx - p * hz)) / jy
        tru["yaw"][k] = (w1[2] - r) / tick_dt - (tz - (p * hy - q * hx)) / jz

        if not all(math.isfinite(v) for v in (px, py, pz, roll, pitch, yaw)):
            nan = diverged = True
        else:
            err = math.dist(truth.position_ned_m, setpoint.position_ned_m)
            tilt_cos = 1.0 - 2.0 * (truth.quaternion_wxyz[1] ** 2 + truth.quaternion_wxyz[2] ** 2)
            diverged = err > DIVERGED_POSITION_ERROR_M or tilt_cos < 0.0
        if diverged:
            k_end = k + 1
            break
        estimate = StateEstimate._make(navigator.estimate(truth))
        if progress is not None and k % report_every == 0:
            progress(k / n_ticks)
    if progress is not None:
        progress(1.0)

    def cut(d: dict[str, np.ndarray], keys) -> dict[str, np.ndarray]:
        return {c: d[c][:k_end] for c in keys}

    onsets = [s for s in fault_onsets_s(scenario) if s <= scenario.duration_s]
    return FlightRecord(
        scenario=scenario.name,
        controller=controller_name,
        t_s=t[:k_end],
        reference=cut(ref, CHANNELS),
        actual=cut(act, CHANNELS),
        inputs=cut(inp, INPUTS),
        disturbance_estimate=cut(est, sorted(has_estimate)),
        disturbance_truth=cut(tru, sorted(has_estimate)),
        fault_onsets_s=onsets,
        predefined_bound_s=getattr(controller, "observer_predefined_time_s", None),
        diverged=diverged,
        nan=nan,
        extra={k: internals.extra[k] for k in REPORTED_EXTRA_KEYS if k in internals.extra},
        gains=Path(gains_path).stem,
    )
