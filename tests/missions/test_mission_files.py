"""QGC .plan and WPL 110 reading/writing: round trips, ComplexItem refusal, malformed input."""

from __future__ import annotations

import json
import math

import pytest

from fcsitl.tools.mission_files import (
    MissionFileError,
    PlanItem,
    from_wire,
    read_mission_file,
    read_plan,
    read_wpl,
    to_wire,
    write_plan,
    write_wpl,
)
from service.harness import REPO

HOME = (47.397742, 8.545594, 488.0)
EXAMPLE = REPO / "configs" / "missions" / "example.plan"


def same_items(a: list[PlanItem], b: list[PlanItem]) -> bool:
    def eq(x: float, y: float) -> bool:
        return (math.isnan(x) and math.isnan(y)) or math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-9)

    return len(a) == len(b) and all(
        (p.command, p.frame, p.autocontinue) == (q.command, q.frame, q.autocontinue)
        and all(eq(x, y) for x, y in zip(p.params, q.params))
        for p, q in zip(a, b)
    )


def test_example_plan_and_wpl_describe_the_same_mission():
    plan_items, notes = read_mission_file(EXAMPLE)
    wpl_items, _ = read_mission_file(EXAMPLE.with_suffix(".waypoints"))
    assert notes == [] and [i.command for i in plan_items] == [22, 16, 178, 16, 16, 20]
    assert same_items(plan_items, wpl_items)
    assert math.isnan(plan_items[1].params[3])  # null yaw -> NaN


def test_round_trips_through_both_formats_and_the_wire():
    items, _ = read_mission_file(EXAMPLE)
    assert same_items(read_plan(write_plan(items, HOME))[0], items)
    assert same_items(read_wpl(write_wpl(items, HOME)), items)
    wire = [to_wire(item, seq) for seq, item in enumerate(items)]
    assert [w.seq for w in wire] == list(range(len(items)))
    assert (wire[1].x, wire[1].y) == (round(items[1].params[4] * 1e7), round(items[1].params[5] * 1e7))
    back = [from_wire(w.frame, w.command, w.autocontinue, w.params, w.x, w.y, w.z) for w in wire]
    assert all(abs(a.params[4] - b.params[4]) < 1e-7 for a, b in zip(back, items))
    assert read_wpl(write_wpl(items, HOME)) != [] and write_wpl(items, HOME).splitlines()[1].startswith("0\t")


def test_complex_items_and_malformed_files_are_refused_clearly(tmp_path):
    doc = json.loads(EXAMPLE.read_text())
    doc["mission"]["items"].append({"type": "ComplexItem", "complexItemType": "survey"})
    with pytest.raises(MissionFileError, match=r"items\[6\]: ComplexItem \(survey\) is not supported"):
        read_plan(json.dumps(doc))
    doc["mission"]["items"].pop()
    doc["geoFence"]["polygons"] = [{"polygon": [[47.0, 8.0]]}]
    assert read_plan(json.dumps(doc))[1] == ["geoFence in the plan ignored (fence/rally are not supported)"]
    for text, match in (
        ("{not json", "not valid JSON"),
        ('{"fileType": "KML"}', "not a QGroundControl plan"),
        ('{"fileType": "Plan", "mission": {"items": [{"type": "SimpleItem", "params": [1]}]}}', "7 values"),
        ('{"fileType": "Plan", "mission": {"items": [{"type": "SimpleItem", "command": 16, "frame": 3,'
         ' "params": [0, 0, 0, 0, "x", 0, 0]}]}}', "not a number"),
        ("QGC WPL 100\n", "first line"),
        ("QGC WPL 110\n1\t0\t3\t16\t0\t0\n", "12 fields"),
        ("QGC WPL 110\n1\t0\t3\tsixteen\t0\t0\t0\t0\t1\t2\t3\t1\n", "bad number"),
    ):
        with pytest.raises(MissionFileError, match=match):
            (read_plan if text.startswith("{") else read_wpl)(text)


def _plan_with_jump(jump_id_of_target: int, ids: tuple[int, int, int] = (1, 2, 3)) -> str:
    """A QGC-style plan: two waypoints and a DO_JUMP naming its target by doJumpId."""
    wp = {"type": "SimpleItem", "autoContinue": True, "command": 16, "frame": 3}
    items = [
        {**wp, "doJumpId": ids[0], "params": [0, 0, 0, None, 47.3978, 8.5456, 10]},
        {**wp, "doJumpId": ids[1], "params": [0, 0, 0, None, 47.3980, 8.5460, 10]},
        {"type": "SimpleItem", "autoContinue": True, "command": 177, "frame": 2, "doJumpId": ids[2],
         "params": [jump_id_of_target, 3, 0, 0, 0, 0, 0]},
    ]
    return json.dumps({"fileType": "Plan", "mission": {"items": items}})


def test_a_do_jump_target_is_a_seq_on_the_wire_and_a_doJumpId_or_wpl_row_in_files():
    items, _ = read_plan(_plan_with_jump(1))  # QGC: jump to the first waypoint
    assert items[2].params[:2] == (0.0, 3.0)
    wire = [to_wire(item, seq) for seq, item in enumerate(items)]
    assert wire[2].params[0] == 0.0  # the seq of the first waypoint, as PX4 takes it
    written = json.loads(write_plan(items, HOME))["mission"]["items"]
    assert written[2]["params"][0] == written[0]["doJumpId"] == 1
    assert same_items(read_plan(write_plan(items, HOME))[0], items)
    # ids need not be 1..n: the target is found by its doJumpId
    assert read_plan(_plan_with_jump(7, ids=(7, 9, 11)))[0][2].params[0] == 0.0
    with pytest.raises(MissionFileError, match=r"items\[2\]: DO_JUMP to doJumpId 5, which no item has"):
        read_plan(_plan_with_jump(5))
    wpl = write_wpl(items, HOME)
    assert wpl.splitlines()[4].split("\t")[3:5] == ["177", "1.00000000"]  # header, home row 0, then rows 1..3; target row 1
    assert same_items(read_wpl(wpl), items)


def test_ambiguous_jump_ids_and_targets_are_refused_with_the_place_named():
    plan = json.loads(_plan_with_jump(1))
    plan["mission"]["items"][1]["doJumpId"] = 1
    with pytest.raises(MissionFileError, match=r"items\[1\]: doJumpId 1 is also mission.items\[0\]'s"):
        read_plan(json.dumps(plan))
    for bad in ([1], True, "1"):
        plan["mission"]["items"][1]["doJumpId"] = bad
        with pytest.raises(MissionFileError, match=r"items\[1\]: doJumpId .* is not an integer"):
            read_plan(json.dumps(plan))
    items, _ = read_plan(_plan_with_jump(1))
    rows = write_wpl(items, HOME).splitlines()
    renumbered = [rows[0], rows[1], rows[2].replace("1\t", "5\t", 1), rows[3], rows[4]]
    jump = renumbered[4].split("\t")
    assert read_wpl("\n".join([*renumbered[:4], "\t".join([*jump[:4], "5.00000000", *jump[5:]])]))[2].params[0] == 0.0
    for target, what in (("0.00000000", "row 0"), ("9.00000000", "row 9")):
        line = "\t".join([*jump[:4], target, *jump[5:]])
        with pytest.raises(MissionFileError, match=rf"line 5: DO_JUMP to {what}, which is no mission item"):
            read_wpl("\n".join([*rows[:4], line]))
