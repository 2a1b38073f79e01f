"""Disturbance profiles (seed 001 value for value), wind through drag, seeded gusts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from plant_helpers import airborne_plant, variant
from sim.airframe import load_airframe
from sim.disturbance import Disturbance, DisturbanceField, GustState, Turbulence, Wind
from sim.profiles import Constant
from sim.scenario import load_scenario
from sim.types import WrenchCommand


def d_position(t: float) -> float:
    """Seed 001 d1 = d2, written out from the paper."""
    if t < 10:
        return 0.0
    if t < 20:
        return 0.5
    if t < 30:
        return 0.5 * math.sin(0.5 * t) + 0.5
    if t < 40:
        return -0.5
    return 0.0


def d_attitude(t: float) -> float:
    """Seed 001 d4 = d5 = d6."""
    if t < 10:
        return 0.0
    if t < 20:
        return 0.2
    if t < 30:
        return 0.2 * math.sin(0.5 * t) + 0.2
    if t < 40:
        return -0.2
    return 0.0


SAMPLE_TIMES = [0.0, 3.3, 9.999, 10.0, 14.2, 19.999, 20.0, 22.5, 27.77, 29.999, 30.0, 35.0, 39.999, 40.0, 45.0, 50.0]


@pytest.mark.parametrize("t", SAMPLE_TIMES)
def test_paper1_disturbances_reproduced_value_for_value(t):
    scenario = load_scenario("paper1-helix")
    frame = load_airframe(scenario.airframe)
    field = DisturbanceField(scenario.disturbances, frame.mass_kg, frame.rigid_body_params().inertia_matrix())
    force, torque = field.evaluate(t)
    m, j = frame.mass_kg, frame.inertia_kg_m2
    d3 = 2.0 - 0.02 * t
    # x -> north, y -> east, altitude -> up (z_ned = -altitude): d3 enters with a minus sign.
    assert force == pytest.approx((m * d_position(t), m * d_position(t), -m * d3), rel=1e-12, abs=1e-12)
    assert torque == pytest.approx((j.xx * d_attitude(t), j.yy * d_attitude(t), j.zz * d_attitude(t)), rel=1e-12, abs=1e-12)


def test_disturbance_accelerations_are_what_the_body_feels(ideal_airframe):
    disturbances = [
        Disturbance(channel="acceleration_ned_m_s2", x=Constant(value=0.5), z=Constant(value=-0.3)),
        Disturbance(channel="angular_acceleration_frd_rad_s2", x=Constant(value=0.2)),
        Disturbance(channel="torque_frd_Nm", z=Constant(value=0.01)),
    ]
    plant = airborne_plant(ideal_airframe, disturbances=disturbances)
    plant.step_many(WrenchCommand(ideal_airframe.weight_N, (0.0, 0.0, 0.0)), 10)
    t = plant.t_s
    vn, _, vd = plant.truth.velocity_ned_m_s
    assert vn == pytest.approx(0.5 * t, rel=1e-6)
    assert vd == pytest.approx(-0.3 * t, rel=1e-3)
    p, _, r = plant.truth.angular_velocity_frd_rad_s
    assert p == pytest.approx(0.2 * t, rel=1e-9)
    assert r == pytest.approx(0.01 / ideal_airframe.inertia_kg_m2.zz * t, rel=1e-9)
    assert plant.truth.disturbance_force_ned_N == pytest.approx((0.5 * ideal_airframe.mass_kg, 0.0, -0.3 * ideal_airframe.mass_kg))


def test_constant_wind_acts_through_linear_drag(ideal_airframe):
    c = 0.5
    frame = variant(ideal_airframe, **{"drag.linear_N_s_m": (c, c, c)})
    plant = airborne_plant(frame, wind=Wind(constant_ned_m_s=(3.0, -2.0, 0.0)))
    plant.step(WrenchCommand(frame.weight_N, (0.0, 0.0, 0.0)))
    a = plant.truth.acceleration_ned_m_s2
    assert a[0] == pytest.approx(c * 3.0 / frame.mass_kg, rel=1e-3)
    assert a[1] == pytest.approx(-c * 2.0 / frame.mass_kg, rel=1e-3)
    assert plant.truth.wind_ned_m_s == (3.0, -2.0, 0.0)


def test_wind_can_change_at_run_time(ideal_airframe):
    plant = airborne_plant(ideal_airframe)
    plant.step(WrenchCommand(ideal_airframe.weight_N, (0.0, 0.0, 0.0)))
    plant.set_wind(Wind(constant_ned_m_s=(0.0, 4.0, 0.0)))
    plant.step(WrenchCommand(ideal_airframe.weight_N, (0.0, 0.0, 0.0)))
    assert plant.truth.wind_ned_m_s == (0.0, 4.0, 0.0)


def test_gusts_are_seeded_and_have_the_configured_statistics():
    turbulence = Turbulence(sigma_ned_m_s=(0.5, 0.3, 0.0), length_scale_m=1.0, reference_speed_m_s=10.0)
    a = GustState(turbulence, 0.001, np.random.default_rng(5))
    b = GustState(turbulence, 0.001, np.random.default_rng(5))
    samples = np.array([a.step() for _ in range(200_000)])
    assert all(a_ == b.step() for a_ in map(tuple, samples[:1000]))
    std = samples.std(axis=0)
    assert std[0] == pytest.approx(0.5, rel=0.1)
    assert std[1] == pytest.approx(0.3, rel=0.1)
    assert std[2] == 0.0
    # Correlation time L / V = 0.1 s: lag-100-step autocorrelation ~ exp(-1).
    x = samples[:, 0]
    rho = np.corrcoef(x[:-100], x[100:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0), abs=0.08)


def test_removing_the_disturbances_at_run_time_clears_them_from_the_truth(ideal_airframe):
    plant = airborne_plant(ideal_airframe)
    plant.set_disturbances([
        Disturbance(channel="force_ned_N", x=Constant(value=1.5)),
        Disturbance(channel="torque_frd_Nm", z=Constant(value=0.2)),
    ])
    plant.step(WrenchCommand(ideal_airframe.weight_N, (0.0, 0.0, 0.0)))
    assert plant.truth.disturbance_force_ned_N == (1.5, 0.0, 0.0)
    assert plant.truth.disturbance_torque_frd_Nm == (0.0, 0.0, 0.2)
    plant.set_disturbances([])
    plant.step(WrenchCommand(ideal_airframe.weight_N, (0.0, 0.0, 0.0)))
    assert plant.truth.disturbance_force_ned_N == (0.0, 0.0, 0.0)
    assert plant.truth.disturbance_torque_frd_Nm == (0.0, 0.0, 0.0)
