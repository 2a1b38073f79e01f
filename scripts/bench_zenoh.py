#!/usr/bin/env python3
"""Zenoh telemetry benchmark (issue 6), loopback only.

1. loop_overhead_pct: one vehicle flies a scripted hover in lockstep (arm at 0.5 s, takeoff at
   1 s, --flight-s of sim time) in this process with the default publication rates;
   overhead = wall time inside TelemetryPublisher.on_tick / wall time of the whole loop
   (it includes building the vehicle snapshot, which the MAVLink streams share when due on
   the same tick). Target < 5 %.
2. zenoh_msgs_per_s: a tight loop builds, serialises and puts `state` payloads
   (the publisher's own path) for --burst-s seconds. Rate = received / wall seconds.
3. loop_slowdown_pct: the whole cost, (wall with Zenoh - wall without) / wall with, over
   --repeats alternated pairs of the same hover: on_tick's time plus what it does not see (the
   sender thread's puts under the GIL, Zenoh's own threads, the subscriber process sharing
   the machine's cores).
4. cpu_slowdown_pct: the same ratio in CPU seconds of this (the vehicle's) process, all its
   threads: what Zenoh costs the vehicle whether or not a core is free, without the time the
   loop waits for a core held by the subscriber process or by another program (a lockstep run
   is CPU-bound; at real-time speed the loop sleeps between ticks). subscriber_cpu_s is the
   subscriber process's CPU seconds during one flight, for the record.
5. realtime_late_*: the same hover at speedup 1 for --realtime-s, twice with Zenoh on
   (publishing to the subscriber) and twice off, alternated: tick lateness against the wall
   schedule (p99 and max of the worse flight, ms) and deadline misses (> 10 ms late, summed),
   where "never slows the control loop" is what counts.
All count what a subscriber in a separate process (connected over tcp/127.0.0.1) receives,
as a real client would: a subscriber in the same process would compete for the GIL.
Prints a summary, or one JSON object with --json.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import zenoh

from fcsitl.service.config import ServiceConfig
from fcsitl.service.flight_script import FlightScript, ScriptAction
from fcsitl.service.pacing import RealTimeStats
from fcsitl.service.runtime import VehicleRuntime, run_paths
from fcsitl.vehicle.interface import VehicleSnapshot
from fcsitl.zenoh.config import ZenohConfig
from fcsitl.zenoh.publisher import JSON
from fcsitl.zenoh.samples import encode, state_payload
from fcsitl.zenoh.session import open_session
from fcsitl.zenoh.telemetry import client_config


def count_samples(endpoint: str, expression: str, idle_s: float) -> None:
    """Subscriber process: print "ready", count samples, print the count after `idle_s` of silence."""
    session = zenoh.open(client_config([endpoint]))
    counter = [0, time.monotonic()]

    def on_sample(_sample: zenoh.Sample) -> None:
        counter[0] += 1
        counter[1] = time.monotonic()

    subscriber = session.declare_subscriber(expression, on_sample)
    print("ready", flush=True)
    sys.stdin.readline()  # the benchmark says "go" once it publishes
    counter[1] = time.monotonic()
    while time.monotonic() - counter[1] < idle_s:
        time.sleep(0.05)
    print(counter[0], flush=True)
    subscriber.undeclare()
    session.close()


class Subscriber:
    """A `count_samples` process; `count()` returns what it received."""

    def __init__(self, endpoint: str, expression: str, idle_s: float = 1.0) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, __file__, "--count-subscriber", endpoint, expression, str(idle_s)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        assert self.proc.stdout is not None and self.proc.stdout.readline().strip() == "ready"

    def go(self) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write("go\n")
        self.proc.stdin.flush()

    def count(self) -> int:
        out, _ = self.proc.communicate(timeout=60)
        return int(out.strip())


def _config(tmp: str, speedup: float = 0.0) -> ServiceConfig:
    return ServiceConfig.model_validate({
        "speedup": speedup, "log_dir": tmp,
        "mavlink": {"gcs_local_port": 0, "api_local_port": 0,
                    "gcs_remote": "127.0.0.1:9", "api_remote": "127.0.0.1:9"},
        "zenoh": {"listen": ["tcp/127.0.0.1:0"]},
    })


def _wait_route(publisher: zenoh.Publisher, timeout_s: float = 5.0) -> None:
    """Until the subscriber's interest has reached the publisher (bounded)."""
    deadline = time.monotonic() + timeout_s
    while publisher.matching_status.matching is False and time.monotonic() < deadline:
        time.sleep(0.01)


def process_cpu_s() -> float:
    """CPU seconds (user + system) of this process, all threads."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def child_cpu_s(pid: int) -> float:
    """CPU seconds of a running child process (Linux /proc; 0 elsewhere)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def flight_without_zenoh(seconds: float, speedup: float = 0.0) -> tuple[float, float, RealTimeStats]:
    """(wall seconds, process CPU seconds, tick lateness) of the same hover with Zenoh off."""
    with tempfile.TemporaryDirectory() as tmp:
        config = ServiceConfig.model_validate({**_config(tmp, speedup).model_dump(), "zenoh": {"enabled": False}})
        script = FlightScript([ScriptAction(at_s=0.5, do="arm"), ScriptAction(at_s=1.0, do="takeoff")],
                              report=lambda _: None)
        runtime = VehicleRuntime(config, run_paths(config), script=script)
        cpu = process_cpu_s()
        start = time.perf_counter()
        asyncio.run(runtime.run(asyncio.Event(), duration_s=seconds))
        return time.perf_counter() - start, process_cpu_s() - cpu, runtime.realtime_stats()


def flight(seconds: float, speedup: float = 0.0) -> tuple[dict, VehicleSnapshot, RealTimeStats]:
    """Publisher share of the control loop's wall time during a hover (lockstep by default),
    the last vehicle snapshot and the tick lateness."""
    with tempfile.TemporaryDirectory() as tmp:
        config = _config(tmp, speedup)
        script = FlightScript([ScriptAction(at_s=0.5, do="arm"), ScriptAction(at_s=1.0, do="takeoff")],
                              report=lambda _: None)
        runtime = VehicleRuntime(config, run_paths(config), script=script)
        assert runtime.telemetry is not None
        subscriber = Subscriber(runtime.zenoh_endpoints[0], "fcsitl/**")
        subscriber.go()
        sub_cpu = child_cpu_s(subscriber.proc.pid)
        cpu = process_cpu_s()
        start = time.perf_counter()
        asyncio.run(runtime.run(asyncio.Event(), duration_s=seconds))
        wall = time.perf_counter() - start
        cpu = process_cpu_s() - cpu
        sub_cpu = child_cpu_s(subscriber.proc.pid) - sub_cpu
        stats = runtime.telemetry.stats
        snapshot = runtime.vehicle.snapshot()
        late = runtime.realtime_stats()
    return {
        "loop_overhead_pct": 100.0 * stats.busy_s / wall,
        "publish_us_per_msg": stats.busy_s / max(1, stats.published) * 1e6,
        "flight_sim_s": seconds, "flight_wall_s": wall, "flight_cpu_s": cpu,
        "subscriber_cpu_s": sub_cpu, "flight_published": stats.published,
        "flight_received": subscriber.count(), "flight_errors": stats.errors,
        "flight_msgs_per_sim_s": stats.published / seconds,
    }, snapshot, late


def burst(seconds: float, snapshot: VehicleSnapshot) -> dict:
    """Sustained publish rate of `state` payloads to a subscriber process over loopback TCP."""
    opened = open_session(ZenohConfig(listen=["tcp/127.0.0.1:0"]), 0)
    assert opened.session is not None, opened.warnings
    subscriber = Subscriber(opened.endpoints[0], "bench/**")
    publisher = opened.session.declare_publisher("bench/state", encoding=JSON,
                                                 congestion_control=zenoh.CongestionControl.DROP)
    _wait_route(publisher)
    subscriber.go()
    sent = 0
    start = time.perf_counter()
    end = start + seconds
    while time.perf_counter() < end:
        publisher.put(encode(state_payload("v1", snapshot)))
        sent += 1
    elapsed = time.perf_counter() - start
    received = subscriber.count()
    publisher.undeclare()
    opened.session.close()
    return {"zenoh_msgs_per_s": received / elapsed, "burst_sent": sent, "burst_received": received,
            "build_and_put_us": elapsed / sent * 1e6}


def slowdown(seconds: float, repeats: int) -> dict:
    """Whole-loop cost of Zenoh: median wall time of the hover with Zenoh on (publishing to a
    subscriber process) and off, alternated `repeats` times."""
    on, off, cpu_on, cpu_off = [], [], [], []
    for _ in range(repeats):
        wall, cpu, _ = flight_without_zenoh(seconds)
        off.append(wall)
        cpu_off.append(cpu)
        flown = flight(seconds)[0]
        on.append(flown["flight_wall_s"])
        cpu_on.append(flown["flight_cpu_s"])
    wall_on, wall_off = statistics.median(on), statistics.median(off)
    c_on, c_off = statistics.median(cpu_on), statistics.median(cpu_off)
    return {"loop_slowdown_pct": 100.0 * (wall_on - wall_off) / wall_on,
            "wall_zenoh_on_s": wall_on, "wall_zenoh_off_s": wall_off,
            "cpu_slowdown_pct": 100.0 * (c_on - c_off) / c_on,
            "cpu_zenoh_on_s": c_on, "cpu_zenoh_off_s": c_off}


def realtime(seconds: float) -> dict:
    """Tick lateness at speedup 1 with Zenoh on (publishing to a subscriber) and off: two
    pairs in the order off, on, on, off; the worse flight of each kind is reported."""
    late: dict[bool, list[RealTimeStats]] = {True: [], False: []}
    received = published = 0
    for zenoh_on in (False, True, True, False):
        if zenoh_on:
            flown, _, stats = flight(seconds, speedup=1.0)
            received += flown["flight_received"]
            published += flown["flight_published"]
        else:
            stats = flight_without_zenoh(seconds, speedup=1.0)[2]
        late[zenoh_on].append(stats)
    result: dict = {"realtime_s": seconds}
    for zenoh_on, name in ((True, "on"), (False, "off")):
        result[f"realtime_late_p99_ms_zenoh_{name}"] = max(s.lateness_p99_ms for s in late[zenoh_on])
        result[f"realtime_late_max_ms_zenoh_{name}"] = max(s.lateness_max_ms for s in late[zenoh_on])
        result[f"realtime_misses_zenoh_{name}"] = sum(s.deadline_misses for s in late[zenoh_on])
    return {**result, "realtime_received": received, "realtime_published": published}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--burst-s", type=float, default=2.0, help="wall seconds of the burst")
    parser.add_argument("--flight-s", type=float, default=20.0, help="sim seconds of the flight")
    parser.add_argument("--repeats", type=int, default=5, help="on/off flight pairs for loop_slowdown_pct")
    parser.add_argument("--realtime-s", type=float, default=10.0, help="sim (= wall) seconds of each real-time flight")
    parser.add_argument("--count-subscriber", nargs=3, metavar=("ENDPOINT", "EXPR", "IDLE_S"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.count_subscriber:
        endpoint, expression, idle_s = args.count_subscriber
        count_samples(endpoint, expression, float(idle_s))
        return
    flown, snapshot, _ = flight(args.flight_s)
    result = {**burst(args.burst_s, snapshot), **flown, **slowdown(args.flight_s, args.repeats),
              **realtime(args.realtime_s)}
    if args.json:
        print(json.dumps(result))
        return
    for key, value in result.items():
        print(f"{key:>24}: {value:.3f}" if isinstance(value, float) else f"{key:>24}: {value}")


if __name__ == "__main__":
    main()
