"""The PX4-personality MAVLink endpoint: links, streams, commands, parameters, offboard input.

Inputs: datagrams on each link; `on_tick(sim_time_s)` from the service after each control tick;
`statustext()` calls. Outputs: HEARTBEAT at 1 Hz of wall time (own task), telemetry streams
on simulated time (wall-rate capped), replies, calls on the `VehicleApi`, a `.tlog`.
Only the `VehicleApi` is used to reach the vehicle. sysid = instance + 1, compid 1.

Accepted targets: target_system 0 or ours, target_component 0 or ours; anything else is
counted (rx_not_for_us) and ignored. Extend with `commands.register(...)` and
`register_message_handler(...)` (missions, fault injection come that way).

Signing: one `SigningState` for all links (link_id = link index); SETUP_SIGNING installs or
clears the key (refused while armed, and unsigned while a key is active), persisted in the
`KeyStore` and never logged. Refusal STATUSTEXTs are rate limited (`RefusalTexts`).
"""

from __future__ import annotations

import asyncio
import logging
import math
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from pymavlink.dialects.v20 import common as mavlink

from fcsitl.mavlink import identity, messages, offboard
from fcsitl.mavlink.commands import (
    CommandRegistry,
    CommandReply,
    CommandRequest,
    command_ack,
)
from fcsitl.mavlink.event_streams import EventGate, EventStreamConfig
from fcsitl.mavlink.info_commands import register_info_commands
from fcsitl.mavlink.link import Address, LinkSpec, UdpLink
from fcsitl.mavlink.mission_protocol import MissionProtocol
from fcsitl.mavlink.param_protocol import ParamProtocol
from fcsitl.mavlink.refusal_texts import RefusalTexts
from fcsitl.mavlink.signing import KEY_LEN, SigningState
from fcsitl.mavlink.signing_keys import KeyStore
from fcsitl.mavlink.streams import StreamScheduler, default_rates_hz
from fcsitl.mavlink.telemetry import ENCODERS, TelemetryContext
from fcsitl.mavlink.tlog import TlogWriter
from fcsitl.mavlink.vehicle_commands import register_vehicle_commands, set_mode
from fcsitl.params import ParamStore
from fcsitl.vehicle.interface import CommandOutcome, VehicleApi, VehicleSnapshot

M = mavlink
HEARTBEAT_PERIOD_S = 1.0
HOUSEKEEPING_PERIOD_S = 0.1
MAX_PENDING_TEXTS = 32

logger = logging.getLogger(__name__)

RxHandler = Callable[[UdpLink, mavlink.MAVLink_message, Address], None]


class MavlinkEndpoint:
    """See the module docstring. Create, `await start()`, call `on_tick`, `await close()`."""

    def __init__(
        self,
        vehicle: VehicleApi,
        params: ParamStore,
        sysid: int,
        links: Sequence[LinkSpec],
        tlog_path: str | Path | None = None,
        wall_clock: Callable[[], float] = time.monotonic,
        unix_clock: Callable[[], float] = time.time,
        compid: int = M.MAV_COMP_ID_AUTOPILOT1,
        signing: SigningState | None = None,
        key_store: KeyStore | None = None,
    ):
        if not 1 <= sysid <= 255:
            raise ValueError(f"sysid {sysid} outside 1..255")
        names = [spec.name for spec in links]
        if len(set(names)) != len(names):
            raise ValueError(f"link names must be unique: {names}")
        self.vehicle = vehicle
        self.params = params
        self.sysid = sysid
        self.compid = compid
        self._wall = wall_clock
        self._unix = unix_clock
        self._tlog = TlogWriter(tlog_path, unix_clock) if tlog_path is not None else None
        self.signing = signing if signing is not None else SigningState(unix_clock=unix_clock)
        self._key_store = key_store
        self._links = [
            UdpLink(s, sysid, compid, self._on_message, wall_clock, self._tlog, self._on_new_peer,
                    self.signing, link_id)
            for link_id, s in enumerate(links)
        ]
        self._schedulers = {
            link.spec.name: StreamScheduler(default_rates_hz(link.spec.kind), ENCODERS) for link in self._links
        }
        self.commands = CommandRegistry()
        register_vehicle_commands(self.commands)
        register_info_commands(self.commands)
        self._params = ParamProtocol(params, self)
        self._handlers: dict[str, RxHandler] = {}
        self._register_builtin_handlers()
        self._missions = MissionProtocol(self, wall_clock)
        self._missions.register(self.register_message_handler, self.commands)
        self._sim_time_s = 0.0
        self._statustext_id = 0
        self._pending_texts: list[mavlink.MAVLink_message] = []
        self._refusal_texts = RefusalTexts()
        self._tasks: list[asyncio.Task] = []
        self._started = False
        self.last_gcs_heartbeat_wall_s: float | None = None
        self._event_gates: dict[str, EventGate] = {}
        # Extra NAMED_VALUE_FLOAT pairs (e.g. active faults), read when telemetry is encoded.
        self.named_values: Callable[[], tuple[tuple[str, float], ...]] = tuple

    # -- lifecycle -----------------------------------------------------------------------
    async def start(self) -> None:
        """Bind every link and start the wall-clock task (HEARTBEAT, tlog flushing)."""
        for link in self._links:
            await link.open()
        self._started = True
        self._tasks.append(asyncio.get_running_loop().create_task(self._wall_timer()))
        pending, self._pending_texts = self._pending_texts, []
        for message in pending:
            self.broadcast(message)

    async def close(self) -> None:
        """Stop tasks, close sockets, flush and close the tlog."""
        for task in self._tasks:
            task.cancel()
        for task in self._tasks:
            try:
                await task
            except asyncio.CancelledError:
                pass
        self._tasks.clear()
        self._params.close()
        for link in self._links:
            link.close()
        self._started = False
        if self._tlog is not None:
            self._tlog.close()

    def local_addresses(self) -> dict[str, Address]:
        """Bound (host, port) of each link by name, for the service's `ready` line."""
        return {link.spec.name: link.local_address for link in self._links}

    def counters(self) -> dict[str, dict[str, int]]:
        """Per-link traffic counters by link name."""
        return {link.spec.name: link.counters.as_dict() for link in self._links}

    @property
    def sim_time_s(self) -> float:
        """Simulated time of the last `on_tick` (s)."""
        return self._sim_time_s

    def link(self, name: str) -> UdpLink:
        for link in self._links:
            if link.spec.name == name:
                return link
        raise KeyError(name)

    # -- outgoing ------------------------------------------------------------------------
    def on_tick(self, sim_time_s: float) -> None:
        """Emit the streams due at `sim_time_s` (cheap when none is due)."""
        self._sim_time_s = sim_time_s
        self._missions.on_tick()
        wall = None
        snapshot = None
        cache: dict[int, list] = {}
        context = None
        for link in self._links:
            scheduler = self._schedulers[link.spec.name]
            if sim_time_s < scheduler.earliest_sim_s and scheduler.earliest_wall_s == math.inf:
                continue
            if wall is None:
                wall = self._wall()
            due = scheduler.due(sim_time_s, wall)
            if not due:
                continue
            if snapshot is None:
                snapshot = self.vehicle.snapshot()
                context = self._telemetry_context()
            gate = self._event_gates.get(link.spec.name)
            for msg_id in due:
                if gate is not None and not gate.allow(msg_id, snapshot, sim_time_s):
                    continue
                batch = cache.get(msg_id)
                if batch is None:
                    batch = cache[msg_id] = ENCODERS[msg_id](snapshot, context)
                for message in batch:
                    link.send(message)

    def enable_event_streams(self, config: EventStreamConfig) -> None:
        """Gate the position streams of every link by the event-trigger rule (event_streams.py)."""
        self._event_gates = {link.spec.name: EventGate(config) for link in self._links}

    def event_stream_counts(self) -> dict[str, dict[str, int]]:
        """Per link: gated position messages sent and suppressed."""
        return {name: {"sent": g.sent, "suppressed": g.suppressed} for name, g in self._event_gates.items()}

    def statustext(self, severity: int, text: str) -> None:
        """Send `text` (MAV_SEVERITY `severity`) on every link, chunked when long."""
        self._statustext_id = self._statustext_id % 65535 + 1
        for message in messages.statustext_messages(severity, text, self._statustext_id):
            if self._started:
                self.broadcast(message)
            elif len(self._pending_texts) < MAX_PENDING_TEXTS:
                self._pending_texts.append(message)

    def refusal_text(self, text: str) -> None:
        """A WARNING explaining a refusal, rate limited so bad input cannot flood the links."""
        if self._refusal_texts.allow(text, self._wall()):
            self.statustext(M.MAV_SEVERITY_WARNING, text)

    def broadcast(self, message: mavlink.MAVLink_message) -> None:
        """Send to every destination of every link."""
        for link in self._links:
            link.send(message)

    def send_to(self, link: UdpLink, message: mavlink.MAVLink_message, address: Address) -> None:
        link.send(message, address)

    # -- HandlerContext ------------------------------------------------------------------
    def snapshot(self) -> VehicleSnapshot:
        return self.vehicle.snapshot()

    def scheduler(self, link_name: str) -> StreamScheduler:
        return self._schedulers[link_name]

    def encode_message(self, msg_id: int) -> list | None:
        if msg_id == M.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            return [identity.autopilot_version(self.sysid)]
        if msg_id == M.MAVLINK_MSG_ID_HEARTBEAT:
            return [identity.heartbeat(self.snapshot())]
        encoder = ENCODERS.get(msg_id)
        if encoder is None:
            return None
        return encoder(self.snapshot(), self._telemetry_context())

    def _telemetry_context(self) -> TelemetryContext:
        p = self.params
        return TelemetryContext(
            self._unix(),
            float(p.get("BAT_LOW_THR", 0.15)),
            float(p.get("BAT_CRIT_THR", 0.07)),
            float(p.get("BAT_EMERGEN_THR", 0.05)),
            self.named_values,
        )

    async def _wall_timer(self) -> None:
        next_heartbeat = self._wall()
        while True:
            now = self._wall()
            if now >= next_heartbeat:
                try:
                    self.broadcast(identity.heartbeat(self.vehicle.snapshot()))
                except Exception:
                    logger.exception("HEARTBEAT could not be built or sent")
                next_heartbeat += HEARTBEAT_PERIOD_S
                if next_heartbeat < now:
                    next_heartbeat = now + HEARTBEAT_PERIOD_S
            if self._tlog is not None:
                self._tlog.flush_if_due()
            await asyncio.sleep(min(HOUSEKEEPING_PERIOD_S, max(0.0, next_heartbeat - self._wall())))

    # -- incoming ------------------------------------------------------------------------
    def register_message_handler(self, msg_type: str, handler: RxHandler) -> None:
        """Handle messages of type `msg_type` (e.g. 'MISSION_COUNT'); replaces a built-in."""
        self._handlers[msg_type] = handler

    def _on_message(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        handler = self._handlers.get(msg.get_type())
        if handler is None:
            return
        target_system = getattr(msg, "target_system", 0)
        target_component = getattr(msg, "target_component", 0)
        if target_system not in (0, self.sysid) or target_component not in (0, self.compid):
            link.counters.rx_not_for_us += 1
            return
        handler(link, msg, address)

    def _on_new_peer(self, link: UdpLink, address: Address) -> None:
        """Greet a new peer with a HEARTBEAT at once (clients connect without waiting 1 s)."""
        link.send(identity.heartbeat(self.vehicle.snapshot()), address)

    def _register_builtin_handlers(self) -> None:
        h = self._handlers
        h["HEARTBEAT"] = self._on_heartbeat
        h["COMMAND_LONG"] = self._on_command_long
        h["COMMAND_INT"] = self._on_command_int
        h["SET_MODE"] = self._on_set_mode
        h["PARAM_REQUEST_LIST"] = lambda link, msg, addr: self._params.handle_request_list(link, addr)
        h["PARAM_REQUEST_READ"] = self._on_param_read
        h["PARAM_SET"] = self._on_param_set
        h["PING"] = self._on_ping
        h["TIMESYNC"] = self._on_timesync
        h["FILE_TRANSFER_PROTOCOL"] = lambda link, msg, addr: link.send(messages.ftp_nak(msg), addr)
        h["SET_POSITION_TARGET_LOCAL_NED"] = self._on_position_target_local
        h["SET_POSITION_TARGET_GLOBAL_INT"] = self._on_position_target_global
        h["SET_ATTITUDE_TARGET"] = self._on_attitude_target
        h["SETUP_SIGNING"] = self._on_setup_signing

    def _on_heartbeat(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        if msg.type == M.MAV_TYPE_GCS:
            self.last_gcs_heartbeat_wall_s = self._wall()

    def _on_command_long(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        request = CommandRequest(
            msg.command, (msg.param1, msg.param2, msg.param3, msg.param4),
            msg.param5, msg.param6, msg.param7, None,
            msg.get_srcSystem(), msg.get_srcComponent(), link.spec.name, msg.confirmation,
        )
        self._run_command(link, request, address)

    def _on_command_int(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        request = CommandRequest(
            msg.command, (msg.param1, msg.param2, msg.param3, msg.param4),
            msg.x, msg.y, msg.z, msg.frame,
            msg.get_srcSystem(), msg.get_srcComponent(), link.spec.name,
        )
        self._run_command(link, request, address)

    def _run_command(self, link: UdpLink, request: CommandRequest, address: Address) -> None:
        result: CommandReply = self.commands.dispatch(request, self, self._wall())
        self._acknowledge(link, request, result.outcome, address)
        for message in result.messages:
            link.send(message, address)

    def _acknowledge(self, link: UdpLink, request: CommandRequest, outcome: CommandOutcome, address: Address) -> None:
        link.send(command_ack(request, outcome), address)
        if not outcome.accepted:
            if outcome.reason:
                self.refusal_text(outcome.reason)
            link.counters.rx_rejected += 1

    def _on_set_mode(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        custom = msg.custom_mode
        outcome = set_mode(self, msg.base_mode, (custom >> 16) & 0xFF, (custom >> 24) & 0xFF)
        request = CommandRequest(
            M.MAV_CMD_DO_SET_MODE, (msg.base_mode, (custom >> 16) & 0xFF, (custom >> 24) & 0xFF, math.nan),
            math.nan, math.nan, math.nan, None, msg.get_srcSystem(), msg.get_srcComponent(), link.spec.name,
        )
        self._acknowledge(link, request, outcome, address)  # PX4 acks SET_MODE as DO_SET_MODE

    def _on_param_read(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        if not self._params.handle_request_read(msg, link, address):
            link.counters.rx_rejected += 1

    def _on_param_set(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        if not self._params.handle_set(msg, link, address):
            link.counters.rx_rejected += 1

    def _on_ping(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        if msg.target_system == 0 and msg.target_component == 0:
            link.send(messages.ping_reply(msg), address)

    def _on_timesync(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        if msg.tc1 == 0:
            link.send(messages.timesync_reply(msg, int(self._sim_time_s * 1e9)), address)

    def _offboard(self, link: UdpLink, decoded: object) -> None:
        if isinstance(decoded, str):
            link.counters.rx_rejected += 1
            self.refusal_text(f"Offboard setpoint refused: {decoded}")
            return
        self.vehicle.offboard_target(decoded)  # type: ignore[arg-type]

    def _on_position_target_local(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        self._offboard(link, offboard.decode_local_ned(msg, self.snapshot()))

    def _on_position_target_global(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        self._offboard(link, offboard.decode_global_int(msg, self.snapshot()))

    def _on_attitude_target(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        self._offboard(link, offboard.decode_attitude_target(msg))

    def _on_setup_signing(self, link: UdpLink, msg: mavlink.MAVLink_message, address: Address) -> None:
        """SETUP_SIGNING: install the key (persisted), or clear it with all zeros + timestamp 0."""
        refusal = self.signing.setup_signing_refusal(msg, self.snapshot().armed)
        if refusal:
            link.counters.rx_rejected += 1
            self.refusal_text(f"Signing setup refused: {refusal}")
            return
        if not any(msg.secret_key):
            self.signing.set_key(None)
            if self._key_store is not None:
                self._key_store.clear()
            self.statustext(M.MAV_SEVERITY_NOTICE, "Signing disabled")
            return
        key = bytes(msg.secret_key[:KEY_LEN])
        self.signing.set_key(key, msg.initial_timestamp)
        if self._key_store is not None:
            self._key_store.save(key, self.signing.current_timestamp())
        self.statustext(M.MAV_SEVERITY_NOTICE, "Signing key set")
