"""Bench plumbing that the claim tests rely on: bench overrides, floor ratios (fast)."""

import pytest

from fcsitl.bench import report
from fcsitl.bench.bench_gains import gains_path_for_flight, scenario_gains
from fcsitl.control.registry import gains_path_for
from sim.config_io import ConfigError


def test_paper1_flies_nptsm2_with_its_scenario_gains():
    assert gains_path_for_flight("paper1-helix", "nptsm2") == gains_path_for("nptsm2-paper1")
    assert gains_path_for_flight("paper1-helix", "nftsmc-eso") is None
    assert gains_path_for_flight("fault-track", "nptsm2") == gains_path_for("nptsm2-ideal")
    assert gains_path_for_flight("fault-track", "nptsm1") is None
    assert gains_path_for_flight("paper2-et", "nptsm2") is None  # no bench file: default gains


def test_bad_bench_file_names_the_key(tmp_path):
    (tmp_path / "s.toml").write_text('controller_gains = { nptsm2 = "no-such-gains" }\n')
    with pytest.raises(ConfigError, match="controller_gains"):
        scenario_gains("s", tmp_path)
    (tmp_path / "t.toml").write_text("gains = {}\n")
    with pytest.raises(ConfigError, match="unknown key"):
        scenario_gains("t", tmp_path)


def test_floor_ratios_are_ise_over_the_joint_floor():
    doc = {"results": [{"ise": {"x": 0.5, "y": 0.3, "z": 1.5}}]}
    floor = {"joint": {"x": 0.25, "y": 0.3, "z": 1.0, "sum": 1.55}, "single_axis": {},
             "assumptions": {}}
    ratio = report.add_floor(doc, floor)["results"][0]["ise_floor_ratio"]
    assert ratio == pytest.approx({"x": 2.0, "y": 1.0, "z": 1.5, "sum": 2.3 / 1.55})
