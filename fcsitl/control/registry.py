"""Controller registry: name -> factory building a FlightController for a VehicleModel.

* `register(name, factory)` with factory(model, gains_path: Path) -> FlightController;
* `register_cascade(name, build_laws)` with build_laws(model, gains_path) ->
  (PositionLaw, AttitudeLaw): the laws are composed into a CascadeController with the
  actuator stage the model asks for and the loop rates of the gains file's `[rates]` table
  (attitude_hz = tick rate, position_hz must divide it).
* `build_controller(name, model, gains_path=None)`: without a path, reads
  configs/controllers/NAME.toml at the repository root (next to fcsitl/);
  `gains_path_for(name, airframe.controller_gains)` gives the airframe's own choice first.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Mapping
from pathlib import Path

from fcsitl.control.allocation import actuator_for
from fcsitl.control.base import AttitudeLaw, FlightController, PositionLaw, VehicleModel
from fcsitl.control.builders import build_seed000_laws
from fcsitl.control.cascade import CascadeController
from fcsitl.control.gains import load_loop_rates
from sim.config_io import ConfigError

REPO_ROOT = Path(__file__).resolve().parents[2]
CONTROLLER_CONFIG_DIR = REPO_ROOT / "configs" / "controllers"

ControllerFactory = Callable[[VehicleModel, Path], FlightController]
LawsFactory = Callable[[VehicleModel, Path], tuple[PositionLaw, AttitudeLaw]]

_FACTORIES: dict[str, ControllerFactory] = {}


def register(name: str, factory: ControllerFactory) -> None:
    """Add (or replace) a controller factory under `name`."""
    _FACTORIES[name] = factory


def cascade_from_laws(
    name: str, model: VehicleModel, gains_path: Path, build_laws: LawsFactory
) -> CascadeController:
    """Compose the laws of a gains file into a CascadeController at the file's loop rates."""
    rates = load_loop_rates(gains_path)
    ratio = rates.attitude_hz / rates.position_hz
    divider = round(ratio)
    if divider < 1 or abs(ratio - divider) > 1e-9:
        raise ConfigError(
            f"{gains_path}: key 'rates': attitude_hz ({rates.attitude_hz}) must be an integer "
            f"multiple of position_hz ({rates.position_hz})"
        )
    position_law, attitude_law = build_laws(model, gains_path)
    return CascadeController(
        name=name,
        position_law=position_law,
        attitude_law=attitude_law,
        actuator=actuator_for(model),
        model=model,
        tick_dt_s=1.0 / rates.attitude_hz,
        position_divider=divider,
    )


def register_cascade(name: str, build_laws: LawsFactory) -> None:
    """Register a controller made of a (PositionLaw, AttitudeLaw) pair from its gains file."""
    register(name, lambda model, path: cascade_from_laws(name, model, path, build_laws))


def controller_names() -> list[str]:
    """Registered controller names, sorted."""
    return sorted(_FACTORIES)


def gains_file(value: str, source: str | Path) -> Path:
    """The gains file `value` names: a bare name is configs/controllers/NAME.toml, anything
    else a path (relative to the repository root). ConfigError naming `source` if missing."""
    if "/" not in value and not value.endswith(".toml"):
        path = CONTROLLER_CONFIG_DIR / f"{value}.toml"
    else:
        path = Path(value) if Path(value).is_absolute() else REPO_ROOT / value
    if not path.is_file():
        raise ConfigError(f"{source}: key 'controller_gains': gains file {value!r} not found ({path})")
    return path


def gains_path_for(name: str, airframe_gains: Mapping[str, str] | None = None,
                   source: str | Path = "airframe") -> Path:
    """The gains controller `name` flies: the airframe's choice for it (Airframe.controller_gains,
    read from `source`) when it has one, else configs/controllers/NAME.toml."""
    if airframe_gains and name in airframe_gains:
        return gains_file(airframe_gains[name], source)
    return CONTROLLER_CONFIG_DIR / f"{name}.toml"


def build_controller(
    name: str, model: VehicleModel, gains_path: str | Path | None = None
) -> FlightController:
    """Build controller `name` with its default gains file or `gains_path`."""
    if name not in _FACTORIES:
        raise KeyError(f"unknown controller {name!r}; known: {', '.join(controller_names())}")
    path = Path(gains_path) if gains_path is not None else gains_path_for(name)
    return _FACTORIES[name](model, path)


for _name in ("nptsm2", "nptsm1", "ptsm", "ntsmc"):
    register_cascade(_name, build_seed000_laws)


def _register_seed_packages() -> None:
    """Each fcsitl/control/seedNNN/ package lists its controllers in CONTROLLERS:
    a mapping name -> build_laws(model, gains_path) -> (PositionLaw, AttitudeLaw)."""
    package_dir = Path(__file__).resolve().parent
    for info in sorted(pkgutil.iter_modules([str(package_dir)]), key=lambda i: i.name):
        if info.ispkg and info.name.startswith("seed"):
            module = importlib.import_module(f"fcsitl.control.{info.name}")
            for name, build_laws in getattr(module, "CONTROLLERS", {}).items():
                register_cascade(name, build_laws)


_register_seed_packages()
