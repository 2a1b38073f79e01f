"""CascadeController + registry in closed loop with the test-fixture rigid body."""

import math
import re

import pytest

from control_plant_fixture import FixturePlant, fly, quad_model
from fcsitl.control.cascade import CascadeController
from fcsitl.control.gains import load_loop_rates
from fcsitl.control.registry import (
    build_controller,
    controller_names,
    gains_path_for,
    register_cascade,
)
from fcsitl.control.builders import build_seed000_laws
from fcsitl.control.types import AttitudeCommand, StateEstimate, TrajectorySetpoint
from sim.config_io import ConfigError
from sim.types import MotorCommand, WrenchCommand

SEED000 = ("nptsm2", "nptsm1", "ptsm", "ntsmc")
TARGET = (0.0, 0.0, -1.0)


def _hold(t: float) -> TrajectorySetpoint:
    return TrajectorySetpoint(t_s=t, position_ned_m=TARGET, yaw_rad=0.3)


def _pos_error(plant: FixturePlant) -> float:
    return math.dist(plant.pos, TARGET)


def test_registry_builds_every_seed000_controller():
    assert set(SEED000) <= set(controller_names())
    for name in SEED000:
        ctl = build_controller(name, quad_model())
        assert isinstance(ctl, CascadeController) and ctl.name == name
        rates = load_loop_rates(gains_path_for(name))
        assert ctl.tick_dt_s == pytest.approx(1 / rates.attitude_hz)
        assert ctl.position_divider == round(rates.attitude_hz / rates.position_hz)
    with pytest.raises(KeyError):
        build_controller("no-such-law", quad_model())


def test_register_cascade_composes_a_laws_factory():
    register_cascade("nptsm2-copy", build_seed000_laws)
    ctl = build_controller("nptsm2-copy", quad_model(), gains_path_for("nptsm2"))
    assert isinstance(ctl, CascadeController) and "nptsm2-copy" in controller_names()


def test_bad_gains_file_names_the_key(tmp_path):
    text = gains_path_for("nptsm2").read_text()
    bad = tmp_path / "bad.toml"
    xy = text.index("[position.xy]")
    bad.write_text(text[:xy] + re.sub(r"tc1_s = [0-9.]+", "tc1_s = -2.0", text[xy:], count=1))
    with pytest.raises(ConfigError, match="position.xy.tc1_s"):
        build_controller("nptsm2", quad_model(), bad)
    rates = tmp_path / "rates.toml"
    rates.write_text(re.sub(r"position_hz = [0-9.]+", "position_hz = 60.0", text, count=1))
    with pytest.raises(ConfigError, match="integer multiple"):
        build_controller("nptsm2", quad_model(), rates)


# ptsm's singular spikes saturate the motors near e = 0 (the baseline's known chattering, kept
# on purpose: nptsm.md 9.10), which leaves it a wider heading band.
@pytest.mark.parametrize(("name", "yaw_tol"), [
    ("nptsm2", 0.02), ("nptsm1", 0.02), ("ntsmc", 0.02), ("ptsm", 0.2)])
def test_closed_loop_reaches_and_holds_the_setpoint(name, yaw_tol):
    model = quad_model()
    ctl = build_controller(name, model)
    plant = FixturePlant(model, pos=[1.0, -1.0, 0.5])
    fly(ctl, plant, _hold, 5.0)
    assert _pos_error(plant) < 0.05
    assert abs(plant.euler[2] - 0.3) < yaw_tol
    assert ctl.internals().extra["nonfinite_events"] == 0.0


def test_nptsm2_rides_through_a_motor_fault():
    model = quad_model()
    ctl = build_controller("nptsm2", model)
    plant = FixturePlant(model, pos=[0.0, 0.0, -1.0])
    worst = [0.0]

    def on_tick(p, c, command):
        if p.t_s >= 2.0:
            p.rho[0], p.bias_N[1] = 0.7, -0.5  # 30 % LOE on motor 1, bias on motor 2
            worst[0] = max(worst[0], _pos_error(p))
        assert all(0.0 <= u <= 1.0 for u in command.normalised)

    fly(ctl, plant, _hold, 6.0, on_tick=on_tick)
    assert worst[0] < 0.1
    assert _pos_error(plant) < 0.01
    d_hat = ctl.internals().disturbance_estimate
    assert set(d_hat) == {"x", "y", "z", "roll", "pitch", "yaw"}
    assert abs(d_hat["yaw"]) > 0.1  # the fault's yaw moment is estimated


def test_velocity_mode_and_heading_hold():
    model = quad_model()
    ctl = build_controller("nptsm2", model)
    plant = FixturePlant(model, pos=[0.0, 0.0, -1.0], euler=[0.0, 0.0, 1.0])
    nan = math.nan

    def setpoint(t):
        return TrajectorySetpoint(t_s=t, position_ned_m=(nan, 0.0, -1.0),
                                  velocity_ned_m_s=(1.0, nan, nan))

    fly(ctl, plant, setpoint, 4.0)
    assert abs(plant.vel[0] - 1.0) < 0.02 and abs(plant.pos[1]) < 0.02
    assert abs(plant.euler[2] - 1.0) < 0.02


def test_non_finite_estimate_gives_a_safe_command_and_recovers():
    model = quad_model()
    ctl = build_controller("nptsm2", model)
    plant = FixturePlant(model, pos=[0.0, 0.0, -1.0])
    ctl.reset(plant.estimate())
    good = plant.estimate()
    bad = StateEstimate(good.t_s, (math.nan, 0.0, -1.0), good.velocity_ned_m_s,
                        good.quaternion_wxyz, good.angular_velocity_frd_rad_s)
    command = ctl.update(bad, _hold(0.0))
    assert all(math.isfinite(u) for u in command.normalised)
    assert ctl.applied().thrust_N == pytest.approx(model.mass_kg * model.gravity_m_s2)
    assert ctl.internals().extra["nonfinite_events"] == 1.0
    command = ctl.update(good, TrajectorySetpoint(0.0, position_ned_m=(1e308, 0.0, -1.0)))
    assert all(math.isfinite(u) for u in command.normalised)
    fly(ctl, plant, _hold, 3.0)
    assert _pos_error(plant) < 0.01


def test_idealised_actuation_and_attitude_only_ticks():
    model = quad_model(idealised=True)
    ctl = build_controller("nptsm2", model)
    plant = FixturePlant(model, pos=[0.5, 0.0, -1.0])
    fly(ctl, plant, _hold, 4.0)
    assert _pos_error(plant) < 0.01
    command = ctl.update_attitude(plant.estimate(), AttitudeCommand(14.7, 0.1, 0.0, 0.3))
    assert isinstance(command, WrenchCommand) and command.torque_frd_Nm[0] > 0.0
    hover = build_controller("nptsm2", quad_model())
    hover.reset(plant.estimate())
    assert isinstance(hover.update(plant.estimate(), _hold(0.0)), MotorCommand)


@pytest.mark.parametrize("name", ["nptsm2", "nftsmc-eso"])
def test_the_position_loop_restarts_at_the_estimate_after_attitude_only_ticks(name):
    """A vehicle flown on attitude targets and handed back to position control: the first
    position command is that of a position loop that never ran before the spell."""
    model = quad_model(idealised=True)
    flown, fresh = build_controller(name, model), build_controller(name, model)
    plant = FixturePlant(model, pos=[0.0, 0.0, -1.0])
    fly(flown, plant, _hold, 2.0)
    fresh.reset(plant.estimate())
    tilt = AttitudeCommand(model.mass_kg * model.gravity_m_s2, 0.15, 0.0, 0.3)
    ratio = round(flown.tick_dt_s / 0.001)
    for _ in range(round(1.5 / flown.tick_dt_s)):  # the vehicle drifts off on a tilt
        estimate = plant.estimate()
        command = flown.update_attitude(estimate, tilt)
        fresh.update_attitude(estimate, tilt)
        for _ in range(ratio):
            plant.step(0.001, command)
    assert plant.pos[1] > 0.5
    estimate = plant.estimate()
    flown.update(estimate, _hold(plant.t_s))
    fresh.update(estimate, _hold(plant.t_s))
    keys = ("thrust_cmd_N", "roll_cmd_rad", "pitch_cmd_rad", "yaw_cmd_rad")
    assert [flown.internals().extra[k] for k in keys] == pytest.approx(
        [fresh.internals().extra[k] for k in keys], rel=1e-9, abs=1e-12)


def test_between_position_samples_the_attitude_reference_moves_with_its_rate():
    model = quad_model()
    ctl = build_controller("nptsm2", model)
    assert ctl.position_divider > 1
    plant = FixturePlant(model, pos=[0.0, 0.0, -1.0])
    ctl.reset(plant.estimate())
    seen = []
    attitude_update = ctl.attitude_law.update

    def spy(dt_s, estimate, command, applied):
        seen.append(command.yaw_rad)
        return attitude_update(dt_s, estimate, command, applied)

    ctl.attitude_law.update = spy
    for k in range(40):  # yaw turning at 0.5 rad/s
        t = k * ctl.tick_dt_s
        ctl.update(plant.estimate(), TrajectorySetpoint(t_s=t, position_ned_m=TARGET,
                                                        yaw_rad=0.5 * t, yaw_rate_rad_s=0.5))
    steps = [b - a for a, b in zip(seen[20:], seen[21:])]
    assert all(step == pytest.approx(0.5 * ctl.tick_dt_s, rel=0.2) for step in steps), steps
