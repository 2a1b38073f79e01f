"""Offboard setpoint decoding: type_mask, LOCAL/BODY frames, GLOBAL_INT conversion, refusals."""

from __future__ import annotations

import math

import pytest
from mavlink_harness import HOME, make_snapshot, wait_until
from pymavlink import mavutil
from pymavlink.dialects.v20 import common as v2

from fcsitl.mavlink.offboard import decode_attitude_target, decode_global_int, decode_local_ned
from fcsitl.vehicle.interface import OffboardAttitudeTarget, OffboardPositionTarget
from sim.geodesy import geodetic_to_ned

M = mavutil.mavlink
NAN = math.nan
POSITION_ONLY = 0x9F8  # MAVSDK set_position_ned
VELOCITY_ONLY = 0x9C7  # MAVSDK set_velocity_ned
YAW = math.pi / 2  # vehicle heading east


def _local(frame, mask, pos=(0, 0, 0), vel=(0, 0, 0), acc=(0, 0, 0), yaw=0.0, yaw_rate=0.0):
    return v2.MAVLink_set_position_target_local_ned_message(0, 1, 1, frame, mask, *pos, *vel, *acc, yaw, yaw_rate)


def _snap_heading(yaw):
    return make_snapshot(quaternion_wxyz=(math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)))


def _nan_equal(a, b, tol=1e-6):
    return all((math.isnan(x) and math.isnan(y)) or abs(x - y) <= tol for x, y in zip(a, b))


def test_local_ned_position_only():
    t = decode_local_ned(_local(M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, pos=(5, -2, -10), yaw=0.5), make_snapshot())
    assert isinstance(t, OffboardPositionTarget)
    assert t.position_ned_m == (5.0, -2.0, -10.0)
    assert all(math.isnan(v) for v in t.velocity_ned_m_s + t.acceleration_ned_m_s2)
    assert t.yaw_rad == 0.5 and math.isnan(t.yaw_rate_rad_s)


def test_body_ned_velocity_is_rotated_by_current_yaw():
    t = decode_local_ned(_local(M.MAV_FRAME_BODY_NED, VELOCITY_ONLY, vel=(2.0, 0.0, -1.0)), _snap_heading(YAW))
    assert _nan_equal(t.velocity_ned_m_s, (0.0, 2.0, -1.0))  # forward = east
    assert all(math.isnan(v) for v in t.position_ned_m)
    t = decode_local_ned(_local(M.MAV_FRAME_BODY_NED, VELOCITY_ONLY, vel=(0.0, 1.0, 0.0)), _snap_heading(YAW))
    assert _nan_equal(t.velocity_ned_m_s, (-1.0, 0.0, 0.0))  # right = south


def test_body_offset_position_is_relative_to_the_vehicle():
    snap = _snap_heading(YAW)
    t = decode_local_ned(_local(M.MAV_FRAME_BODY_OFFSET_NED, POSITION_ONLY, pos=(3.0, 0.0, -1.0), yaw=0.1), snap)
    x, y, z = snap.position_ned_m
    assert _nan_equal(t.position_ned_m, (x, y + 3.0, z - 1.0))
    assert t.yaw_rad == pytest.approx(YAW + 0.1)


def test_global_int_is_converted_around_home():
    lat, lon = 47.3980, 8.5460
    msg = v2.MAVLink_set_position_target_global_int_message(
        0, 1, 1, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, POSITION_ONLY, int(lat * 1e7), int(lon * 1e7), 15.0,
        0, 0, 0, 0, 0, 0, 1.0, 0,
    )
    t = decode_global_int(msg, make_snapshot())
    n, e, d = geodetic_to_ned(lat, lon, HOME.altitude_amsl_m + 15.0, HOME.latitude_deg, HOME.longitude_deg, HOME.altitude_amsl_m)
    assert _nan_equal(t.position_ned_m, (n, e, d), tol=1e-3)
    assert 20.0 < n < 40.0 and 20.0 < e < 40.0 and d == pytest.approx(-15.0, abs=0.01)
    amsl = v2.MAVLink_set_position_target_global_int_message(
        0, 1, 1, M.MAV_FRAME_GLOBAL_INT, POSITION_ONLY, int(lat * 1e7), int(lon * 1e7), HOME.altitude_amsl_m + 15.0,
        0, 0, 0, 0, 0, 0, 1.0, 0,
    )
    assert _nan_equal(decode_global_int(amsl, make_snapshot()).position_ned_m, t.position_ned_m, tol=1e-3)


@pytest.mark.parametrize(
    "msg",
    [
        _local(M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, pos=(NAN, 0, 0)),
        _local(M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, pos=(math.inf, 0, 0)),
        _local(M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, pos=(1e7, 0, 0)),
        _local(M.MAV_FRAME_LOCAL_NED, VELOCITY_ONLY, vel=(0, 500.0, 0)),
        _local(M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, yaw=100.0),
        _local(M.MAV_FRAME_LOCAL_NED, 0x1C7, vel=(1, 0, 0), yaw_rate=NAN),
        _local(M.MAV_FRAME_LOCAL_NED, POSITION_ONLY | 512),
        _local(M.MAV_FRAME_LOCAL_NED, 0xDFF),
        _local(M.MAV_FRAME_GLOBAL_INT, POSITION_ONLY),
    ],
)
def test_invalid_local_setpoints_are_refused(msg):
    assert isinstance(decode_local_ned(msg, make_snapshot()), str)


def test_invalid_global_setpoints_are_refused():
    bad_lat = v2.MAVLink_set_position_target_global_int_message(
        0, 1, 1, M.MAV_FRAME_GLOBAL_INT, POSITION_ONLY, 950000000, 0, 500.0, 0, 0, 0, 0, 0, 0, 0, 0)
    terrain = v2.MAVLink_set_position_target_global_int_message(
        0, 1, 1, M.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT, POSITION_ONLY, 473980000, 85460000, 5.0, 0, 0, 0, 0, 0, 0, 0, 0)
    assert isinstance(decode_global_int(bad_lat, make_snapshot()), str)
    assert isinstance(decode_global_int(terrain, make_snapshot()), str)


def test_attitude_target():
    q = (math.cos(0.1), math.sin(0.1), 0.0, 0.0)
    ok = decode_attitude_target(v2.MAVLink_set_attitude_target_message(0, 1, 1, 0x07, [1.05 * v for v in q], 0, 0, 0, 0.6))
    assert isinstance(ok, OffboardAttitudeTarget)
    assert _nan_equal(ok.quaternion_wxyz, q) and ok.thrust_normalised == pytest.approx(0.6)
    assert all(math.isnan(r) for r in ok.body_rate_frd_rad_s)
    for bad in (
        v2.MAVLink_set_attitude_target_message(0, 1, 1, 0x07, [1, 0, 0, 0], 0, 0, 0, 1.5),
        v2.MAVLink_set_attitude_target_message(0, 1, 1, 0x07, [NAN, 0, 0, 0], 0, 0, 0, 0.5),
        v2.MAVLink_set_attitude_target_message(0, 1, 1, 0x07, [0, 0, 0, 0], 0, 0, 0, 0.5),
        v2.MAVLink_set_attitude_target_message(0, 1, 1, 0x80, [1, 0, 0, 0], 100.0, 0, 0, 0.5),
    ):
        assert isinstance(decode_attitude_target(bad), str)


def test_offboard_over_udp_reaches_the_vehicle_and_bad_ones_do_not(harness):
    c = harness.client(sysid=245, compid=190)
    c.mav.set_position_target_local_ned_send(0, 1, 1, M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, 1, 2, -5, 0, 0, 0, 0, 0, 0, 0.2, 0)
    c.mav.set_position_target_local_ned_send(0, 1, 1, M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, NAN, 2, -5, 0, 0, 0, 0, 0, 0, 0, 0)
    c.mav.set_position_target_local_ned_send(0, 9, 1, M.MAV_FRAME_LOCAL_NED, POSITION_ONLY, 1, 2, -5, 0, 0, 0, 0, 0, 0, 0, 0)
    assert wait_until(lambda: harness.endpoint.counters()["gcs"]["rx_rejected"] == 1
                      and harness.endpoint.counters()["gcs"]["rx_not_for_us"] == 1)
    assert len(harness.vehicle.targets) == 1
    assert harness.vehicle.targets[0].position_ned_m == (1.0, 2.0, -5.0)
