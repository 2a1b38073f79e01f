"""The MAVLink mission protocol (MISSION_TYPE_MISSION) on top of the vehicle's mission API.

- Upload: MISSION_COUNT -> the vehicle requests each item with MISSION_REQUEST_INT (re-sent
  every `RETRY_S` of wall time without an answer; abandoned after `TIMEOUT_S` without progress:
  MISSION_ACK ERROR) -> MISSION_ITEM_INT, validated (`mission_items`) -> MISSION_ACK. A refused
  item, a sequence jump (INVALID_SEQUENCE), too many items (NO_SPACE) or the vehicle refusing
  the mission (DENIED) ends the transfer with that MISSION_ACK and a STATUSTEXT; the stored
  mission is unchanged. Duplicate items (seq already received) are ignored. A MISSION_COUNT
  of 0 clears. One upload at a time: another client gets DENIED while one is running.
- Download: MISSION_REQUEST_LIST -> MISSION_COUNT; MISSION_REQUEST_INT -> MISSION_ITEM_INT
  (the uploaded fields verbatim, `current` = the item flown next); out of range ->
  MISSION_ACK INVALID_SEQUENCE. The client's final MISSION_ACK needs no answer.
- MISSION_CLEAR_ALL (mission or all types) -> MISSION_ACK; MISSION_SET_CURRENT and
  MAV_CMD_DO_SET_MISSION_CURRENT (p1 seq, -1 = keep) -> MISSION_CURRENT;
  MAV_CMD_MISSION_START (p1 first item, NaN = current) -> mode MISSION.
- Fence and rally (mission_type 1, 2) -> MISSION_ACK UNSUPPORTED with that mission_type.
- Progress (`on_tick`): MISSION_ITEM_REACHED once per completed item and MISSION_CURRENT on
  every change of (seq, total, state), both broadcast; the 1 Hz MISSION_CURRENT stream runs too.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from pymavlink.dialects.v20 import common as mavlink

from fcsitl.mavlink.commands import CommandRegistry, CommandReply, CommandRequest, HandlerContext, reply
from fcsitl.mavlink.link import Address, UdpLink
from fcsitl.mavlink.mission_items import DecodedItem, Refusal, WireItem, decode_item
from fcsitl.vehicle.interface import FlightMode, MavResult, MissionItem, VehicleApi, VehicleSnapshot

M = mavlink
RETRY_S = 0.25  # PX4 MAVLINK_MISSION_RETRY_TIMEOUT_DEFAULT
TIMEOUT_S = 5.0  # PX4 MAVLINK_MISSION_PROTOCOL_TIMEOUT_DEFAULT
MAX_ITEMS = 1000
MISSION = M.MAV_MISSION_TYPE_MISSION


class MissionHost(Protocol):
    """What the protocol needs from the endpoint."""

    vehicle: VehicleApi

    def snapshot(self) -> VehicleSnapshot: ...

    def statustext(self, severity: int, text: str) -> None: ...

    def broadcast(self, message: mavlink.MAVLink_message) -> None: ...

    def encode_message(self, msg_id: int) -> list | None: ...


@dataclass(slots=True)
class _Upload:
    link: UdpLink
    address: Address
    system: int
    component: int
    count: int
    progress_wall_s: float
    request_wall_s: float
    items: list[DecodedItem] = field(default_factory=list)


def _ack(system: int, component: int, result: int, mission_type: int = MISSION) -> mavlink.MAVLink_message:
    return M.MAVLink_mission_ack_message(system, component, result, mission_type)


class MissionProtocol:
    """See the module docstring. `register` wires it into an endpoint."""

    def __init__(self, host: MissionHost, wall_clock: Callable[[], float]) -> None:
        self._host = host
        self._wall = wall_clock
        self._stored: tuple[WireItem, ...] = ()
        self._upload: _Upload | None = None
        self._reached_count = 0
        self._last_current: tuple[int, int, int] | None = None

    @property
    def stored(self) -> tuple[WireItem, ...]:
        """The mission as uploaded (what a download returns)."""
        return self._stored

    def register(
        self, register_handler: Callable[[str, Callable], None], commands: CommandRegistry
    ) -> None:
        for name, handler in (
            ("MISSION_COUNT", self._on_count),
            ("MISSION_ITEM_INT", self._on_item),
            ("MISSION_REQUEST_LIST", self._on_request_list),
            ("MISSION_REQUEST_INT", self._on_request),
            ("MISSION_CLEAR_ALL", self._on_clear_all),
            ("MISSION_SET_CURRENT", self._on_set_current),
        ):
            register_handler(name, handler)
        commands.register(M.MAV_CMD_DO_SET_MISSION_CURRENT, self._cmd_set_current, state_changing=True)
        commands.register(M.MAV_CMD_MISSION_START, self._cmd_mission_start, state_changing=True)

    # -- per tick ------------------------------------------------------------------------
    def on_tick(self) -> None:
        """Re-request / abandon a stalled upload; report progress changes (every tick, so that
        each MISSION_ITEM_REACHED goes out)."""
        upload = self._upload
        if upload is not None:
            now = self._wall()
            if now - upload.progress_wall_s >= TIMEOUT_S:
                self._end_upload(M.MAV_MISSION_ERROR, "Mission upload timed out, mission unchanged")
            elif now - upload.request_wall_s >= RETRY_S:
                self._request_next(upload, now)
        progress = self._host.vehicle.mission_progress()
        if progress.reached_count != self._reached_count:
            self._reached_count = progress.reached_count
            if progress.reached_seq >= 0:
                self._host.broadcast(M.MAVLink_mission_item_reached_message(progress.reached_seq))
        current = (progress.current_seq, progress.total, progress.state)
        if current != self._last_current:
            self._last_current = current
            self._broadcast_current()

    def _broadcast_current(self) -> None:
        for message in self._host.encode_message(M.MAVLINK_MSG_ID_MISSION_CURRENT) or ():
            self._host.broadcast(message)

    # -- upload --------------------------------------------------------------------------
    def _on_count(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        system, component = msg.get_srcSystem(), msg.get_srcComponent()
        if self._refused_type(link, msg, address):
            return
        upload = self._upload
        if upload is not None and (upload.system, upload.component) != (system, component):
            self._refuse(link, address, system, component, M.MAV_MISSION_DENIED,
                         "Mission upload refused: another upload is in progress")
            return
        if msg.count > MAX_ITEMS:
            self._refuse(link, address, system, component, M.MAV_MISSION_NO_SPACE,
                         f"Mission upload refused: {msg.count} items, at most {MAX_ITEMS}")
            return
        if msg.count == 0:
            self._upload = None
            self._clear(link, address, system, component)
            return
        now = self._wall()
        self._upload = _Upload(link, address, system, component, msg.count, now, now)
        self._request_next(self._upload, now)

    def _request_next(self, upload: _Upload, now: float) -> None:
        upload.request_wall_s = now
        upload.link.send(
            M.MAVLink_mission_request_int_message(upload.system, upload.component, len(upload.items), MISSION),
            upload.address,
        )

    def _on_item(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        upload = self._upload
        if (
            upload is None
            or msg.mission_type != MISSION
            or (upload.system, upload.component) != (msg.get_srcSystem(), msg.get_srcComponent())
        ):
            link.counters.rx_rejected += 1
            return
        expected = len(upload.items)
        if msg.seq < expected:
            return  # a duplicate answer to a re-sent request
        if msg.seq > expected:
            self._end_upload(M.MAV_MISSION_INVALID_SEQUENCE,
                             f"Mission rejected: item {msg.seq} received, {expected} expected")
            return
        decoded = decode_item(msg, self._host.snapshot().home.altitude_amsl_m)
        if isinstance(decoded, Refusal):
            self._end_upload(decoded.result, f"Mission rejected: item {msg.seq}: {decoded.reason}")
            return
        upload.items.append(decoded)
        now = self._wall()
        upload.progress_wall_s = now
        if len(upload.items) < upload.count:
            self._request_next(upload, now)
            return
        items: tuple[MissionItem, ...] = tuple(d.item for d in upload.items)
        outcome = self._host.vehicle.set_mission(items)
        if not outcome.accepted:
            self._end_upload(M.MAV_MISSION_DENIED, outcome.reason or "Mission rejected by the vehicle")
            return
        self._stored = tuple(d.wire for d in upload.items)
        skipped = [f"{d.wire.seq} (cmd {d.wire.command})" for d in upload.items if d.skipped]
        self._end_upload(M.MAV_MISSION_ACCEPTED, "")
        if skipped:
            self._host.statustext(M.MAV_SEVERITY_INFO, "Mission items skipped in flight: " + ", ".join(skipped))
        self._broadcast_current()

    def _end_upload(self, result: int, reason: str) -> None:
        upload, self._upload = self._upload, None
        assert upload is not None
        upload.link.send(_ack(upload.system, upload.component, result), upload.address)
        if reason:
            self._host.statustext(M.MAV_SEVERITY_WARNING, reason)
            upload.link.counters.rx_rejected += 1

    def _refused_type(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> bool:
        """Refuse (and say True) a fence or rally message: only missions are kept."""
        if msg.mission_type == MISSION:
            return False
        self._refuse(link, address, msg.get_srcSystem(), msg.get_srcComponent(),
                     M.MAV_MISSION_UNSUPPORTED,
                     f"Mission type {msg.mission_type} not supported (fence/rally)", msg.mission_type)
        return True

    def _refuse(self, link: UdpLink, address: Address, system: int, component: int, result: int,
                reason: str, mission_type: int = MISSION) -> None:
        link.send(_ack(system, component, result, mission_type), address)
        self._host.statustext(M.MAV_SEVERITY_WARNING, reason)
        link.counters.rx_rejected += 1

    # -- download ------------------------------------------------------------------------
    def _on_request_list(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        system, component = msg.get_srcSystem(), msg.get_srcComponent()
        if self._refused_type(link, msg, address):
            return
        link.send(M.MAVLink_mission_count_message(system, component, len(self._stored), MISSION), address)

    def _on_request(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        system, component = msg.get_srcSystem(), msg.get_srcComponent()
        if self._refused_type(link, msg, address):
            return
        if not 0 <= msg.seq < len(self._stored):
            self._refuse(link, address, system, component, M.MAV_MISSION_INVALID_SEQUENCE,
                         f"Mission download: no item {msg.seq}")
            return
        current = self._host.vehicle.mission_progress().current_seq
        link.send(self._stored[msg.seq].message(system, component, msg.seq == current), address)

    # -- clear / current / start ---------------------------------------------------------
    def _on_clear_all(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        system, component = msg.get_srcSystem(), msg.get_srcComponent()
        if msg.mission_type not in (MISSION, M.MAV_MISSION_TYPE_ALL):
            self._refuse(link, address, system, component, M.MAV_MISSION_UNSUPPORTED,
                         f"Mission type {msg.mission_type} not supported (fence/rally)", msg.mission_type)
            return
        self._clear(link, address, system, component, msg.mission_type)

    def _clear(self, link: UdpLink, address: Address, system: int, component: int,
               mission_type: int = MISSION) -> None:
        outcome = self._host.vehicle.set_mission(())
        if not outcome.accepted:
            self._refuse(link, address, system, component, M.MAV_MISSION_DENIED, outcome.reason, mission_type)
            return
        self._stored = ()
        link.send(_ack(system, component, M.MAV_MISSION_ACCEPTED, mission_type), address)
        self._broadcast_current()

    def _on_set_current(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        outcome = self._host.vehicle.set_mission_current(msg.seq)
        if not outcome.accepted:
            self._host.statustext(M.MAV_SEVERITY_WARNING, outcome.reason)
            link.counters.rx_rejected += 1
        self._broadcast_current()

    def _cmd_set_current(self, req: CommandRequest, ctx: HandlerContext) -> CommandReply:
        seq = req.params[0]
        if seq == -1.0 or math.isnan(seq):
            return reply(MavResult.ACCEPTED, messages=tuple(self._current_messages()))
        if not math.isfinite(seq) or seq != int(seq):
            return reply(MavResult.DENIED, f"Set mission current: {seq} is not an item number")
        outcome = ctx.vehicle.set_mission_current(int(seq))
        return CommandReply(outcome, tuple(self._current_messages()))

    def _cmd_mission_start(self, req: CommandRequest, ctx: HandlerContext) -> CommandReply:
        first = req.params[0]
        total = len(self._stored)
        if not math.isnan(first) and (not math.isfinite(first) or first != int(first) or not 0 <= first < total):
            return reply(MavResult.DENIED, f"Mission start: first item {first} not in 0..{total - 1}")
        outcome = ctx.vehicle.set_mode(FlightMode.MISSION)
        if outcome.accepted and not math.isnan(first):
            outcome = ctx.vehicle.set_mission_current(int(first))
        return CommandReply(outcome)

    def _current_messages(self) -> list:
        return self._host.encode_message(M.MAVLINK_MSG_ID_MISSION_CURRENT) or []
