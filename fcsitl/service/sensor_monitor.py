"""From plant sensor samples to the vehicle's health, GPS fix and battery inputs.

Truthful health: a sensor is healthy while it keeps delivering samples; one that has been
silent for longer than `timeout_s` of sim time (failed, or injected OFF) is reported unhealthy,
which SYS_STATUS and the pre-arm checks then show.
"""

from __future__ import annotations

import math

from fcsitl.vehicle.interface import BatteryState, GpsFix, SensorHealth
from sim.sensors import SensorReadings

NAMES: tuple[str, ...] = SensorReadings._fields  # ("imu", "gps", "baro", "mag", "battery")


class SensorMonitor:
    """Keeps the latest sample and its time per sensor."""

    def __init__(self, timeout_s: float = 0.5) -> None:
        self.timeout_s = timeout_s
        self._last_t = dict.fromkeys(NAMES, -math.inf)
        self._gps = None
        self._battery = None
        self._alive_now: tuple[bool, ...] = ()
        self.version = 0  # changes whenever health, the GPS fix or the battery reading may have

    def update(self, t_s: float, readings: SensorReadings) -> None:
        """Record the samples that arrived at this poll (sim time t_s)."""
        last_t = self._last_t
        for name, sample in zip(NAMES, readings):  # SensorReadings is in NAMES order
            if sample is not None:
                last_t[name] = sample.t_s
        if readings.gps is not None:
            self._gps = readings.gps
            self.version += 1
        if readings.battery is not None:
            self._battery = readings.battery
            self.version += 1
        timeout = self.timeout_s
        alive = tuple(t_s - last_t[name] <= timeout for name in NAMES)
        if alive != self._alive_now:
            self._alive_now = alive
            self.version += 1

    def _alive(self, name: str, t_s: float) -> bool:
        return t_s - self._last_t[name] <= self.timeout_s

    def health(self, t_s: float) -> SensorHealth:
        imu = self._alive("imu", t_s)
        gps = self._alive("gps", t_s) and self._gps is not None and self._gps.fix_type >= 3
        battery = self._alive("battery", t_s)
        baro = self._alive("baro", t_s)
        mag = self._alive("mag", t_s)
        return SensorHealth(
            gyro=imu, accel=imu, mag=mag, baro=baro, gps=gps, battery=battery,
            motors=True, prearm_ok=imu and baro and mag and battery,
        )

    def gps_fix(self, t_s: float) -> GpsFix | None:
        """The latest fix, or None while the GPS is silent."""
        g = self._gps
        if g is None or not self._alive("gps", t_s):
            return None
        return GpsFix(
            fix_type=g.fix_type, satellites_visible=g.satellites, latitude_deg=g.latitude_deg,
            longitude_deg=g.longitude_deg, altitude_amsl_m=g.altitude_m, eph_m=g.eph_m,
            epv_m=g.epv_m, velocity_ned_m_s=g.velocity_ned_m_s,
        )

    def battery(self, t_s: float) -> BatteryState:
        """The latest reading; a silent battery monitor reads as empty (PX4 battery OFF)."""
        b = self._battery
        if b is None or not self._alive("battery", t_s):
            return BatteryState(voltage_V=0.0, current_A=0.0, remaining_fraction=0.0, consumed_Ah=math.nan)
        return BatteryState(b.voltage_V, b.current_A, b.remaining, b.consumed_Ah)
