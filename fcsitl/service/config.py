"""Configuration of `fcsitl run` (configs/service.toml), validated by pydantic.

Command-line options override the file: `ServiceConfig.with_overrides(...)` returns a new,
re-validated config so a bad option gets the same clear error as a bad file key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field, SecretStr

from fcsitl.zenoh.config import ZenohConfig
from sim.config_io import ConfigError, StrictModel, load_toml, validate_mapping

CONFIG_DIR = Path(__file__).resolve().parent.parent.parent / "configs"
DEFAULT_SERVICE_CONFIG = CONFIG_DIR / "service.toml"

GCS_REMOTE_PORT = 14550
API_REMOTE_PORT = 14540
GCS_LOCAL_PORT = 18570
API_LOCAL_PORT = 14580


class HomeConfig(StrictModel):
    """Geodetic home (PX4 SITL default: Zurich, 47.397742, 8.545594, 488 m AMSL)."""

    latitude_deg: float = Field(47.397742, ge=-90.0, le=90.0)
    longitude_deg: float = Field(8.545594, ge=-180.0, le=180.0)
    altitude_amsl_m: float = Field(488.0, ge=-500.0, le=9000.0)


class MavlinkConfig(StrictModel):
    """UDP links, PX4 SITL convention (ports get +instance)."""

    gcs_remote: str = f"127.0.0.1:{GCS_REMOTE_PORT}"
    api_remote: str = f"127.0.0.1:{API_REMOTE_PORT}"
    gcs_local_port: int = Field(GCS_LOCAL_PORT, ge=0, le=65535)
    api_local_port: int = Field(API_LOCAL_PORT, ge=0, le=65535)
    bind_host: str = "127.0.0.1"
    event_streams: bool = False  # position streams sent only on motion (fcsitl/mavlink/event_streams.py)
    event_position_threshold_m: float = Field(0.05, gt=0.0, le=100.0)
    event_velocity_threshold_m_s: float = Field(0.05, gt=0.0, le=100.0)
    event_keepalive_s: float = Field(1.0, gt=0.0, le=60.0)
    # MAVLink 2 signing (docs/security.md): the key is 64 hex digits, never printed.
    signing: Literal["off", "optional", "required"] = "optional"
    signing_key: SecretStr | None = None
    signing_key_file: str | None = None


class PlantConfig(StrictModel):
    """The service's plant. dt_s is the longest RK4 step (s): each controller tick is stepped
    in equal parts no longer than it (4 ms = PX4 Gazebo Classic's 250 Hz physics step; the
    rotor lag is solved exactly per step, and a scripted 60 s flight with two gotos and a
    landing stays within 0.18 mm of the same flight on a 1 ms plant)."""

    dt_s: float = Field(0.004, gt=0.0, le=0.01)
    seed: int = Field(1, ge=0)
    sensor_noise: bool = True


class ServiceConfig(StrictModel):
    airframe: str = "default"
    controller: str = "nptsm2"
    instance: int = Field(0, ge=0, le=200)
    speedup: float = Field(1.0, ge=0.0, le=1000.0)
    home: HomeConfig = HomeConfig()
    mavlink: MavlinkConfig = MavlinkConfig()
    plant: PlantConfig = PlantConfig()
    log_dir: str = "runs"
    params_file: str | None = None
    zenoh: ZenohConfig = ZenohConfig()  # Zenoh telemetry (fcsitl/zenoh/)

    @property
    def sysid(self) -> int:
        """PX4 SITL: MAV_SYS_ID = instance + 1."""
        return self.instance + 1

    def with_overrides(self, source: str, **overrides: Any) -> ServiceConfig:
        """Apply non-None overrides (dotted keys allowed: 'home.latitude_deg') and re-validate."""
        data = self.model_dump()
        for key, value in overrides.items():
            if value is None:
                continue
            target = data
            parts = key.split(".")
            for part in parts[:-1]:
                target = target[part]
            target[parts[-1]] = value
        return validate_mapping(data, ServiceConfig, source)


def load_service_config(path: str | Path | None) -> ServiceConfig:
    """Load a service TOML (default configs/service.toml; missing default = built-in values)."""
    if path is None:
        if DEFAULT_SERVICE_CONFIG.exists():
            return load_toml(DEFAULT_SERVICE_CONFIG, ServiceConfig)
        return ServiceConfig()
    return load_toml(path, ServiceConfig)


def parse_host_port(text: str, what: str) -> tuple[str, int]:
    """'HOST:PORT' -> (host, port) or ConfigError naming the option."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ConfigError(f"{what}: expected HOST:PORT with a port in 1..65535 (got {text!r})")
    return host.strip("[]"), int(port)
