"""An airframe's `controller_gains` choose the gains its flights use, in the service and the bench.

Seed 003's airframe (configs/airframes/awan.toml, 50 ms motors) names nptsm2's slow-motor gains:
`fcsitl run --airframe awan` must fly them (and say so in the ready line), and a takeoff there
must hold its altitude, which the default gains cannot (their attitude loop outruns the motors).
"""

from __future__ import annotations

import asyncio
import math
from pathlib import Path

import pytest

from fcsitl.bench.runner import run_flight
from fcsitl.control.registry import CONTROLLER_CONFIG_DIR, gains_path_for
from fcsitl.service.flight_script import FlightScript, ScriptAction
from fcsitl.vehicle.params import VEHICLE_PARAM_DEFAULTS
from fcsitl.vehicle.rotations import euler_zyx_rad
from sim.airframe import load_airframe
from sim.config_io import ConfigError

from service.harness import RunningVehicle
from service.inprocess import in_process_runtime

SLOW = CONTROLLER_CONFIG_DIR / "nptsm2-slow-motors.toml"


def test_the_airframe_choice_wins_over_the_controller_default_only_for_its_controllers():
    awan = load_airframe("awan").controller_gains
    assert gains_path_for("nptsm2", awan) == SLOW
    assert gains_path_for("ntsmc", awan) == CONTROLLER_CONFIG_DIR / "ntsmc.toml"
    assert gains_path_for("nptsm2", {}) == CONTROLLER_CONFIG_DIR / "nptsm2.toml"
    with pytest.raises(ConfigError, match="airframe x.*'no-such-gains'"):
        gains_path_for("nptsm2", {"nptsm2": "no-such-gains"}, "airframe x")


def test_the_bench_flies_the_airframe_choice_on_its_scenarios():
    record = run_flight("paper3-awan", "nptsm2")
    assert record.gains == "nptsm2-slow-motors"


def test_the_service_flies_the_airframe_choice_and_holds_a_takeoff(tmp_path: Path):
    script = FlightScript([ScriptAction(at_s=1.0, do="arm"), ScriptAction(at_s=1.5, do="takeoff")])
    rt = in_process_runtime(tmp_path, script, airframe="awan", controller="nptsm2")
    max_tilt_deg = 0.0
    try:
        assert rt.gains_path == SLOW and rt.gains_name == "nptsm2-slow-motors"
        while rt.sim_time_s < 12.0:
            rt.tick()
            if rt.sim_time_s > 2.0:
                roll, pitch, _ = euler_zyx_rad(rt.plant.truth.quaternion_wxyz)
                max_tilt_deg = max(max_tilt_deg, math.degrees(max(abs(roll), abs(pitch))))
        altitude_m = -rt.plant.truth.position_ned_m[2]
    finally:
        asyncio.run(rt.close())
    assert altitude_m == pytest.approx(VEHICLE_PARAM_DEFAULTS["MIS_TAKEOFF_ALT"], abs=0.2)
    assert max_tilt_deg < 10.0


def test_fcsitl_run_says_which_gains_it_flies(tmp_path: Path):
    for airframe, gains in (("awan", "nptsm2-slow-motors"), ("default", "nptsm2")):
        folder = tmp_path / airframe
        folder.mkdir()
        with RunningVehicle(folder, "--airframe", airframe) as vehicle:
            assert f" controller=nptsm2 gains={gains} " in vehicle.ready.string
