"""Parameter definitions as data: PX4 names clients read, `FC_*` controller, `SIH_*`/`SIM_*` plant.

PX4 names, types and defaults follow PX4's multicopter defaults (commander, navigator,
mc_pos_control, battery and simulator_sih parameter files). `SIM_*` names follow ArduPilot
SITL. Units are SI unless the unit string says otherwise (deg where PX4/ArduPilot use deg).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from fcsitl.params.store import ParamDef, ParamType, ParamValue

I, F = ParamType.INT32, ParamType.REAL32

# Controller registry names in FC_CTRL index order (the service may pass its own list).
DEFAULT_CONTROLLER_NAMES: tuple[str, ...] = (
    "nptsm2",
    "nptsm1",
    "ptsm",
    "ntsmc",
    "nftsmc-eso",
    "nftsmc",
    "pd-eso",
    "pid",
    "et-adrc",
    "dsc-nn",
    "backstepping-ao",
)
DEFAULT_CONTROLLER = "nptsm2"


def _d(
    name: str,
    ptype: ParamType,
    default: ParamValue,
    low: ParamValue,
    high: ParamValue,
    unit: str = "",
    text: str = "",
    reboot: bool = False,
    live: bool = True,
) -> ParamDef:
    return ParamDef(name, ptype, default, low, high, unit, text, reboot, live)


PX4_DEFINITIONS: tuple[ParamDef, ...] = (
    # navigator / takeoff / return
    _d("MIS_TAKEOFF_ALT", F, 2.5, 0.0, 80.0, "m", "Default takeoff altitude above home"),
    _d("NAV_MC_ALT_RAD", F, 0.8, 0.05, 5.0, "m", "Altitude acceptance radius (multicopter)"),
    _d("NAV_ACC_RAD", F, 10.0, 0.05, 200.0, "m", "Horizontal acceptance radius of waypoints"),
    _d("MIS_DIST_1WP", F, 900.0, 0.0, 10000.0, "m", "Maximum distance of the first waypoint from home (0 off)"),
    _d("RTL_RETURN_ALT", F, 30.0, 0.0, 150.0, "m", "Return altitude above home"),
    _d("RTL_DESCEND_ALT", F, 10.0, 2.0, 100.0, "m", "Return: loiter/descend altitude"),
    _d("RTL_LAND_DELAY", F, 0.0, -1.0, 300.0, "s", "Return: hover before landing (-1 never)"),
    _d("RTL_CONE_ANG", I, 45, 0, 90, "deg", "Return: half cone angle (0 = no cone)"),
    # multicopter position control
    _d("MPC_XY_CRUISE", F, 5.0, 0.1, 20.0, "m/s", "Horizontal cruise speed in auto modes"),
    _d("MPC_XY_VEL_MAX", F, 12.0, 0.1, 20.0, "m/s", "Maximum horizontal speed"),
    _d("MPC_Z_VEL_MAX_UP", F, 3.0, 0.5, 8.0, "m/s", "Maximum ascent speed"),
    _d("MPC_Z_VEL_MAX_DN", F, 1.5, 0.5, 4.0, "m/s", "Maximum descent speed"),
    _d("MPC_ACC_HOR", F, 3.0, 0.5, 15.0, "m/s^2", "Horizontal acceleration in auto modes"),
    _d("MPC_ACC_UP_MAX", F, 4.0, 0.5, 15.0, "m/s^2", "Maximum upward acceleration"),
    _d("MPC_ACC_DOWN_MAX", F, 3.0, 0.5, 15.0, "m/s^2", "Maximum downward acceleration"),
    _d("MPC_JERK_AUTO", F, 4.0, 1.0, 80.0, "m/s^3", "Jerk limit in auto modes"),
    _d("MPC_LAND_SPEED", F, 0.7, 0.1, 4.0, "m/s", "Final landing descent speed"),
    _d("MPC_LAND_ALT1", F, 10.0, 0.0, 122.0, "m", "Below it the landing descent slows"),
    _d("MPC_LAND_ALT2", F, 5.0, 0.0, 122.0, "m", "Below it the descent is MPC_LAND_SPEED"),
    _d("MPC_TKO_SPEED", F, 1.5, 0.1, 5.0, "m/s", "Takeoff climb speed"),
    _d("MPC_TILTMAX_AIR", F, 45.0, 20.0, 89.0, "deg", "Maximum tilt in air"),
    # commander: arming, modes, failsafes
    _d("COM_OF_LOSS_T", F, 1.0, 0.0, 60.0, "s", "Offboard setpoint loss timeout"),
    _d("COM_OBL_RC_ACT", I, 0, 0, 7, "", "Offboard loss action: 0 Pos 1 Alt 2 Stab 3 RTL 4 Land 5 Hold 6 Term 7 Disarm"),
    _d("COM_DISARM_LAND", F, 2.0, -1.0, 20.0, "s", "Auto-disarm after landing (<=0 off)"),
    _d("COM_DISARM_PRFLT", F, 10.0, -1.0, 20.0, "s", "Auto-disarm without takeoff (<=0 off)"),
    _d("COM_RC_IN_MODE", I, 4, 0, 4, "", "Manual control input (4 = disabled)"),
    _d("COM_RC_LOSS_T", F, 0.5, 0.0, 35.0, "s", "Manual control loss timeout"),
    _d("NAV_RCL_ACT", I, 2, 0, 6, "", "Manual control loss action: 0 off 1 Hold 2 RTL 3 Land 5 Term 6 Disarm"),
    _d("NAV_DLL_ACT", I, 0, 0, 6, "", "Datalink loss action: 0 off 1 Hold 2 RTL 3 Land 5 Term 6 Disarm"),
    _d("COM_DL_LOSS_T", I, 10, 5, 300, "s", "Datalink (GCS heartbeat) loss timeout"),
    _d("COM_LOW_BAT_ACT", I, 0, 0, 3, "", "Battery failsafe: 0 warn 2 Land 3 RTL then Land"),
    _d("COM_ARM_WO_GPS", I, 1, 0, 2, "", "Arming without GNSS: 0 deny, 1 allow"),
    _d("COM_FAIL_ACT_T", F, 5.0, 0.0, 25.0, "s", "Hold delay before a failsafe action"),
    _d("COM_ACT_FAIL_ACT", I, 0, 0, 4, "", "Actuator failure action: 0 warn 1 Hold 2 Land 3 RTL 4 Term"),
    _d("FC_ACT_FAIL_THR", F, 0.5, 0.05, 2.0, "", "Actuator failure: observer thrust deviation / hover thrust per motor"),
    _d("FC_ACT_FAIL_T", F, 0.5, 0.0, 10.0, "s", "Actuator failure: time above FC_ACT_FAIL_THR before it is declared"),
    # geofence
    _d("GF_ACTION", I, 2, 0, 5, "", "Geofence action: 0 none 1 warn 2 Hold 3 RTL 4 Term 5 Land"),
    _d("GF_MAX_HOR_DIST", F, 0.0, 0.0, 10000.0, "m", "Maximum horizontal distance from home (0 off)"),
    _d("GF_MAX_VER_DIST", F, 0.0, 0.0, 10000.0, "m", "Maximum height above home (0 off)"),
    # battery
    _d("BAT_LOW_THR", F, 0.15, 0.12, 0.5, "", "Low battery threshold (fraction)"),
    _d("BAT_CRIT_THR", F, 0.07, 0.05, 0.5, "", "Critical battery threshold (fraction)"),
    _d("BAT_EMERGEN_THR", F, 0.05, 0.03, 0.5, "", "Emergency battery threshold (fraction)"),
    # system
    _d("SYS_FAILURE_EN", I, 0, 0, 1, "", "Allow MAV_CMD_INJECT_FAILURE"),
    _d("SYS_HITL", I, 2, 0, 2, "", "Simulation mode marker (2 = SIH)", reboot=True),
    _d("SYS_AUTOSTART", I, 10040, 0, 9999999, "", "Airframe id (10040 = SIH quadrotor X)", reboot=True),
    _d("MAV_SYS_ID", I, 1, 1, 250, "", "MAVLink system id", reboot=True),
)


def fc_definitions(
    controller_names: Sequence[str] = DEFAULT_CONTROLLER_NAMES,
    default_controller: str = DEFAULT_CONTROLLER,
) -> tuple[ParamDef, ...]:
    """`FC_*` definitions; FC_CTRL indexes `controller_names` (the registry's list)."""
    if not controller_names:
        raise ValueError("controller_names must not be empty")
    default_index = (
        list(controller_names).index(default_controller)
        if default_controller in controller_names
        else 0
    )
    listing = ", ".join(f"{i} {name}" for i, name in enumerate(controller_names))
    return (
        _d("FC_CTRL", I, default_index, 0, len(controller_names) - 1, "",
           f"Controller: {listing}", reboot=True, live=False),
        _d("FC_ATT_RATE_HZ", I, 250, 50, 2000, "Hz", "Attitude loop rate", reboot=True, live=False),
        _d("FC_POS_RATE_HZ", I, 50, 10, 1000, "Hz", "Position loop rate", reboot=True, live=False),
    )


def controller_name(
    params: Mapping[str, ParamValue], controller_names: Sequence[str] = DEFAULT_CONTROLLER_NAMES
) -> str:
    """The controller name that FC_CTRL selects in `params`."""
    return controller_names[int(params["FC_CTRL"])]


SIH_DEFINITIONS: tuple[ParamDef, ...] = (
    _d("SIH_MASS", F, 1.0, 0.01, 100.0, "kg", "Vehicle mass"),
    _d("SIH_IXX", F, 0.025, 0.0, 100.0, "kg m^2", "Inertia about body x"),
    _d("SIH_IYY", F, 0.025, 0.0, 100.0, "kg m^2", "Inertia about body y"),
    _d("SIH_IZZ", F, 0.03, 0.0, 100.0, "kg m^2", "Inertia about body z"),
    _d("SIH_IXY", F, 0.0, -100.0, 100.0, "kg m^2", "Inertia product xy"),
    _d("SIH_IXZ", F, 0.0, -100.0, 100.0, "kg m^2", "Inertia product xz"),
    _d("SIH_IYZ", F, 0.0, -100.0, 100.0, "kg m^2", "Inertia product yz"),
    _d("SIH_T_MAX", F, 5.0, 0.0, 100.0, "N", "Maximum thrust per rotor"),
    _d("SIH_Q_MAX", F, 0.1, 0.0, 10.0, "N m", "Maximum reaction torque per rotor"),
    _d("SIH_L_ROLL", F, 0.2, 0.0, 2.0, "m", "Roll arm length"),
    _d("SIH_L_PITCH", F, 0.2, 0.0, 2.0, "m", "Pitch arm length"),
    _d("SIH_KDV", F, 1.0, 0.0, 10.0, "N/(m/s)", "Linear translational drag"),
    _d("SIH_KDW", F, 0.025, 0.0, 10.0, "N m/(rad/s)", "Rotational damping"),
    _d("SIH_T_TAU", F, 0.05, 0.0, 1.0, "s", "Rotor first-order time constant"),
    _d("SIH_LOC_LAT0", F, 47.397742, -90.0, 90.0, "deg", "Home latitude (float32: ~0.5 m resolution)", reboot=True),
    _d("SIH_LOC_LON0", F, 8.545594, -180.0, 180.0, "deg", "Home longitude (float32)", reboot=True),
    _d("SIH_LOC_H0", F, 488.0, -420.0, 8848.0, "m", "Home altitude AMSL", reboot=True),
    _d("SIH_WIND_N", F, 0.0, -30.0, 30.0, "m/s", "Constant wind, north component"),
    _d("SIH_WIND_E", F, 0.0, -30.0, 30.0, "m/s", "Constant wind, east component"),
    _d("SIH_VEHICLE_TYPE", I, 0, 0, 0, "", "Vehicle type (0 = quadrotor)", reboot=True),
    _d("SIM_RATE_HZ", I, 1000, 100, 10000, "Hz", "Plant integration rate", reboot=True, live=False),
)

SIM_DEFINITIONS: tuple[ParamDef, ...] = (
    _d("SIM_WIND_SPD", F, 0.0, 0.0, 50.0, "m/s", "Wind speed"),
    _d("SIM_WIND_DIR", F, 180.0, 0.0, 360.0, "deg", "Direction the wind comes from"),
    _d("SIM_WIND_TURB", F, 0.0, 0.0, 20.0, "m/s", "Turbulence amplitude"),
    _d("SIM_WIND_TC", F, 5.0, 0.0, 100.0, "s", "Turbulence time constant"),
    _d("SIM_WIND_DIR_Z", F, 0.0, -90.0, 90.0, "deg", "Vertical wind angle (0 = horizontal)"),
    _d("SIM_WIND_T", I, 0, 0, 2, "", "Wind altitude profile: 0 square law, 1 none, 2 linear"),
    _d("SIM_WIND_T_ALT", F, 60.0, 0.0, 1000.0, "m", "Altitude of full wind speed"),
    _d("SIM_WIND_T_COEF", F, 0.01, 0.0, 1.0, "", "Linear wind profile coefficient"),
    _d("SIM_ENGINE_FAIL", I, 0, 0, 255, "", "Bitmask of failed motors (bit 0 = motor 1)"),
    _d("SIM_ENGINE_MUL", F, 0.0, 0.0, 1.0, "", "Thrust factor of the motors in SIM_ENGINE_FAIL"),
    _d("SIM_WRONG_MUL", F, 0.7, 0.0, 1.0, "", "Thrust factor of a motor injected WRONG (INJECT_FAILURE)"),
    _d("SIM_DIST_FN", F, 0.0, -50.0, 50.0, "N", "Constant disturbance force, north"),
    _d("SIM_DIST_FE", F, 0.0, -50.0, 50.0, "N", "Constant disturbance force, east"),
    _d("SIM_DIST_FD", F, 0.0, -50.0, 50.0, "N", "Constant disturbance force, down"),
    _d("SIM_DIST_TX", F, 0.0, -5.0, 5.0, "N m", "Constant disturbance torque, body x (FRD)"),
    _d("SIM_DIST_TY", F, 0.0, -5.0, 5.0, "N m", "Constant disturbance torque, body y (FRD)"),
    _d("SIM_DIST_TZ", F, 0.0, -5.0, 5.0, "N m", "Constant disturbance torque, body z (FRD)"),
)


def default_definitions(
    controller_names: Sequence[str] = DEFAULT_CONTROLLER_NAMES,
    default_controller: str = DEFAULT_CONTROLLER,
) -> tuple[ParamDef, ...]:
    """Every built-in definition (PX4 names, FC_*, SIH_*, SIM_*)."""
    return (
        PX4_DEFINITIONS
        + fc_definitions(controller_names, default_controller)
        + SIH_DEFINITIONS
        + SIM_DEFINITIONS
    )
