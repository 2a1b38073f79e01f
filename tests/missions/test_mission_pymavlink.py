"""A raw pymavlink client flies a mission on `fcsitl run` (lockstep, real UDP on loopback).

upload (vehicle-driven MISSION_REQUEST_INT) -> download equals upload -> arm -> MISSION_START ->
MISSION_CURRENT / MISSION_ITEM_REACHED progress through 3 waypoints, a speed change and RTL ->
mission COMPLETE -> landed -> auto-disarmed, back at home.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time

import pytest
from pymavlink import mavutil

from service.harness import REPO, Client, RunningVehicle

pytestmark = pytest.mark.slow
M = mavutil.mavlink
NAN = math.nan
M_PER_DEG_LAT = 111_195.0
REL, MISSION_FRAME = M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_FRAME_MISSION


def mission(lat0: float, lon0: float) -> list[tuple]:
    """(frame, command, p1..p4, x, y, z): 3 waypoints, 3 m/s after the first, then RTL."""
    m_per_deg_lon = M_PER_DEG_LAT * math.cos(math.radians(lat0))

    def at(north: float, east: float) -> tuple[int, int]:
        return round((lat0 + north / M_PER_DEG_LAT) * 1e7), round((lon0 + east / m_per_deg_lon) * 1e7)

    return [
        (REL, 16, 0.0, 1.5, 0.0, NAN, *at(12.0, 0.0), 8.0),
        (MISSION_FRAME, 178, 1.0, 3.0, -1.0, 0.0, 0, 0, 0.0),
        (REL, 16, 0.0, 1.5, 0.0, NAN, *at(12.0, 12.0), 8.0),
        (REL, 16, 1.0, 1.5, 0.0, 90.0, *at(0.0, 12.0), 8.0),
        (MISSION_FRAME, 20, 0.0, 0.0, 0.0, 0.0, 0, 0, 0.0),
    ]


def upload(client: Client, items: list[tuple]) -> list[int]:
    target = client.conn.target_system
    client.mav.mission_count_send(target, 1, len(items), 0)
    requested = []
    while True:
        msg = client.wait(["MISSION_REQUEST_INT", "MISSION_ACK"])
        if msg.get_type() == "MISSION_ACK":
            assert msg.type == M.MAV_MISSION_ACCEPTED
            return requested
        requested.append(msg.seq)
        frame, command, *params, x, y, z = items[msg.seq]
        client.mav.mission_item_int_send(target, 1, msg.seq, frame, command, int(msg.seq == 0), 1,
                                         *params, x, y, z, 0)


def download(client: Client) -> list[tuple]:
    target = client.conn.target_system
    client.mav.mission_request_list_send(target, 1, 0)
    count = client.wait("MISSION_COUNT").count
    items = []
    for seq in range(count):
        client.mav.mission_request_int_send(target, 1, seq, 0)
        m = client.wait("MISSION_ITEM_INT", lambda msg: msg.seq == seq)
        items.append((m.frame, m.command, m.param1, m.param2, m.param3, m.param4, m.x, m.y, m.z))
    client.mav.mission_ack_send(target, 1, 0, 0)
    return items


def same(a: tuple, b: tuple) -> bool:
    return all((isinstance(x, float) and math.isnan(x) and math.isnan(y)) or x == pytest.approx(y)
               for x, y in zip(a, b, strict=True))


def test_pymavlink_flies_a_mission_with_speed_change_and_rtl(tmp_path):
    with RunningVehicle(tmp_path) as vehicle:
        client = Client(vehicle.gcs_port)
        try:
            client.wait_heartbeat()
            home = client.wait("GLOBAL_POSITION_INT")
            lat0, lon0 = home.lat * 1e-7, home.lon * 1e-7
            items = mission(lat0, lon0)
            requested = upload(client, items)
            # items requested in order; a request the vehicle re-sends after its 0.25 s wall-clock
            # retry (PX4's behaviour when an answer is late) repeats the item it waits for
            assert [seq for k, seq in enumerate(requested) if seq not in requested[:k]] == [0, 1, 2, 3, 4]
            assert all(a == b or a == b + 1 for b, a in zip(requested, requested[1:]))
            assert all(same(a, b) for a, b in zip(download(client), items, strict=True))
            idle = client.wait("MISSION_CURRENT")
            assert (idle.seq, idle.total, idle.mission_state) == (0, 5, M.MISSION_STATE_NOT_STARTED)

            assert client.command_long(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
            assert client.command_long(M.MAV_CMD_MISSION_START, 0, 0).result == M.MAV_RESULT_ACCEPTED

            reached, currents, states, speeds, max_alt = [], [], set(), {}, 0.0
            complete_at = None
            deadline = time.monotonic() + 200.0
            while time.monotonic() < deadline:
                msg = client.wait(["MISSION_ITEM_REACHED", "MISSION_CURRENT", "GLOBAL_POSITION_INT",
                                   "HEARTBEAT"], timeout_s=10.0)
                kind = msg.get_type()
                if kind == "MISSION_ITEM_REACHED":
                    reached.append(msg.seq)
                elif kind == "MISSION_CURRENT":
                    currents.append(msg.seq)
                    states.add(msg.mission_state)
                    if msg.mission_state == M.MISSION_STATE_COMPLETE and complete_at is None:
                        complete_at = len(reached)
                elif kind == "GLOBAL_POSITION_INT":
                    leg = len(reached)
                    speeds[leg] = max(speeds.get(leg, 0.0), math.hypot(msg.vx, msg.vy) / 100.0)
                    max_alt = max(max_alt, msg.relative_alt / 1000.0)
                    last_pos = msg
                elif msg.get_srcComponent() == 1 and complete_at is not None:
                    if not msg.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED:
                        break
            else:
                raise AssertionError(f"mission not done; reached {reached}")
            assert reached == [0, 1, 2, 3, 4] and complete_at == 5
            assert currents == sorted(currents) and currents[-1] == 4
            assert {M.MISSION_STATE_ACTIVE, M.MISSION_STATE_COMPLETE} <= states
            assert 4.0 < speeds[0] < 6.0  # MPC_XY_CRUISE (5 m/s) to the first waypoint
            # DO_CHANGE_SPEED 3 m/s afterwards: well below the cruise speed even with the
            # controller's overshoot in the 90-degree corners (and the yaw turn on leg 3)
            assert 2.5 < speeds[2] < 4.6 and 2.5 < speeds[3] < 4.6
            assert 7.0 < max_alt < 12.5  # waypoints at 8 m, RTL at RTL_DESCEND_ALT (10 m)
            north = (last_pos.lat * 1e-7 - lat0) * M_PER_DEG_LAT
            east = (last_pos.lon * 1e-7 - lon0) * M_PER_DEG_LAT * math.cos(math.radians(lat0))
            assert math.hypot(north, east) < 1.0 and last_pos.relative_alt / 1000.0 < 0.3
            state = client.wait("EXTENDED_SYS_STATE")
            assert state.landed_state == M.MAV_LANDED_STATE_ON_GROUND
        finally:
            client.close()
        assert vehicle.stop() == 0


def test_example_script_flies_its_mission(tmp_path):
    with RunningVehicle(tmp_path) as vehicle:
        done = subprocess.run(
            [sys.executable, str(REPO / "scripts" / "mission_example.py"),
             "--connect", f"udpout:127.0.0.1:{vehicle.gcs_port}"],
            cwd=REPO, capture_output=True, text=True, timeout=180,
        )
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    assert [line for line in lines if line.startswith("reached item")] == [f"reached item {i}" for i in range(4)]
    assert lines[-1] == "mission complete, landed and disarmed"
