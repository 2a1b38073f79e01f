"""Client side of the mission protocol for the CLI (over a `VehicleConnection`).

upload: MISSION_COUNT (re-sent up to `TRIES` times while the vehicle stays silent), then answer
every MISSION_REQUEST_INT with the MISSION_ITEM_INT until the vehicle's MISSION_ACK.
download: MISSION_REQUEST_LIST -> MISSION_COUNT, then MISSION_REQUEST_INT per item (each
retried) -> MISSION_ITEM_INT, and a final MISSION_ACK. clear: MISSION_CLEAR_ALL -> MISSION_ACK.
A refusal raises `MissionRefused` with the MAV_MISSION_RESULT name and the vehicle's STATUSTEXT.
"""

from __future__ import annotations

import time

from fcsitl.tools.connection import M, VehicleConnection, VehicleUnreachable
from fcsitl.mavlink.mission_items import WireItem
from fcsitl.tools.mission_files import PlanItem, from_wire, to_wire

TRIES = 3
MISSION = M.MAV_MISSION_TYPE_MISSION


class MissionRefused(RuntimeError):
    """The vehicle answered with a MISSION_ACK other than ACCEPTED."""


def _result_name(result: int) -> str:
    entry = M.enums["MAV_MISSION_RESULT"].get(result)
    return entry.name if entry is not None else str(result)


def _refusal(link: VehicleConnection, ack, text: str) -> MissionRefused:
    if not text:
        extra = link.recv("STATUSTEXT", 0.5)
        text = extra.text if extra is not None else ""
    return MissionRefused(f"{_result_name(ack.type)}{': ' + text if text else ''}")


def upload(link: VehicleConnection, items: list[PlanItem]) -> None:
    """Replace the vehicle's mission by `items` (raises MissionRefused / VehicleUnreachable)."""
    wire: list[WireItem] = [to_wire(item, seq) for seq, item in enumerate(items)]
    target = link.target_system
    text = ""
    for _ in range(TRIES):
        link.mav.mission_count_send(target, 1, len(wire), MISSION)
        while True:
            msg = link.recv(["MISSION_REQUEST_INT", "MISSION_ACK", "STATUSTEXT"])
            if msg is None:
                break
            kind = msg.get_type()
            if kind == "STATUSTEXT":
                text = msg.text
            elif kind == "MISSION_ACK":
                if msg.type != M.MAV_MISSION_ACCEPTED:
                    raise _refusal(link, msg, text)
                return
            elif 0 <= msg.seq < len(wire):
                link.mav.send(wire[msg.seq].message(target, 1, current=msg.seq == 0))
    raise VehicleUnreachable(f"no answer to the mission upload after {TRIES} tries")


def _request(link: VehicleConnection, send, kind: str, condition):
    for _ in range(TRIES):
        send()
        msg = link.recv([kind, "MISSION_ACK"], condition=lambda m: m.get_type() == "MISSION_ACK" or condition(m))
        if msg is None:
            continue
        if msg.get_type() == "MISSION_ACK":
            raise _refusal(link, msg, "")
        return msg
    raise VehicleUnreachable(f"no {kind} after {TRIES} tries")


def download(link: VehicleConnection) -> list[PlanItem]:
    """The vehicle's mission as uploaded."""
    target = link.target_system
    count = _request(
        link, lambda: link.mav.mission_request_list_send(target, 1, MISSION), "MISSION_COUNT",
        lambda m: m.mission_type == MISSION,
    ).count
    items = []
    for seq in range(count):
        msg = _request(
            link, lambda: link.mav.mission_request_int_send(target, 1, seq, MISSION), "MISSION_ITEM_INT",
            lambda m, seq=seq: m.seq == seq,
        )
        params = (msg.param1, msg.param2, msg.param3, msg.param4)
        items.append(from_wire(msg.frame, msg.command, msg.autocontinue, params, msg.x, msg.y, msg.z))
    link.mav.mission_ack_send(target, 1, M.MAV_MISSION_ACCEPTED, MISSION)
    return items


def clear(link: VehicleConnection) -> None:
    """MISSION_CLEAR_ALL, acknowledged."""
    target = link.target_system
    for _ in range(TRIES):
        link.mav.mission_clear_all_send(target, 1, MISSION)
        ack = link.recv("MISSION_ACK")
        if ack is None:
            continue
        if ack.type != M.MAV_MISSION_ACCEPTED:
            raise _refusal(link, ack, "")
        return
    raise VehicleUnreachable(f"no MISSION_ACK for the clear after {TRIES} tries")


def home_position(link: VehicleConnection) -> tuple[float, float, float]:
    """The vehicle's home (lat deg, lon deg, alt m AMSL) from HOME_POSITION (requested)."""
    link.command_long(M.MAV_CMD_REQUEST_MESSAGE, (M.MAVLINK_MSG_ID_HOME_POSITION,))
    msg = link.recv("HOME_POSITION")
    if msg is None:
        raise VehicleUnreachable("no HOME_POSITION from the vehicle")
    return (msg.latitude * 1e-7, msg.longitude * 1e-7, msg.altitude * 1e-3)


def wait_until_done(link: VehicleConnection, timeout_s: float, report) -> bool:
    """Follow MISSION_CURRENT / MISSION_ITEM_REACHED, calling `report(text)`, until the mission
    is complete and the vehicle is disarmed or holding; False on timeout."""
    deadline = time.monotonic() + timeout_s
    complete = False
    while time.monotonic() < deadline:
        msg = link.recv(["MISSION_ITEM_REACHED", "MISSION_CURRENT", "HEARTBEAT"], 1.0)
        if msg is None:
            continue
        kind = msg.get_type()
        if kind == "MISSION_ITEM_REACHED":
            report(f"reached item {msg.seq}")
        elif kind == "MISSION_CURRENT" and msg.mission_state == M.MISSION_STATE_COMPLETE and not complete:
            complete = True
            report("mission complete")
        elif kind == "HEARTBEAT" and msg.get_srcComponent() == 1 and complete:
            if not msg.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED:
                report("landed and disarmed")
                return True
            if msg.system_status == M.MAV_STATE_ACTIVE and _holding(link):
                return True
    return False


def _holding(link: VehicleConnection) -> bool:
    """In the air after the last item (not landing): EXTENDED_SYS_STATE says IN_AIR."""
    state = link.recv("EXTENDED_SYS_STATE", 1.5)
    return state is not None and state.landed_state == M.MAV_LANDED_STATE_IN_AIR
