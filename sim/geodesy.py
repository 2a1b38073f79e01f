"""WGS-84 geodesy in pure `math`: geodetic <-> ECEF <-> local NED.

Latitude/longitude in degrees, altitudes in m above the WGS-84 ellipsoid (treated as AMSL, as
PX4 SITL does), ECEF and NED coordinates in m. ECEF -> geodetic is the exact closed form of
Vermeille (2002, J. Geodesy 76:451-454), extended as in Vermeille (2011, J. Geodesy
85:105-117) to the evolute of the meridian ellipse (within ~43 km of the centre): no
iteration, and the poles, the equator and the centre need no division by zero.
"""

from __future__ import annotations

import math

A_M = 6378137.0
F = 1.0 / 298.257223563
B_M = A_M * (1.0 - F)
E2 = F * (2.0 - F)
E4 = E2 * E2
_ONE_MINUS_E2 = 1.0 - E2
_SQRT_ONE_MINUS_E2 = math.sqrt(_ONE_MINUS_E2)

Vec3 = tuple[float, float, float]


def geodetic_to_ecef(lat_deg: float, lon_deg: float, alt_m: float) -> Vec3:
    """ECEF (x, y, z) in m of latitude/longitude (deg) and ellipsoid height (m), WGS-84.

    x = (N + h) cos(lat) cos(lon), y = (N + h) cos(lat) sin(lon), z = (N (1 - e^2) + h) sin(lat)
    with the prime-vertical radius N = a / sqrt(1 - e^2 sin^2(lat)).
    """
    lat = math.radians(lat_deg)
    lon = math.radians(lon_deg)
    s = math.sin(lat)
    c = math.cos(lat)
    n = A_M / math.sqrt(1.0 - E2 * s * s)
    rho = (n + alt_m) * c
    return (rho * math.cos(lon), rho * math.sin(lon), (n * _ONE_MINUS_E2 + alt_m) * s)


def ecef_to_geodetic(x: float, y: float, z: float) -> Vec3:
    """Latitude/longitude (deg) and ellipsoid height (m) of ECEF (x, y, z) in m, WGS-84.

    Vermeille (2002) closed form: with p = (x^2 + y^2) / a^2, q = (1 - e^2) z^2 / a^2 and
    r = (p + q - e^4) / 6, u is the largest root of u^2 (u - 3 r) = e^4 p q / 2 (Cardano outside
    the evolute, trigonometric inside it), then v = sqrt(u^2 + e^4 q),
    w = e^2 (u + v - q) / (2 v), k = sqrt(u + v + w^2) - w, D = k rho / (k + e^2),
    lat = atan2(z, D), h = (k + e^2 - 1) / k * sqrt(D^2 + z^2). A point in the equatorial plane
    (q = 0) within a e^2 of the axis has two nearest ellipse points, at +-lat with
    tan(lat) = sqrt(e^4 - p) / sqrt(p (1 - e^2)) and h = -b sqrt(1 - p / e^2); the one on the
    side of the sign of z is returned. Exact to rounding everywhere.
    """
    lon_deg = math.degrees(math.atan2(y, x))
    rho = math.hypot(x, y)
    sqrt_p = rho / A_M
    sqrt_q = _SQRT_ONE_MINUS_E2 * abs(z) / A_M
    p = sqrt_p * sqrt_p
    q = sqrt_q * sqrt_q
    r = (p + q - E4) / 6.0
    if q == 0.0 and r <= 0.0:
        lat = math.atan2(math.sqrt(E4 - p), sqrt_p * _SQRT_ONE_MINUS_E2)
        return (math.degrees(math.copysign(lat, z)), lon_deg, -B_M * math.sqrt(1.0 - p / E2))
    sqrt_s = 0.5 * E2 * sqrt_p * sqrt_q
    s = sqrt_s * sqrt_s
    r3 = r * r * r
    edge = s + 2.0 * r3
    if edge >= 0.0:
        big = sqrt_s + math.sqrt(edge)
        small = 2.0 * r3 / big if big > 0.0 else 0.0
        u = r + math.cbrt(0.5 * big * big) + math.cbrt(0.5 * small * small)
    else:
        theta = math.atan2(sqrt_s * math.sqrt(-edge), -(r3 + s))
        u = -4.0 * r * math.sin((theta + 4.0 * math.pi) / 6.0) * math.sin(theta / 6.0)
    v = math.hypot(u, E2 * sqrt_q)
    uv = u + v
    w = E2 * (uv - q) / (2.0 * v)
    k = uv / (math.sqrt(uv + w * w) + w) if w >= 0.0 else math.sqrt(uv + w * w) - w
    d = k * rho / (k + E2)
    lat_deg = math.degrees(math.atan2(z, d))
    return (lat_deg, lon_deg, (k + E2 - 1.0) / k * math.hypot(d, z))


class LocalTangentPlane:
    """Local NED frame (m) tangent to the WGS-84 ellipsoid at an origin (deg, deg, m).

    NED = R (ecef - ecef0) with the rows of R the north, east and down unit vectors at the
    origin; the inverse uses R^T. Origin ECEF and trigonometry are computed once.
    """

    __slots__ = ("latitude_deg", "longitude_deg", "altitude_m", "_x0", "_y0", "_z0",
                 "_sin_lat", "_cos_lat", "_sin_lon", "_cos_lon")

    def __init__(self, lat0_deg: float, lon0_deg: float, alt0_m: float) -> None:
        self.latitude_deg = lat0_deg
        self.longitude_deg = lon0_deg
        self.altitude_m = alt0_m
        self._x0, self._y0, self._z0 = geodetic_to_ecef(lat0_deg, lon0_deg, alt0_m)
        lat = math.radians(lat0_deg)
        lon = math.radians(lon0_deg)
        self._sin_lat = math.sin(lat)
        self._cos_lat = math.cos(lat)
        self._sin_lon = math.sin(lon)
        self._cos_lon = math.cos(lon)

    def to_geodetic(self, n: float, e: float, d: float) -> Vec3:
        """Latitude/longitude (deg) and ellipsoid height (m) of the NED offset (m) from the origin."""
        sl, cl, so, co = self._sin_lat, self._cos_lat, self._sin_lon, self._cos_lon
        t = -sl * n - cl * d
        return ecef_to_geodetic(
            self._x0 + co * t - so * e,
            self._y0 + so * t + co * e,
            self._z0 + cl * n - sl * d,
        )

    def to_ned(self, lat_deg: float, lon_deg: float, alt_m: float) -> Vec3:
        """NED offset (m) from the origin of latitude/longitude (deg) and ellipsoid height (m)."""
        x, y, z = geodetic_to_ecef(lat_deg, lon_deg, alt_m)
        dx, dy, dz = x - self._x0, y - self._y0, z - self._z0
        sl, cl, so, co = self._sin_lat, self._cos_lat, self._sin_lon, self._cos_lon
        t = co * dx + so * dy
        return (cl * dz - sl * t, co * dy - so * dx, -cl * t - sl * dz)


def ned_to_geodetic(n: float, e: float, d: float, lat0_deg: float, lon0_deg: float, alt0_m: float) -> Vec3:
    """Latitude/longitude (deg) and ellipsoid height (m) of NED (m) about the origin (deg, deg, m)."""
    return LocalTangentPlane(lat0_deg, lon0_deg, alt0_m).to_geodetic(n, e, d)


def geodetic_to_ned(lat_deg: float, lon_deg: float, alt_m: float,
                    lat0_deg: float, lon0_deg: float, alt0_m: float) -> Vec3:
    """NED (m) about the origin (deg, deg, m) of latitude/longitude (deg) and ellipsoid height (m)."""
    return LocalTangentPlane(lat0_deg, lon0_deg, alt0_m).to_ned(lat_deg, lon_deg, alt_m)
