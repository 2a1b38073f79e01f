"""Test support: a fake VehicleApi, an endpoint in a background event loop, pymavlink helpers."""

from __future__ import annotations

import asyncio
import math
import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass, field
from pathlib import Path

os.environ.setdefault("MAVLINK20", "1")

from pymavlink import mavutil  # noqa: E402

from fcsitl.control.types import ControllerInternals  # noqa: E402
from fcsitl.mavlink import LinkKind, LinkSpec, MavlinkEndpoint  # noqa: E402
from fcsitl.params import ParamStore, default_definitions  # noqa: E402
from fcsitl.vehicle.interface import (  # noqa: E402
    ACCEPTED,
    BatteryState,
    CommandOutcome,
    FlightMode,
    GpsFix,
    HomePosition,
    LandedState,
    MissionProgress,
    SensorHealth,
    VehicleSnapshot,
)

HOME = HomePosition(47.397742, 8.545594, 488.0, (0.0, 0.0, 0.0))
SYSID = 1
WAIT_S = 3.0


def make_snapshot(**overrides: object) -> VehicleSnapshot:
    """A plausible hovering-on-the-ground snapshot; override any field."""
    base = VehicleSnapshot(
        t_s=12.5,
        armed=False,
        mode=FlightMode.HOLD,
        landed_state=LandedState.ON_GROUND,
        failsafe_active=False,
        position_ned_m=(1.0, 2.0, -3.0),
        velocity_ned_m_s=(0.5, -0.25, -1.0),
        quaternion_wxyz=(math.cos(0.25), 0.0, 0.0, math.sin(0.25)),  # yaw 0.5 rad
        angular_velocity_frd_rad_s=(0.01, 0.02, 0.03),
        latitude_deg=47.3977509,
        longitude_deg=8.5456205,
        altitude_amsl_m=491.0,
        home=HOME,
        gps=GpsFix(3, 12, 47.3977509, 8.5456205, 491.0, 0.8, 1.2, (0.5, -0.25, -1.0)),
        battery=BatteryState(12.1, 8.5, 0.8, 0.4),
        health=SensorHealth(),
        motor_outputs_normalised=(0.5, 0.5, 0.5, 0.5),
        internals=ControllerInternals(
            disturbance_estimate={"x": 0.1, "y": -0.2, "z": 0.3, "roll": 1.0, "pitch": 2.0, "yaw": 3.0},
            sliding={"x": 0.01, "roll": -0.5},
        ),
    )
    return base._replace(**overrides)


@dataclass
class FakeVehicle:
    """Records every VehicleApi call; returns `outcomes[method]` (default ACCEPTED)."""

    snap: VehicleSnapshot = field(default_factory=make_snapshot)
    outcomes: dict[str, CommandOutcome] = field(default_factory=dict)
    calls: list[tuple] = field(default_factory=list)
    targets: list[object] = field(default_factory=list)
    mission: tuple = ()

    def _record(self, name: str, *args: object) -> CommandOutcome:
        self.calls.append((name, *args))
        return self.outcomes.get(name, ACCEPTED)

    def arm(self, force: bool) -> CommandOutcome:
        return self._record("arm", force)

    def disarm(self, force: bool) -> CommandOutcome:
        return self._record("disarm", force)

    def set_mode(self, mode: FlightMode) -> CommandOutcome:
        return self._record("set_mode", mode)

    def takeoff(self, altitude_amsl_m: float, yaw_rad: float) -> CommandOutcome:
        return self._record("takeoff", altitude_amsl_m, yaw_rad)

    def land(self) -> CommandOutcome:
        return self._record("land")

    def return_to_launch(self) -> CommandOutcome:
        return self._record("return_to_launch")

    def reposition(self, latitude_deg: float, longitude_deg: float, altitude_amsl_m: float, yaw_rad: float) -> CommandOutcome:
        return self._record("reposition", latitude_deg, longitude_deg, altitude_amsl_m, yaw_rad)

    def change_speed(self, ground_speed_m_s: float) -> CommandOutcome:
        return self._record("change_speed", ground_speed_m_s)

    def offboard_target(self, target: object) -> None:
        self.targets.append(target)

    def set_mission(self, items: tuple) -> CommandOutcome:
        outcome = self._record("set_mission", items)
        if outcome.accepted:
            self.mission = items
        return outcome

    def set_mission_current(self, seq: int) -> CommandOutcome:
        return self._record("set_mission_current", seq)

    def mission_progress(self) -> MissionProgress:
        return self.snap.mission

    def snapshot(self) -> VehicleSnapshot:
        return self.snap


def wait_until(condition: Callable[[], bool], timeout_s: float = WAIT_S) -> bool:
    """Poll `condition` until true or the timeout; returns its last value."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.005)
    return condition()


class Harness:
    """An endpoint in its own event-loop thread, ticked with sim time = elapsed wall time."""

    def __init__(self, tmp_path: Path, links: list[LinkSpec], tick: bool = True, **endpoint_options: object):
        self.vehicle = FakeVehicle()
        self.params = ParamStore(default_definitions(), tmp_path / "params")
        self.tlog_path = tmp_path / "run" / "flight.tlog"
        self.loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self._thread.start()
        self.endpoint: MavlinkEndpoint = self.call(
            lambda: MavlinkEndpoint(self.vehicle, self.params, SYSID, links, self.tlog_path, **endpoint_options)
        )
        self.run(self.endpoint.start())
        self._ticker_task: asyncio.Task | None = None
        if tick:
            self.call(self._start_ticker)
        self.clients: list[mavutil.mavfile] = []

    def _start_ticker(self) -> None:
        t0 = time.monotonic()

        async def ticker() -> None:
            while True:
                self.endpoint.on_tick(time.monotonic() - t0)
                await asyncio.sleep(0.002)

        self._ticker_task = self.loop.create_task(ticker())

    def call(self, fn: Callable[[], object]) -> object:
        """Run `fn()` in the loop thread and return its result."""
        future: Future = Future()

        def runner() -> None:
            try:
                future.set_result(fn())
            except BaseException as exc:  # pragma: no cover - surfaced to the test
                future.set_exception(exc)

        self.loop.call_soon_threadsafe(runner)
        return future.result(timeout=WAIT_S)

    def run(self, coroutine: object) -> object:
        return asyncio.run_coroutine_threadsafe(coroutine, self.loop).result(timeout=WAIT_S)  # type: ignore[arg-type]

    def port(self, link: str = "gcs") -> int:
        return self.endpoint.local_addresses()[link][1]

    def client(self, link: str = "gcs", sysid: int = 255, compid: int = 190) -> mavutil.mavfile:
        """A pymavlink udpout client that has introduced itself (HEARTBEAT) and seen ours."""
        conn = mavutil.mavlink_connection(
            f"udpout:127.0.0.1:{self.port(link)}", source_system=sysid, source_component=compid, dialect="common"
        )
        self.clients.append(conn)
        conn.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        assert conn.wait_heartbeat(timeout=WAIT_S) is not None
        return conn

    def close(self) -> None:
        for conn in self.clients:
            conn.close()
        if self._ticker_task is not None:
            self.loop.call_soon_threadsafe(self._ticker_task.cancel)
        self.run(self.endpoint.close())
        self.loop.call_soon_threadsafe(self.loop.stop)
        self._thread.join(timeout=WAIT_S)
        self.loop.close()


def loopback_links() -> list[LinkSpec]:
    return [
        LinkSpec("gcs", LinkKind.GCS, remote_port=None),
        LinkSpec("api", LinkKind.ONBOARD, remote_port=None),
    ]



def recv(conn: mavutil.mavfile, msg_type: str | list[str], timeout_s: float = WAIT_S, **fields: object):
    """Next message of `msg_type` whose attributes equal `fields` (None on timeout)."""
    deadline = time.monotonic() + timeout_s
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return None
        msg = conn.recv_match(type=msg_type, blocking=True, timeout=remaining)
        if msg is None:
            return None
        if all(getattr(msg, k) == v for k, v in fields.items()):
            return msg
