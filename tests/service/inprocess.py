"""The full service in this process, stepped tick by tick (lockstep, no sockets opened).

`in_process_runtime(tmp_path, script, **config)` builds a VehicleRuntime on the default
service configuration with Zenoh off and MAVLink remotes on the discard port; the caller
ticks it (`ticks_until`) and must `asyncio.run(rt.close())` at the end (logs, parameters).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from fcsitl.control.types import TrajectorySetpoint

from fcsitl.service.config import ServiceConfig
from fcsitl.service.flight_script import FlightScript
from fcsitl.service.runtime import VehicleRuntime, run_paths


def in_process_runtime(tmp_path: Path, script: FlightScript | None = None, **config: object) -> VehicleRuntime:
    """A VehicleRuntime logging under `tmp_path`; `config` overrides ServiceConfig keys."""
    settings = {
        "speedup": 0.0,
        "log_dir": str(tmp_path),
        "zenoh": {"enabled": False},
        "mavlink": {"gcs_local_port": 0, "api_local_port": 0,
                    "gcs_remote": "127.0.0.1:9", "api_remote": "127.0.0.1:9"},
        **config,
    }
    service_config = ServiceConfig.model_validate(settings)
    return VehicleRuntime(service_config, run_paths(service_config), script=script)


def ticks_until(rt: VehicleRuntime, until_s: float) -> Iterator[float]:
    """Tick `rt` until sim time `until_s`; yields each tick's sim time (s) after the tick ran."""
    while rt.sim_time_s < until_s:
        t_s = rt.sim_time_s
        rt.tick()
        yield t_s


def new_setpoints(rt: VehicleRuntime, seen: list[TrajectorySetpoint]) -> None:
    """Append the vehicle's position-loop setpoint to `seen` when it is a new one."""
    sp = rt.vehicle.last_setpoint
    if sp is not None and (not seen or sp is not seen[-1]):
        seen.append(sp)
