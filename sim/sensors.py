"""Sensor samples from plant truth, with seeded noise and constant bias, at configured rates.

IMU   specific force f = R^T (a - g e_down) in FRD (m/s^2; reads (0, 0, -g) at rest) and
      gyro = omega_frd (rad/s), each + bias + N(0, sigma^2) per sample.
GPS   geodetic lat/lon (deg) / alt (m AMSL) from NED position about a home point via
      sim/geodesy.py (exact WGS-84), NED velocity; noise on NED position and velocity; fix type 3,
      satellites, eph/epv (m) as configured.
Baro  pressure altitude (m AMSL) + noise, pressure from the ISA troposphere formula
      p = 101325 (1 - 2.25577e-5 h)^5.25588 Pa, temperature 15 C - 6.5 K/km.
Mag   constant earth field NED (gauss) rotated into FRD + noise.
Battery  the plant's battery reading.
A sensor with an active "off" fault (sim/faults.py) produces no samples. Sample times are
k / rate_hz on the simulated clock (integer counters, no drift). Noise standard deviations
are per sample (not densities).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from pydantic import Field

from sim.battery import BatterySample
from sim.config_io import StrictModel
from sim.faults import FaultSet, FaultUnit
from sim.geodesy import LocalTangentPlane
from sim.plant import Plant
from sim.types import TruthState, Vec3



class ImuConfig(StrictModel):
    rate_hz: float = Field(default=250.0, gt=0.0, le=10000.0)
    accel_noise_m_s2: float = Field(default=0.0, ge=0.0, le=100.0)
    gyro_noise_rad_s: float = Field(default=0.0, ge=0.0, le=10.0)
    accel_bias_m_s2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gyro_bias_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)


class GpsConfig(StrictModel):
    rate_hz: float = Field(default=10.0, gt=0.0, le=100.0)
    position_noise_m: float = Field(default=0.0, ge=0.0, le=100.0)
    velocity_noise_m_s: float = Field(default=0.0, ge=0.0, le=10.0)
    satellites: int = Field(default=12, ge=0, le=64)
    eph_m: float = Field(default=0.5, ge=0.0, le=1000.0)
    epv_m: float = Field(default=0.8, ge=0.0, le=1000.0)


class BaroConfig(StrictModel):
    rate_hz: float = Field(default=50.0, gt=0.0, le=1000.0)
    altitude_noise_m: float = Field(default=0.0, ge=0.0, le=100.0)
    altitude_bias_m: float = Field(default=0.0, ge=-1.0e3, le=1.0e3)


class MagConfig(StrictModel):
    rate_hz: float = Field(default=50.0, gt=0.0, le=1000.0)
    field_ned_gauss: tuple[float, float, float] = (0.21, 0.015, 0.42)  # about Zurich (PX4 home)
    noise_gauss: float = Field(default=0.0, ge=0.0, le=10.0)


class BatteryMonitorConfig(StrictModel):
    rate_hz: float = Field(default=10.0, gt=0.0, le=1000.0)


class HomeConfig(StrictModel):
    """Geodetic home (PX4 SITL default: 47.397742 N, 8.545594 E, 488 m AMSL)."""

    latitude_deg: float = Field(default=47.397742, ge=-90.0, le=90.0)
    longitude_deg: float = Field(default=8.545594, ge=-180.0, le=180.0)
    altitude_m: float = Field(default=488.0, ge=-500.0, le=9000.0)


class SensorsConfig(StrictModel):
    home: HomeConfig = HomeConfig()
    imu: ImuConfig = ImuConfig()
    gps: GpsConfig = GpsConfig()
    baro: BaroConfig = BaroConfig()
    mag: MagConfig = MagConfig()
    battery: BatteryMonitorConfig = BatteryMonitorConfig()


class ImuSample(NamedTuple):
    t_s: float
    specific_force_frd_m_s2: Vec3
    angular_velocity_frd_rad_s: Vec3


class GpsSample(NamedTuple):
    t_s: float
    latitude_deg: float
    longitude_deg: float
    altitude_m: float
    velocity_ned_m_s: Vec3
    fix_type: int
    satellites: int
    eph_m: float
    epv_m: float


class BaroSample(NamedTuple):
    t_s: float
    pressure_Pa: float
    altitude_m: float
    temperature_C: float


class MagSample(NamedTuple):
    t_s: float
    field_frd_gauss: Vec3


class SensorReadings(NamedTuple):
    """Samples that became due at one poll; None where none was due or the sensor failed."""

    imu: ImuSample | None = None
    gps: GpsSample | None = None
    baro: BaroSample | None = None
    mag: MagSample | None = None
    battery: BatterySample | None = None


def rotate_world_to_body(q: tuple, v: Vec3) -> Vec3:
    """R(q)^T v for a unit quaternion (w, x, y, z) that rotates body into world."""
    w, x, y, z = q
    vx, vy, vz = v
    return (
        (1 - 2 * (y * y + z * z)) * vx + 2 * (x * y + w * z) * vy + 2 * (x * z - w * y) * vz,
        2 * (x * y - w * z) * vx + (1 - 2 * (x * x + z * z)) * vy + 2 * (y * z + w * x) * vz,
        2 * (x * z + w * y) * vx + 2 * (y * z - w * x) * vy + (1 - 2 * (x * x + y * y)) * vz,
    )


def isa_pressure_Pa(altitude_m: float) -> float:
    """ISA troposphere static pressure at a geopotential altitude (m)."""
    return 101325.0 * (1.0 - 2.25577e-5 * altitude_m) ** 5.25588


class _Clock:
    """Integer sample counter: due when t >= k / rate (within a nanosecond)."""

    def __init__(self, rate_hz: float) -> None:
        self.period_s = 1.0 / rate_hz
        self.k = 0
        self._next_s = -1.0e-9  # k * period_s - 1 ns: due when t_s reaches it

    def due(self, t_s: float) -> bool:
        if t_s < self._next_s:
            return False
        self.k = math.floor((t_s + 1.0e-9) / self.period_s) + 1
        self._next_s = self.k * self.period_s - 1.0e-9
        return True


class SensorSuite:
    """Samples the sensors of one plant; `poll()` after each plant step."""

    def __init__(self, plant: Plant, config: SensorsConfig, rng: np.random.Generator) -> None:
        self.plant = plant
        self.config = config
        self._rng = rng
        self._pool: list[float] = []
        self._pool_index = 0
        imu = config.imu
        self._imu_constants = (plant.airframe.gravity_m_s2, imu.accel_noise_m_s2, imu.gyro_noise_rad_s,
                               tuple(imu.accel_bias_m_s2), tuple(imu.gyro_bias_rad_s))
        home = config.home
        self._home_plane = LocalTangentPlane(home.latitude_deg, home.longitude_deg, home.altitude_m)
        # Per sensor, in SensorReadings order: its clock, the fault units that silence it, its sampler.
        self._sensors = tuple(
            (_Clock(getattr(config, name).rate_hz), units, getattr(self, f"_sample_{name}"))
            for name, units in (
                ("imu", (FaultUnit.ACCEL, FaultUnit.GYRO)),
                ("gps", (FaultUnit.GPS,)),
                ("baro", (FaultUnit.BARO,)),
                ("mag", (FaultUnit.MAG,)),
                ("battery", (FaultUnit.BATTERY,)),
            )
        )

    @property
    def faults(self) -> FaultSet:
        return self.plant.faults

    _POOL_SIZE = 3 * 1024

    def _noise(self, sigma: float, n: int = 3) -> tuple:
        """n independent N(0, sigma^2) draws, taken from a pre-drawn pool of standard normals
        (one generator call per 1024 samples instead of one per sample; still deterministic)."""
        if sigma <= 0.0:
            return (0.0,) * n
        if self._pool_index + n > len(self._pool):
            self._pool = self._rng.standard_normal(self._POOL_SIZE).tolist()
            self._pool_index = 0
        i = self._pool_index
        self._pool_index = i + n
        if n == 3:
            a, b, c = self._pool[i:i + 3]
            return (sigma * a, sigma * b, sigma * c)
        return tuple(sigma * v for v in self._pool[i:i + n])

    def poll(self) -> SensorReadings:
        """Samples due at the plant's current time (a sensor with an active OFF fault is silent)."""
        truth = self.plant.truth
        t = truth.t_s
        faults = self.plant.faults
        check_faults = len(faults) > 0
        samples = []
        for clock, units, sample in self._sensors:
            if clock.due(t) and not (check_faults and any(faults.is_failed(u, 1, t) for u in units)):
                samples.append(sample(truth))
            else:
                samples.append(None)
        return SensorReadings(*samples)

    def _sample_imu(self, truth: TruthState) -> ImuSample:
        g, accel_sigma, gyro_sigma, (bax, bay, baz), (bgx, bgy, bgz) = self._imu_constants
        an, ae, ad = truth.acceleration_ned_m_s2
        fx, fy, fz = rotate_world_to_body(truth.quaternion_wxyz, (an, ae, ad - g))
        nax, nay, naz = self._noise(accel_sigma)
        ngx, ngy, ngz = self._noise(gyro_sigma)
        p, q, r = truth.angular_velocity_frd_rad_s
        return ImuSample(
            truth.t_s,
            (fx + bax + nax, fy + bay + nay, fz + baz + naz),
            (p + bgx + ngx, q + bgy + ngy, r + bgz + ngz),
        )

    def _sample_gps(self, truth: TruthState) -> GpsSample:
        c = self.config.gps
        n, e, d = (p + w for p, w in zip(truth.position_ned_m, self._noise(c.position_noise_m)))
        lat, lon, alt = self._home_plane.to_geodetic(n, e, d)
        vel = tuple(v + w for v, w in zip(truth.velocity_ned_m_s, self._noise(c.velocity_noise_m_s)))
        return GpsSample(truth.t_s, lat, lon, alt, vel, 3, c.satellites, c.eph_m, c.epv_m)

    def _sample_baro(self, truth: TruthState) -> BaroSample:
        c = self.config.baro
        alt = self.config.home.altitude_m - truth.position_ned_m[2] + c.altitude_bias_m
        alt += self._noise(c.altitude_noise_m, 1)[0]
        return BaroSample(truth.t_s, isa_pressure_Pa(alt), alt, 15.0 - 0.0065 * alt)

    def _sample_mag(self, truth: TruthState) -> MagSample:
        c = self.config.mag
        body = rotate_world_to_body(truth.quaternion_wxyz, c.field_ned_gauss)
        return MagSample(truth.t_s, tuple(v + n for v, n in zip(body, self._noise(c.noise_gauss))))

    def _sample_battery(self, truth: TruthState) -> BatterySample:
        return self.plant.battery.sample(truth.t_s)
