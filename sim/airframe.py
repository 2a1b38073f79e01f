"""Airframe data (configs/airframes/*.toml) validated by pydantic, and its physics views.

An airframe holds what is fixed about a vehicle: mass, inertia, drag, rotor geometry and
motor constants, battery. `rigid_body_params()` and `rotor_params()` turn it into the plain
constants the per-step physics uses. Motors are in PX4 quadrotor X order (sim/README.md).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import pydantic
from pydantic import Field

from sim.config_io import ConfigError, StrictModel, load_toml
from sim.rigid_body import RigidBodyParams
from sim.rotors import RotorParams

NonNegative = Annotated[float, Field(ge=0.0)]
Vec3NonNeg = tuple[NonNegative, NonNegative, NonNegative]
AIRFRAME_DIR = Path(__file__).resolve().parent.parent / "configs" / "airframes"


class InertiaConfig(StrictModel):
    """Inertia matrix entries about the centre of mass in body FRD, kg m^2 (J[0][1] = xy)."""

    xx: float = Field(gt=0.0, le=1.0e3)
    yy: float = Field(gt=0.0, le=1.0e3)
    zz: float = Field(gt=0.0, le=1.0e3)
    xy: float = Field(default=0.0, ge=-1.0e3, le=1.0e3)
    xz: float = Field(default=0.0, ge=-1.0e3, le=1.0e3)
    yz: float = Field(default=0.0, ge=-1.0e3, le=1.0e3)

    @pydantic.model_validator(mode="after")
    def _positive_definite(self) -> InertiaConfig:
        matrix = np.array(
            [[self.xx, self.xy, self.xz], [self.xy, self.yy, self.yz], [self.xz, self.yz, self.zz]]
        )
        if np.linalg.eigvalsh(matrix).min() <= 0.0:
            raise ValueError("inertia matrix must be positive definite")
        return self


class DragConfig(StrictModel):
    """Drag: force per NED axis on the air-relative velocity; torque per FRD body axis."""

    linear_N_s_m: Vec3NonNeg = (0.0, 0.0, 0.0)
    quadratic_N_s2_m2: Vec3NonNeg = (0.0, 0.0, 0.0)
    angular_linear_Nm_s_rad: Vec3NonNeg = (0.0, 0.0, 0.0)
    angular_quadratic_Nm_s2_rad2: Vec3NonNeg = (0.0, 0.0, 0.0)


class RotorConfig(StrictModel):
    """One rotor: position in body FRD (m) and spin direction seen from above."""

    x_m: float = Field(ge=-10.0, le=10.0)
    y_m: float = Field(ge=-10.0, le=10.0)
    spin: Literal["ccw", "cw"]


class MotorConfig(StrictModel):
    """Motor + propeller constants, shared by all rotors."""

    thrust_coefficient_N_s2: float = Field(gt=0.0, le=1.0)
    moment_coefficient_Nm_s2: float = Field(ge=0.0, le=1.0)
    speed_min_rad_s: float = Field(default=0.0, ge=0.0)
    speed_max_rad_s: float = Field(gt=0.0, le=1.0e5)
    time_constant_s: float = Field(default=0.0, ge=0.0, le=10.0)
    slew_max_rad_s2: float | None = Field(default=None, gt=0.0)
    rotor_inertia_kg_m2: float = Field(default=0.0, ge=0.0, le=1.0)

    @pydantic.model_validator(mode="after")
    def _speed_range(self) -> MotorConfig:
        if self.speed_min_rad_s >= self.speed_max_rad_s:
            raise ValueError("speed_min_rad_s must be below speed_max_rad_s")
        return self


class BatteryConfig(StrictModel):
    """LiPo pack (see sim/battery.py for the model)."""

    cells: int = Field(default=4, ge=1, le=14)
    capacity_Ah: float = Field(default=5.0, gt=0.0, le=1000.0)
    internal_resistance_ohm: float = Field(default=0.02, ge=0.0, le=10.0)
    propulsion_efficiency: float = Field(default=0.7, gt=0.0, le=1.0)
    avionics_current_A: float = Field(default=0.5, ge=0.0, le=100.0)
    initial_state_of_charge: float = Field(default=1.0, ge=0.0, le=1.0)


class Airframe(StrictModel):
    """A quadrotor airframe (configs/airframes/NAME.toml)."""

    name: str
    description: str = ""
    source: str = ""
    mass_kg: float = Field(gt=0.0, le=1000.0)
    gravity_m_s2: float = Field(default=9.80665, gt=0.0, le=30.0)
    inertia_kg_m2: InertiaConfig
    drag: DragConfig = DragConfig()
    motor: MotorConfig
    rotors: list[RotorConfig] = Field(min_length=4, max_length=4)
    battery: BatteryConfig = BatteryConfig()
    # Gains files tuned for this airframe, by controller name (a bare name is
    # configs/controllers/NAME.toml); every flight of the airframe uses them unless the
    # flight names its own (fcsitl.control.registry.gains_path_for).
    controller_gains: dict[str, str] = {}

    @property
    def weight_N(self) -> float:
        """m g."""
        return self.mass_kg * self.gravity_m_s2

    @property
    def thrust_max_N(self) -> float:
        """Sum of the rotors' maximum thrust."""
        return len(self.rotors) * self.motor.thrust_coefficient_N_s2 * self.motor.speed_max_rad_s**2

    @property
    def hover_command(self) -> float:
        """Normalised motor command that holds hover with all rotors equal."""
        return self.weight_N / self.thrust_max_N

    def rigid_body_params(self) -> RigidBodyParams:
        """Constants for sim.rigid_body."""
        j = self.inertia_kg_m2
        d = self.drag
        return RigidBodyParams(
            mass_kg=self.mass_kg,
            gravity_m_s2=self.gravity_m_s2,
            inertia_kg_m2=(j.xx, j.yy, j.zz, j.xy, j.xz, j.yz),
            drag_linear_N_s_m=d.linear_N_s_m,
            drag_quadratic_N_s2_m2=d.quadratic_N_s2_m2,
            angular_drag_linear_Nm_s_rad=d.angular_linear_Nm_s_rad,
            angular_drag_quadratic_Nm_s2_rad2=d.angular_quadratic_Nm_s2_rad2,
        )

    def rotor_params(self) -> RotorParams:
        """Constants for sim.rotors."""
        m = self.motor
        return RotorParams(
            position_frd_m=tuple((r.x_m, r.y_m) for r in self.rotors),
            spin=tuple(1 if r.spin == "ccw" else -1 for r in self.rotors),
            thrust_coefficient_N_s2=m.thrust_coefficient_N_s2,
            moment_coefficient_Nm_s2=m.moment_coefficient_Nm_s2,
            speed_min_rad_s=m.speed_min_rad_s,
            speed_max_rad_s=m.speed_max_rad_s,
            time_constant_s=m.time_constant_s,
            slew_max_rad_s2=m.slew_max_rad_s2,
            rotor_inertia_kg_m2=m.rotor_inertia_kg_m2,
        )

    def hover_rotor_speed_rad_s(self) -> float:
        """Rotor speed at which the four rotors together carry the weight."""
        return math.sqrt(self.weight_N / (len(self.rotors) * self.motor.thrust_coefficient_N_s2))


def airframe_names() -> list[str]:
    """Names of the airframes shipped in configs/airframes/."""
    return sorted(p.stem for p in AIRFRAME_DIR.glob("*.toml"))


def resolve_config(name_or_path: str | Path, directory: Path) -> Path:
    """A bare name -> directory/NAME.toml; anything with a suffix or separator is a path."""
    text = str(name_or_path)
    if text.endswith(".toml") or "/" in text or "\\" in text:
        return Path(text)
    path = directory / f"{text}.toml"
    if not path.exists():
        known = sorted(p.stem for p in directory.glob("*.toml"))
        raise ConfigError(f"{path}: no such configuration (known: {', '.join(known)})")
    return path


def load_airframe(name_or_path: str | Path) -> Airframe:
    """Load configs/airframes/NAME.toml (bare name) or a TOML file path."""
    return load_toml(resolve_config(name_or_path, AIRFRAME_DIR), Airframe)
