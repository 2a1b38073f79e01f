"""Mission files: QGroundControl `.plan` (JSON) and QGC WPL 110 text, both ways.

A file becomes a list of `PlanItem` (command, frame, params p1..p7 with p5/p6 = latitude/
longitude in degrees for global frames, autocontinue), which `to_wire` turns into the fields
of MISSION_ITEM_INT (x/y degE7 in global frames). Unset values (`null` in a .plan) are NaN.
- `.plan`: `mission.items[]` of type SimpleItem (command, frame, params[7], autoContinue,
  doJumpId). ComplexItem (survey, corridor scan, structure scan) is refused with a message;
  geofence and rally points are ignored (reported by `read_mission_file`'s notes).
- WPL 110: `QGC WPL 110` then one tab-separated line per item: index, current, frame, command,
  p1..p7, autocontinue. Index 0 is the home position (ArduPilot convention, also how QGC writes
  these files); it is dropped on reading and written from the vehicle's home on writing.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from fcsitl.mavlink.mission_items import WireItem

WPL_HEADER = "QGC WPL 110"
GLOBAL_FRAMES = frozenset({0, 3, 5, 6, 10, 11})  # MAV_FRAME_GLOBAL* (x/y are lat/lon)
NAN = math.nan
DO_JUMP = 177  # param1: the target (doJumpId in .plan, WPL row index in WPL, seq on the wire)


class MissionFileError(ValueError):
    """A mission file that cannot be used (message says where and why)."""


@dataclass(frozen=True, slots=True)
class PlanItem:
    command: int
    frame: int
    params: tuple[float, float, float, float, float, float, float]  # p1..p7
    autocontinue: bool = True


def to_wire(item: PlanItem, seq: int) -> WireItem:
    """Item `seq` of a mission as the MISSION_ITEM_INT fields it is sent with."""
    p = item.params
    if item.frame in GLOBAL_FRAMES:
        x, y = (0 if math.isnan(v) else round(v * 1e7) for v in (p[4], p[5]))
    else:
        x, y = (0 if math.isnan(v) else round(v) for v in (p[4], p[5]))
    return WireItem(seq, item.frame, item.command, int(item.autocontinue), (p[0], p[1], p[2], p[3]), x, y, p[6])


def from_wire(frame: int, command: int, autocontinue: int, params: tuple[float, ...], x: int, y: int,
              z: float) -> PlanItem:
    scale = 1e-7 if frame in GLOBAL_FRAMES else 1.0
    p1, p2, p3, p4 = params
    return PlanItem(command, frame, (p1, p2, p3, p4, x * scale, y * scale, z), bool(autocontinue))


def _number(value: object, where: str) -> float:
    if value is None:
        return NAN
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MissionFileError(f"{where}: {value!r} is not a number")
    return float(value)


def read_plan(text: str) -> tuple[list[PlanItem], list[str]]:
    """Items of a QGC .plan document and notes about what was ignored."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise MissionFileError(f"not valid JSON: {exc}") from None
    if not isinstance(doc, dict) or doc.get("fileType") != "Plan" or not isinstance(doc.get("mission"), dict):
        raise MissionFileError('not a QGroundControl plan (needs "fileType": "Plan" and "mission")')
    raw_items = doc["mission"].get("items", [])
    if not isinstance(raw_items, list):
        raise MissionFileError("mission.items must be a list")
    items = []
    jump_ids: dict[int, int] = {}  # doJumpId -> item index (the seq it is uploaded with)
    for index, raw in enumerate(raw_items):
        where = f"mission.items[{index}]"
        if not isinstance(raw, dict):
            raise MissionFileError(f"{where}: not an object")
        kind = raw.get("type")
        if kind == "ComplexItem":
            raise MissionFileError(
                f"{where}: ComplexItem ({raw.get('complexItemType', '?')}) is not supported; "
                "only SimpleItem missions can be uploaded (replace surveys/scans by waypoints)"
            )
        if kind != "SimpleItem":
            raise MissionFileError(f"{where}: unknown item type {kind!r}")
        params = raw.get("params")
        if not isinstance(params, list) or len(params) != 7:
            raise MissionFileError(f"{where}: params must be a list of 7 values")
        command, frame = raw.get("command"), raw.get("frame")
        if not isinstance(command, int) or not isinstance(frame, int):
            raise MissionFileError(f"{where}: command and frame must be integers")
        values = tuple(_number(v, f"{where}.params[{i}]") for i, v in enumerate(params))
        _add_jump_id(jump_ids, raw.get("doJumpId", index + 1), index)
        items.append(PlanItem(command, frame, values, bool(raw.get("autoContinue", True))))  # type: ignore[arg-type]
    items = [_jump_target_of_plan(item, jump_ids, f"mission.items[{i}]") for i, item in enumerate(items)]
    notes = []
    for key, inner in (("geoFence", ("circles", "polygons")), ("rallyPoints", ("points",))):
        section = doc.get(key)
        if isinstance(section, dict) and any(section.get(k) for k in inner):
            notes.append(f"{key} in the plan ignored (fence/rally are not supported)")
    return items, notes


def _with_jump_target(item: PlanItem, target: float) -> PlanItem:
    return PlanItem(item.command, item.frame, (target, *item.params[1:]), item.autocontinue)  # type: ignore[arg-type]


def _add_jump_id(jump_ids: dict[int, int], jump_id: object, index: int) -> None:
    """Record item `index`'s doJumpId (QGC writes one per item; absent = its 1-based position)."""
    if isinstance(jump_id, bool) or not isinstance(jump_id, int):
        raise MissionFileError(f"mission.items[{index}]: doJumpId {jump_id!r} is not an integer")
    if jump_id in jump_ids:
        raise MissionFileError(f"mission.items[{index}]: doJumpId {jump_id} is also "
                               f"mission.items[{jump_ids[jump_id]}]'s")
    jump_ids[jump_id] = index


def _seq_of(target: float, seqs: dict[int, int]) -> int | None:
    """The seq that a DO_JUMP's param1 names through `seqs` (file id -> seq), or None."""
    if math.isfinite(target) and target == int(target):
        return seqs.get(int(target))
    return None


def _jump_target_of_plan(item: PlanItem, jump_ids: dict[int, int], where: str) -> PlanItem:
    """A .plan DO_JUMP names its target by doJumpId (QGC); the vehicle wants the item's seq."""
    if item.command != DO_JUMP:
        return item
    seq = _seq_of(item.params[0], jump_ids)
    if seq is None:
        raise MissionFileError(f"{where}: DO_JUMP to doJumpId {item.params[0]:g}, which no item has")
    return _with_jump_target(item, float(seq))


def read_wpl(text: str) -> list[PlanItem]:
    """Items of a QGC WPL 110 file (line index 0, the home position, dropped)."""
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines or lines[0].split() != WPL_HEADER.split():
        raise MissionFileError(f"not a WPL file (first line must be {WPL_HEADER!r})")
    items = []
    positions: dict[int, int] = {}  # row index -> item position (the seq it is uploaded with)
    jump_lines: dict[int, int] = {}  # item position of a DO_JUMP -> its line number
    for number, line in enumerate(lines[1:], start=2):
        fields = line.split("\t") if "\t" in line else line.split()
        if len(fields) != 12:
            raise MissionFileError(f"line {number}: 12 fields expected, got {len(fields)}")
        try:
            index, _, frame, command = (int(f) for f in fields[:4])
            params = tuple(float(f) for f in fields[4:11])
            autocontinue = int(fields[11])
        except ValueError:
            raise MissionFileError(f"line {number}: bad number in {line!r}") from None
        if index == 0:
            continue
        if index in positions:
            raise MissionFileError(f"line {number}: row index {index} used twice")
        positions[index] = len(items)
        if command == DO_JUMP:
            jump_lines[len(items)] = number
        items.append(PlanItem(command, frame, params, bool(autocontinue)))  # type: ignore[arg-type]
    for position, number in jump_lines.items():  # a target is a row index (home = 0): the item's seq
        target = items[position].params[0]
        seq = _seq_of(target, positions)
        if seq is None:
            raise MissionFileError(f"line {number}: DO_JUMP to row {target:g}, which is no mission item")
        items[position] = _with_jump_target(items[position], float(seq))
    return items


def read_mission_file(path: str | Path) -> tuple[list[PlanItem], list[str]]:
    """Items (and notes) of a .plan or WPL file, recognised by its content."""
    text = Path(path).read_text(encoding="utf-8")
    if text.lstrip().startswith("{"):
        return read_plan(text)
    return read_wpl(text), []


def _json_value(value: float) -> float | None:
    return None if math.isnan(value) else value


def _file_params(item: PlanItem) -> tuple[float, ...]:
    """Params as both file formats store them: a DO_JUMP's target is seq + 1 (in a .plan the
    target's doJumpId, in WPL its row, the home row being 0)."""
    if item.command != DO_JUMP:
        return item.params
    return (item.params[0] + 1.0, *item.params[1:])


def write_plan(items: list[PlanItem], home: tuple[float, float, float]) -> str:
    """A QGC .plan document; `home` = (lat deg, lon deg, alt m AMSL)."""
    mission_items = [
        {
            "type": "SimpleItem",
            "autoContinue": item.autocontinue,
            "command": item.command,
            "doJumpId": index + 1,
            "frame": item.frame,
            "params": [_json_value(v) for v in _file_params(item)],
        }
        for index, item in enumerate(items)
    ]
    doc = {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "fcsitl",
        "mission": {
            "version": 2,
            "firmwareType": 12,
            "vehicleType": 2,
            "cruiseSpeed": 15,
            "hoverSpeed": 5,
            "plannedHomePosition": list(home),
            "items": mission_items,
        },
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "rallyPoints": {"points": [], "version": 2},
    }
    return json.dumps(doc, indent=4) + "\n"


def write_wpl(items: list[PlanItem], home: tuple[float, float, float]) -> str:
    """A QGC WPL 110 file with `home` as line index 0."""
    rows = [(0, 0, 16, (0.0, 0.0, 0.0, 0.0, *home), True)]
    rows += [(item.frame, 0, item.command, _file_params(item), item.autocontinue) for item in items]
    lines = [WPL_HEADER]
    for index, (frame, current, command, params, autocontinue) in enumerate(rows):
        values = "\t".join(f"{v:.8f}" for v in params)
        lines.append(f"{index}\t{current}\t{frame}\t{command}\t{values}\t{int(autocontinue)}")
    return "\n".join(lines) + "\n"
