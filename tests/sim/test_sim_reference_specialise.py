"""Reference trajectories (exact derivatives) and the constant-folding specialiser."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim.profiles import Piecewise
from sim.reference import AxesReference, HelixReference, WaypointReference
from sim.rigid_body import RigidBodyParams, make_derivative
from sim.scenario import load_scenario
from sim.specialise import specialise


def _check_derivatives(reference, times, h=1e-5):
    for t in times:
        s, sp, sm = reference.at(t), reference.at(t + h), reference.at(t - h)
        for axis in range(3):
            v_fd = (sp.position_ned_m[axis] - sm.position_ned_m[axis]) / (2 * h)
            a_fd = (sp.velocity_ned_m_s[axis] - sm.velocity_ned_m_s[axis]) / (2 * h)
            assert s.velocity_ned_m_s[axis] == pytest.approx(v_fd, abs=1e-6)
            assert s.acceleration_ned_m_s2[axis] == pytest.approx(a_fd, abs=1e-6)
        assert s.yaw_rate_rad_s == pytest.approx((sp.yaw_rad - sm.yaw_rad) / (2 * h), abs=1e-6)


def test_paper1_helix_reference_is_the_seed_001_trajectory():
    ref = load_scenario("paper1-helix").reference
    for t in (0.0, 7.3, 31.0, 50.0):
        s = ref.at(t)
        assert s.position_ned_m == pytest.approx((math.cos(0.5 * t), math.sin(0.5 * t), -(2.0 + 0.2 * t)))
        assert s.yaw_rad == pytest.approx(math.pi / 3)
    _check_derivatives(ref, (0.5, 13.0, 44.4))


def test_waypoint_and_axes_references_have_exact_derivatives():
    wp = WaypointReference.model_validate(
        {"points": [{"time_s": 0.0, "position_ned_m": (0, 0, -1)}, {"time_s": 4.0, "position_ned_m": (3, -2, -5)}, {"time_s": 6.0, "position_ned_m": (3, 0, -5)}],
         "yaw": {"kind": "ramp", "slope_per_s": 0.1}}
    )
    assert wp.at(4.0).position_ned_m == (3, -2, -5) and wp.at(4.0).velocity_ned_m_s == (0.0, 0.0, 0.0)
    assert wp.at(2.0).position_ned_m == pytest.approx((1.5, -1.0, -3.0))
    _check_derivatives(wp, (0.7, 2.0, 3.9, 5.1))
    axes = AxesReference.model_validate(
        {"x": {"kind": "sinusoid", "amplitude": 2.0, "omega_rad_s": 0.7, "phase_rad": 0.3},
         "y": {"kind": "ramp", "slope_per_s": -0.4, "offset": 1.0, "start_s": 1.0},
         "z": {"kind": "constant", "value": -3.0}}
    )
    _check_derivatives(axes, (0.3, 2.0, 9.0))
    assert HelixReference(radius_m=2.0, omega_rad_s=0.5).at(0.0).velocity_ned_m_s == pytest.approx((0.0, 1.0, 0.0))


def test_piecewise_segments_must_be_ordered():
    with pytest.raises(ValueError, match="increasing"):
        Piecewise.model_validate({"segments": [{"start_s": 5.0, "profile": {"kind": "constant", "value": 1.0}},
                                               {"start_s": 1.0, "profile": {"kind": "constant", "value": 2.0}}]})


def test_specialised_derivative_matches_the_plain_closure():
    rng = np.random.default_rng(0)
    params = RigidBodyParams(1.2, 9.81, (0.02, 0.03, 0.05, 0.0, 0.0, 0.0), drag_linear_N_s_m=(0.1, 0.0, 0.3))
    plain = make_derivative(params, 0.3)
    folded = specialise(plain)
    assert folded.__code__.co_code != plain.__code__.co_code  # terms were really removed
    for _ in range(50):
        y = tuple(rng.normal(size=10))
        k = tuple(rng.normal(size=10))
        u = tuple(rng.normal(size=11))
        assert folded(y, k, u) == pytest.approx(plain(y, k, u), rel=1e-15, abs=1e-15)


def test_the_rk4_step_is_one_function_with_its_stages_inlined_and_the_same_numbers():
    from sim.ops import ARRAY_OPS, FLOAT_OPS
    from sim.rigid_body import make_rk4_step

    params = RigidBodyParams(1.2, 9.81, (0.02, 0.03, 0.05, 0.001, 0.0, 0.0), drag_linear_N_s_m=(0.1, 0.0, 0.3))
    fused = make_rk4_step(params, FLOAT_OPS, 0.001)
    plain = make_rk4_step(params, ARRAY_OPS, 0.001)  # the closures as written, on arrays
    assert not {"f0", "f_half", "f_full"} & set(fused.__code__.co_names)  # no stage is called
    rng = np.random.default_rng(1)
    for _ in range(20):
        s = tuple(rng.normal(size=13))
        u = tuple(rng.normal(size=11))
        expected = plain(tuple(np.array([v]) for v in s), tuple(np.array([v]) for v in u))
        assert fused(s, u) == pytest.approx([float(v[0]) for v in expected], rel=1e-12, abs=1e-15)


def test_inlining_keeps_values_read_after_the_source_of_a_copy_is_reassigned():
    def make():
        scale = 2.0

        def inner(a, b):
            x = a
            y = b * scale
            return (x, y)

        def outer(v, w):
            p, q = inner(v, w)
            v = v + 1.0  # p was a copy of the old v
            return p + q + v

        return outer

    outer = make()
    folded = specialise(outer)
    assert "inner" not in folded.__code__.co_names
    for v, w in ((1.0, 2.0), (-3.5, 0.25)):
        assert folded(v, w) == outer(v, w)



def _unpacking_counts(fn) -> int:
    """How many `a, b, ... = name` statements the specialised source of fn compiles to."""
    import ast
    import builtins

    import sim.specialise as module

    seen: list[int] = []
    original = builtins.compile

    def spy(tree, filename, mode):
        seen.append(sum(
            isinstance(n, ast.Assign) and isinstance(n.targets[0], ast.Tuple)
            and isinstance(n.value, ast.Name) for n in ast.walk(tree)))
        return original(tree, filename, mode)

    module.compile = spy
    try:
        specialise(fn)
    finally:
        del module.compile
    return seen[0]


def _unpacking_cases():
    """Callers of a closure that unpacks its tuple argument: `twice` with the tuple unchanged,
    `reassigned`, `stored` and `passed` with it rebound, changed in place or passed on."""
    gain = 3.0

    def stage(y, u):
        a, b = u
        return y * gain + a - b

    def flip(values):
        values.reverse()
        return 0.0

    def twice(y, u):
        y1 = stage(y, u)
        y2 = stage(y1, u)
        return y1 + y2

    def reassigned(y, u):
        a, b = u
        u = (b, a)  # the tuple changes: the second unpacking must read the new one
        c, d = u
        a = a + 1.0  # an earlier target changes: later reads keep their own values
        return a * 7.0 + b * 5.0 + c * 3.0 + d

    def stored(y, u):
        y1 = stage(y, u)
        u[0] = y1  # a list changed in place: the second unpacking must see it
        y2 = stage(y1, u)
        return y1 + y2

    def passed(y, u):
        y1 = stage(y, u)
        z = flip(u)  # a call may change it
        y2 = stage(y1, u)
        return y1 + y2 + z

    return twice, reassigned, stored, passed


def test_an_unchanged_tuple_is_unpacked_once_and_reassignments_are_followed():
    twice, reassigned, _, _ = _unpacking_cases()
    assert _unpacking_counts(twice) == 1
    assert _unpacking_counts(reassigned) == 2
    folded_twice, folded_reassigned = specialise(twice), specialise(reassigned)
    for y, u in ((1.0, (2.0, 0.5)), (-3.0, (0.25, 4.0))):
        assert folded_twice(y, u) == twice(y, u)
        assert folded_reassigned(y, u) == reassigned(y, u)


def test_a_tuple_parameter_changed_in_place_or_passed_on_is_unpacked_again():
    for fn in _unpacking_cases()[2:]:
        assert _unpacking_counts(fn) == 2
        folded = specialise(fn)
        for y, u in ((1.0, (2.0, 0.5)), (-3.0, (0.25, 4.0))):
            assert folded(y, list(u)) == fn(y, list(u))


def _closures():
    """Callers whose calls must stay calls: inside an expression, with a free name the caller
    also binds, with an argument that has side effects, inside a comprehension."""
    offset = 2.0
    shift = 5.0

    def triple(x):
        return x * 3.0

    def shifted(x):
        return x + shift

    def double(x):
        return x + x

    def in_expression(x):
        return triple(x) + offset

    def captures(x):
        shift = x  # the caller's own shift, not the one shifted() reads
        y = shifted(x)
        return y + shift

    def side_effect(values):
        y = double(values.pop())
        return y

    def comprehension(x):
        y = triple(x)
        return sum([v for v in (y, x)])

    return in_expression, captures, side_effect, comprehension


@pytest.mark.parametrize("index", range(4))
def test_calls_that_cannot_be_inlined_safely_stay_calls(index):
    plain = _closures()[index]
    folded = specialise(plain)
    make_args = (lambda: (3.0,), lambda: (1.0,), lambda: ([1.0, 2.0, 3.0],), lambda: (2.0,))[index]
    assert folded(*make_args()) == plain(*make_args())
