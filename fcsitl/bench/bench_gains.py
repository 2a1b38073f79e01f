"""Per-scenario bench settings: configs/bench/SCENARIO.toml (gains overrides, ISE floor).

A scenario file describes the flight (sim/, docs/scenario-format.md); which gains a controller
flies it with is a bench choice, kept beside it in configs/bench/<scenario name>.toml:

    controller_gains = { nptsm2 = "nptsm2-paper1" }

Each value is a gains file: a bare name means configs/controllers/NAME.toml, anything else a
path (relative to the repository root). `run_flight` uses the override when no explicit
gains_path is given; without one a controller flies the airframe's choice
(`controller_gains` in configs/airframes/NAME.toml), else its default gains.

    ise_floor = { altitude_disturbance_down = false }

names the physical ISE floor of seed 001's helix (fcsitl/control/seed001/ise_floor.py) as the
reference of this scenario; `scenario_floor(scenario)` computes it under the scenario's own
actuation limits (tilt, thrust range), the table's other keys passed to ise_floor().
"""

from __future__ import annotations

import math
from pathlib import Path

from fcsitl.control.registry import REPO_ROOT, gains_file
from sim.config_io import ConfigError, read_toml

BENCH_CONFIG_DIR = REPO_ROOT / "configs" / "bench"
KNOWN_KEYS = {"controller_gains", "ise_floor"}


def _settings(scenario_name: str, config_dir: Path) -> tuple[Path, dict]:
    source = config_dir / f"{scenario_name}.toml"
    if not source.is_file():
        return source, {}
    data = read_toml(source)
    unknown = set(data) - KNOWN_KEYS
    if unknown:
        raise ConfigError(f"{source}: unknown key(s) {sorted(unknown)}; known: {sorted(KNOWN_KEYS)}")
    return source, data


def scenario_gains(scenario_name: str, config_dir: Path = BENCH_CONFIG_DIR) -> dict[str, Path]:
    """controller name -> gains file for `scenario_name` ({} without a bench file)."""
    source, data = _settings(scenario_name, config_dir)
    table = data.get("controller_gains", {})
    if not isinstance(table, dict) or not all(isinstance(v, str) for v in table.values()):
        raise ConfigError(f"{source}: key 'controller_gains': must map names to gains files")
    return {name: gains_file(value, source) for name, value in table.items()}


def gains_path_for_flight(scenario_name: str, controller_name: str) -> Path | None:
    """The bench override for this controller on this scenario, or None (default gains)."""
    return scenario_gains(scenario_name).get(controller_name)


def scenario_floor(scenario, config_dir: Path = BENCH_CONFIG_DIR) -> dict | None:
    """The ISE floor named by the scenario's bench file (ise_floor() result), or None."""
    source, data = _settings(scenario.name, config_dir)
    options = data.get("ise_floor")
    if options is None:
        return None
    if not isinstance(options, dict):
        raise ConfigError(f"{source}: key 'ise_floor': must be a table of ise_floor() options")
    from fcsitl.control.seed001.ise_floor import ise_floor

    act = scenario.actuation
    try:
        return ise_floor(
            tilt_max_rad=math.radians(act.tilt_max_deg),
            thrust_min_hover=act.thrust_min_hover,
            thrust_max_hover=act.thrust_max_hover,
            **options,
        )
    except TypeError as exc:
        raise ConfigError(f"{source}: key 'ise_floor': {exc}") from exc
