"""The parameter store: typed, range-checked values with subscribers and JSON persistence.

Inputs: `ParamDef` definitions (data) and `set()` calls from MAVLink, the CLI or the service.
Outputs: the current values, read as a `Mapping[str, int | float]` (INT32 -> int, REAL32 ->
float), change callbacks, and a JSON file `params.json` in the storage folder that a restart
reloads. Index order is the sorted order of the names, so it is the same at every start.
A refused `set()` raises `ParamError` and changes nothing.
"""

from __future__ import annotations

import enum
import json
import math
import os
import struct
import tempfile
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

PARAM_FILE_NAME = "params.json"
MAX_NAME_LENGTH = 16  # PARAM_VALUE.param_id is char[16]
_FILE_VERSION = 1

ParamValue = int | float
ChangeCallback = Callable[[str, ParamValue], None]


class ParamType(enum.IntEnum):
    """The two MAV_PARAM_TYPE values PX4 uses."""

    INT32 = 6
    REAL32 = 9


class ParamError(ValueError):
    """A parameter request was refused; the message says why. Nothing was changed."""


@dataclass(frozen=True, slots=True)
class ParamDef:
    """One parameter definition.

    live_tunable: the running service applies a change at once (subscribers react);
    reboot_required: the value is stored but takes effect at the next start.
    """

    name: str
    type: ParamType
    default: ParamValue
    min: ParamValue
    max: ParamValue
    unit: str = ""
    description: str = ""
    reboot_required: bool = False
    live_tunable: bool = True

    def __post_init__(self) -> None:
        if not self.name or len(self.name) > MAX_NAME_LENGTH or not self.name.isascii():
            raise ValueError(f"parameter name {self.name!r} must be 1..16 ASCII characters")
        if self.min > self.max:
            raise ValueError(f"{self.name}: min {self.min} > max {self.max}")
        error = _check_value(self, self.default)
        if error:
            raise ValueError(f"{self.name}: default {self.default!r}: {error}")


def _f32(value: float) -> float:
    """`value` rounded to the nearest float32 (what travels in PARAM_VALUE)."""
    return struct.unpack("<f", struct.pack("<f", value))[0]


def _check_value(definition: ParamDef, value: object) -> str:
    """Empty string if `value` is acceptable for `definition`, else the reason."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"must be a number (got {type(value).__name__})"
    if not math.isfinite(value):
        return f"must be finite (got {value})"
    if definition.type is ParamType.INT32:
        if isinstance(value, float) and not value.is_integer():
            return f"is INT32 and {value} is not an integer"
        if not -(2**31) <= value < 2**31:
            return "is out of the INT32 range"
        low, high = definition.min, definition.max
    else:
        # accept the float32 image of the bounds: a client can only send float32 values
        low = min(definition.min, _f32(definition.min))
        high = max(definition.max, _f32(definition.max))
    if not low <= value <= high:
        return f"must be within [{definition.min}, {definition.max}] (got {value})"
    return ""


def _normalise(definition: ParamDef, value: ParamValue) -> ParamValue:
    return int(value) if definition.type is ParamType.INT32 else float(value)


class ParamStore(Mapping[str, ParamValue]):
    """Parameter values by name; see the module docstring for the contract.

    storage_dir: folder of `params.json` (None = not persisted). Values found there are
    applied when their definition exists (now or when added later); invalid stored values
    are skipped and listed in `load_warnings`.
    """

    def __init__(self, definitions: Iterable[ParamDef], storage_dir: str | Path | None = None):
        self._defs: dict[str, ParamDef] = {}
        self._values: dict[str, ParamValue] = {}
        self._names: list[str] = []
        self._index: dict[str, int] = {}
        self._subscribers: list[ChangeCallback] = []
        self._stored: dict[str, object] = {}
        self.load_warnings: list[str] = []
        self._path = Path(storage_dir) / PARAM_FILE_NAME if storage_dir is not None else None
        if self._path is not None and self._path.exists():
            self._stored = self._read_file(self._path)
        self.add_definitions(definitions)

    # -- Mapping -------------------------------------------------------------------------
    def __getitem__(self, name: str) -> ParamValue:
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def get(self, name: str, default: ParamValue | None = None) -> ParamValue | None:
        """The value of `name`, or `default` (one dict lookup: the control loop reads often)."""
        return self._values.get(name, default)

    def __contains__(self, name: object) -> bool:
        return name in self._values

    # -- definitions and order -----------------------------------------------------------
    def add_definitions(self, definitions: Iterable[ParamDef], replace: bool = False) -> None:
        """Add definitions (e.g. generated from the airframe at start-up).

        replace=False refuses a name that exists (ValueError); replace=True swaps the
        definition and keeps the current value if it is valid for the new one.
        """
        for definition in definitions:
            existing = self._defs.get(definition.name)
            if existing is not None and not replace:
                raise ValueError(f"parameter {definition.name} is already defined")
            self._defs[definition.name] = definition
            current = self._values.get(definition.name)
            if current is not None and not _check_value(definition, current):
                value = _normalise(definition, current)
            else:
                value = _normalise(definition, definition.default)
            if definition.name in self._stored:
                stored = self._stored.pop(definition.name)
                error = _check_value(definition, stored)
                if error:
                    self.load_warnings.append(f"{definition.name}: stored value {error}")
                else:
                    value = _normalise(definition, stored)  # type: ignore[arg-type]
            self._values[definition.name] = value
        self._names = sorted(self._defs)
        self._index = {name: i for i, name in enumerate(self._names)}

    def definition(self, name: str) -> ParamDef:
        """The definition of `name` (KeyError if unknown)."""
        return self._defs[name]

    def definitions(self) -> list[ParamDef]:
        """All definitions in index order."""
        return [self._defs[name] for name in self._names]

    def index_of(self, name: str) -> int:
        """Stable index of `name` (KeyError if unknown)."""
        return self._index[name]

    def name_at(self, index: int) -> str:
        """Name at `index` (IndexError if out of range; negative indices refused)."""
        if not 0 <= index < len(self._names):
            raise IndexError(f"parameter index {index} out of range 0..{len(self._names) - 1}")
        return self._names[index]

    # -- changing values -----------------------------------------------------------------
    def check(self, name: str, value: object, param_type: ParamType | None = None) -> str:
        """Empty string if `set(name, value, param_type)` would succeed, else the reason."""
        definition = self._defs.get(name)
        if definition is None:
            return f"unknown parameter {name!r}"
        if param_type is not None and param_type != definition.type:
            return f"{name} is {definition.type.name}, not {ParamType(param_type).name}"
        error = _check_value(definition, value)
        return f"{name} {error}" if error else ""

    def set(self, name: str, value: ParamValue, param_type: ParamType | None = None) -> bool:
        """Set `name` to `value` (type-checked against `param_type` when given).

        Returns True if the value changed. Raises ParamError (nothing changed) on an unknown
        name, a type mismatch, a non-finite or out-of-range value. Persists and notifies
        subscribers on change.
        """
        error = self.check(name, value, param_type)
        if error:
            raise ParamError(error)
        new = _normalise(self._defs[name], value)
        if self._values[name] == new:
            return False
        self._values[name] = new
        self.save()
        for callback in list(self._subscribers):
            callback(name, new)
        return True

    def subscribe(self, callback: ChangeCallback) -> Callable[[], None]:
        """Call `callback(name, value)` after every change; returns an unsubscribe function."""
        self._subscribers.append(callback)
        return lambda: self._subscribers.remove(callback)

    # -- persistence ---------------------------------------------------------------------
    def save(self) -> None:
        """Write the non-default values atomically (tmp file + rename). No-op without storage.

        No fsync: a killed process never leaves a torn file; only a power cut can lose the
        last change (an fsync would stall the event loop for milliseconds).
        """
        if self._path is None:
            return
        changed = {
            name: self._values[name]
            for name in self._names
            if self._values[name] != _normalise(self._defs[name], self._defs[name].default)
        }
        changed.update(self._stored)  # keep values of definitions not (yet) added
        document = {"version": _FILE_VERSION, "params": changed}
        self._path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(prefix=".params.", suffix=".tmp", dir=self._path.parent)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                json.dump(document, handle, indent=1, sort_keys=True)
            os.replace(tmp_name, self._path)
        except BaseException:
            Path(tmp_name).unlink(missing_ok=True)
            raise

    def _read_file(self, path: Path) -> dict[str, object]:
        try:
            document = json.loads(path.read_text(encoding="utf-8"))
            values = document["params"]
            if not isinstance(values, dict):
                raise TypeError("'params' is not an object")
            return dict(values)
        except (OSError, ValueError, KeyError, TypeError) as exc:
            self.load_warnings.append(f"{path}: unreadable, defaults used ({exc})")
            return {}
