"""Jerk-, acceleration- and speed-limited reference toward a target point (auto modes).

State: position p (m), velocity v (m/s), acceleration a (m/s^2), all local NED. Each step the
jerk j (m/s^3) is held or switched inside the step and integrated exactly:
    p' = p + v t + a t^2/2 + j t^3/6,   v' = v + a t + j t^2/2,   a' = a + j t,
so p, v and a are continuous and |a' - a| <= J dt (J = MPC_JERK_AUTO).

One axis, target d >= 0 m ahead, v and a counted toward it, limits V (m/s), A (m/s^2), J:
- Ramp to a speed w (the building block): the minimum-time change from (v, a) to (w, 0).
  With v_r = v + a|a|/(2J) (the speed once a is ramped straight to 0) and s = sign(w - v_r),
  a^ = s a: the acceleration goes to s a_p at jerk s J (-s J if it starts above a_p), holds,
  and returns to 0 at -s J, where
      a_p = min(A, sqrt(s (w - v) J + a^2/2)),  t1 = |a_p - a^|/J,  t3 = a_p/J,
      t2 = (s (w - v) - (a_p + a^) t1/2 - a_p^2/(2J)) / a_p   (0 unless a_p = A)   [s].
- Braking distance D(v, a) (m): the furthest point ahead on the ramp to w = 0. From a = 0:
  D = v (v/A + A/J)/2 when the ramp reaches A (v >= A^2/J), else D = v sqrt(v/J).
- Step rule: if D(v, a) >= d the axis is on its braking curve and follows the ramp to 0
  exactly for dt, so it comes to rest at the target without overshoot. Otherwise it goes:
  along the ramp to V when v_r >= V, else at the largest constant j with |a'| <= A whose end
  state keeps v_r' <= V, i.e. a'|a'|/(2J) + a' dt/2 <= V - v - a dt/2 (closed form in a').
  If that step would end with D(v', a') > d - (p' - p), bisection finds the largest constant
  j that keeps D(v', a') + (p' - p) <= d (the next state lies on the braking curve); when even
  the smallest j overshoots, the axis follows the ramp to 0. A move from rest is thus the
  minimum-time jerk-limited profile (J ramps, A plateau, V cruise) to within a step.

Horizontal motion is 2-D: the along-track axis points from the reference to the target,
the cross-track velocity v_c is ramped to 0, and the along-track speed limit is
sqrt(V^2 - v_c,peak^2) with v_c,peak = max(|v_c|, |v_c + a_c|a_c|/(2J)|). For a move from
rest, or along the current velocity, v_c = a_c = 0 and the path is straight. For a target
off the current track, when the sum of both axes at full limits would leave |a'| <= A or
|a' - a| <= J dt, the axes share the limits (cross share c = |v_c|/|v| within [0.3, 0.95],
along share sqrt(1 - c^2)); a step still outside them is replaced by the constant-jerk step
toward the projected a'. The speed can then exceed V by a fraction of a percent.
Vertical motion is one axis with the up (-z) or down (+z) speed limit toward the target.
Plain float arithmetic: a step costs about 5-20 microseconds.
"""

from __future__ import annotations

import math

Vec3 = tuple[float, float, float]
Ramp = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]  # (jerk, s) x 3

_ON_CURVE_M = 1e-9  # within this distance of the braking curve the axis brakes
_AT_SPEED_M_S = 1e-9  # within this of the speed limit the axis ramps to it
_BISECTIONS = 48
_LIMIT_SLACK = 1e-12  # relative rounding allowance before the 2-D step is limited
_ON_TRACK = 1e-12  # cross-track speed (m/s) and acceleration (m/s^2) counted as rounding
_CROSS_SHARE_MIN, _CROSS_SHARE_MAX = 0.3, 0.95  # cross-track share of A, J off the track


def _ramp(v: float, a: float, w: float, acc: float, jerk: float) -> Ramp:
    """Minimum-time (jerk, duration s) phases from (v m/s, a m/s^2) to (w m/s, 0)."""
    s = 1.0 if w >= v + a * abs(a) / (2.0 * jerk) else -1.0
    a_hat = s * a
    gap = s * (w - v)
    peak = min(acc, math.sqrt(max(0.0, gap * jerk + 0.5 * a_hat * a_hat)))
    t1 = abs(peak - a_hat) / jerk
    t3 = peak / jerk
    t2 = 0.0
    if peak >= acc:
        t2 = max(0.0, (gap - 0.5 * (peak + a_hat) * t1 - 0.5 * peak * t3) / peak)
    return ((s * jerk if peak >= a_hat else -s * jerk, t1), (0.0, t2), (-s * jerk, t3))


def _follow(v: float, a: float, w: float, ramp: Ramp, dt_s: float) -> tuple[float, float, float]:
    """(distance m, v, a) after `dt_s` on `ramp` toward speed `w`, holding w once it ends."""
    p = 0.0
    left = dt_s
    for jerk, duration in ramp:
        t = min(duration, left)
        p += t * (v + t * (0.5 * a + t * jerk / 6.0))
        v += t * (a + 0.5 * jerk * t)
        a += jerk * t
        left -= t
        if left <= 0.0:
            return p, v, a
    return p + w * left, w, 0.0


def _distance(v: float, a: float, ramp: Ramp) -> float:
    """Distance (m) covered over the whole of `ramp` from (v, a)."""
    p = 0.0
    for jerk, t in ramp:
        p += t * (v + t * (0.5 * a + t * jerk / 6.0))
        v += t * (a + 0.5 * jerk * t)
        a += jerk * t
    return p


def _rest_distance(v: float, acc: float, jerk: float) -> float:
    """D(v, 0) for v >= 0 (m): v (v/A + A/J)/2 with a plateau (v >= A^2/J), else v sqrt(v/J)."""
    if v * jerk >= acc * acc:
        return 0.5 * v * (v / acc + acc / jerk)
    return v * math.sqrt(v / jerk)


def _braking_distance(v: float, a: float, acc: float, jerk: float) -> float:
    """D(v, a): furthest distance ahead (m, >= 0) reached on the ramp to rest."""
    if v + a * abs(a) / (2.0 * jerk) >= 0.0:
        return max(0.0, _distance(v, a, _ramp(v, a, 0.0, acc, jerk)))
    if v <= 0.0:
        return 0.0
    # decelerating too hard already: v reaches 0 while the ramp still raises a (jerk +J)
    t = (-a - math.sqrt(max(0.0, a * a - 2.0 * jerk * v))) / jerk
    return t * (v + t * (0.5 * a + t * jerk / 6.0))


def _constant_jerk(v: float, a: float, jerk: float, dt_s: float) -> tuple[float, float, float]:
    """(distance m, v, a) after `dt_s` at constant `jerk`."""
    return (
        dt_s * (v + dt_s * (0.5 * a + dt_s * jerk / 6.0)),
        v + dt_s * (a + 0.5 * jerk * dt_s),
        a + jerk * dt_s,
    )


def _speed_limited_jerk(v: float, a: float, v_max: float, jerk: float, dt_s: float) -> float:
    """Largest constant jerk (m/s^3) after which ramping a to 0 still ends at <= v_max."""
    room = v_max - v - 0.5 * a * dt_s
    if room >= 0.0:
        a_next = jerk * (math.sqrt(0.25 * dt_s * dt_s + 2.0 * room / jerk) - 0.5 * dt_s)
    else:
        a_next = 0.5 * (jerk * dt_s - math.sqrt(jerk * jerk * dt_s * dt_s - 8.0 * jerk * room))
    return (a_next - a) / dt_s


def _axis_step(
    d: float, v: float, a: float, v_max: float, acc: float, jerk: float, dt_s: float
) -> tuple[float, float, float]:
    """One step toward a target `d` >= 0 m ahead: (advance m, v, a), counted toward it.

    `far`: even the fastest state this step can reach (speed below v_top = max(V, v_r) +
    A^2/(2J), |a'| <= A) brakes short of the target, as D(v', a') <= D(v_top, 0) + v_top A/J.
    """
    if v == 0.0 and a == 0.0 and d <= _ON_CURVE_M:
        return 0.0, 0.0, 0.0
    v_reach = v + a * abs(a) / (2.0 * jerk)
    v_top = max(v_max, v_reach) + acc * acc / (2.0 * jerk)
    far = v_top * (dt_s + acc / jerk) + _rest_distance(v_top, acc, jerk) < d - _ON_CURVE_M
    if not far and _braking_distance(v, a, acc, jerk) >= d - _ON_CURVE_M:
        return _follow(v, a, 0.0, _ramp(v, a, 0.0, acc, jerk), dt_s)
    j_low = max(-jerk, min(jerk, (-acc - a) / dt_s))
    j_high = max(-jerk, min(jerk, (acc - a) / dt_s))
    if v == v_max and a == 0.0:
        go = (v * dt_s, v, 0.0)
    elif v_reach >= v_max - _AT_SPEED_M_S:
        go = _follow(v, a, v_max, _ramp(v, a, v_max, acc, jerk), dt_s)
    else:
        j_go = max(j_low, min(j_high, _speed_limited_jerk(v, a, v_max, jerk, dt_s)))
        go = _constant_jerk(v, a, j_go, dt_s)
    if far or go[0] + _braking_distance(go[1], go[2], acc, jerk) <= d:
        return go
    low = _constant_jerk(v, a, j_low, dt_s)
    if low[0] + _braking_distance(low[1], low[2], acc, jerk) > d:
        return _follow(v, a, 0.0, _ramp(v, a, 0.0, acc, jerk), dt_s)
    lo, hi = j_low, (go[2] - a) / dt_s
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        step = _constant_jerk(v, a, mid, dt_s)
        if step[0] + _braking_distance(step[1], step[2], acc, jerk) <= d:
            lo, low = mid, step
        else:
            hi = mid
    return low


def _within(ax: float, ay: float, dax: float, day: float, acc: float, dacc: float) -> bool:
    """True when |a| <= acc and |a - a_previous| <= dacc (m/s^2), up to rounding."""
    slack = 1.0 + _LIMIT_SLACK
    return math.hypot(ax, ay) <= acc * slack and math.hypot(dax, day) <= dacc * slack


def _along_cross_step(
    d: float,
    v_along: float,
    a_along: float,
    v_cross: float,
    a_cross: float,
    speed_max: float,
    acc: float,
    jerk: float,
    dt_s: float,
    along_share: float,
    cross_share: float,
) -> tuple[float, float, float, float, float, float]:
    """(advance m, v, a) along the track toward the target `d` m ahead, then across it (ramp
    to rest), each axis with its share of `acc` and `jerk`; the along-track speed limit leaves
    room for the highest cross-track speed still to come."""
    cross_jerk = cross_share * jerk
    cross_peak = max(abs(v_cross), abs(v_cross + a_cross * abs(a_cross) / (2.0 * cross_jerk)))
    along_max = math.sqrt(max(0.0, speed_max * speed_max - cross_peak * cross_peak))
    ramp = _ramp(v_cross, a_cross, 0.0, cross_share * acc, cross_jerk)
    return _axis_step(
        d, v_along, a_along, along_max, along_share * acc, along_share * jerk, dt_s
    ) + _follow(v_cross, a_cross, 0.0, ramp, dt_s)


class SmoothReference:
    """Reference state (position, velocity, acceleration in NED) driven toward a target."""

    __slots__ = ("position_ned_m", "velocity_ned_m_s", "acceleration_ned_m_s2", "_target_ned_m")

    def __init__(self, position_ned_m: Vec3, velocity_ned_m_s: Vec3 = (0.0, 0.0, 0.0)) -> None:
        self.position_ned_m: Vec3 = position_ned_m
        self.velocity_ned_m_s: Vec3 = velocity_ned_m_s
        self.acceleration_ned_m_s2: Vec3 = (0.0, 0.0, 0.0)
        self.target_ned_m = position_ned_m

    @property
    def target_ned_m(self) -> Vec3:
        """The point (m NED) the reference moves to and comes to rest at."""
        return self._target_ned_m

    @target_ned_m.setter
    def target_ned_m(self, target: Vec3) -> None:
        if not math.isfinite(sum(target)):
            raise ValueError(f"reference target must be finite, got {target}")
        self._target_ned_m = target

    def step(
        self,
        dt_s: float,
        xy_speed_max_m_s: float,
        z_speed_up_max_m_s: float,
        z_speed_down_max_m_s: float,
        xy_acc_max_m_s2: float,
        z_acc_max_m_s2: float,
        jerk_max_m_s3: float,
    ) -> None:
        """Advance the reference by `dt_s` (s) under the given limits (all > 0)."""
        self._step_horizontal(dt_s, xy_speed_max_m_s, xy_acc_max_m_s2, jerk_max_m_s3)
        self._step_vertical(
            dt_s, z_speed_up_max_m_s, z_speed_down_max_m_s, z_acc_max_m_s2, jerk_max_m_s3
        )

    def _step_horizontal(self, dt_s: float, speed_max: float, acc: float, jerk: float) -> None:
        px, py, pz = self.position_ned_m
        vx, vy, vz = self.velocity_ned_m_s
        ax, ay, az = self.acceleration_ned_m_s2
        ex, ey = self.target_ned_m[0] - px, self.target_ned_m[1] - py
        dist = math.hypot(ex, ey)
        speed = math.hypot(vx, vy)
        if dist > 0.0:
            ux, uy = ex / dist, ey / dist
        elif speed > 0.0:
            ux, uy = vx / speed, vy / speed
        else:
            ux, uy = 1.0, 0.0
        v_along, v_cross = vx * ux + vy * uy, vy * ux - vx * uy
        a_along, a_cross = ax * ux + ay * uy, ay * ux - ax * uy
        if abs(v_cross) <= _ON_TRACK and abs(a_cross) <= _ON_TRACK:
            s_a, v_a, a_a = _axis_step(dist, v_along, a_along, speed_max, acc, jerk, dt_s)
            self.position_ned_m = (px + s_a * ux, py + s_a * uy, pz)
            self.velocity_ned_m_s = (v_a * ux, v_a * uy, vz)
            self.acceleration_ned_m_s2 = (a_a * ux, a_a * uy, az)
            return
        s_a, v_a, a_a, s_c, v_c, a_c = _along_cross_step(
            dist, v_along, a_along, v_cross, a_cross, speed_max, acc, jerk, dt_s, 1.0, 1.0
        )
        nax, nay = a_a * ux - a_c * uy, a_a * uy + a_c * ux
        if not _within(nax, nay, nax - ax, nay - ay, acc, jerk * dt_s):
            fraction = abs(v_cross) / speed if speed > 0.0 else 0.0
            cross = min(_CROSS_SHARE_MAX, max(_CROSS_SHARE_MIN, fraction))
            s_a, v_a, a_a, s_c, v_c, a_c = _along_cross_step(
                dist, v_along, a_along, v_cross, a_cross, speed_max, acc, jerk, dt_s,
                math.sqrt(1.0 - cross * cross), cross,
            )
            nax, nay = a_a * ux - a_c * uy, a_a * uy + a_c * ux
            if not _within(nax, nay, nax - ax, nay - ay, acc, jerk * dt_s):
                self._limited_horizontal_step(dt_s, acc, jerk, nax, nay)
                return
        self.position_ned_m = (px + s_a * ux - s_c * uy, py + s_a * uy + s_c * ux, pz)
        self.velocity_ned_m_s = (v_a * ux - v_c * uy, v_a * uy + v_c * ux, vz)
        self.acceleration_ned_m_s2 = (nax, nay, az)

    def _limited_horizontal_step(
        self, dt_s: float, acc: float, jerk: float, ax_next: float, ay_next: float
    ) -> None:
        """Constant-jerk step toward (ax_next, ay_next) m/s^2, with a' projected onto
        |a'| <= acc and then onto |a' - a| <= jerk dt."""
        px, py, pz = self.position_ned_m
        vx, vy, vz = self.velocity_ned_m_s
        ax, ay, az = self.acceleration_ned_m_s2
        size = math.hypot(ax_next, ay_next)
        if size > acc:
            ax_next, ay_next = ax_next * acc / size, ay_next * acc / size
        change = math.hypot(ax_next - ax, ay_next - ay)
        scale = min(1.0, jerk * dt_s / change) if change > 0.0 else 1.0
        jx, jy = (ax_next - ax) * scale / dt_s, (ay_next - ay) * scale / dt_s
        sx, nvx, nax = _constant_jerk(vx, ax, jx, dt_s)
        sy, nvy, nay = _constant_jerk(vy, ay, jy, dt_s)
        self.position_ned_m = (px + sx, py + sy, pz)
        self.velocity_ned_m_s = (nvx, nvy, vz)
        self.acceleration_ned_m_s2 = (nax, nay, az)

    def _step_vertical(
        self, dt_s: float, up_max: float, down_max: float, acc: float, jerk: float
    ) -> None:
        px, py, pz = self.position_ned_m
        vx, vy, vz = self.velocity_ned_m_s
        ax, ay, az = self.acceleration_ned_m_s2
        ez = self.target_ned_m[2] - pz
        sign = 1.0 if ez > 0.0 or (ez == 0.0 and vz >= 0.0) else -1.0
        s, v, a = _axis_step(
            abs(ez), sign * vz, sign * az, down_max if sign > 0.0 else up_max, acc, jerk, dt_s
        )
        self.position_ned_m = (px, py, pz + sign * s)
        self.velocity_ned_m_s = (vx, vy, sign * v)
        self.acceleration_ned_m_s2 = (ax, ay, sign * a)

    def at_target(self, tolerance_m: float = 0.01, speed_tolerance_m_s: float = 0.05) -> bool:
        """True when the reference is within `tolerance_m` of the target and nearly at rest."""
        px, py, pz = self.position_ned_m
        tx, ty, tz = self.target_ned_m
        vx, vy, vz = self.velocity_ned_m_s
        return (
            math.hypot(px - tx, py - ty, pz - tz) <= tolerance_m
            and math.hypot(vx, vy, vz) <= speed_tolerance_m_s
        )


def ramp_speed(
    speed_m_s: float, acc_m_s2: float, goal_m_s: float, acc_max_m_s2: float, jerk_m_s3: float,
    dt_s: float,
) -> tuple[float, float]:
    """(speed m/s, acceleration m/s^2) after `dt_s` on the minimum-time ramp toward `goal_m_s`
    under |a| <= acc_max_m_s2 and |da/dt| <= jerk_m_s3 (one axis)."""
    ramp = _ramp(speed_m_s, acc_m_s2, goal_m_s, acc_max_m_s2, jerk_m_s3)
    _, speed, acc = _follow(speed_m_s, acc_m_s2, goal_m_s, ramp, dt_s)
    return speed, acc


def _rest_offset(v: float, a: float, acc: float, jerk: float) -> float:
    """Signed distance (m) to where braking at once from (v, a) comes to rest."""
    return _distance(v, a, _ramp(v, a, 0.0, acc, jerk))


def stopping_point(
    position_ned_m: Vec3,
    velocity_ned_m_s: Vec3,
    xy_acc_m_s2: float,
    z_acc_m_s2: float,
    jerk_m_s3: float,
    acceleration_ned_m_s2: Vec3 = (0.0, 0.0, 0.0),
) -> Vec3:
    """Where a vehicle at `position_ned_m` (m NED) with the given velocity and acceleration
    comes to rest when it brakes at once under the limits (horizontally along its velocity)."""
    vx, vy, vz = velocity_ned_m_s
    ax, ay, az = acceleration_ned_m_s2
    speed = math.hypot(vx, vy)
    north, east = position_ned_m[0], position_ned_m[1]
    if speed > 0.0:
        ux, uy = vx / speed, vy / speed
        along = _rest_offset(speed, ax * ux + ay * uy, xy_acc_m_s2, jerk_m_s3)
        north, east = north + along * ux, east + along * uy
    return (north, east, position_ned_m[2] + _rest_offset(vz, az, z_acc_m_s2, jerk_m_s3))
