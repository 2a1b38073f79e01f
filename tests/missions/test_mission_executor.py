"""Mission mode on synthetic time: the vehicle logic with a fake controller and a point mass."""

from __future__ import annotations

import math

from fcsitl.geo import GeoPoint, ned_to_geodetic
from fcsitl.vehicle.interface import FlightMode, LandedState, MavResult, MissionItem
from fcsitl.vehicle.mission import ACTIVE, COMPLETE, NO_MISSION, NOT_STARTED, PAUSED
from vehicle.harness import HOME, Sim

NAN = math.nan
WP, LOITER, RTL, LAND, TAKEOFF, DELAY, JUMP, SPEED = 16, 19, 20, 21, 22, 93, 177, 178
HOME_GEO = GeoPoint(HOME.latitude_deg, HOME.longitude_deg, HOME.altitude_amsl_m)


def at(seq: int, command: int, north: float, east: float, height: float, **fields) -> MissionItem:
    point = ned_to_geodetic((north, east, 0.0), HOME_GEO)
    return MissionItem(seq, command, point.latitude_deg, point.longitude_deg,
                       HOME.altitude_amsl_m + height, **fields)


def do(seq: int, command: int, **fields) -> MissionItem:
    return MissionItem(seq, command, **fields)


def texts(sim: Sim) -> list[str]:
    return [e.text for e in sim.vehicle.drain_events()]


def reached_log(sim: Sim, predicate, timeout_s: float) -> list[int]:
    """Step until `predicate(sim)`; the seqs of MISSION_ITEM_REACHED in order (one per change)."""
    seen, count = [], sim.vehicle.mission_progress().reached_count
    start = sim.t_s
    while not predicate(sim):
        assert sim.t_s - start < timeout_s, f"not reached within {timeout_s} s; seen {seen}"
        sim.tick()
        progress = sim.vehicle.mission_progress()
        assert progress.reached_count - count in (0, 1)  # at most one item per tick
        if progress.reached_count != count:
            count = progress.reached_count
            seen.append(progress.reached_seq)
    return seen


def test_mission_mode_needs_a_mission_and_reports_no_mission() -> None:
    sim = Sim()
    outcome = sim.vehicle.set_mode(FlightMode.MISSION)
    assert outcome.result == MavResult.TEMPORARILY_REJECTED and "no valid mission" in outcome.reason
    assert sim.vehicle.mission_progress().state == NO_MISSION
    assert sim.vehicle.set_mission_current(0).result == MavResult.DENIED


def test_full_mission_from_the_ground_takes_off_flies_lands_and_disarms() -> None:
    sim = Sim()
    items = (
        at(0, WP, 0.0, 0.0, 5.0, acceptance_radius_m=0.5),
        do(1, SPEED, speed_m_s=2.0),
        at(2, WP, 10.0, 0.0, 5.0, hold_s=2.0, acceptance_radius_m=0.5, yaw_rad=math.pi / 2),
        at(3, LOITER, 10.0, 10.0, 8.0, hold_s=1.0, acceptance_radius_m=0.5),
        do(4, DELAY, hold_s=1.5),
        do(5, RTL),
    )
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.mission_progress().state == NOT_STARTED
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    assert sim.vehicle.arm(force=False).accepted
    sim.tick()
    assert sim.vehicle.landed_state() in (LandedState.ON_GROUND, LandedState.TAKEOFF)
    assert sim.vehicle.mission_progress().state == ACTIVE
    sim.run_until(lambda s: s.vehicle.landed_state() == LandedState.TAKEOFF, 2.0)
    sim.run_until(lambda s: s.height_m > 4.0, 20.0)
    assert sim.vehicle.mission_progress().reached_count == 0  # the implicit takeoff is no item
    seen = reached_log(sim, lambda s: s.vehicle.mission_progress().reached_seq == 2, 60.0)
    assert seen == [0, 1, 2]
    assert math.hypot(sim.p[0] - 10.0, sim.p[1]) < 0.5 and abs(sim.height_m - 5.0) < 0.8
    assert sim.ctrl.setpoint.yaw_rad == math.pi / 2
    speeds = []

    def loiter_done(s: Sim) -> bool:
        speeds.append(math.hypot(s.v[0], s.v[1]))
        return s.vehicle.mission_progress().current_seq == 4

    assert reached_log(sim, loiter_done, 60.0) == [3]
    assert 1.8 < max(speeds) <= 2.05  # DO_CHANGE_SPEED 2 m/s instead of MPC_XY_CRUISE 5 m/s
    seen = reached_log(sim, lambda s: not s.vehicle.armed, 120.0)
    assert seen == [4, 5]
    progress = sim.vehicle.mission_progress()
    assert progress.state == COMPLETE and progress.total == 6
    assert math.hypot(sim.p[0], sim.p[1]) < 0.5 and sim.height_m == 0.0
    assert "Mission finished" in texts(sim)


def test_takeoff_item_land_item_and_restart_after_completion() -> None:
    sim = Sim()
    items = (
        do(0, TAKEOFF, altitude_amsl_m=HOME.altitude_amsl_m + 4.0),
        at(1, WP, 5.0, 0.0, 4.0, acceptance_radius_m=1.0),
        at(2, LAND, 5.0, 5.0, NAN),
    )
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.arm(force=False).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    seen = reached_log(sim, lambda s: not s.vehicle.armed, 90.0)
    assert seen == [0, 1, 2]
    assert math.hypot(sim.p[0] - 5.0, sim.p[1] - 5.0) < 0.3
    assert sim.vehicle.mission_progress().state == COMPLETE
    assert sim.vehicle.arm(force=False).accepted  # re-armed on the ground: restart from item 0
    sim.tick()
    progress = sim.vehicle.mission_progress()
    assert progress.state == ACTIVE and progress.current_seq == 0


def test_last_waypoint_held_when_mission_ends_in_the_air_and_pause_resume() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    items = (at(0, WP, 6.0, 0.0, 3.0, acceptance_radius_m=0.3), at(1, WP, 6.0, 6.0, 3.0))
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    sim.run_until(lambda s: s.vehicle.mission_progress().current_seq == 1, 30.0)
    assert sim.vehicle.set_mode(FlightMode.HOLD).accepted
    sim.tick()
    assert sim.vehicle.mission_progress().state == PAUSED
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    sim.run_until(lambda s: s.vehicle.mission_progress().state == COMPLETE, 30.0)
    sim.run(5.0)
    assert math.hypot(sim.p[0] - 6.0, sim.p[1] - 6.0) < 0.2 and sim.vehicle.armed
    assert sim.vehicle.effective_mode() == FlightMode.MISSION


def test_set_current_jumps_and_clearing_in_flight_holds() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    items = (at(0, WP, 30.0, 0.0, 3.0), at(1, WP, 0.0, 4.0, 3.0, acceptance_radius_m=0.3))
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    sim.run(1.0)
    assert sim.vehicle.set_mission_current(1).accepted
    assert sim.vehicle.set_mission_current(2).result == MavResult.DENIED
    sim.run_until(lambda s: s.vehicle.mission_progress().state == COMPLETE, 30.0)
    assert sim.p[0] < 3.0  # never went on to 30 m north
    assert sim.vehicle.set_mission(()).accepted
    assert sim.vehicle.effective_mode() == FlightMode.HOLD
    assert sim.vehicle.mission_progress().state == NO_MISSION


def test_first_waypoint_too_far_refused_and_mission_kept() -> None:
    sim = Sim(MIS_DIST_1WP=100.0)
    kept = (at(0, WP, 5.0, 0.0, 3.0),)
    assert sim.vehicle.set_mission(kept).accepted
    outcome = sim.vehicle.set_mission((do(0, SPEED, speed_m_s=3.0), at(1, WP, 150.0, 0.0, 3.0)))
    assert outcome.result == MavResult.DENIED and "MIS_DIST_1WP" in outcome.reason
    assert sim.vehicle.mission_progress().total == 1


def test_do_jump_repeats_its_loop_then_goes_on_and_restarts_with_the_mission() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    items = (
        at(0, WP, 4.0, 0.0, 3.0, acceptance_radius_m=0.5),
        at(1, WP, 4.0, 4.0, 3.0, acceptance_radius_m=0.5),
        do(2, JUMP, jump_seq=0, jump_repeat=2),
        at(3, WP, 0.0, 4.0, 3.0, acceptance_radius_m=0.5),
        do(4, JUMP, jump_seq=3, jump_repeat=0),  # a jump taken 0 times is passed over
    )
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    current_seen = []

    def done(s: Sim) -> bool:
        seq = s.vehicle.mission_progress().current_seq
        if not current_seen or current_seen[-1] != seq:
            current_seen.append(seq)
        return s.vehicle.mission_progress().state == COMPLETE

    assert reached_log(sim, done, 120.0) == [0, 1, 0, 1, 0, 1, 3]  # jumps are no reached items
    assert current_seen == [0, 1, 0, 1, 0, 1, 3, 4]  # a DO_JUMP is never current in flight; 4 = the end
    assert math.hypot(sim.p[0], sim.p[1] - 4.0) < 0.5
    assert sim.vehicle.set_mission(items).accepted  # a new upload starts the counts again
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    assert reached_log(sim, lambda s: s.vehicle.mission_progress().state == COMPLETE, 120.0) == [
        0, 1, 0, 1, 0, 1, 3]


def _fly_jump_chain(repeat: int) -> tuple[list[int], list[int]]:
    """(reached seqs, current seqs seen) of WP 0, JUMP 1 -> 2, JUMP 2 -> 1, WP 3 (both `repeat`)."""
    sim = Sim()
    sim.arm_and_takeoff()
    items = (
        at(0, WP, 4.0, 0.0, 3.0, acceptance_radius_m=0.5),
        do(1, JUMP, jump_seq=2, jump_repeat=repeat),
        do(2, JUMP, jump_seq=1, jump_repeat=repeat),
        at(3, WP, 0.0, 4.0, 3.0, acceptance_radius_m=0.5),
    )
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    current_seen: list[int] = []

    def done(s: Sim) -> bool:
        current_seen.append(s.vehicle.mission_progress().current_seq)
        return s.vehicle.mission_progress().state == COMPLETE

    reached = reached_log(sim, done, 120.0)
    assert math.hypot(sim.p[0], sim.p[1] - 4.0) < 0.5
    return reached, [seq for i, seq in enumerate(current_seen) if i == 0 or current_seen[i - 1] != seq]


def test_a_chain_of_jumps_is_followed_within_the_tick_that_reaches_it() -> None:
    reached, current = _fly_jump_chain(repeat=2)  # 1->2->1->2->1, then both exhausted: 6 steps
    assert reached == [0, 3] and current == [0, 3]


def test_a_chain_longer_than_a_tick_goes_on_next_tick_and_completes() -> None:
    reached, current = _fly_jump_chain(repeat=6)  # 12 jumps and 2 steps on: two ticks
    assert reached == [0, 3]
    assert current[0] == 0 and current[-1] == 3 and len(current) == 3 and current[1] in (1, 2)


def test_a_mission_starting_on_a_jump_takes_off_for_the_item_it_jumps_to() -> None:
    sim = Sim()
    items = (
        do(0, JUMP, jump_seq=2, jump_repeat=1),
        at(1, WP, 0.0, 0.0, 40.0),  # never flown first: no implicit climb to 40 m
        do(2, TAKEOFF, altitude_amsl_m=HOME.altitude_amsl_m + 4.0),
        at(3, WP, 4.0, 0.0, 4.0, acceptance_radius_m=0.5),
    )
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    assert sim.vehicle.arm(force=False).accepted
    sim.tick()
    assert sim.vehicle.mission_progress().current_seq == 2  # the jump was taken on entering MISSION
    heights = []
    seen = reached_log(sim, lambda s: heights.append(s.height_m) or s.vehicle.mission_progress().reached_seq == 3, 60.0)
    assert seen == [2, 3] and max(heights) < 5.0


def test_a_held_mission_keeps_its_jump_for_when_it_goes_on() -> None:
    sim = Sim()
    sim.arm_and_takeoff()
    items = (
        at(0, WP, 4.0, 0.0, 3.0, acceptance_radius_m=0.5),
        at(1, WP, 4.0, 4.0, 3.0, acceptance_radius_m=0.5, autocontinue=False),
        do(2, JUMP, jump_seq=0, jump_repeat=1),
        at(3, WP, 0.0, 4.0, 3.0, acceptance_radius_m=0.5),
    )
    assert sim.vehicle.set_mission(items).accepted
    assert sim.vehicle.set_mode(FlightMode.MISSION).accepted
    assert reached_log(sim, lambda s: s.vehicle.mission_progress().reached_seq == 1, 60.0) == [0, 1]
    sim.run(2.0)
    assert sim.vehicle.mission_progress().current_seq == 2  # held after item 1: the jump waits
    assert sim.vehicle.set_mission_current(2).accepted  # go on: the jump is taken now
    assert reached_log(sim, lambda s: s.vehicle.mission_progress().reached_count == 4, 60.0) == [0, 1]
    sim.run(2.0)  # back to 0, then held again after 1
    assert sim.vehicle.mission_progress().current_seq == 2
    assert sim.vehicle.set_mission_current(2).accepted  # the jump is spent: on to 3
    assert reached_log(sim, lambda s: s.vehicle.mission_progress().state == COMPLETE, 60.0) == [3]


def test_a_jump_to_itself_or_outside_the_mission_is_refused_and_the_mission_kept() -> None:
    sim = Sim()
    kept = (at(0, WP, 5.0, 0.0, 3.0),)
    assert sim.vehicle.set_mission(kept).accepted
    for target in (1, 2, -1):
        outcome = sim.vehicle.set_mission((at(0, WP, 5.0, 0.0, 3.0), do(1, JUMP, jump_seq=target, jump_repeat=1)))
        assert outcome.result == MavResult.DENIED
        assert f"DO_JUMP item 1 jumps to {target}, not another item of 0..1" in outcome.reason
    assert sim.vehicle.mission_progress().total == 1
