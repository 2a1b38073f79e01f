"""The publisher sees every fault edge and fault-set change at its tick, even between periodic
samples and even for a fault shorter than the status look (50 ms); status changes show within
that look. A real Zenoh session on loopback; the puts are recorded instead of sent."""

from __future__ import annotations

import json
from types import SimpleNamespace

from fcsitl.zenoh.config import ZenohConfig
from fcsitl.zenoh.publisher import CHANGE_CHECK_PERIOD_S, TelemetryPublisher
from fcsitl.zenoh.session import open_session
from sim.faults import Fault, FaultSet, FaultType, FaultUnit

TICK_S = 0.004


class Recorder:
    """Stands in for the BackgroundSender: keeps (key, document)."""

    def __init__(self) -> None:
        self.sent: list[tuple[str, dict]] = []

    def submit(self, publisher, data: bytes) -> None:
        self.sent.append((str(publisher.key_expr).rsplit("/", 1)[1], json.loads(data)))

    def close(self) -> None:
        pass


def _vehicle(armed: bool, landed_state: str) -> SimpleNamespace:
    """What the publisher reads of a vehicle; its snapshot follows changes to `armed`."""
    vehicle = SimpleNamespace(failsafe_state=SimpleNamespace(action=0, cause=None), armed=armed)
    vehicle.snapshot = lambda: SimpleNamespace(armed=vehicle.armed, mode="HOLD", landed_state=landed_state)
    return vehicle


def _publisher(faults: FaultSet, vehicle: SimpleNamespace):
    opened = open_session(ZenohConfig(listen=["tcp/127.0.0.1:0"]), 0)
    assert opened.session is not None, opened.warnings
    source = SimpleNamespace(vehicle=vehicle, plant=SimpleNamespace(faults=faults),
                             controller=None, controller_name="nptsm2")
    rates = {"state": 0.0, "status": 1.0, "control": 0.0, "observer": 0.0, "faults": 1.0, "truth": 0.0}
    publisher = TelemetryPublisher(opened.session, "v1", rates, source, {}, lambda: None)
    recorder = Recorder()
    publisher._sender.close()
    publisher._sender = recorder  # type: ignore[assignment]
    return publisher, recorder


def _fly(publisher: TelemetryPublisher, seconds: float, on_tick=lambda t: None) -> None:
    for k in range(int(round(seconds / TICK_S))):
        t = k * TICK_S
        on_tick(t)
        if publisher.wants_tick(t):
            publisher.on_tick(t, None)  # type: ignore[arg-type]


def test_a_fault_shorter_than_the_status_look_is_published_at_both_edges(monkeypatch):
    fault = Fault(unit=FaultUnit.MOTOR, instance=1, type=FaultType.OFF, start_s=1.003, end_s=1.011)
    faults = FaultSet([fault])
    vehicle = _vehicle(armed=True, landed_state="IN_AIR")
    publisher, recorder = _publisher(faults, vehicle)
    monkeypatch.setattr(publisher, "_payload", lambda key, t, truth: {
        "t_s": t, "active": [f.active(t) for _, f in faults.items()]})
    try:
        _fly(publisher, 2.0)
    finally:
        publisher.close()
    published = [(round(doc["t_s"], 3), doc["active"]) for key, doc in recorder.sent if key == "faults"]
    assert (1.004, [True]) in published and (1.012, [False]) in published  # first ticks past each edge
    assert published[0] == (0.0, [False])


def test_a_fault_added_between_samples_is_published_at_the_next_tick(monkeypatch):
    faults = FaultSet()
    vehicle = _vehicle(armed=True, landed_state="IN_AIR")
    publisher, recorder = _publisher(faults, vehicle)
    monkeypatch.setattr(publisher, "_payload", lambda key, t, truth: {"t_s": t, "count": len(faults)})

    def inject(t: float) -> None:
        if abs(t - 0.5) < 1e-9:
            faults.add(Fault(unit=FaultUnit.MOTOR, instance=2, type=FaultType.OFF, start_s=0.0))

    try:
        _fly(publisher, 0.6, inject)
    finally:
        publisher.close()
    published = [(round(doc["t_s"], 3), doc["count"]) for key, doc in recorder.sent if key == "faults"]
    assert (0.5, 1) in published


def test_a_status_change_is_published_within_the_look_period(monkeypatch):
    faults = FaultSet()
    vehicle = _vehicle(armed=False, landed_state="ON_GROUND")
    publisher, recorder = _publisher(faults, vehicle)
    monkeypatch.setattr(publisher, "_payload", lambda key, t, truth: {"t_s": t, "armed": vehicle.armed})

    def arm(t: float) -> None:
        if t >= 0.301:  # between two looks
            vehicle.armed = True

    try:
        _fly(publisher, 0.5, arm)
    finally:
        publisher.close()
    armed_at = [doc["t_s"] for key, doc in recorder.sent if key == "status" and doc["armed"]]
    assert armed_at and 0.301 <= armed_at[0] <= 0.301 + CHANGE_CHECK_PERIOD_S + TICK_S
