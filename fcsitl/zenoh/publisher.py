"""Publish one vehicle's telemetry keys on sim time and answer its queryables.

Called from the control loop at the ticks where something is due (`wants_tick`: a periodic
key, a fault edge, a change of the fault set, or the status look, made at each tick that
publishes a key built from the vehicle snapshot and at least every CHANGE_CHECK_PERIOD_S of sim
time: with the default 20 Hz `state` the looks ride on its ticks and cost no tick of their
own). Per published sample: build the payload document (fcsitl/zenoh/samples.py), serialise it to JSON (pydantic-core's encoder) and hand one Zenoh
put (CongestionControl.DROP) to the sender thread, so a slow or absent subscriber never blocks
the loop (measured by scripts/bench_zenoh.py). A failing payload or put is counted and skipped, never raised.
Queryables run on Zenoh's threads and only read cached bytes or thread-safe snapshots.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Protocol

import zenoh

from fcsitl.control.base import FlightController
from fcsitl.vehicle.interface import VehicleSnapshot
from fcsitl.vehicle.vehicle import Vehicle
from fcsitl.zenoh.payloads import InfoPayload, ParamsPayload
from fcsitl.zenoh.samples import (
    Document,
    control_payload,
    encode,
    faults_payload,
    observer_payload,
    state_payload,
    status_payload,
    truth_payload,
)
from fcsitl.zenoh.schedule import RateSchedule
from fcsitl.zenoh.sender import BackgroundSender
from sim.plant import Plant
from sim.types import TruthState

logger = logging.getLogger(__name__)
JSON = zenoh.Encoding.APPLICATION_JSON
KEYS = ("state", "status", "control", "observer", "faults", "truth")
CHANGE_CHECK_PERIOD_S = 0.05  # longest sim time (s) between two looks for a status change
SNAPSHOT_KEYS = frozenset({"state", "status", "control", "observer"})  # built from VehicleSnapshot


class TelemetrySource(Protocol):
    """What the publisher reads (VehicleRuntime has these)."""

    vehicle: Vehicle
    controller: FlightController
    controller_name: str
    plant: Plant


@dataclass
class PublisherStats:
    """Counters: samples put, samples skipped on error, wall time (s) spent in on_tick."""

    published: int = 0
    errors: int = 0
    busy_s: float = 0.0


def key_prefix(vehicle: str) -> str:
    return f"fcsitl/{vehicle}"


class TelemetryPublisher:
    """See the module docstring. `close()` undeclares everything and closes the session."""

    def __init__(self, session: zenoh.Session, vehicle: str, rates_hz: dict[str, float],
                 source: TelemetrySource, params: Mapping[str, float | int],
                 info: Callable[[], InfoPayload]) -> None:
        self.session = session
        self.vehicle = vehicle
        self.stats = PublisherStats()
        self._source = source
        self._params = params
        self._info = info
        self._schedule = RateSchedule(rates_hz)
        self._sender = BackgroundSender()
        prefix = key_prefix(vehicle)
        self._publishers = {
            key: session.declare_publisher(f"{prefix}/{key}", encoding=JSON,
                                           congestion_control=zenoh.CongestionControl.DROP)
            for key in KEYS
        }
        self.t_s = 0.0  # sim time (s) of the last tick
        self._latest_state: bytes | None = None
        self._status_signature: tuple | None = None
        self._faults_signature: tuple | None = None
        self._next_change_check_s = -math.inf
        self.next_due_s = -math.inf  # sim time (s) before which on_tick has nothing to do
        self._faults_version = -1
        self._next_fault_edge_s = -math.inf
        self._queryables = [
            session.declare_queryable(f"{prefix}/params", self._on_params),
            session.declare_queryable(f"{prefix}/info", self._on_info),
            session.declare_queryable(f"{prefix}/state", self._on_state),
        ]

    # -- per tick ------------------------------------------------------------------------------
    def wants_tick(self, t_s: float) -> bool:
        """True when `on_tick` has work at sim time `t_s`: a periodic key, the status look, a
        fault edge, or a fault added or removed since the last look."""
        return t_s >= self.next_due_s or self._source.plant.faults.version != self._faults_version

    def on_tick(self, t_s: float, truth: TruthState) -> None:
        """Publish the keys due at sim time `t_s`; status when it changed (looked at with
        every snapshot-based key and at least every CHANGE_CHECK_PERIOD_S of sim time) and
        faults when they changed (at the tick of each fault edge and of each change to the
        fault set)."""
        start = time.perf_counter()
        self.t_s = t_s
        due = self._schedule.due(t_s)
        if t_s + 1e-9 >= self._next_change_check_s or not SNAPSHOT_KEYS.isdisjoint(due):
            self._next_change_check_s = t_s + CHANGE_CHECK_PERIOD_S
            status_sig = self._status_now(self._source.vehicle.snapshot())
            if status_sig != self._status_signature:
                self._status_signature = status_sig
                if "status" not in due:
                    due.append("status")
        faults = self._source.plant.faults
        if faults.version != self._faults_version or t_s + 1e-9 >= self._next_fault_edge_s:
            self._faults_version = faults.version
            self._next_fault_edge_s = min(
                (edge for _, f in faults.items() for edge in (f.start_s, f.end_s) if edge > t_s + 1e-9),
                default=math.inf,
            )
            faults_sig = self._faults_now(t_s)
            if faults_sig != self._faults_signature:
                self._faults_signature = faults_sig
                if "faults" not in due:
                    due.append("faults")
        for key in due:
            self._publish(key, t_s, truth)
        self.next_due_s = min(self._schedule.earliest_s, self._next_change_check_s,
                              self._next_fault_edge_s) - 1e-9
        self.stats.busy_s += time.perf_counter() - start

    def _status_now(self, snapshot: VehicleSnapshot) -> tuple:
        fs = self._source.vehicle.failsafe_state
        return (snapshot.armed, snapshot.mode, snapshot.landed_state, fs.action, fs.cause)

    def _faults_now(self, t_s: float) -> tuple:
        faults = self._source.plant.faults
        if not len(faults):
            return (faults.version,)
        return (faults.version, *(f.active(t_s) for _, f in faults.items()))

    def _payload(self, key: str, t_s: float, truth: TruthState) -> Document:
        src, name = self._source, self.vehicle
        if key == "truth":
            return truth_payload(name, truth)
        if key == "faults":
            return faults_payload(name, t_s, src.plant.faults.items())
        snapshot = src.vehicle.snapshot()  # built once per tick by the vehicle
        if key == "state":
            return state_payload(name, snapshot)
        if key == "status":
            return status_payload(name, snapshot, src.vehicle.failsafe_state)
        if key == "control":
            return control_payload(name, src.controller_name, snapshot, src.vehicle.last_setpoint,
                                   src.controller.applied())
        return observer_payload(name, src.controller_name, snapshot.t_s, snapshot.internals)

    def _publish(self, key: str, t_s: float, truth: TruthState) -> None:
        try:
            data = encode(self._payload(key, t_s, truth))
        except ValueError:
            self.stats.errors += 1
            if self.stats.errors == 1:
                logger.exception("Zenoh %s sample skipped", key)
            return
        self._sender.submit(self._publishers[key], data)
        self.stats.published += 1
        if key == "state":
            self._latest_state = data

    # -- queryables (Zenoh threads) --------------------------------------------------------------
    def _reply(self, query: zenoh.Query, key: str, data: bytes) -> None:
        query.reply(f"{key_prefix(self.vehicle)}/{key}", data, encoding=JSON)

    def _on_params(self, query: zenoh.Query) -> None:
        values = dict(self._params.items())
        payload = ParamsPayload(vehicle=self.vehicle, t_s=self.t_s, params=values)
        self._reply(query, "params", payload.model_dump_json().encode())

    def _on_info(self, query: zenoh.Query) -> None:
        self._reply(query, "info", self._info().model_dump_json().encode())

    def _on_state(self, query: zenoh.Query) -> None:
        data = self._latest_state
        if data is None:
            query.reply_err(b"no state sample yet (state_hz = 0 or not started)")
            return
        self._reply(query, "state", data)

    def close(self) -> None:
        self._sender.close()
        for entity in (*self._queryables, *self._publishers.values()):
            entity.undeclare()
        self.session.close()
