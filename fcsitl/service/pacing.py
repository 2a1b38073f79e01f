"""Pacing of simulated time against the wall clock, with real-time quality statistics.

`Pacer(speedup)` maps sim time t_s to the wall deadline wall0 + t_s / speedup. speedup 0 means
lockstep (as fast as the CPU allows): no waiting, only a cooperative yield so the endpoints'
tasks run, once per `LOCKSTEP_YIELD_S` of wall time (a yield costs more than a tick's
bookkeeping; input waits at most that long, 1 ms, before the loop reads it).
Lateness = wall time at which a tick actually started minus its deadline; a tick
later than `miss_threshold_s` counts as a deadline miss. Statistics are kept in a fixed-size
ring so memory stays bounded on long runs.
"""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class RealTimeStats:
    """Tick lateness against the wall schedule (ms); zeros in lockstep."""

    ticks: int
    lateness_p50_ms: float
    lateness_p99_ms: float
    lateness_max_ms: float
    deadline_misses: int


class Pacer:
    """Waits until each tick's wall deadline (speedup > 0) or just yields (speedup 0)."""

    _SPIN_S = 0.0004  # final stretch done by a short busy wait: the event loop wakes late
    LOCKSTEP_YIELD_S = 0.001  # lockstep: wall time between two yields to the event loop

    def __init__(
        self,
        speedup: float,
        miss_threshold_s: float = 0.010,
        wall_clock: Callable[[], float] = time.perf_counter,
        window: int = 20000,
    ) -> None:
        if not (speedup >= 0.0 and math.isfinite(speedup)):
            raise ValueError(f"speedup must be a finite number >= 0 (got {speedup})")
        self.speedup = speedup
        self._clock = wall_clock
        self._miss_threshold_s = miss_threshold_s
        self._wall0: float | None = None
        self._sim0 = 0.0
        self._ring = [0.0] * window
        self._count = 0
        self._misses = 0
        self._cached: RealTimeStats | None = None
        self._next_yield_s = -math.inf

    @property
    def lockstep(self) -> bool:
        return self.speedup == 0.0

    def deadline(self, sim_t_s: float) -> float:
        """Wall time (pacer clock) at which the tick for sim time t_s is due."""
        if self._wall0 is None:
            self._wall0, self._sim0 = self._clock(), sim_t_s
        return self._wall0 + (sim_t_s - self._sim0) / self.speedup

    def must_wait(self) -> bool:
        """False while a lockstep loop may skip `wait_for` (no yield due yet)."""
        return not self.lockstep or self._clock() >= self._next_yield_s

    async def wait_for(self, sim_t_s: float) -> None:
        """Return when the tick for `sim_t_s` is due (call it when `must_wait()`); record its
        lateness. In lockstep: one yield to the event loop."""
        if self.lockstep:  # the caller asked must_wait() first
            await asyncio.sleep(0)
            self._next_yield_s = self._clock() + self.LOCKSTEP_YIELD_S
            return
        due = self.deadline(sim_t_s)
        remaining = due - self._clock()
        if remaining > self._SPIN_S:
            await asyncio.sleep(remaining - self._SPIN_S)
        else:
            await asyncio.sleep(0)
        while self._clock() < due:
            pass
        lateness = self._clock() - due
        self._ring[self._count % len(self._ring)] = lateness
        self._count += 1
        if lateness > self._miss_threshold_s:
            self._misses += 1

    def stats(self, fresh: bool = False) -> RealTimeStats:
        """Percentiles over the most recent window of ticks (cached for 250 ticks unless fresh)."""
        if not fresh and self._cached is not None and self._count - self._cached.ticks < 250:
            return self._cached
        self._cached = self._compute_stats()
        return self._cached

    def _compute_stats(self) -> RealTimeStats:
        n = min(self._count, len(self._ring))
        if n == 0:
            return RealTimeStats(self._count, 0.0, 0.0, 0.0, self._misses)
        values = sorted(self._ring[:n])

        def pct(q: float) -> float:
            return values[min(n - 1, int(q * (n - 1) + 0.5))] * 1000.0

        return RealTimeStats(self._count, pct(0.5), pct(0.99), values[-1] * 1000.0, self._misses)
