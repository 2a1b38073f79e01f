"""geo conversions, the smooth reference generator and the land detector."""

from __future__ import annotations

import math

import pytest

from fcsitl.control.types import StateEstimate
from fcsitl.geo import GeoPoint, geodetic_to_ned, is_valid_geodetic, ned_to_geodetic
from fcsitl.vehicle.land_detector import TRIGGER_TIME_S, LandDetector
from fcsitl.vehicle.reference import SmoothReference, stopping_point

HOME = GeoPoint(47.397742, 8.545594, 488.0)


def test_geodetic_round_trip_and_scale() -> None:
    point = ned_to_geodetic((100.0, -50.0, -20.0), HOME)
    assert point.altitude_amsl_m == pytest.approx(508.0, abs=0.01)
    assert point.latitude_deg > HOME.latitude_deg and point.longitude_deg < HOME.longitude_deg
    assert geodetic_to_ned(point, HOME) == pytest.approx((100.0, -50.0, -20.0), abs=1e-6)
    one_deg_lat = geodetic_to_ned(GeoPoint(HOME.latitude_deg + 1.0, HOME.longitude_deg, 488.0), HOME)
    assert one_deg_lat[0] == pytest.approx(111_200.0, rel=0.005)


def test_valid_geodetic() -> None:
    assert is_valid_geodetic(47.0, 8.0)
    assert not is_valid_geodetic(91.0, 8.0)
    assert not is_valid_geodetic(47.0, math.inf)
    assert not is_valid_geodetic(math.nan, 8.0)


def _run_reference(
    target, seconds=30.0, dt=0.01, v_xy=5.0, up=3.0, down=1.5, a_xy=3.0, a_z=3.0, jerk=4.0
):
    ref = SmoothReference((0.0, 0.0, 0.0))
    ref.target_ned_m = target
    history = []
    for _ in range(int(seconds / dt)):
        ref.step(dt, v_xy, up, down, a_xy, a_z, jerk)
        history.append((ref.position_ned_m, ref.velocity_ned_m_s, ref.acceleration_ned_m_s2))
    return ref, history


def test_reference_respects_speed_and_acceleration_limits_and_arrives() -> None:
    ref, history = _run_reference((60.0, 80.0, -12.0))
    assert ref.at_target()
    speeds_xy = [math.hypot(v[0], v[1]) for _, v, _ in history]
    climbs = [-v[2] for _, v, _ in history]
    accs_xy = [math.hypot(a[0], a[1]) for _, _, a in history]
    assert max(speeds_xy) == pytest.approx(5.0, abs=1e-6)
    assert max(climbs) <= 3.0 + 1e-9
    assert max(accs_xy) <= 3.0 + 1e-6
    # straight path: north/east stay in the 3:4 ratio; overshoot below 1 cm (discretisation)
    for p, _, _ in history:
        assert p[0] * 80.0 == pytest.approx(p[1] * 60.0, abs=1e-6)
        assert p[0] <= 60.0 + 0.01


def test_reference_descends_at_the_down_limit() -> None:
    _, history = _run_reference((0.0, 0.0, 20.0), seconds=20.0)
    assert max(v[2] for _, v, _ in history) == pytest.approx(1.5, abs=1e-6)


def test_stopping_point() -> None:
    # braking distance D = v (v/A + A/J)/2 with an acceleration plateau (v >= A^2/J),
    # D = v sqrt(v/J) without one
    assert stopping_point((0.0, 0.0, -5.0), (4.0, 0.0, 2.0), 2.0, 4.0, 4.0) == pytest.approx(
        (4.0 * (4.0 / 2.0 + 2.0 / 4.0) / 2.0, 0.0, -5.0 + 2.0 * math.sqrt(2.0 / 4.0))
    )


def _estimate(t, z=0.0, vz=0.0, vx=0.0):
    return StateEstimate(t, (0.0, 0.0, z), (vx, 0.0, vz), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def test_land_detector_takeoff_and_landing() -> None:
    det = LandDetector()
    assert det.update(0.0, False, _estimate(0.0, z=-5.0), 1.0)  # disarmed = landed
    assert det.update(0.1, True, _estimate(0.1, z=-5.1), 1.0)
    assert not det.update(0.2, True, _estimate(0.2, z=-5.4, vz=-1.0), 1.0)
    # hovering still at hover thrust never counts as landed
    for i in range(300):
        assert not det.update(0.3 + i * 0.01, True, _estimate(0.3, z=-5.4), 1.0)
    # low thrust, no motion: landed after the trigger time
    t0 = 4.0
    assert not det.update(t0, True, _estimate(t0), 0.2)
    assert not det.update(t0 + TRIGGER_TIME_S - 0.05, True, _estimate(t0), 0.2)
    assert det.update(t0 + TRIGGER_TIME_S + 0.01, True, _estimate(t0), 0.2)


def test_land_detector_motion_resets_the_timer() -> None:
    det = LandDetector()
    det.update(0.0, True, _estimate(0.0, z=-1.0), 1.0)
    det.update(0.1, True, _estimate(0.1, z=-1.0), 1.0)
    det.landed = False
    det.update(1.0, True, _estimate(1.0), 0.2)
    det.update(1.5, True, _estimate(1.5, vx=2.0), 0.2)  # sliding: not still
    assert not det.update(2.2, True, _estimate(2.2), 0.2)
    assert det.update(3.6, True, _estimate(3.6), 0.2)
