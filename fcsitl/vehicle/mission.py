"""Mission executor (PX4 AUTO.MISSION, multicopter): which leg to fly for the current item.

Pure, on explicit time. The vehicle converts uploaded `MissionItem`s to local-NED
`PlannedItem`s (`plan_items`), calls `begin` whenever the navigator enters MISSION and
`update` on every tick in MISSION; the returned `MissionLeg` is what the navigator flies (a new
leg object means "retarget"). Items complete in order, at most one per tick:
- implicit takeoff: started on the ground with an item other than NAV_TAKEOFF, climb vertically
  to max(MIS_TAKEOFF_ALT, height of the first positional item) before flying that item;
- NAV_WAYPOINT / NAV_LOITER_TIME: fly there at the cruise speed; reached within the acceptance
  radius (item, else NAV_ACC_RAD) horizontally and NAV_MC_ALT_RAD vertically, then hold `hold_s`;
- NAV_TAKEOFF: climb vertically to the item altitude (never descends), done within NAV_MC_ALT_RAD;
- NAV_LAND: fly to the item position (if given) at the current altitude, then land; done on
  touchdown. NAV_RETURN_TO_LAUNCH: the RETURN behaviour; done on touchdown;
- NAV_DELAY: brake, wait `hold_s`. DO_CHANGE_SPEED: a cruise-speed change (`take_speed_change`);
- DO_JUMP: the next item is `jump_seq`, `jump_repeat` times (counted per DO_JUMP item); then
  the mission goes on past it. Jumps are followed in the tick that arrives at them (at most
  MAX_JUMPS_PER_TICK in a row; a longer chain goes on next tick), when the mission begins and
  when it goes on after a hold, so a DO_JUMP is never the item flown (a mission that ends on
  one reports that last seq when COMPLETE). A jump is no reached item; the counts restart
  with the mission;
- any other command: skipped.
After the last item the mission is COMPLETE and the last leg is held (on the ground the vehicle
idles); `begin` on the ground after completion restarts from item 0. autocontinue=False stops
after that item (holding) until `set_current` or the next `begin`.
Positions m NED (local frame), heights m above home, times s, speeds m/s.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from fcsitl.control.types import NAN, Vec3
from fcsitl.vehicle.interface import MissionCommand, MissionItem, MissionProgress
from fcsitl.vehicle.params import param

C = MissionCommand
POSITION_COMMANDS = frozenset({C.NAV_WAYPOINT, C.NAV_LOITER_TIME, C.NAV_TAKEOFF, C.NAV_LAND})
LAND_GOTO_RADIUS_M = 1.0  # NAV_LAND with a position: descend once this close horizontally
MAX_JUMPS_PER_TICK = 10  # DO_JUMPs followed in one tick; a cycle of jumps cannot stall a tick

# MISSION_STATE values (common.xml)
NO_MISSION, NOT_STARTED, ACTIVE, PAUSED, COMPLETE = 1, 2, 3, 4, 5


class LegKind(enum.Enum):
    """What the navigator does for a leg."""

    GOTO = 1  # fly to target_ned_m at the cruise speed
    TAKEOFF = 2  # climb to target_ned_m at MPC_TKO_SPEED
    HOLD = 3  # brake to the stopping point and stay
    LAND = 4  # descend at target_ned_m's north/east until touchdown
    RETURN = 5  # the RETURN mode behaviour


@dataclass(frozen=True, slots=True)
class MissionLeg:
    kind: LegKind
    target_ned_m: Vec3
    yaw_rad: float = NAN  # NaN keeps the heading


@dataclass(frozen=True, slots=True)
class PlannedItem:
    """A MissionItem in the local frame; NaN target components = the position at item start."""

    seq: int
    command: int
    target_ned_m: Vec3
    hold_s: float
    acceptance_radius_m: float  # NaN = NAV_ACC_RAD
    yaw_rad: float
    speed_m_s: float
    autocontinue: bool
    jump_seq: int = -1  # DO_JUMP only
    jump_repeat: int = 0


GeodeticToNed = Callable[[float, float, float], Vec3]


def plan_items(items: Sequence[MissionItem], to_ned: GeodeticToNed) -> tuple[PlannedItem, ...]:
    """Convert items with `to_ned(lat_deg, lon_deg, alt_amsl_m)`, which returns NaN components
    for NaN inputs (NaN lat/lon: NaN north/east; NaN altitude: NaN down)."""
    return tuple(
        PlannedItem(
            item.seq,
            item.command,
            to_ned(item.latitude_deg, item.longitude_deg, item.altitude_amsl_m),
            item.hold_s,
            item.acceptance_radius_m,
            item.yaw_rad,
            item.speed_m_s,
            item.autocontinue,
            item.jump_seq,
            item.jump_repeat,
        )
        for item in items
    )


def _resolve(target: Vec3, position: Vec3) -> Vec3:
    n, e, d = (t if math.isfinite(t) else p for t, p in zip(target, position))
    return (n, e, d)


def _horizontal_m(a: Vec3, b: Vec3) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


class MissionExecutor:
    """See the module docstring. `home_ned_m`: home in the local frame (m NED)."""

    def __init__(self, home_ned_m: Vec3) -> None:
        self._home_down_m = home_ned_m[2]
        self.items: tuple[PlannedItem, ...] = ()
        self.current = 0
        self.complete = False
        self.started = False
        self.reached_seq = -1
        self.reached_count = 0
        self._leg: MissionLeg | None = None
        self._takeoff_leg: MissionLeg | None = None
        self._entered = False
        self._waiting = False
        self._land_goto = False
        self._item_t0_s = 0.0
        self._reached_t_s: float | None = None
        self._speed_change: float | None = None
        self._jumps_taken: dict[int, int] = {}  # DO_JUMP seq -> jumps taken so far

    # --- commands -----------------------------------------------------------------------------

    def load(self, items: tuple[PlannedItem, ...]) -> None:
        """Replace the mission; it starts again from item 0 (not started)."""
        self.items = items
        self.current = 0
        self.complete = self.started = self._waiting = False
        self._leg = self._takeoff_leg = None
        self._entered = False
        self._jumps_taken = {}

    def set_current(self, seq: int) -> bool:
        """Fly item `seq` next; False (nothing changed) when out of range."""
        if not 0 <= seq < len(self.items):
            return False
        self.current = seq
        self.complete = self._waiting = False
        self._entered = False
        return True

    def begin(self, position_ned_m: Vec3, landed: bool, params: Mapping[str, float]) -> None:
        """The navigator entered MISSION at `position_ned_m`: resume (or restart when complete
        and landed), taking off first when on the ground."""
        if not self.items:
            return
        if self.complete and landed:
            self.current, self.complete = 0, False
            self._jumps_taken = {}
        self.started = True
        self._waiting = self._entered = False
        self._leg = self._takeoff_leg = None
        self._resolve_jumps()
        if landed and not self.complete and self.items[self.current].command != C.NAV_TAKEOFF:
            height_m = max(param(params, "MIS_TAKEOFF_ALT"), self._first_height_m())
            target = (position_ned_m[0], position_ned_m[1], self._home_down_m - height_m)
            self._takeoff_leg = MissionLeg(LegKind.TAKEOFF, target)

    def take_speed_change(self) -> float | None:
        """A pending DO_CHANGE_SPEED value (m/s; -2 = default; cleared by reading), or None."""
        speed, self._speed_change = self._speed_change, None
        return speed

    def progress(self, active: bool) -> MissionProgress:
        """MISSION_CURRENT view; `active` = the vehicle flies MISSION now (armed)."""
        if not self.items:
            state = NO_MISSION
        elif self.complete:
            state = COMPLETE
        elif not self.started:
            state = NOT_STARTED
        else:
            state = ACTIVE if active else PAUSED
        return MissionProgress(
            self.current, len(self.items), state, self.reached_seq, self.reached_count
        )

    # --- per tick -----------------------------------------------------------------------------

    def update(
        self, t_s: float, position_ned_m: Vec3, landed: bool, params: Mapping[str, float]
    ) -> MissionLeg | None:
        """The leg to fly at `t_s` (None without a mission)."""
        if not self.items:
            return None
        alt_rad_m = param(params, "NAV_MC_ALT_RAD")
        if self._takeoff_leg is not None:
            if position_ned_m[2] > self._takeoff_leg.target_ned_m[2] + alt_rad_m:
                return self._takeoff_leg
            self._takeoff_leg = None
        if self.complete or self._waiting:
            return self._hold_leg(position_ned_m)
        self._resolve_jumps()
        item = self.items[self.current]
        if self.complete or item.command == C.DO_JUMP:  # the end, or a chain longer than a tick's
            return self._hold_leg(position_ned_m)
        if not self._entered:
            self._enter(item, t_s, position_ned_m, params)
        if self._done(item, t_s, position_ned_m, landed, params):
            self._finish(item)
        return self._hold_leg(position_ned_m)

    def _hold_leg(self, position_ned_m: Vec3) -> MissionLeg:
        if self._leg is None:
            self._leg = MissionLeg(LegKind.HOLD, position_ned_m)
        return self._leg

    def _first_height_m(self) -> float:
        for item in self.items[self.current :]:
            if item.command in POSITION_COMMANDS and item.command != C.NAV_LAND:
                down = item.target_ned_m[2]
                if math.isfinite(down):
                    return self._home_down_m - down
        return 0.0

    def _enter(
        self, item: PlannedItem, t_s: float, position: Vec3, params: Mapping[str, float]
    ) -> None:
        self._entered = True
        self._item_t0_s, self._reached_t_s = t_s, None
        command, target = item.command, _resolve(item.target_ned_m, position)
        if command in (C.NAV_WAYPOINT, C.NAV_LOITER_TIME):
            self._leg = MissionLeg(LegKind.GOTO, target, item.yaw_rad)
        elif command == C.NAV_TAKEOFF:
            down = item.target_ned_m[2]
            if not math.isfinite(down):
                down = self._home_down_m - param(params, "MIS_TAKEOFF_ALT")
            climb_to = (position[0], position[1], min(down, position[2]))
            self._leg = MissionLeg(LegKind.TAKEOFF, climb_to, item.yaw_rad)
        elif command == C.NAV_LAND:
            self._land_goto = _horizontal_m(target, position) > LAND_GOTO_RADIUS_M
            kind = LegKind.GOTO if self._land_goto else LegKind.LAND
            self._leg = MissionLeg(kind, (target[0], target[1], position[2]), item.yaw_rad)
        elif command == C.NAV_RETURN_TO_LAUNCH:
            self._leg = MissionLeg(LegKind.RETURN, position)
        elif command == C.NAV_DELAY:
            self._leg = MissionLeg(LegKind.HOLD, position)
        elif command == C.DO_CHANGE_SPEED:
            self._speed_change = item.speed_m_s

    def _done(
        self,
        item: PlannedItem,
        t_s: float,
        position: Vec3,
        landed: bool,
        params: Mapping[str, float],
    ) -> bool:
        command, leg = item.command, self._leg
        if command in (C.NAV_WAYPOINT, C.NAV_LOITER_TIME):
            assert leg is not None
            if self._reached_t_s is None:
                radius = item.acceptance_radius_m
                if not radius > 0.0:
                    radius = param(params, "NAV_ACC_RAD")
                vertical_m = abs(position[2] - leg.target_ned_m[2])
                if _horizontal_m(position, leg.target_ned_m) > radius or vertical_m > param(
                    params, "NAV_MC_ALT_RAD"
                ):
                    return False
                self._reached_t_s = t_s
            return t_s - self._reached_t_s >= item.hold_s
        if command == C.NAV_TAKEOFF:
            assert leg is not None
            return position[2] <= leg.target_ned_m[2] + param(params, "NAV_MC_ALT_RAD")
        if command == C.NAV_LAND and self._land_goto:
            assert leg is not None
            if _horizontal_m(position, leg.target_ned_m) <= LAND_GOTO_RADIUS_M:
                self._land_goto = False
                self._leg = MissionLeg(LegKind.LAND, leg.target_ned_m, leg.yaw_rad)
            return False
        if command in (C.NAV_LAND, C.NAV_RETURN_TO_LAUNCH):
            return landed
        if command == C.NAV_DELAY:
            return t_s - self._item_t0_s >= item.hold_s
        return True

    def _finish(self, item: PlannedItem) -> None:
        self._entered = False
        self.reached_seq = item.seq
        self.reached_count += 1
        self._waiting = not item.autocontinue
        self._advance()
        if not self._waiting:  # a held mission follows its jumps when it goes on
            self._resolve_jumps()

    def _advance(self) -> None:
        if self.current + 1 >= len(self.items):
            self.complete = True
        else:
            self.current += 1

    def _resolve_jumps(self) -> None:
        """Follow the DO_JUMPs at `current` (at most MAX_JUMPS_PER_TICK) to an item to fly."""
        for _ in range(MAX_JUMPS_PER_TICK):
            item = self.items[self.current]
            if self.complete or item.command != C.DO_JUMP:
                return
            taken = self._jumps_taken.get(item.seq, 0)
            if taken < item.jump_repeat:
                self._jumps_taken[item.seq] = taken + 1
                self.current = item.jump_seq
            else:
                self._advance()
