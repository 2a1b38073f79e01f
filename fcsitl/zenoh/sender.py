"""Hand Zenoh puts to a daemon thread so the control loop never waits on the transport.

A Zenoh put normally takes ~10 us, but with a subscriber attached it can wait for the
transmit queue (up to the session's wait_before_drop, 1 ms by default) when the machine is
busy; measured at ~0.3 ms per put in lockstep on two shared cores. `submit` is one put into a
C-implemented `queue.SimpleQueue` (no Python-level lock or condition on the control loop's
side); when `capacity` entries are already waiting the new one is dropped and counted.
"""

from __future__ import annotations

import logging
import queue
import threading

import zenoh

logger = logging.getLogger(__name__)
_STOP = None  # queued by close(): the thread drains what came before it, then ends


class BackgroundSender:
    """FIFO of (publisher, bytes) drained by one daemon thread; see the module docstring."""

    def __init__(self, capacity: int = 1024) -> None:
        self.capacity = capacity
        self.dropped = 0
        self.failed = 0
        self._queue: queue.SimpleQueue[tuple[zenoh.Publisher, bytes] | None] = queue.SimpleQueue()
        self._thread = threading.Thread(target=self._run, name="zenoh-sender", daemon=True)
        self._thread.start()

    def submit(self, publisher: zenoh.Publisher, data: bytes) -> None:
        """Queue one put (never blocks)."""
        if self._queue.qsize() >= self.capacity:
            self.dropped += 1
            return
        self._queue.put((publisher, data))

    def _run(self) -> None:
        while (item := self._queue.get()) is not _STOP:
            publisher, data = item
            try:
                publisher.put(data)
            except zenoh.ZError:
                self.failed += 1
                if self.failed == 1:
                    logger.exception("Zenoh put failed")

    def close(self, timeout_s: float = 2.0) -> None:
        """Send what is queued (bounded by `timeout_s`), then stop the thread."""
        self._queue.put(_STOP)
        self._thread.join(timeout_s)
