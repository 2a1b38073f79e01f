"""Unit behaviour of seed 001's building blocks: TD, ESO, NFTSMC law, extraction, gains."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fcsitl.control.seed001.eso import LinearESO
from fcsitl.control.seed001.extraction import extract_attitude
from fcsitl.control.seed001.gains import NftsmcEsoGains, load_gains
from fcsitl.control.seed001.laws import NftsmLaw, NftsmParameters, nftsm_surface
from fcsitl.control.seed001.td import CascadeTD, fhan
from sim.config_io import ConfigError

POSITION_GAINS = NftsmParameters(1.0, 1.0, 5.0 / 3.0, 5.0 / 3.0, 0.2, 1.0, 0.2)


def test_cascade_td_outputs_converge_to_reference_derivatives() -> None:
    td = CascadeTD(r1=100.0, r2=2.0, h0_s=0.001)
    td.reset(0.0, 0.0, 0.0)  # started off the reference's derivatives on purpose
    dt = 0.001
    worst = [0.0, 0.0, 0.0]
    for k in range(1, 8001):
        t = k * dt
        value, rate, accel = td.update(dt, math.cos(0.5 * t))
        if t >= 4.0:
            exact = (math.cos(0.5 * t), -0.5 * math.sin(0.5 * t), -0.25 * math.cos(0.5 * t))
            for i, got in enumerate((value, rate, accel)):
                worst[i] = max(worst[i], abs(got - exact[i]))
    assert worst[0] < 3e-3
    assert worst[1] < 1e-2
    assert worst[2] < 2e-2


def test_fhan_reaches_a_step_in_about_the_time_optimal_time() -> None:
    td = CascadeTD(r1=100.0, r2=2.0, h0_s=0.001).first
    td.reset(0.0, 0.0)
    dt = 0.001
    reached = None
    for k in range(1, 2000):
        value, _ = td.update(dt, 1.0)
        if reached is None and abs(value - 1.0) < 1e-3 and abs(td.v2) < 1e-2:
            reached = k * dt
    assert reached is not None
    assert reached == pytest.approx(2.0 * math.sqrt(1.0 / 100.0), rel=0.15)
    assert fhan(0.0, 0.0, 100.0, 0.001) == 0.0


def test_eso_estimates_a_step_disturbance_within_the_expected_time() -> None:
    b0, w, dt = 0.5, 25.0, 0.001
    eso = LinearESO(w, b0)
    eso.reset(0.0)
    y, v = 0.0, 0.0
    settle = None
    for k in range(3000):
        t = k * dt
        d = 0.5 if t >= 1.0 else 0.0
        u = -4.0 * y - 3.0 * v  # any bounded input
        eso.update(dt, y, u)
        if t > 1.0 and settle is None and abs(eso.z3 - d) < 0.025:
            settle = t - 1.0
        v += dt * (b0 * u + d)
        y += dt * v
    assert settle is not None and settle < 0.5
    assert eso.z3 == pytest.approx(0.5, abs=1e-3)
    assert eso.z2 == pytest.approx(v, abs=1e-3)


def test_nftsm_reaching_law_gives_the_designed_sliding_derivative() -> None:
    """S' = beta (p/q) |e'|^(p/q-1) (-k1 S - k2 sat(S)) on e'' = r'' - a (no disturbance)."""
    g = POSITION_GAINS
    law = NftsmLaw(g)
    e, de, dt = 0.7, -0.3, 1e-6
    a = law.command(dt, e, de, 0.0)
    s0 = nftsm_surface(e, de, g)
    s1 = nftsm_surface(e + dt * de, de + dt * (-a), g)
    expected = g.beta * g.p_over_q * abs(de) ** (g.p_over_q - 1.0) * (-g.k1 * s0 - g.k2 * 1.0)
    assert (s1 - s0) / dt == pytest.approx(expected, rel=1e-4)


def test_nftsm_double_integrator_converges_from_seed_initial_error() -> None:
    law = NftsmLaw(POSITION_GAINS)
    x, v, dt = 0.0, 0.0, 0.001
    errors = []
    for k in range(20000):
        a = law.command(dt, 1.0 - x, -v, 0.0)
        v += dt * a
        x += dt * v
        if k % 5000 == 4999:
            errors.append(abs(1.0 - x))
    assert errors == sorted(errors, reverse=True)
    assert errors[-1] < 2e-3 and abs(v) < 1e-2


@given(e=st.floats(-5, 5), de=st.floats(-5, 5))
@settings(max_examples=200, deadline=None)
def test_nftsm_law_is_finite_everywhere_including_zero(e: float, de: float) -> None:
    law = NftsmLaw(NftsmParameters(0.07, 0.06, 7.0 / 3.0, 7.0 / 5.0, 40.0, 3.0, 0.2))
    assert math.isfinite(law.command(0.001, e, de, 0.0))
    assert math.isfinite(law.command(0.001, 0.0, 0.0, 0.0))


@given(
    fx=st.floats(-200, 200), fy=st.floats(-200, 200), fz=st.floats(-200, 200),
    yaw=st.floats(-math.pi, math.pi),
)
@settings(max_examples=300, deadline=None)
def test_extraction_respects_tilt_and_thrust_limits(fx, fy, fz, yaw) -> None:
    hover = 19.6
    thrust, roll, pitch = extract_attitude((fx, fy, fz), yaw, math.radians(30.0),
                                           0.05 * hover, 2.0 * hover)
    tilt = math.acos(math.cos(roll) * math.cos(pitch))
    assert tilt <= math.radians(30.0) + 1e-9
    assert 0.05 * hover <= thrust <= 2.0 * hover


@given(f=st.floats(1.0, 60.0), pitch=st.floats(-1.2, 1.2), yaw=st.floats(-3.0, 3.0))
@settings(max_examples=200, deadline=None)
def test_extraction_inverts_the_thrust_direction_in_the_pitch_plane(f, pitch, yaw) -> None:
    """With roll 0 the paper's formulas are exact: (f, 0, pitch) is recovered in NED/FRD."""
    cy, sy, sp, cp = math.cos(yaw), math.sin(yaw), math.sin(pitch), math.cos(pitch)
    force = (-f * sp * cy, -f * sp * sy, -f * cp)  # -f * body z axis in NED
    thrust, roll, got_pitch = extract_attitude(force, yaw, 0.5 * math.pi, 0.0, 1e9)
    assert thrust == pytest.approx(f, rel=1e-9)
    assert roll == pytest.approx(0.0, abs=1e-9)
    assert got_pitch == pytest.approx(pitch, abs=1e-9)


def test_table2_attitude_exponent_7_3_is_rejected_with_the_reason(tmp_path: Path) -> None:
    source = Path(__file__).resolve().parents[2] / "configs/controllers/nftsmc-eso.toml"
    text = source.read_text().replace("p = 7\nq = 5", "p = 7\nq = 3", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match="7/3 must lie in"):
        load_gains("nftsmc-eso", NftsmcEsoGains, str(bad))


def test_shipped_gain_files_load() -> None:
    gains = load_gains("nftsmc-eso", NftsmcEsoGains)
    assert (gains.x.k1, gains.y.k1, gains.z.k1, gains.roll.k1, gains.yaw.k1) == (
        0.2, 0.4, 1.0, 40.0, 15.0)
    assert gains.sat_width == 0.2


def test_position_eso_is_fed_the_virtual_input_the_law_issued() -> None:
    """After the first update the position ESO's input is u = f_d R(phi_d, theta_d, psi_d) e3
    of the law's own last command, whatever the plant applied (docs/seed001.md, ESO)."""
    from fcsitl.control.seed001 import build_nftsmc_eso
    from fcsitl.control.seed001.position import issued_force_ned
    from fcsitl.control.types import AppliedWrench, StateEstimate, TrajectorySetpoint

    from .paper_model import vehicle_model

    model = vehicle_model(limits=True)
    estimate = StateEstimate(0.0, (0.0, 1.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0),
                             (0.0, 0.0, 0.0))
    setpoint = TrajectorySetpoint(0.0, (1.0, 0.0, -2.0), (0.0, 0.5, -0.2), (-0.25, 0.0, 0.0),
                                  math.pi / 3.0)
    hover = AppliedWrench(model.mass_kg * model.gravity_m_s2, (0.0, 0.0, 0.0))
    commands = []
    for applied_second in (hover, AppliedWrench(0.0, (0.0, 0.0, 0.0))):
        law = build_nftsmc_eso(model)[0]
        law.reset(estimate)
        first = law.update(0.001, estimate, setpoint, hover)
        eso_x = law._esos[0]
        z2_before = eso_x.z2
        commands.append(law.update(0.001, estimate, setpoint, applied_second))
        issued = issued_force_ned(first.thrust_N, first.roll_rad, first.pitch_rad, first.yaw_rad)
        # z2' = z3 + b0 u (+ correction 0: y equals z1 on the unmoved estimate)
        assert eso_x.z2 - z2_before == pytest.approx(0.001 * issued[0] / model.mass_kg, rel=1e-9)
    assert commands[0] == commands[1]
