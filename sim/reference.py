"""Reference trajectories as data, with exact analytic derivatives (NED, SI).

kinds:
    hover      position_ned_m fixed
    helix      x = cx + a cos(w t + phi), y = cy + a sin(w t + phi), z = cz + climb t
               (climb_rate_ned_m_s < 0 climbs: NED z points down); a circle has climb 0
    axes       one profile (sim/profiles.py) per NED axis
    waypoints  arrival times and positions; between two waypoints the minimum-jerk blend
               s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero velocity and acceleration at each
               waypoint); before the first time the first point, after the last the last.
Every kind has a yaw profile (default constant 0). `at(t)` returns position, velocity,
acceleration, yaw and yaw rate.
"""

from __future__ import annotations

import bisect
import math
from typing import Annotated, Literal, NamedTuple, Union

import pydantic
from pydantic import Field

from sim.config_io import StrictModel
from sim.profiles import Constant, Profile
from sim.types import Vec3


class ReferenceSample(NamedTuple):
    """Reference at one time: NED position/velocity/acceleration, yaw and yaw rate (the field
    order of fcsitl's TrajectorySetpoint, so one converts to the other by unpacking)."""

    t_s: float
    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    acceleration_ned_m_s2: Vec3
    yaw_rad: float
    yaw_rate_rad_s: float


class _Base(StrictModel):
    yaw: Profile = Constant(value=0.0)

    def _sample(self, t: float, p: Vec3, v: Vec3, a: Vec3) -> ReferenceSample:
        return ReferenceSample(t, p, v, a, self.yaw.value_at(t), self.yaw.rate_at(t))


class HoverReference(_Base):
    kind: Literal["hover"] = "hover"
    position_ned_m: tuple[float, float, float]

    def at(self, t: float) -> ReferenceSample:
        return self._sample(t, self.position_ned_m, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


class HelixReference(_Base):
    kind: Literal["helix"] = "helix"
    center_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius_m: float = Field(ge=0.0, le=1.0e4)
    omega_rad_s: float = Field(ge=-100.0, le=100.0)
    phase_rad: float = 0.0
    climb_rate_ned_m_s: float = Field(default=0.0, ge=-100.0, le=100.0)

    def at(self, t: float) -> ReferenceSample:
        a, w = self.radius_m, self.omega_rad_s
        c, s = math.cos(w * t + self.phase_rad), math.sin(w * t + self.phase_rad)
        cx, cy, cz = self.center_ned_m
        vz = self.climb_rate_ned_m_s
        return self._sample(
            t,
            (cx + a * c, cy + a * s, cz + vz * t),
            (-a * w * s, a * w * c, vz),
            (-a * w * w * c, -a * w * w * s, 0.0),
        )


class AxesReference(_Base):
    kind: Literal["axes"] = "axes"
    x: Profile
    y: Profile
    z: Profile

    def at(self, t: float) -> ReferenceSample:
        axes = (self.x, self.y, self.z)
        return self._sample(
            t,
            tuple(p.value_at(t) for p in axes),  # type: ignore[arg-type]
            tuple(p.rate_at(t) for p in axes),  # type: ignore[arg-type]
            tuple(p.accel_at(t) for p in axes),  # type: ignore[arg-type]
        )


class Waypoint(StrictModel):
    time_s: float = Field(ge=0.0)
    position_ned_m: tuple[float, float, float]


class WaypointReference(_Base):
    kind: Literal["waypoints"] = "waypoints"
    points: list[Waypoint] = Field(min_length=1)

    @pydantic.model_validator(mode="after")
    def _increasing(self) -> WaypointReference:
        times = [p.time_s for p in self.points]
        if any(b <= a for a, b in zip(times, times[1:])):
            raise ValueError("waypoint times must be strictly increasing")
        return self

    def at(self, t: float) -> ReferenceSample:
        pts = self.points
        times = [p.time_s for p in pts]
        zero = (0.0, 0.0, 0.0)
        if t <= times[0]:
            return self._sample(t, pts[0].position_ned_m, zero, zero)
        if t >= times[-1]:
            return self._sample(t, pts[-1].position_ned_m, zero, zero)
        i = bisect.bisect_right(times, t) - 1
        t0, t1 = times[i], times[i + 1]
        span = t1 - t0
        tau = (t - t0) / span
        s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau * tau)
        ds = 30.0 * tau * tau * (1.0 - tau) ** 2 / span
        dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (span * span)
        p0, p1 = pts[i].position_ned_m, pts[i + 1].position_ned_m
        delta = tuple(b - a for a, b in zip(p0, p1))
        return self._sample(
            t,
            tuple(a + s * d for a, d in zip(p0, delta)),  # type: ignore[arg-type]
            tuple(ds * d for d in delta),  # type: ignore[arg-type]
            tuple(dds * d for d in delta),  # type: ignore[arg-type]
        )


Reference = Annotated[
    Union[HoverReference, HelixReference, AxesReference, WaypointReference], Field(discriminator="kind")
]
