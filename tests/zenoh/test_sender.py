"""BackgroundSender: puts leave the caller's thread, in order, bounded, and failures are counted."""

from __future__ import annotations

import queue
import threading

import zenoh

import fcsitl.zenoh.sender as sender_module
from fcsitl.zenoh.sender import BackgroundSender


class RecordingPublisher:
    """Stands in for a zenoh.Publisher; `gate` holds the sender thread inside put()."""

    def __init__(self, fail_on: bytes | None = None) -> None:
        self.received: list[bytes] = []
        self.threads: set[str] = set()
        self.gate = threading.Event()
        self.entered = threading.Event()
        self.fail_on = fail_on

    def put(self, data: bytes) -> None:
        self.threads.add(threading.current_thread().name)
        self.entered.set()
        self.gate.wait(5.0)
        if data == self.fail_on:
            raise zenoh.ZError("refused")
        self.received.append(data)


def test_puts_run_in_order_on_the_sender_thread_and_close_drains_the_queue():
    publisher = RecordingPublisher()
    publisher.gate.set()
    sender = BackgroundSender()
    for i in range(100):
        sender.submit(publisher, str(i).encode())  # type: ignore[arg-type]
    sender.close()
    assert publisher.received == [str(i).encode() for i in range(100)]
    assert publisher.threads == {"zenoh-sender"}
    assert sender.dropped == 0 and sender.failed == 0


def test_a_full_queue_drops_and_counts_new_samples_without_blocking():
    publisher = RecordingPublisher()
    sender = BackgroundSender(capacity=3)
    sender.submit(publisher, b"first")  # type: ignore[arg-type]
    assert publisher.entered.wait(5.0)  # the thread now holds "first" inside put()
    for i in range(10):
        sender.submit(publisher, f"s{i}".encode())  # type: ignore[arg-type]
    assert sender.dropped == 7
    publisher.gate.set()
    sender.close()
    assert publisher.received == [b"first", b"s0", b"s1", b"s2"]


def test_a_failing_put_is_counted_and_the_next_one_still_goes_out():
    publisher = RecordingPublisher(fail_on=b"bad")
    publisher.gate.set()
    sender = BackgroundSender()
    for data in (b"a", b"bad", b"b"):
        sender.submit(publisher, data)  # type: ignore[arg-type]
    sender.close()
    assert publisher.received == [b"a", b"b"] and sender.failed == 1


def test_the_thread_is_woken_only_when_parked_and_drains_a_stream_in_bursts(monkeypatch):
    wakes = []

    class CountingQueue(queue.SimpleQueue):
        def put(self, item, block=True, timeout=None):
            wakes.append(item)
            super().put(item, block, timeout)

    monkeypatch.setattr(sender_module.queue, "SimpleQueue", CountingQueue)
    publisher = RecordingPublisher()
    publisher.gate.set()
    sender = BackgroundSender(coalesce_s=5.0)
    for i in range(200):  # a lockstep-like stream: far faster than one drain per coalesce_s
        sender.submit(publisher, str(i).encode())  # type: ignore[arg-type]
    sender.close()
    assert publisher.received == [str(i).encode() for i in range(200)]
    assert len(wakes) <= 3  # not one per sample (close() adds one)


def test_a_sample_after_an_idle_spell_goes_out_without_waiting_for_the_coalescing_period():
    publisher = RecordingPublisher()
    publisher.gate.set()
    sender = BackgroundSender(coalesce_s=5.0)
    sender.submit(publisher, b"first")  # type: ignore[arg-type]
    assert publisher.entered.wait(2.0)  # sent at once: the thread had not drained before
    sender.close()
    assert publisher.received == [b"first"]


def test_close_cuts_a_coalescing_wait_short_and_sends_what_is_queued(monkeypatch):
    waiting = threading.Event()

    class WatchedQueue(queue.SimpleQueue):
        def get(self, block=True, timeout=None):
            if timeout is not None:
                waiting.set()  # the thread is in its coalescing wait
            return super().get(block, timeout)

    monkeypatch.setattr(sender_module.queue, "SimpleQueue", WatchedQueue)
    publisher = RecordingPublisher()
    publisher.gate.set()
    sender = BackgroundSender(coalesce_s=60.0)
    sender.submit(publisher, b"first")  # type: ignore[arg-type]
    assert publisher.entered.wait(2.0)  # drained at once; the next drain is due in 60 s
    sender.submit(publisher, b"second")  # type: ignore[arg-type]
    assert waiting.wait(5.0)
    sender.close(timeout_s=10.0)
    assert not sender._thread.is_alive()  # it did not sit out the 60 s
    assert publisher.received == [b"first", b"second"]
