"""Local NED <-> geodetic conversion around a reference point (WGS-84, exact, sim/geodesy.py).

Inputs and outputs: latitude/longitude in degrees, altitudes in m AMSL (ellipsoid heights are
treated as AMSL, as PX4 SITL does), local positions in m NED relative to the reference point.
Each conversion goes through ECEF in closed form (a few microseconds per call);
`TelemetryGeodetic` keeps the reference point's tangent plane for the per-tick telemetry path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim import geodesy

Vec3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class GeoPoint:
    """A geodetic point: latitude/longitude in degrees, altitude in m AMSL."""

    latitude_deg: float
    longitude_deg: float
    altitude_amsl_m: float


def geodetic_to_ned(point: GeoPoint, origin: GeoPoint) -> Vec3:
    """Position of `point` in the local NED frame centred on `origin` (m)."""
    return geodesy.geodetic_to_ned(
        point.latitude_deg,
        point.longitude_deg,
        point.altitude_amsl_m,
        origin.latitude_deg,
        origin.longitude_deg,
        origin.altitude_amsl_m,
    )


def ned_to_geodetic(position_ned_m: Vec3, origin: GeoPoint) -> GeoPoint:
    """Geodetic point at `position_ned_m` (m NED) from `origin`."""
    return GeoPoint(*geodesy.ned_to_geodetic(
        position_ned_m[0],
        position_ned_m[1],
        position_ned_m[2],
        origin.latitude_deg,
        origin.longitude_deg,
        origin.altitude_amsl_m,
    ))


def is_valid_geodetic(latitude_deg: float, longitude_deg: float) -> bool:
    """True when latitude is within [-90, 90] and longitude within [-180, 180] (finite)."""
    return (
        math.isfinite(latitude_deg)
        and math.isfinite(longitude_deg)
        and -90.0 <= latitude_deg <= 90.0
        and -180.0 <= longitude_deg <= 180.0
    )


class TelemetryGeodetic:
    """NED (m) -> geodetic about a fixed `origin`, exact, with the origin's tangent plane cached."""

    def __init__(self, origin: GeoPoint) -> None:
        self.origin = origin
        self._plane = geodesy.LocalTangentPlane(origin.latitude_deg, origin.longitude_deg, origin.altitude_amsl_m)

    def to_geodetic(self, position_ned_m: Vec3) -> GeoPoint:
        """Geodetic point at `position_ned_m` (m NED) from the origin."""
        return GeoPoint(*self._plane.to_geodetic(position_ned_m[0], position_ned_m[1], position_ned_m[2]))
