"""The last line before the plant: only finite plant commands get through.

The vehicle already replaces a non-finite controller output by its blind-descent command;
this guard makes the runtime's promise independent of that: a MotorCommand or WrenchCommand
with a NaN or Inf value is replaced by the last finite command (the `initial` stop command
before any) and counted, so the plant (which raises on a non-finite WrenchCommand) never
sees one.
"""

from __future__ import annotations

import math

from sim.types import MotorCommand, PlantCommand, WrenchCommand


def is_finite_command(command: PlantCommand) -> bool:
    """True when every value of a Motor/WrenchCommand is finite."""
    if isinstance(command, MotorCommand):
        return math.isfinite(sum(command.normalised))  # a sum of finite values is finite
    if isinstance(command, WrenchCommand):
        return math.isfinite(command.thrust_N + sum(command.torque_frd_Nm))
    return False


class CommandGuard:
    """`check(command)` -> a finite command; `rejected` counts the replacements."""

    def __init__(self, initial: PlantCommand) -> None:
        self._last = initial
        self.rejected = 0

    def check(self, command: PlantCommand) -> PlantCommand:
        if is_finite_command(command):
            self._last = command
            return command
        self.rejected += 1
        return self._last
