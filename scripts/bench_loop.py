#!/usr/bin/env python3
"""Offline closed-loop real-time factor: nptsm2 + plant at 1 kHz, one core (issue 3 target >= 30x).

Flies the `fault-track` scenario (motors, drag, wind, two actuator faults, navigator noise)
through the same loop `fcsitl bench` uses, minus the per-tick recording, and reports simulated
seconds per wall second. Prints a line, or one JSON object with --json:
    {"closed_loop_rtf": ..., "us_per_sim_ms": ..., "controller": ..., "scenario": ...}
"""

from __future__ import annotations

import argparse
import json
import time

from fcsitl.control.registry import build_controller
from fcsitl.control.types import StateEstimate, TrajectorySetpoint
from fcsitl.model_from_airframe import vehicle_model_from_airframe
from sim.airframe import load_airframe
from sim.scenario import build_navigator, build_plant, load_scenario


def closed_loop_rtf(scenario_name: str, controller_name: str, duration_s: float) -> dict:
    scenario = load_scenario(scenario_name)
    airframe = load_airframe(scenario.airframe)
    model = vehicle_model_from_airframe(airframe, scenario.actuation)
    controller = build_controller(controller_name, model)
    plant = build_plant(scenario, airframe)
    navigator = build_navigator(scenario)
    steps = max(1, round(controller.tick_dt_s / scenario.dt_s))
    tick_dt = steps * scenario.dt_s
    n_ticks = int(round(duration_s / tick_dt))
    reference = scenario.reference

    def estimate_now() -> StateEstimate:
        return StateEstimate._make(navigator.estimate(plant.truth))  # same fields, same order

    controller.reset(estimate_now())
    start = time.perf_counter()
    for k in range(n_ticks):
        setpoint = TrajectorySetpoint._make(reference.at(k * tick_dt))  # same fields, same order
        plant.step_many(controller.update(estimate_now(), setpoint), steps)
    wall = time.perf_counter() - start
    sim = n_ticks * tick_dt
    return {
        "closed_loop_rtf": sim / wall,
        "us_per_sim_ms": wall / sim * 1e3,
        "controller": controller_name,
        "scenario": scenario_name,
        "plant_hz": 1.0 / scenario.dt_s,
        "controller_tick_hz": 1.0 / tick_dt,
        "sim_s": sim,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="fault-track")
    parser.add_argument("--controller", default="nptsm2")
    parser.add_argument("--duration", type=float, default=30.0, help="simulated seconds")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    result = closed_loop_rtf(args.scenario, args.controller, args.duration)
    if args.json:
        print(json.dumps(result))
    else:
        print(f"{result['controller']} on {result['scenario']}: closed-loop RTF "
              f"{result['closed_loop_rtf']:.1f}x ({result['us_per_sim_ms']:.1f} us per simulated ms)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
