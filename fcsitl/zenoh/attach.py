"""Attach Zenoh telemetry to a running vehicle: open the session, warn, build the publisher.

Warnings (unreachable router, taken port) go to stderr and, as MAVLink STATUSTEXT, to the
GCS; the vehicle flies on in every case.
"""

from __future__ import annotations

import platform
import sys
from importlib import metadata
from typing import Protocol

import fcsitl
from fcsitl.mavlink.endpoint import MavlinkEndpoint
from fcsitl.params import ParamStore
from fcsitl.service.config import ServiceConfig
from fcsitl.zenoh.payloads import InfoPayload
from fcsitl.zenoh.publisher import TelemetryPublisher, TelemetrySource
from fcsitl.zenoh.session import open_session
from sim.airframe import Airframe

MAV_SEVERITY_WARNING = 4


class Attachable(TelemetrySource, Protocol):
    config: ServiceConfig
    airframe: Airframe
    endpoint: MavlinkEndpoint
    params: ParamStore


def versions() -> dict[str, str]:
    """Versions of fcsitl, Zenoh, pymavlink and Python."""
    def dist(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "unknown"

    return {"fcsitl": fcsitl.__version__, "zenoh": dist("eclipse-zenoh"),
            "pymavlink": dist("pymavlink"), "python": platform.python_version()}


def attach_telemetry(runtime: Attachable) -> tuple[TelemetryPublisher | None, list[str]]:
    """(publisher or None, listen endpoints) for `runtime`; None when Zenoh is off or failed."""
    config = runtime.config
    zcfg = config.zenoh
    if not zcfg.enabled:
        print("fcsitl run: warning: Zenoh telemetry off (--no-zenoh or zenoh.enabled = false)",
              file=sys.stderr, flush=True)
        return None, []
    opened = open_session(zcfg, config.instance)
    for text in opened.warnings:
        print(f"fcsitl run: warning: {text}", file=sys.stderr, flush=True)
        runtime.endpoint.statustext(MAV_SEVERITY_WARNING, text)
    if opened.session is None:
        return None, []
    name = zcfg.name_for(config.sysid)
    rates = zcfg.rates.by_key()
    versions_now = versions()

    def info() -> InfoPayload:
        return InfoPayload(
            vehicle=name, t_s=publisher.t_s, sysid=config.sysid, instance=config.instance,
            airframe=runtime.airframe.name, controller=runtime.controller_name,
            gains=runtime.gains_name,
            versions=versions_now,
            mavlink={k: f"{h}:{p}" for k, (h, p) in runtime.endpoint.local_addresses().items()},
            zenoh_endpoints=opened.endpoints,
            home_latitude_deg=config.home.latitude_deg,
            home_longitude_deg=config.home.longitude_deg,
            home_altitude_amsl_m=config.home.altitude_amsl_m,
            rates_hz=rates,
        )

    publisher = TelemetryPublisher(opened.session, name, rates, runtime, runtime.params, info)
    return publisher, opened.endpoints
