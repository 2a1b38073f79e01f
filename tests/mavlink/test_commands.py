"""COMMAND_LONG / COMMAND_INT handling over UDP: ACKs, NaN defaults, conversions, refusals."""

from __future__ import annotations

import math

import pytest
from mavlink_harness import HOME, recv, wait_until
from pymavlink import mavutil

from fcsitl.vehicle.interface import CommandOutcome, FlightMode, MavResult

M = mavutil.mavlink
NAN = math.nan
N7 = (NAN,) * 7


def _long(conn, command, params, target=(1, 1), confirmation=0):
    conn.mav.command_long_send(*target, command, confirmation, *params)


def _ack(conn, command):
    return recv(conn, "COMMAND_ACK", command=command)


def _same(a, b) -> bool:
    """Equal, both NaN, or equal to float32 precision (COMMAND_LONG params are float32)."""
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-7)
    return a == b


def _calls_equal(actual, expected) -> bool:
    return len(actual) == len(expected) and all(
        len(x) == len(y) and all(_same(p, q) for p, q in zip(x, y)) for x, y in zip(actual, expected)
    )


# (command, params p1..p7, expected result, expected vehicle calls)
LONG_CASES = [
    ("arm MAVSDK (NaN)", M.MAV_CMD_COMPONENT_ARM_DISARM, (1, NAN, NAN, NAN, NAN, NAN, NAN), MavResult.ACCEPTED, [("arm", False)]),
    ("arm force PX4", M.MAV_CMD_COMPONENT_ARM_DISARM, (1, 21196, 0, 0, 0, 0, 0), MavResult.ACCEPTED, [("arm", True)]),
    ("arm force MAVProxy", M.MAV_CMD_COMPONENT_ARM_DISARM, (1, 2989, 0, 0, 0, 0, 0), MavResult.ACCEPTED, [("arm", True)]),
    ("disarm", M.MAV_CMD_COMPONENT_ARM_DISARM, (0, 0, 0, 0, 0, 0, 0), MavResult.ACCEPTED, [("disarm", False)]),
    ("arm p1 NaN", M.MAV_CMD_COMPONENT_ARM_DISARM, N7, MavResult.DENIED, []),
    ("arm p1 = 3", M.MAV_CMD_COMPONENT_ARM_DISARM, (3, 0, 0, 0, 0, 0, 0), MavResult.DENIED, []),
    ("takeoff MAVSDK all NaN", M.MAV_CMD_NAV_TAKEOFF, N7, MavResult.ACCEPTED, [("takeoff", NAN, NAN)]),
    ("takeoff QGC AMSL", M.MAV_CMD_NAV_TAKEOFF, (-1, 0, 0, NAN, NAN, NAN, 498.0), MavResult.ACCEPTED, [("takeoff", 498.0, NAN)]),
    ("takeoff MAVProxy relative", M.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, 0, 0, 0, 10.0), MavResult.ACCEPTED, [("takeoff", 498.0, 0.0)]),
    ("takeoff inf alt", M.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, 0, 0, 0, math.inf), MavResult.DENIED, []),
    ("takeoff alt below home", M.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, 0, 0, 0, -5.0), MavResult.DENIED, []),
    ("takeoff bad lat", M.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, NAN, 95.0, 8.0, NAN), MavResult.DENIED, []),
    ("land", M.MAV_CMD_NAV_LAND, N7, MavResult.ACCEPTED, [("land",)]),
    ("rtl", M.MAV_CMD_NAV_RETURN_TO_LAUNCH, N7, MavResult.ACCEPTED, [("return_to_launch",)]),
    ("set mode LAND", M.MAV_CMD_DO_SET_MODE, (1, 4, 6, NAN, NAN, NAN, NAN), MavResult.ACCEPTED, [("set_mode", FlightMode.LAND)]),
    ("set mode OFFBOARD sub NaN", M.MAV_CMD_DO_SET_MODE, (1, 6, NAN, 0, 0, 0, 0), MavResult.ACCEPTED, [("set_mode", FlightMode.OFFBOARD)]),
    ("set mode unknown pair", M.MAV_CMD_DO_SET_MODE, (1, 4, 12, 0, 0, 0, 0), MavResult.UNSUPPORTED, []),
    ("set mode no custom flag", M.MAV_CMD_DO_SET_MODE, (0, 4, 3, 0, 0, 0, 0), MavResult.DENIED, []),
    ("set mode fractional", M.MAV_CMD_DO_SET_MODE, (1, 4.5, 3, 0, 0, 0, 0), MavResult.DENIED, []),
    ("reposition long AMSL", M.MAV_CMD_DO_REPOSITION, (-1, 1, 0, 0.3, 47.398, 8.546, 500.0), MavResult.ACCEPTED, [("reposition", 47.398, 8.546, 500.0, 0.3)]),
    ("reposition all NaN", M.MAV_CMD_DO_REPOSITION, N7, MavResult.ACCEPTED, [("reposition", NAN, NAN, NAN, NAN)]),
    ("reposition with speed", M.MAV_CMD_DO_REPOSITION, (3.0, 1, 0, NAN, 47.398, 8.546, NAN), MavResult.ACCEPTED, [("reposition", 47.398, 8.546, NAN, NAN), ("change_speed", 3.0)]),
    ("reposition lat only", M.MAV_CMD_DO_REPOSITION, (-1, 1, 0, NAN, 47.398, NAN, NAN), MavResult.DENIED, []),
    ("reposition bad lon", M.MAV_CMD_DO_REPOSITION, (-1, 1, 0, NAN, 47.0, 200.0, NAN), MavResult.DENIED, []),
    ("change speed ground", M.MAV_CMD_DO_CHANGE_SPEED, (1, 4.0, -1, 0, 0, 0, 0), MavResult.ACCEPTED, [("change_speed", 4.0)]),
    ("change speed default", M.MAV_CMD_DO_CHANGE_SPEED, (1, -2, -1, 0, 0, 0, 0), MavResult.ACCEPTED, [("change_speed", NAN)]),
    ("change speed no change", M.MAV_CMD_DO_CHANGE_SPEED, (1, -1, -1, 0, 0, 0, 0), MavResult.ACCEPTED, []),
    ("change speed climb", M.MAV_CMD_DO_CHANGE_SPEED, (2, 1.0, -1, 0, 0, 0, 0), MavResult.UNSUPPORTED, []),
    ("change speed too fast", M.MAV_CMD_DO_CHANGE_SPEED, (1, 500.0, -1, 0, 0, 0, 0), MavResult.DENIED, []),
    ("unknown command", 31337, N7, MavResult.UNSUPPORTED, []),
    ("do orbit (not served)", M.MAV_CMD_DO_ORBIT, N7, MavResult.UNSUPPORTED, []),
]


@pytest.mark.parametrize("name, command, params, result, calls", LONG_CASES, ids=[c[0] for c in LONG_CASES])
def test_command_long_table(harness, name, command, params, result, calls):
    c = harness.client(sysid=200, compid=42)
    _long(c, command, params)
    ack = _ack(c, command)
    assert ack is not None, "no COMMAND_ACK"
    assert ack.result == result
    assert (ack.target_system, ack.target_component) == (200, 42)
    assert ack.progress == 255
    assert _calls_equal(harness.vehicle.calls, calls), harness.vehicle.calls


def test_target_component_zero_accepted_and_other_targets_ignored(harness):
    c = harness.client()
    _long(c, M.MAV_CMD_NAV_LAND, N7, target=(1, 0))
    assert _ack(c, M.MAV_CMD_NAV_LAND).result == MavResult.ACCEPTED
    _long(c, M.MAV_CMD_NAV_LAND, N7, target=(0, 0))
    assert _ack(c, M.MAV_CMD_NAV_LAND).result == MavResult.ACCEPTED
    _long(c, M.MAV_CMD_NAV_RETURN_TO_LAUNCH, N7, target=(2, 1))
    _long(c, M.MAV_CMD_NAV_RETURN_TO_LAUNCH, N7, target=(1, 154))
    assert wait_until(lambda: harness.endpoint.counters()["gcs"]["rx_not_for_us"] == 2)
    assert ("return_to_launch",) not in harness.vehicle.calls


def test_command_int_reposition_degE7_and_relative_frame(harness):
    c = harness.client()
    c.mav.command_int_send(1, 1, M.MAV_FRAME_GLOBAL_INT, M.MAV_CMD_DO_REPOSITION, 0, 0,
                           -1, 1, 0, 0.5, 473980000, 85460000, 505.0)
    assert _ack(c, M.MAV_CMD_DO_REPOSITION).result == MavResult.ACCEPTED
    c.mav.command_int_send(1, 1, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_CMD_DO_REPOSITION, 0, 0,
                           -1, 1, 0, NAN, 2**31 - 1, 2**31 - 1, 20.0)
    assert _ack(c, M.MAV_CMD_DO_REPOSITION).result == MavResult.ACCEPTED
    c.mav.command_int_send(1, 1, M.MAV_FRAME_LOCAL_NED, M.MAV_CMD_DO_REPOSITION, 0, 0,
                           -1, 1, 0, NAN, 0, 0, 20.0)
    assert _ack(c, M.MAV_CMD_DO_REPOSITION).result == MavResult.DENIED
    first, second = harness.vehicle.calls
    assert first[0] == "reposition" and first[1:3] == pytest.approx((47.398, 8.546), abs=1e-7)
    assert first[3:] == (505.0, 0.5)
    assert math.isnan(second[1]) and math.isnan(second[2])
    assert second[3] == pytest.approx(HOME.altitude_amsl_m + 20.0)


def test_command_int_takeoff_relative_frame(harness):
    c = harness.client()
    c.mav.command_int_send(1, 1, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_CMD_NAV_TAKEOFF, 0, 0,
                           NAN, 0, 0, NAN, 2**31 - 1, 2**31 - 1, 600.0)
    assert _ack(c, M.MAV_CMD_NAV_TAKEOFF).result == MavResult.ACCEPTED
    assert harness.vehicle.calls[0][1] == pytest.approx(HOME.altitude_amsl_m + 600.0)


def test_refusal_reason_is_sent_as_statustext(harness):
    harness.vehicle.outcomes["arm"] = CommandOutcome(MavResult.DENIED, "Arming denied: battery low")
    c = harness.client()
    _long(c, M.MAV_CMD_COMPONENT_ARM_DISARM, (1, 0, 0, 0, 0, 0, 0))
    assert _ack(c, M.MAV_CMD_COMPONENT_ARM_DISARM).result == MavResult.DENIED
    text = recv(c, "STATUSTEXT", text="Arming denied: battery low")
    assert text is not None and text.severity == M.MAV_SEVERITY_WARNING


def test_repeated_command_is_reacked_without_repeating_the_action(harness):
    c = harness.client()
    for confirmation in range(3):  # a client retransmitting after lost ACKs
        _long(c, M.MAV_CMD_NAV_TAKEOFF, N7, confirmation=confirmation)
        assert _ack(c, M.MAV_CMD_NAV_TAKEOFF).result == MavResult.ACCEPTED
    assert [call[0] for call in harness.vehicle.calls] == ["takeoff"]
    # arm, disarm, arm: different parameters in between, so all three run
    for p1 in (1, 0, 1):
        _long(c, M.MAV_CMD_COMPONENT_ARM_DISARM, (p1, 0, 0, 0, 0, 0, 0))
        assert _ack(c, M.MAV_CMD_COMPONENT_ARM_DISARM).result == MavResult.ACCEPTED
    assert [call[0] for call in harness.vehicle.calls[1:]] == ["arm", "disarm", "arm"]


def test_set_mode_message_packed_custom_mode(harness):
    c = harness.client()
    c.mav.set_mode_send(1, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, FlightMode.RETURN.custom_mode)
    ack = _ack(c, M.MAV_CMD_DO_SET_MODE)
    assert ack is not None and ack.result == MavResult.ACCEPTED
    assert harness.vehicle.calls == [("set_mode", FlightMode.RETURN)]
    c.mav.set_mode_send(1, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, (9 << 16))
    assert _ack(c, M.MAV_CMD_DO_SET_MODE).result == MavResult.UNSUPPORTED
    c.mav.set_mode_send(5, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, FlightMode.LAND.custom_mode)
    assert wait_until(lambda: harness.endpoint.counters()["gcs"]["rx_not_for_us"] == 1)
    assert len(harness.vehicle.calls) == 1


@pytest.mark.parametrize(
    "msg_id, msg_type",
    [
        (M.MAVLINK_MSG_ID_AUTOPILOT_VERSION, "AUTOPILOT_VERSION"),
        (M.MAVLINK_MSG_ID_HOME_POSITION, "HOME_POSITION"),
        (M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE, "EXTENDED_SYS_STATE"),
        (M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, "GLOBAL_POSITION_INT"),
        (M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION, "ATTITUDE_QUATERNION"),
        (M.MAVLINK_MSG_ID_SYS_STATUS, "SYS_STATUS"),
        (M.MAVLINK_MSG_ID_GPS_RAW_INT, "GPS_RAW_INT"),
        (M.MAVLINK_MSG_ID_BATTERY_STATUS, "BATTERY_STATUS"),
        (M.MAVLINK_MSG_ID_HEARTBEAT, "HEARTBEAT"),
    ],
)
def test_request_message_acks_then_sends(tmp_path, msg_id, msg_type):
    from mavlink_harness import Harness, loopback_links

    h = Harness(tmp_path, loopback_links(), tick=False)  # no streams: the reply is the request's
    try:
        c = h.client()
        _long(c, M.MAV_CMD_REQUEST_MESSAGE, (msg_id, 0, 0, 0, 0, 0, 0))
        assert _ack(c, M.MAV_CMD_REQUEST_MESSAGE).result == MavResult.ACCEPTED
        assert recv(c, msg_type) is not None
    finally:
        h.close()


def test_autopilot_version_contents_and_capabilities_command(harness):
    c = harness.client()
    _long(c, M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, (1, 0, 0, 0, 0, 0, 0))
    assert _ack(c, M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES).result == MavResult.ACCEPTED
    v = recv(c, "AUTOPILOT_VERSION")
    for bit in (M.MAV_PROTOCOL_CAPABILITY_MISSION_INT, M.MAV_PROTOCOL_CAPABILITY_COMMAND_INT,
                M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE, M.MAV_PROTOCOL_CAPABILITY_MAVLINK2,
                M.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED,
                M.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_GLOBAL_INT,
                M.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET):
        assert v.capabilities & bit
    assert not v.capabilities & M.MAV_PROTOCOL_CAPABILITY_FTP
    assert v.flight_sw_version >> 24 == 1 and (v.flight_sw_version >> 16) & 0xFF >= 14
    assert v.uid != 0


@pytest.mark.parametrize("msg_id", [397, 395, 435, 12345])
def test_request_message_unsupported(harness, msg_id):
    c = harness.client()
    _long(c, M.MAV_CMD_REQUEST_MESSAGE, (msg_id, 0, 0, 0, 0, 0, 0))
    assert _ack(c, M.MAV_CMD_REQUEST_MESSAGE).result == MavResult.UNSUPPORTED


def test_get_home_position_command(harness):
    c = harness.client()
    _long(c, M.MAV_CMD_GET_HOME_POSITION, (0,) * 7, target=(1, 0))
    assert _ack(c, M.MAV_CMD_GET_HOME_POSITION).result == MavResult.ACCEPTED
    home = recv(c, "HOME_POSITION")
    assert (home.latitude, home.longitude, home.altitude) == (473977420, 85455940, 488000)


def test_request_message_gps_raw_while_gps_off_fails(harness):
    
    harness.vehicle.snap = harness.vehicle.snap._replace(gps=None)
    c = harness.client()
    _long(c, M.MAV_CMD_REQUEST_MESSAGE, (M.MAVLINK_MSG_ID_GPS_RAW_INT, 0, 0, 0, 0, 0, 0))
    assert _ack(c, M.MAV_CMD_REQUEST_MESSAGE).result == MavResult.FAILED
