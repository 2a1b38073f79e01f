"""Scalar time profiles as data, with exact first and second derivatives.

Used for disturbances (values only) and reference trajectories (values and derivatives).
Every expression is a function of absolute scenario time t (s), as seed 001 writes them:
    constant   v = value
    step       v = before for t < time_s, after for t >= time_s
    ramp       v = offset + slope_per_s (t - start_s) for t >= start_s, offset before
    sinusoid   v = offset + amplitude sin(omega_rad_s t + phase_rad)
    piecewise  segments [{start_s, profile}], each active from its start_s to the next
               start_s (the last one forever); 0 before the first segment.
"""

from __future__ import annotations

import bisect
import functools
import math
from collections.abc import Callable
from typing import Annotated, Literal, Union

import pydantic
from pydantic import Field

from sim.config_io import StrictModel


class Constant(StrictModel):
    """v(t) = value."""

    kind: Literal["constant"] = "constant"
    value: float

    def value_at(self, t: float) -> float:
        return self.value

    def rate_at(self, t: float) -> float:
        return 0.0

    def accel_at(self, t: float) -> float:
        return 0.0


class Step(StrictModel):
    """v(t) = before (t < time_s), after (t >= time_s); derivatives 0 away from the jump."""

    kind: Literal["step"] = "step"
    time_s: float = Field(ge=0.0)
    before: float = 0.0
    after: float

    def value_at(self, t: float) -> float:
        return self.after if t >= self.time_s else self.before

    def rate_at(self, t: float) -> float:
        return 0.0

    def accel_at(self, t: float) -> float:
        return 0.0


class Ramp(StrictModel):
    """v(t) = offset + slope_per_s (t - start_s) for t >= start_s, else offset."""

    kind: Literal["ramp"] = "ramp"
    offset: float = 0.0
    slope_per_s: float
    start_s: float = 0.0

    def value_at(self, t: float) -> float:
        return self.offset + self.slope_per_s * (t - self.start_s) if t >= self.start_s else self.offset

    def rate_at(self, t: float) -> float:
        return self.slope_per_s if t >= self.start_s else 0.0

    def accel_at(self, t: float) -> float:
        return 0.0


def _sinusoid_value(offset: float, amplitude: float, omega_rad_s: float, phase_rad: float,
                    t: float, sin: Callable[[float], float] = math.sin) -> float:
    """offset + amplitude sin(omega_rad_s t + phase_rad)."""
    return offset + amplitude * sin(omega_rad_s * t + phase_rad)


class Sinusoid(StrictModel):
    """v(t) = offset + amplitude sin(omega_rad_s t + phase_rad)."""

    kind: Literal["sinusoid"] = "sinusoid"
    amplitude: float
    omega_rad_s: float
    phase_rad: float = 0.0
    offset: float = 0.0

    def value_at(self, t: float) -> float:
        return _sinusoid_value(self.offset, self.amplitude, self.omega_rad_s, self.phase_rad, t)

    def evaluator(self) -> Callable[[float], float]:
        """t -> value_at(t) with the parameters bound once (cheaper per call, same numbers)."""
        return functools.partial(_sinusoid_value, self.offset, self.amplitude, self.omega_rad_s,
                                 self.phase_rad)

    def rate_at(self, t: float) -> float:
        w = self.omega_rad_s
        return self.amplitude * w * math.cos(w * t + self.phase_rad)

    def accel_at(self, t: float) -> float:
        w = self.omega_rad_s
        return -self.amplitude * w * w * math.sin(w * t + self.phase_rad)


SegmentProfile = Annotated[Union[Constant, Step, Ramp, Sinusoid], Field(discriminator="kind")]


class Segment(StrictModel):
    """One piece of a piecewise profile, active from start_s to the next segment's start."""

    start_s: float = Field(ge=0.0)
    profile: SegmentProfile


class Piecewise(StrictModel):
    """Piecewise profile: 0 before the first segment; segments sorted by start_s."""

    kind: Literal["piecewise"] = "piecewise"
    segments: list[Segment] = Field(min_length=1)
    _starts: list[float] = pydantic.PrivateAttr(default_factory=list)

    @pydantic.model_validator(mode="after")
    def _sorted(self) -> Piecewise:
        starts = [s.start_s for s in self.segments]
        if any(b <= a for a, b in zip(starts, starts[1:])):
            raise ValueError("segments must have strictly increasing start_s")
        self._starts = starts
        return self

    def _segment(self, t: float) -> SegmentProfile | None:
        index = bisect.bisect_right(self._starts, t) - 1
        return None if index < 0 else self.segments[index].profile

    def value_at(self, t: float) -> float:
        seg = self._segment(t)
        return 0.0 if seg is None else seg.value_at(t)

    def rate_at(self, t: float) -> float:
        seg = self._segment(t)
        return 0.0 if seg is None else seg.rate_at(t)

    def accel_at(self, t: float) -> float:
        seg = self._segment(t)
        return 0.0 if seg is None else seg.accel_at(t)


Profile = Annotated[Union[Constant, Step, Ramp, Sinusoid, Piecewise], Field(discriminator="kind")]
