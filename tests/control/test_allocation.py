"""Quad-X allocation: exact round trip, saturation priorities (roll/pitch, then thrust, then yaw), idealised actuation."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from control_plant_fixture import FixturePlant, quad_model
from fcsitl.control.allocation import IdealisedActuation, QuadXAllocator, actuator_for
from sim.types import MotorCommand, WrenchCommand

MODEL = quad_model()
ALLOC = QuadXAllocator(MODEL)


@settings(max_examples=300, deadline=None)
@given(st.floats(8.0, 22.0), st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-0.05, 0.05))
def test_unsaturated_round_trip_is_exact(thrust, tx, ty, tz):
    command, applied = ALLOC.apply(thrust, tx, ty, tz)
    assert isinstance(command, MotorCommand)
    assert all(0.0 < u < 1.0 for u in command.normalised)
    assert math.isclose(applied.thrust_N, thrust, rel_tol=1e-12)
    for got, want in zip(applied.torque_frd_Nm, (tx, ty, tz)):
        assert abs(got - want) < 1e-12
    # The fixture plant (independent r x F sum) sees the same wrench.
    plant_thrust, plant_tau = FixturePlant(MODEL).wrench_of(command)
    assert math.isclose(plant_thrust, thrust, rel_tol=1e-12)
    assert all(abs(a - b) < 1e-12 for a, b in zip(plant_tau, (tx, ty, tz)))


def test_motor_signs_follow_the_px4_x_layout():
    """+roll torque speeds up the left motors (2, 3), +pitch the front ones (1, 3)."""
    u = ALLOC.apply(14.7, 0.2, 0.0, 0.0)[0].normalised
    assert u[1] > u[0] and u[2] > u[3]
    u = ALLOC.apply(14.7, 0.0, 0.2, 0.0)[0].normalised
    assert u[0] > u[1] and u[2] > u[3]
    u = ALLOC.apply(14.7, 0.0, 0.0, 0.05)[0].normalised  # CCW motors 1, 2 give +yaw reaction
    assert u[0] > u[2] and u[1] > u[3]


@settings(max_examples=300, deadline=None)
@given(st.floats(4.0, 36.0), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-2.0, 2.0))
def test_roll_pitch_keep_authority_thrust_gives_way_then_yaw(thrust, tx, ty, tz):
    command, applied = ALLOC.apply(thrust, tx, ty, tz)
    assert all(0.0 <= u <= 1.0 for u in command.normalised)
    # The collective is lowered, never raised (PX4 without airmode) ...
    assert applied.thrust_N <= min(thrust, 32.0) + 1e-9
    _, rp_only = ALLOC.apply(thrust, tx, ty, 0.0)
    ax, ay = applied.torque_frd_Nm[:2]
    bx, by = rp_only.torque_frd_Nm[:2]
    # ... so a roll/pitch demand that fits at some lower collective is met in full, ...
    if thrust >= 8.0 and abs(tx) + abs(ty) <= 2.0 * 0.1767766953 * 8.0 * 0.5:
        assert math.isclose(bx, tx, abs_tol=1e-9) and math.isclose(by, ty, abs_tol=1e-9)
    # a yaw demand never takes roll/pitch authority away (it is desaturated first) ...
    assert math.hypot(ax, ay) >= math.hypot(bx, by) - 1e-9
    # ... roll/pitch are scaled together, keeping their direction, never amplified ...
    assert abs(ax * ty - ay * tx) < 1e-9 and math.hypot(ax, ay) <= math.hypot(tx, ty) + 1e-9
    # ... and yaw is reduced, never reversed or amplified.
    yaw = applied.torque_frd_Nm[2]
    assert math.copysign(1.0, tz) * yaw >= -1e-12 and abs(yaw) <= abs(tz) + 1e-12


def test_full_thrust_gives_way_to_a_roll_demand():
    _, applied = ALLOC.apply(32.0, 0.5, 0.0, 0.0)  # every motor at T_max: no differential left
    assert math.isclose(applied.torque_frd_Nm[0], 0.5, rel_tol=1e-12)
    assert math.isclose(applied.thrust_N, 32.0 - 0.5 / 0.1767766953, rel_tol=1e-9)  # top motors at T_max
    _, hover = ALLOC.apply(16.0, 0.5, 0.0, 0.0)  # room enough: thrust untouched
    assert math.isclose(hover.thrust_N, 16.0, rel_tol=1e-12)


def test_roll_pitch_scaled_when_infeasible_at_any_collective():
    _, applied = ALLOC.apply(30.0, 3.0, 0.0, 0.5)  # 3 N m needs more than 0..T_max across the arms
    assert math.isclose(applied.thrust_N, 16.0, rel_tol=1e-12)  # centred: the most roll fits
    assert math.isclose(applied.torque_frd_Nm[0], 2.0 * 0.1767766953 * 8.0, rel_tol=1e-9)
    assert abs(applied.torque_frd_Nm[2]) < 1e-12  # no headroom left for yaw


def test_idealised_actuation_clamps_to_model_limits():
    model = quad_model(idealised=True)
    stage = actuator_for(model)
    assert isinstance(stage, IdealisedActuation)
    command, applied = stage.apply(100.0, 5.0, -5.0, 0.1)
    assert isinstance(command, WrenchCommand)
    assert command.thrust_N == model.thrust_max_N
    assert command.torque_frd_Nm == (2.0, -2.0, 0.1)
    assert applied.thrust_N == command.thrust_N and applied.torque_frd_Nm == command.torque_frd_Nm
    assert stage.apply(-1.0, 0.0, 0.0, 0.0)[0].thrust_N == model.thrust_min_N
