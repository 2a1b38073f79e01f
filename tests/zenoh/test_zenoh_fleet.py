"""`fcsitl fleet 3`: three real vehicles, each on its own MAVLink ports and Zenoh prefix.

Real time (not lockstep: three lockstep processes would saturate the two cores). A probe
connected only to vehicle 0's endpoint sees the whole fleet (the others connect there and
Zenoh's gossip introduces them); stopping vehicle 0 leaves the other two flying and published.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from zenoh_support import Probe, check_payload, zenoh_endpoint
from service.harness import REPO, Client, free_udp_port
from sim.geodesy import geodetic_to_ned

pytestmark = pytest.mark.slow
PID_RE = re.compile(r"^fleet instance=(\d+) sysid=(\d+) pid=(\d+)")
READY_RE = re.compile(r"^ready sysid=(\d+) gcs=[\d.]+:(\d+) api=[\d.]+:(\d+)")


class Fleet:
    """`fcsitl fleet N` in a subprocess, its stdout collected with bounded waits."""

    def __init__(self, tmp_path: Path, count: int) -> None:
        config = tmp_path / "service.toml"
        config.write_text("\n".join([
            f'log_dir = "{tmp_path / "runs"}"',
            "[mavlink]",
            f'gcs_remote = "127.0.0.1:{free_udp_port()}"',
            f'api_remote = "127.0.0.1:{free_udp_port()}"',
            "gcs_local_port = 0",
            "api_local_port = 0",
            "[zenoh]",
            'listen = ["tcp/127.0.0.1:0"]',
        ]) + "\n")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "fcsitl.cli", "fleet", str(count), "--config", str(config)],
            cwd=REPO, stdout=subprocess.PIPE, text=True, bufsize=1,
        )
        self.lines: list[str] = []
        self._cond = threading.Condition()
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            with self._cond:
                self.lines.append(line.rstrip("\n"))
                self._cond.notify_all()

    def wait_line(self, pattern: str, timeout_s: float = 90.0) -> str:
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                for line in self.lines:
                    if re.search(pattern, line):
                        return line
                remaining = deadline - time.monotonic()
                assert remaining > 0, f"no line matching {pattern!r} in {self.lines}"
                self._cond.wait(remaining)

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=40)


def _east_m(a: dict, b: dict) -> float:
    """East offset (m) of state `b` from state `a` (geodetic positions)."""
    _, east, _ = geodetic_to_ned(b["latitude_deg"], b["longitude_deg"], b["altitude_amsl_m"],
                                 a["latitude_deg"], a["longitude_deg"], a["altitude_amsl_m"])
    return east


def test_three_vehicles_have_their_own_ports_and_prefixes_and_survive_one_stop(tmp_path):
    fleet = Fleet(tmp_path, 3)
    try:
        fleet.wait_line(r"^fleet ready count=3")
        ready = {int(m.group(1)): (m, line) for line in fleet.lines if (m := READY_RE.match(line))}
        pids = {int(m.group(2)): int(m.group(3)) for line in fleet.lines if (m := PID_RE.match(line))}
        assert set(ready) == set(pids) == {1, 2, 3}
        ports = {m.group(2) for m, _ in ready.values()} | {m.group(3) for m, _ in ready.values()}
        assert len(ports) == 6

        clients = {sysid: Client(int(m.group(2))) for sysid, (m, _) in ready.items()}
        try:
            for sysid, client in clients.items():
                assert client.wait_heartbeat(timeout_s=20).get_srcSystem() == sysid

            with Probe([zenoh_endpoint(ready[1][1])]) as probe:
                states = {}
                for sysid in (1, 2, 3):
                    got = probe.wait_for(lambda r, s=sysid: r.key == f"fcsitl/v{s}/state", timeout_s=30)
                    check_payload("state", got.payload)
                    assert got.payload["vehicle"] == f"v{sysid}"
                    states[sysid] = got.payload
                assert _east_m(states[1], states[2]) == pytest.approx(5.0, abs=0.5)
                assert _east_m(states[1], states[3]) == pytest.approx(10.0, abs=0.5)

                os.kill(pids[1], signal.SIGTERM)  # vehicle 0, the one the others connected to
                fleet.wait_line(r"^\[v1\] stopped ", timeout_s=30)
                after = probe.mark()
                for sysid in (2, 3):
                    later = probe.wait_for(
                        lambda r, s=sysid: r.key == f"fcsitl/v{s}/state"
                        and r.payload["t_s"] > states[s]["t_s"] + 1.0, start=after, timeout_s=30)
                    assert later.payload["vehicle"] == f"v{sysid}"
                    clients[sysid].wait_heartbeat(timeout_s=10)
                assert fleet.proc.poll() is None
        finally:
            for client in clients.values():
                client.close()
    finally:
        code = fleet.stop()
    assert code == 0
    assert fleet.wait_line(r"^fleet stopped exit_codes=0,0,0")
