"""The mission protocol over real loopback UDP against an endpoint with a fake vehicle.

Upload/download/clear/set-current, fence/rally refusals, progress reporting, the vehicle-driven
re-request of a dropped MISSION_REQUEST_INT and the upload timeout, and a table of bad items:
each refused with the right MISSION_ACK + STATUSTEXT while the stored mission stays as it was.
"""

from __future__ import annotations

import math
import time

import pytest
from pymavlink import mavutil

from fcsitl.mavlink import mission_protocol
from fcsitl.vehicle.interface import CommandOutcome, MavResult, MissionProgress
from mavlink.mavlink_harness import HOME, Harness, loopback_links, recv, wait_until

M = mavutil.mavlink
NAN, INF = math.nan, math.inf
LAT, LON = int(HOME.latitude_deg * 1e7), int(HOME.longitude_deg * 1e7)
REL, MISSION_FRAME = M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_FRAME_MISSION


def item(seq, command=16, frame=REL, p=(0.0, 0.0, 0.0, NAN), x=LAT, y=LON, z=10.0, autocontinue=1):
    """MISSION_ITEM_INT fields after target_system/component, as a dict for easy changes."""
    return dict(seq=seq, frame=frame, command=command, current=int(seq == 0), autocontinue=autocontinue,
                p=p, x=x, y=y, z=z)


def send_item(conn, it: dict, mission_type: int = 0) -> None:
    conn.mav.mission_item_int_send(1, 1, it["seq"], it["frame"], it["command"], it["current"],
                                   it["autocontinue"], *it["p"], it["x"], it["y"], it["z"], mission_type)


GOOD = [
    item(0, z=10.0, p=(0.0, 2.0, 0.0, NAN)),
    item(1, 178, MISSION_FRAME, p=(1.0, 3.0, -1.0, 0.0), x=0, y=0, z=0.0),
    item(2, 16, x=LAT + 900, y=LON + 400, z=12.0, p=(3.0, 1.5, 0.0, 90.0)),
    item(3, 2000, MISSION_FRAME, p=(0.0, 1.0, 0.0, 0.0), x=0, y=0, z=NAN),
    item(4, 20, MISSION_FRAME, x=0, y=0, z=0.0),
]


def upload(conn, items: list[dict], drop_once: frozenset[int] = frozenset(), timeout_s: float = 5.0):
    """Client side of an upload; answers each request (ignoring the first request of each seq
    in `drop_once`); returns (MISSION_ACK, requested seqs in order)."""
    conn.mav.mission_count_send(1, 1, len(items), 0)
    dropped, requested = set(), []
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        msg = recv(conn, ["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"], deadline - time.monotonic())
        if msg is None:
            break
        assert msg.get_type() != "MISSION_REQUEST", "legacy MISSION_REQUEST must never be sent"
        if msg.get_type() == "MISSION_ACK":
            return msg, requested
        assert (msg.target_system, msg.target_component) == (255, 190)
        requested.append(msg.seq)
        if msg.seq in drop_once and msg.seq not in dropped:
            dropped.add(msg.seq)
            continue
        send_item(conn, items[msg.seq])
    raise AssertionError(f"no MISSION_ACK; requested {requested}")


def download(conn) -> list:
    conn.mav.mission_request_list_send(1, 1, 0)
    count = recv(conn, "MISSION_COUNT")
    assert count is not None and (count.target_system, count.target_component) == (255, 190)
    got = []
    for seq in range(count.count):
        conn.mav.mission_request_int_send(1, 1, seq, 0)
        msg = recv(conn, "MISSION_ITEM_INT", seq=seq)
        assert msg is not None, f"no item {seq}"
        got.append(msg)
    conn.mav.mission_ack_send(1, 1, 0, 0)
    return got


def same(msg, it: dict) -> bool:
    fields = (msg.seq, msg.frame, msg.command, msg.autocontinue, msg.x, msg.y)
    expected = (it["seq"], it["frame"], it["command"], it["autocontinue"], it["x"], it["y"])
    floats = (msg.param1, msg.param2, msg.param3, msg.param4, msg.z)
    wanted = (*it["p"], it["z"])
    return fields == expected and all(
        (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-6) for a, b in zip(floats, wanted)
    )


@pytest.fixture
def h(tmp_path):
    harness = Harness(tmp_path, loopback_links())
    yield harness
    harness.close()


def mission_calls(h: Harness) -> list:
    return [c for c in h.vehicle.calls if c[0] == "set_mission"]


def test_upload_then_download_returns_the_items_verbatim(h):
    conn = h.client()
    ack, requested = upload(conn, GOOD)
    assert ack.type == M.MAV_MISSION_ACCEPTED and ack.mission_type == 0
    assert (ack.target_system, ack.target_component) == (255, 190)
    assert requested == [0, 1, 2, 3, 4]
    text = recv(conn, "STATUSTEXT")
    assert text is not None and "skipped" in text.text and "3 (cmd 2000)" in text.text
    (call,) = mission_calls(h)
    items = call[1]
    assert [i.command for i in items] == [16, 178, 16, 2000, 20]
    assert items[0].altitude_amsl_m == pytest.approx(HOME.altitude_amsl_m + 10.0)
    assert items[0].acceptance_radius_m == 2.0 and math.isnan(items[0].yaw_rad)
    assert items[1].speed_m_s == 3.0 and math.isnan(items[1].latitude_deg)
    assert items[2].hold_s == 3.0 and items[2].yaw_rad == pytest.approx(math.pi / 2)
    assert items[2].latitude_deg == pytest.approx((LAT + 900) * 1e-7)
    got = download(conn)
    assert len(got) == len(GOOD) and all(same(m, it) for m, it in zip(got, GOOD))
    assert [m.current for m in got] == [1, 0, 0, 0, 0]


def test_dropped_request_is_re_requested_and_duplicates_are_ignored(h):
    conn = h.client()
    ack, requested = upload(conn, GOOD[:3], drop_once=frozenset({1}))
    assert ack.type == M.MAV_MISSION_ACCEPTED
    assert requested == [0, 1, 1, 2]  # seq 1 requested again after the retry timeout
    conn.mav.mission_count_send(1, 1, 2, 0)
    first = recv(conn, "MISSION_REQUEST_INT", seq=0)
    send_item(conn, GOOD[0])
    send_item(conn, GOOD[0])  # duplicate answer
    assert recv(conn, "MISSION_REQUEST_INT", seq=1) is not None and first is not None
    send_item(conn, GOOD[1])
    ack = recv(conn, "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_ACCEPTED and len(mission_calls(h)[-1][1]) == 2


def test_silent_client_times_out_and_mission_is_unchanged(h, monkeypatch):
    monkeypatch.setattr(mission_protocol, "TIMEOUT_S", 1.0)
    conn = h.client()
    assert upload(conn, GOOD[:2])[0].type == M.MAV_MISSION_ACCEPTED
    conn.mav.mission_count_send(1, 1, 3, 0)
    requests = []
    t0 = time.monotonic()
    while (msg := recv(conn, ["MISSION_REQUEST_INT", "MISSION_ACK"], 3.0)) is not None:
        if msg.get_type() == "MISSION_ACK":
            break
        requests.append(msg.seq)
    assert msg is not None and msg.type == M.MAV_MISSION_ERROR
    assert 0.9 < time.monotonic() - t0 < 2.0 and len(requests) >= 3 and set(requests) == {0}
    assert len(mission_calls(h)) == 1 and len(download(conn)) == 2


# (what is wrong, field changes of the bad item 1, expected MISSION_ACK result)
BAD_ITEMS = [
    ("local frame", dict(frame=M.MAV_FRAME_LOCAL_NED), M.MAV_MISSION_UNSUPPORTED_FRAME),
    ("mission frame for a waypoint", dict(frame=MISSION_FRAME), M.MAV_MISSION_UNSUPPORTED_FRAME),
    ("terrain frame", dict(frame=M.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT), M.MAV_MISSION_UNSUPPORTED_FRAME),
    ("latitude > 90", dict(x=950_000_000), M.MAV_MISSION_INVALID_PARAM5_X),
    ("latitude < -90", dict(x=-950_000_000), M.MAV_MISSION_INVALID_PARAM5_X),
    ("longitude > 180", dict(y=1_850_000_000), M.MAV_MISSION_INVALID_PARAM6_Y),
    ("waypoint at 0, 0", dict(x=0, y=0), M.MAV_MISSION_INVALID_PARAM5_X),
    ("altitude NaN", dict(z=NAN), M.MAV_MISSION_INVALID_PARAM7),
    ("altitude +Inf", dict(z=INF), M.MAV_MISSION_INVALID_PARAM7),
    ("altitude below home", dict(z=-5.0), M.MAV_MISSION_INVALID_PARAM7),
    ("altitude AMSL below home", dict(frame=M.MAV_FRAME_GLOBAL_INT, z=400.0), M.MAV_MISSION_INVALID_PARAM7),
    ("altitude too high", dict(z=20000.0), M.MAV_MISSION_INVALID_PARAM7),
    ("negative hold", dict(p=(-1.0, 0.0, 0.0, NAN)), M.MAV_MISSION_INVALID_PARAM1),
    ("infinite hold", dict(p=(INF, 0.0, 0.0, NAN)), M.MAV_MISSION_INVALID_PARAM1),
    ("negative acceptance", dict(p=(0.0, -3.0, 0.0, NAN)), M.MAV_MISSION_INVALID_PARAM2),
    ("infinite param3", dict(p=(0.0, 0.0, -INF, NAN)), M.MAV_MISSION_INVALID_PARAM3),
    ("yaw 720 deg", dict(p=(0.0, 0.0, 0.0, 720.0)), M.MAV_MISSION_INVALID_PARAM4),
    ("autocontinue 3", dict(autocontinue=3), M.MAV_MISSION_INVALID),
    ("speed 0", dict(command=178, frame=MISSION_FRAME, p=(1.0, 0.0, -1.0, 0.0)), M.MAV_MISSION_INVALID_PARAM2),
    ("speed 100", dict(command=178, frame=MISSION_FRAME, p=(1.0, 100.0, -1.0, 0.0)), M.MAV_MISSION_INVALID_PARAM2),
    ("climb speed type", dict(command=178, frame=MISSION_FRAME, p=(2.0, 3.0, -1.0, 0.0)), M.MAV_MISSION_INVALID_PARAM1),
    ("negative delay", dict(command=93, frame=MISSION_FRAME, p=(-1.0, 0.0, 0.0, 0.0)), M.MAV_MISSION_INVALID_PARAM1),
    ("takeoff to 0 m", dict(command=22, z=0.0), M.MAV_MISSION_INVALID_PARAM7),
    ("local frame for a DO item", dict(command=178, frame=M.MAV_FRAME_LOCAL_NED, p=(1.0, 3.0, -1.0, 0.0)),
     M.MAV_MISSION_UNSUPPORTED_FRAME),
    ("jump target -1", dict(command=177, frame=MISSION_FRAME, p=(-1.0, 2.0, 0.0, 0.0)), M.MAV_MISSION_INVALID_PARAM1),
    ("jump target 0.5", dict(command=177, frame=MISSION_FRAME, p=(0.5, 2.0, 0.0, 0.0)), M.MAV_MISSION_INVALID_PARAM1),
    ("jump target NaN", dict(command=177, frame=MISSION_FRAME, p=(NAN, 2.0, 0.0, 0.0)), M.MAV_MISSION_INVALID_PARAM1),
    ("jump repeat -1", dict(command=177, frame=MISSION_FRAME, p=(0.0, -1.0, 0.0, 0.0)), M.MAV_MISSION_INVALID_PARAM2),
    ("jump repeat 70000", dict(command=177, frame=MISSION_FRAME, p=(0.0, 7e4, 0.0, 0.0)), M.MAV_MISSION_INVALID_PARAM2),
]


def test_a_jump_item_reaches_the_vehicle_with_its_target_and_count_and_downloads_verbatim(h):
    conn = h.client()
    jump = item(1, 177, MISSION_FRAME, p=(0.0, 3.0, 0.0, 0.0), x=0, y=0, z=0.0)
    assert upload(conn, [GOOD[0], jump])[0].type == M.MAV_MISSION_ACCEPTED
    stored = h.vehicle.mission[1]
    assert (stored.command, stored.jump_seq, stored.jump_repeat) == (177, 0, 3)
    assert h.vehicle.mission[0].jump_seq == -1
    assert same(download(conn)[1], jump)


@pytest.mark.parametrize(("what", "changes", "result"), BAD_ITEMS, ids=[c[0] for c in BAD_ITEMS])
def test_bad_item_refused_with_its_result_and_nothing_changes(h, what, changes, result):
    conn = h.client()
    assert upload(conn, GOOD[:2])[0].type == M.MAV_MISSION_ACCEPTED
    bad = [GOOD[0], {**item(1), **changes}, GOOD[2]]
    ack, requested = upload(conn, bad)
    assert ack.type == result, M.enums["MAV_MISSION_RESULT"][ack.type].name
    assert requested == [0, 1]
    text = recv(conn, "STATUSTEXT")
    assert text is not None and text.text.startswith("Mission rejected: item 1")
    assert len(mission_calls(h)) == 1
    got = download(conn)
    assert len(got) == 2 and all(same(m, it) for m, it in zip(got, GOOD[:2]))


def test_sequence_errors_capacity_and_vehicle_refusal(h):
    conn = h.client()
    conn.mav.mission_count_send(1, 1, 3, 0)
    assert recv(conn, "MISSION_REQUEST_INT", seq=0) is not None
    send_item(conn, GOOD[0])
    assert recv(conn, "MISSION_REQUEST_INT", seq=1) is not None
    send_item(conn, GOOD[2])  # seq 2 while 1 is expected
    assert recv(conn, "MISSION_ACK").type == M.MAV_MISSION_INVALID_SEQUENCE
    conn.mav.mission_count_send(1, 1, 5000, 0)
    assert recv(conn, "MISSION_ACK").type == M.MAV_MISSION_NO_SPACE
    h.vehicle.outcomes["set_mission"] = CommandOutcome(MavResult.DENIED, "Mission rejected: too far")
    ack, _ = upload(conn, GOOD[:2])
    assert ack.type == M.MAV_MISSION_DENIED
    assert recv(conn, "STATUSTEXT", text="Mission rejected: too far") is not None
    assert download(conn) == [] and h.vehicle.mission == ()
    conn.mav.mission_item_int_send(1, 1, 0, REL, 16, 0, 1, 0, 0, 0, NAN, LAT, LON, 5.0, 0)  # no upload
    conn.mav.mission_request_int_send(1, 1, 7, 0)
    assert recv(conn, "MISSION_ACK").type == M.MAV_MISSION_INVALID_SEQUENCE


def test_fence_and_rally_are_refused_cleanly(h):
    conn = h.client()
    for mission_type in (M.MAV_MISSION_TYPE_FENCE, M.MAV_MISSION_TYPE_RALLY):
        conn.mav.mission_count_send(1, 1, 2, mission_type)
        ack = recv(conn, "MISSION_ACK")
        assert (ack.type, ack.mission_type) == (M.MAV_MISSION_UNSUPPORTED, mission_type)
        conn.mav.mission_request_list_send(1, 1, mission_type)
        ack = recv(conn, "MISSION_ACK")
        assert (ack.type, ack.mission_type) == (M.MAV_MISSION_UNSUPPORTED, mission_type)
        conn.mav.mission_clear_all_send(1, 1, mission_type)
        assert recv(conn, "MISSION_ACK").type == M.MAV_MISSION_UNSUPPORTED
    assert mission_calls(h) == []


def test_clear_set_current_start_and_progress_messages(h):
    conn = h.client()
    assert upload(conn, GOOD[:3])[0].type == M.MAV_MISSION_ACCEPTED
    conn.mav.mission_set_current_send(1, 1, 2)
    assert wait_until(lambda: ("set_mission_current", 2) in h.vehicle.calls)
    assert recv(conn, "MISSION_CURRENT") is not None
    conn.mav.command_long_send(1, 1, M.MAV_CMD_DO_SET_MISSION_CURRENT, 0, 1, 0, 0, 0, 0, 0, 0)
    assert recv(conn, "COMMAND_ACK", command=M.MAV_CMD_DO_SET_MISSION_CURRENT).result == 0
    assert ("set_mission_current", 1) in h.vehicle.calls
    conn.mav.command_long_send(1, 1, M.MAV_CMD_DO_SET_MISSION_CURRENT, 0, 1.5, 0, 0, 0, 0, 0, 0)
    assert recv(conn, "COMMAND_ACK", command=M.MAV_CMD_DO_SET_MISSION_CURRENT).result == MavResult.DENIED
    conn.mav.command_long_send(1, 1, M.MAV_CMD_MISSION_START, 0, 9, 0, 0, 0, 0, 0, 0)
    assert recv(conn, "COMMAND_ACK", command=M.MAV_CMD_MISSION_START).result == MavResult.DENIED
    conn.mav.command_long_send(1, 1, M.MAV_CMD_MISSION_START, 0, 0, 0, 0, 0, 0, 0, 0)
    assert recv(conn, "COMMAND_ACK", command=M.MAV_CMD_MISSION_START).result == 0
    assert h.vehicle.calls[-2:][0][0] == "set_mode" and h.vehicle.calls[-1] == ("set_mission_current", 0)

    h.vehicle.snap = h.vehicle.snap._replace(mission=MissionProgress(1, 3, 3, 0, 1))
    reached = recv(conn, "MISSION_ITEM_REACHED")
    current = recv(conn, "MISSION_CURRENT", seq=1)
    assert reached.seq == 0 and (current.total, current.mission_state) == (3, 3)
    h.vehicle.snap = h.vehicle.snap._replace(mission=MissionProgress(2, 3, 5, 2, 3))
    assert recv(conn, "MISSION_ITEM_REACHED").seq == 2
    assert recv(conn, "MISSION_CURRENT", mission_state=5) is not None

    conn.mav.mission_clear_all_send(1, 1, 0)
    assert recv(conn, "MISSION_ACK").type == M.MAV_MISSION_ACCEPTED
    assert h.vehicle.mission == () and download(conn) == []
