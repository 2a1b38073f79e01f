"""Hand Zenoh puts to a daemon thread so the control loop never waits on the transport.

A Zenoh put normally takes ~10 us, but with a subscriber attached it can wait for the
transmit queue (up to the session's wait_before_drop, 1 ms by default) when the machine is
busy; measured at ~0.3 ms per put in lockstep on two shared cores. `submit` appends to a
`collections.deque` (atomic, no lock); when `capacity` entries are already waiting the new one
is dropped and counted.

Wake-ups are what cost the loop, not the puts themselves: waking the thread once per sample
(one futex wake, then the woken thread takes the GIL and Zenoh's tx thread and the subscriber
wake in turn) preempted the loop thread ~1400 times in a 20 s lockstep hover and cost it
~2x the time of on_tick itself (scripts/bench_zenoh.py, loop_slowdown_pct). So the thread is
woken only when it is parked (it found nothing to send), and it drains at most once every
`coalesce_s` of wall time: at real-time speed and the default rates (samples tens of ms apart)
a sample mostly goes out at once, while a lockstep run sends its samples in a few dozen bursts
a second. A sample waits at most `coalesce_s` (wall) in the queue; `close()` cuts the wait short.
"""

from __future__ import annotations

import collections
import logging
import queue
import threading
import time

import zenoh

logger = logging.getLogger(__name__)
COALESCE_S = 0.01  # at most one drain per 10 ms of wall time


class BackgroundSender:
    """FIFO of (publisher, bytes) drained by one daemon thread; see the module docstring."""

    def __init__(self, capacity: int = 1024, coalesce_s: float = COALESCE_S) -> None:
        self.capacity = capacity
        self.coalesce_s = coalesce_s
        self.dropped = 0
        self.failed = 0
        self._pending: collections.deque[tuple[zenoh.Publisher, bytes]] = collections.deque()
        self._wake: queue.SimpleQueue[None] = queue.SimpleQueue()
        self._parked = False  # the thread is (about to be) blocked on _wake
        self._closing = False
        self._thread = threading.Thread(target=self._run, name="zenoh-sender", daemon=True)
        self._thread.start()

    def submit(self, publisher: zenoh.Publisher, data: bytes) -> None:
        """Queue one put (never blocks; wakes the thread only if it is parked)."""
        pending = self._pending
        if len(pending) >= self.capacity:
            self.dropped += 1
            return
        pending.append((publisher, data))
        if self._parked:  # read after the append: a thread that parks later sees the entry
            self._parked = False
            self._wake.put(None)

    def _run(self) -> None:
        pending = self._pending
        last_drain = -float("inf")
        while True:
            if not pending and not self._closing:
                self._parked = True
                if not pending and not self._closing:  # checked again after publishing _parked
                    self._wake.get()  # a stale wake-up only costs one empty pass
                self._parked = False
            wait_s = self.coalesce_s - (time.perf_counter() - last_drain)
            if wait_s > 0.0 and not self._closing:
                try:  # woken early only by close() (or a stale wake-up: one early drain)
                    self._wake.get(timeout=wait_s)
                except queue.Empty:
                    pass
            last_drain = time.perf_counter()
            closing = self._closing  # read before draining: all that close() follows is queued
            self._drain()
            if closing:
                return

    def _drain(self) -> None:
        pending = self._pending
        while pending:
            publisher, data = pending.popleft()
            try:
                publisher.put(data)
            except zenoh.ZError:
                self.failed += 1
                if self.failed == 1:
                    logger.exception("Zenoh put failed")

    def close(self, timeout_s: float = 2.0) -> None:
        """Send what is queued (bounded by `timeout_s`), then stop the thread."""
        self._closing = True
        self._wake.put(None)
        self._thread.join(timeout_s)
