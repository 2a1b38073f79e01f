"""WGS-84 geodesy: known ECEF values, a published reference point, exact round trips, NED."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fcsitl.geo import GeoPoint, TelemetryGeodetic, ned_to_geodetic as geo_ned_to_geodetic
from sim.geodesy import (
    A_M,
    B_M,
    E2,
    LocalTangentPlane,
    ecef_to_geodetic,
    geodetic_to_ecef,
    geodetic_to_ned,
    ned_to_geodetic,
)

LAT_TOL_DEG = 1e-9
ALT_TOL_M = 1e-6
HOME = (47.397742, 8.545594, 488.0)


def _lon_error_deg(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def _assert_geodetic_close(got: tuple[float, float, float], want: tuple[float, float, float]) -> None:
    assert abs(got[0] - want[0]) < LAT_TOL_DEG
    if abs(want[0]) < 90.0:
        assert _lon_error_deg(got[1], want[1]) < LAT_TOL_DEG
    assert abs(got[2] - want[2]) < ALT_TOL_M


def test_constants() -> None:
    assert B_M == pytest.approx(6356752.314245, abs=1e-6)
    assert E2 == pytest.approx(0.00669437999014, abs=1e-14)


@pytest.mark.parametrize(
    ("geodetic", "ecef"),
    [
        ((0.0, 0.0, 0.0), (A_M, 0.0, 0.0)),
        ((0.0, 90.0, 0.0), (0.0, A_M, 0.0)),
        ((0.0, 180.0, 0.0), (-A_M, 0.0, 0.0)),
        ((0.0, -90.0, 100.0), (0.0, -A_M - 100.0, 0.0)),
        ((90.0, 0.0, 0.0), (0.0, 0.0, B_M)),
        ((-90.0, 0.0, 1000.0), (0.0, 0.0, -B_M - 1000.0)),
    ],
)
def test_known_ecef_values(geodetic, ecef) -> None:
    assert geodetic_to_ecef(*geodetic) == pytest.approx(ecef, abs=1e-6)
    _assert_geodetic_close(ecef_to_geodetic(*ecef), geodetic)


def test_published_reference_point() -> None:
    """EPSG Guidance Note 7-2, geographic/geocentric conversion example (WGS 84)."""
    lat = 53.0 + 48.0 / 60.0 + 33.820 / 3600.0
    lon = 2.0 + 7.0 / 60.0 + 46.380 / 3600.0
    ecef = (3771793.968, 140253.342, 5124304.349)
    assert geodetic_to_ecef(lat, lon, 73.0) == pytest.approx(ecef, abs=1e-3)
    got = ecef_to_geodetic(*ecef)
    assert got[0] == pytest.approx(lat, abs=1e-8)
    assert got[1] == pytest.approx(lon, abs=1e-8)
    assert got[2] == pytest.approx(73.0, abs=1e-3)


def test_axis_equator_and_centre() -> None:
    for z in (1.0, 1.0e4, 1.0e6, B_M, 1.0e7):
        for sign in (1.0, -1.0):
            lat, _, h = ecef_to_geodetic(0.0, 0.0, sign * z)
            assert lat == sign * 90.0
            assert h == pytest.approx(z - B_M, abs=ALT_TOL_M)
    for rho in (A_M * E2 * 1.001, 1.0e6, A_M, 2.0 * A_M):
        assert ecef_to_geodetic(rho, 0.0, 0.0) == pytest.approx((0.0, 0.0, rho - A_M), abs=ALT_TOL_M)
    lat, lon, h = ecef_to_geodetic(0.0, 0.0, 0.0)
    assert (abs(lat), lon) == (90.0, 0.0) and h == pytest.approx(-B_M, abs=ALT_TOL_M)


@pytest.mark.parametrize(
    "point",
    [(1.0, 0.0, 0.0), (A_M * E2 * 0.5, 0.0, 0.0), (A_M * E2, 0.0, 0.0), (1.0e4, 2.0e4, 3.0e4),
     (3.0e4, 0.0, 1.0e-3), (1.0e-3, 0.0, 4.0e4), (2.0e4, -1.0e4, -1.0e3)],
)
def test_deep_interior_points_map_to_the_nearest_ellipse_point(point) -> None:
    lat, lon, h = ecef_to_geodetic(*point)
    assert geodetic_to_ecef(lat, lon, h) == pytest.approx(point, abs=1e-6)
    rho, z = math.hypot(point[0], point[1]), point[2]
    nearest = min(
        math.hypot(A_M * math.cos(t) - rho, B_M * math.sin(t) - z)
        for t in (math.pi * (i / 4000.0 - 0.5) for i in range(4001))
    )
    assert h < 0.0 and -h <= nearest + 1e-6


def test_round_trip_grid() -> None:
    latitudes = [-90.0, 0.0, 90.0] + [i / 10.0 for i in range(-899, 900)]
    for lat in latitudes:
        for lon in (-180.0, -179.5, -90.0, 0.0, 33.3, 90.0, 180.0):
            for alt in (-400.0, 0.0, 488.0, 9000.0, 1.0e5):
                _assert_geodetic_close(ecef_to_geodetic(*geodetic_to_ecef(lat, lon, alt)), (lat, lon, alt))


@settings(max_examples=300, deadline=None)
@given(
    st.floats(-90.0, 90.0),
    st.floats(-180.0, 180.0),
    st.floats(-400.0, 1.0e5),
)
def test_round_trip_property(lat: float, lon: float, alt: float) -> None:
    _assert_geodetic_close(ecef_to_geodetic(*geodetic_to_ecef(lat, lon, alt)), (lat, lon, alt))


@settings(max_examples=300, deadline=None)
@given(st.tuples(*[st.floats(-1.0e8, 1.0e8)] * 3))
def test_every_ecef_point_is_reproduced(point: tuple[float, float, float]) -> None:
    back = geodetic_to_ecef(*ecef_to_geodetic(*point))
    assert math.dist(back, point) <= 1e-6 + 1e-15 * math.hypot(*point)


ORIGINS = [HOME, (0.0, 0.0, 0.0), (-33.9, 151.2, 50.0), (89.9, -120.0, 2800.0), (-89.9, 179.9, -400.0),
           (90.0, 0.0, 0.0), (0.0, -180.0, 9000.0)]
OFFSETS = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0), (100.0, -50.0, -20.0),
           (1.0e5, 0.0, 0.0), (0.0, -1.0e5, 0.0), (0.0, 0.0, -1.0e5), (7.0e4, 7.0e4, 1.0e3), (-1.0e5, 1.0e5, -1.0e5)]


@pytest.mark.parametrize("origin", ORIGINS)
def test_ned_round_trip_within_100_km(origin) -> None:
    x0 = geodetic_to_ecef(*origin)
    for ned in OFFSETS:
        point = ned_to_geodetic(*ned, *origin)
        assert geodetic_to_ned(*point, *origin) == pytest.approx(ned, abs=ALT_TOL_M)
        assert math.dist(geodetic_to_ecef(*point), x0) == pytest.approx(math.hypot(*ned), abs=ALT_TOL_M)


@settings(max_examples=300, deadline=None)
@given(
    st.floats(-90.0, 90.0),
    st.floats(-180.0, 180.0),
    st.floats(-400.0, 9000.0),
    st.tuples(*[st.floats(-1.0e5, 1.0e5)] * 3),
)
def test_ned_round_trip_property(lat0: float, lon0: float, alt0: float, ned: tuple[float, float, float]) -> None:
    plane = LocalTangentPlane(lat0, lon0, alt0)
    assert plane.to_ned(*plane.to_geodetic(*ned)) == pytest.approx(ned, abs=ALT_TOL_M)


def test_ned_axes_point_north_east_down() -> None:
    lat0, lon0, alt0 = HOME
    assert geodetic_to_ned(lat0, lon0, alt0 + 100.0, *HOME) == pytest.approx((0.0, 0.0, -100.0), abs=1e-6)
    lat, lon, _ = ned_to_geodetic(1000.0, 0.0, 0.0, *HOME)
    assert lat > lat0 and lon == pytest.approx(lon0, abs=1e-12)
    lat, lon, _ = ned_to_geodetic(0.0, 1000.0, 0.0, *HOME)
    assert lon > lon0 and lat == pytest.approx(lat0, abs=1e-3)
    _, _, alt = ned_to_geodetic(0.0, 0.0, 10.0, *HOME)
    assert alt == pytest.approx(alt0 - 10.0, abs=1e-6)


def test_plane_matches_free_functions_in_any_call_order() -> None:
    plane = LocalTangentPlane(*HOME)
    ned = (1234.5, -678.9, -42.0)
    first = plane.to_geodetic(*ned)
    ned_to_geodetic(5.0, 5.0, 5.0, 0.0, 0.0, 0.0)
    assert plane.to_geodetic(*ned) == first == ned_to_geodetic(*ned, *HOME)
    assert plane.to_ned(*first) == geodetic_to_ned(*first, *HOME)


def test_telemetry_geodetic_is_exact() -> None:
    origin = GeoPoint(*HOME)
    telemetry = TelemetryGeodetic(origin)
    for ned in OFFSETS:
        assert telemetry.to_geodetic(ned) == geo_ned_to_geodetic(ned, origin)
