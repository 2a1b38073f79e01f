"""Issue 3 claims on paper1-helix (seed 001's set-up), flown through the real bench.

Every controller flies the whole 50 s scenario once (module fixture); nptsm2 uses the
scenario's bench gains (configs/bench/paper1-helix.toml). ISE is against the raw reference.
"""

import pytest

from claims import PAPER1_NPTSM2_SUM_MAX, POSITION, TABLE3, TABLE3_FACTOR
from fcsitl.bench import report
from fcsitl.bench.runner import run_flight

pytestmark = pytest.mark.slow
CONTROLLERS = ("nptsm2", "nftsmc-eso", "nftsmc", "pd-eso", "pid")


@pytest.fixture(scope="module")
def ise() -> dict[str, dict[str, float]]:
    out = {}
    for name in CONTROLLERS:
        result = report.result_of(run_flight("paper1-helix", name))
        assert not result["diverged"] and not result["nan"], name
        out[name] = result["ise"]
    return out


def test_nptsm2_beats_nftsmc_eso_on_every_axis(ise):
    for axis in POSITION:
        assert ise["nptsm2"][axis] < ise["nftsmc-eso"][axis], axis


def test_nptsm2_is_near_the_physical_limit(ise):
    assert sum(ise["nptsm2"][a] for a in POSITION) <= PAPER1_NPTSM2_SUM_MAX


def test_nftsmc_eso_beats_nftsmc_on_every_axis(ise):
    for axis in POSITION:
        assert ise["nftsmc-eso"][axis] < ise["nftsmc"][axis], axis


@pytest.mark.parametrize("axis", POSITION)
def test_nftsmc_eso_beats_pid(ise, axis):
    assert ise["nftsmc-eso"][axis] < ise["pid"][axis]


@pytest.mark.parametrize("axis", POSITION)
def test_nftsmc_eso_within_factor_of_table3(ise, axis):
    """x has the least margin (~1.13 vs 1.178 allowed, docs/seed001.md)."""
    assert ise["nftsmc-eso"][axis] <= TABLE3_FACTOR * TABLE3["nftsmc-eso"][axis]
