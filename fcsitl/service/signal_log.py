"""High-rate log of the loop's internal signals: one CSV row per `decimation` control ticks.

Columns: sim time, plant truth (position NED, attitude quaternion), the estimate's position,
the setpoint, the applied wrench, motor commands and every controller internal (disturbance
estimates `D_<channel>`, sliding variables `s_<channel>`). The file is flushed at least every
`flush_period_s` of wall time and on close, so a killed process loses under that much.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from fcsitl.control.types import AppliedWrench, ControllerInternals
from sim.types import MotorCommand, PlantCommand, TruthState

FIXED_COLUMNS = (
    "t_s",
    "truth_pn_m", "truth_pe_m", "truth_pd_m", "truth_qw", "truth_qx", "truth_qy", "truth_qz",
    "est_pn_m", "est_pe_m", "est_pd_m",
    "sp_pn_m", "sp_pe_m", "sp_pd_m",
    "thrust_N", "tau_x_Nm", "tau_y_Nm", "tau_z_Nm",
    "u1", "u2", "u3", "u4",
)
CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")
COLUMNS = FIXED_COLUMNS + tuple(f"D_{c}" for c in CHANNELS) + tuple(f"s_{c}" for c in CHANNELS)
ROW_FORMAT = ",".join(["%.6g"] * len(COLUMNS)) + "\n"
NAN = float("nan")
NAN4 = (NAN, NAN, NAN, NAN)


class SignalLog:
    """Append-only CSV writer with wall-clock flushing."""

    def __init__(
        self,
        path: Path,
        flush_period_s: float = 0.2,
        wall_clock: Callable[[], float] = time.monotonic,
        decimation: int = 1,
    ) -> None:
        self.path = path
        self._file: TextIO = path.open("w", encoding="utf-8", buffering=1 << 16)
        self._file.write(",".join(COLUMNS) + "\n")
        self._clock = wall_clock
        self._flush_period_s = flush_period_s
        self._last_flush = wall_clock()
        self._decimation = max(1, decimation)
        self._count = 0

    def row_due(self) -> bool:
        """Count one control tick; True on every `decimation`-th (then call `write`)."""
        self._count += 1
        return (self._count - 1) % self._decimation == 0

    def write(
        self,
        truth: TruthState,
        estimate_position_ned_m: tuple[float, float, float],
        setpoint_position_ned_m: tuple[float, float, float],
        applied: AppliedWrench,
        command: PlantCommand,
        internals: ControllerInternals,
    ) -> None:
        """One row."""
        motors = command.normalised if isinstance(command, MotorCommand) else NAN4
        d, s = internals.disturbance_estimate, internals.sliding
        self._file.write(ROW_FORMAT % (
            truth.t_s, *truth.position_ned_m, *truth.quaternion_wxyz,
            *estimate_position_ned_m, *setpoint_position_ned_m,
            applied.thrust_N, *applied.torque_frd_Nm, *motors,
            *[d.get(c, NAN) for c in CHANNELS],
            *[s.get(c, NAN) for c in CHANNELS],
        ))
        now = self._clock()
        if now - self._last_flush >= self._flush_period_s:
            self._file.flush()
            self._last_flush = now

    def close(self) -> None:
        if not self._file.closed:
            self._file.flush()
            self._file.close()
