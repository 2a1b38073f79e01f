"""Sim-time rate schedules for the Zenoh keys (one grid per key, no wall-clock cap).

A key at rate f (Hz) is due at t0, t0 + 1/f, t0 + 2/f, ... of simulated time, taken at the
first control tick at or after each instant, so over any window its mean rate is f whatever
the speedup (at speedup K the wall rate is K f). A run that falls behind by more than one period
(it cannot, on sim time, unless a tick is longer than the period) restarts the grid.
"""

from __future__ import annotations

import math


class RateSchedule:
    """Which keys are due at sim time t (s); rate 0 = never periodic."""

    def __init__(self, rates_hz: dict[str, float]) -> None:
        self._period_s = {k: 1.0 / r for k, r in rates_hz.items() if r > 0.0}
        self._next_s = {k: -math.inf for k in self._period_s}
        self.earliest_s = -math.inf  # no key is due before this sim time (s)

    def due(self, t_s: float) -> list[str]:
        """The keys due at `t_s`, advancing their grids."""
        if t_s + 1e-9 < self.earliest_s:
            return []
        due = []
        for key, next_s in self._next_s.items():
            if t_s + 1e-9 < next_s:
                continue
            period = self._period_s[key]
            following = next_s + period
            self._next_s[key] = following if following > t_s else t_s + period
            due.append(key)
        self.earliest_s = min(self._next_s.values(), default=math.inf)
        return due
