"""The PX4 parameters the vehicle logic reads, with their PX4 multicopter defaults.

The parameter store serves these names; the vehicle reads them from a `Mapping[str, float]`
on every use, so a live PARAM_SET applies at once. A name missing from the mapping falls back
to the default below. Units follow PX4 (m, m/s, m/s^2, s, fractions 0..1, enums as floats).
"""

from __future__ import annotations

from collections.abc import Mapping

VEHICLE_PARAM_DEFAULTS: dict[str, float] = {
    # takeoff / landing / return (navigator, mc_pos_control; RTL values from rc.mc_defaults)
    "MIS_TAKEOFF_ALT": 2.5,  # m above home
    "NAV_MC_ALT_RAD": 0.8,  # m, altitude acceptance radius (takeoff done)
    "NAV_ACC_RAD": 10.0,  # m, horizontal acceptance radius of mission waypoints
    "MIS_DIST_1WP": 900.0,  # m, first mission waypoint at most this far from home; 0 = no check
    "RTL_RETURN_ALT": 30.0,  # m above home
    "RTL_DESCEND_ALT": 10.0,  # m above home
    "RTL_LAND_DELAY": 0.0,  # s hover at RTL_DESCEND_ALT before landing; -1 = never land
    "RTL_CONE_ANG": 45.0,  # deg half-angle of the return-altitude cone; 0 = no cone
    "MPC_XY_CRUISE": 5.0,  # m/s horizontal speed in auto modes
    "MPC_XY_VEL_MAX": 12.0,  # m/s
    "MPC_Z_VEL_MAX_UP": 3.0,  # m/s
    "MPC_Z_VEL_MAX_DN": 1.5,  # m/s
    "MPC_ACC_HOR": 3.0,  # m/s^2 horizontal acceleration in auto modes
    "MPC_ACC_UP_MAX": 4.0,  # m/s^2
    "MPC_ACC_DOWN_MAX": 3.0,  # m/s^2
    "MPC_JERK_AUTO": 4.0,  # m/s^3 jerk limit in auto modes
    "MPC_LAND_SPEED": 0.7,  # m/s final descent
    "MPC_LAND_ALT1": 10.0,  # m above home: below it the descent slows down
    "MPC_LAND_ALT2": 5.0,  # m above home: below it the descent is MPC_LAND_SPEED
    "MPC_TKO_SPEED": 1.5,  # m/s
    # commander
    "COM_OF_LOSS_T": 1.0,  # s
    # 0 Position, 1 Altitude, 2 Stabilized, 3 Return, 4 Land, 5 Hold, 6 Terminate, 7 Disarm
    "COM_OBL_RC_ACT": 0.0,
    "COM_DISARM_LAND": 2.0,  # s, <= 0 disables
    "COM_DISARM_PRFLT": 10.0,  # s, <= 0 disables
    "COM_RC_IN_MODE": 4.0,  # 4 = manual control disabled (SITL without RC)
    "NAV_DLL_ACT": 0.0,  # 0 Disabled, 1 Hold, 2 Return, 3 Land, 5 Terminate, 6 Disarm
    "COM_DL_LOSS_T": 10.0,  # s
    "COM_LOW_BAT_ACT": 0.0,  # 0 Warning, 2 Land, 3 Return at critical / Land at emergency
    "COM_ARM_WO_GPS": 1.0,  # 0 deny arming without GNSS, 1/2 allow
    "COM_FAIL_ACT_T": 5.0,  # s Hold before the failsafe action; 0 disables the delay
    "COM_ACT_FAIL_ACT": 0.0,  # 0 Warning, 1 Hold, 2 Land, 3 Return, 4 Terminate
    # geofence (navigator/geofence_params.yaml)
    "GF_ACTION": 2.0,  # 0 None, 1 Warning, 2 Hold, 3 Return, 4 Terminate, 5 Land
    "GF_MAX_HOR_DIST": 0.0,  # m from home, 0 = off
    "GF_MAX_VER_DIST": 0.0,  # m above home, 0 = off
    # battery (battery_params)
    "BAT_LOW_THR": 0.15,
    "BAT_CRIT_THR": 0.07,
    "BAT_EMERGEN_THR": 0.05,
}


def param(params: Mapping[str, float], name: str) -> float:
    """Current value of parameter `name` as float (the default when the store lacks it)."""
    value = params.get(name)
    return VEHICLE_PARAM_DEFAULTS[name] if value is None else float(value)
