"""Issue 3 / seed 000 claims on fault-track, flown through the real bench (all 8 controllers
once, module fixture): the observers settle within their predefined time T0 after start and
after each fault, nptsm2's attitude torques chatter less than nptsm1's, its largest error after
the fault is below ptsm's and ntsmc's, and it has the lowest position ISE of all.
"""

import pytest

from claims import POSITION
from fcsitl.bench import report
from fcsitl.bench.runner import run_flight
from fcsitl.control.gains import load_controller_config
from fcsitl.bench.bench_gains import gains_path_for_flight

pytestmark = pytest.mark.slow
CONTROLLERS = ("nptsm2", "nptsm1", "ptsm", "ntsmc", "nftsmc-eso", "nftsmc", "pd-eso", "pid")
CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def results() -> dict[str, dict]:
    out = {}
    for name in CONTROLLERS:
        result = report.result_of(run_flight("fault-track", name))
        assert not result["diverged"] and not result["nan"], name
        out[name] = result
    return out


def test_nptsm2_observers_settle_within_their_predefined_time(results):
    r = results["nptsm2"]
    cfg = load_controller_config(gains_path_for_flight("fault-track", "nptsm2"))
    t0 = {"position": cfg.position.observer.t0_s, "attitude": cfg.attitude.observer.t0_s}
    assert r["predefined_bound_s"] == max(t0.values())
    settle = r["observer_settle_by_channel_s"]
    assert set(settle) == set(CHANNELS)
    for channel in CHANNELS:
        loop = "position" if channel in POSITION else "attitude"
        assert settle[channel] is not None, channel  # None: never settles
        assert settle[channel] <= t0[loop], (channel, settle[channel], t0[loop])
    assert r["observer_settled"] and r["observer_settle_s"] <= r["predefined_bound_s"]


def test_nptsm2_chatters_less_than_nptsm1_on_the_attitude_torques(results):
    for torque in ("tau_x", "tau_y", "tau_z"):
        assert results["nptsm2"]["tv_u_per_s"][torque] < results["nptsm1"]["tv_u_per_s"][torque]


@pytest.mark.parametrize("other", ["ptsm", "ntsmc"])
@pytest.mark.parametrize("channel", ["x", "y", "roll", "pitch", "yaw"])
def test_nptsm2_has_the_lower_max_error_after_the_fault(results, other, channel):
    """The channels the motor faults disturb (their torques tilt the vehicle)."""
    mine, theirs = (results[n]["max_abs_error_after_fault"][channel] for n in ("nptsm2", other))
    assert mine < theirs


def test_nptsm2_max_altitude_error_after_the_fault_vs_ptsm(results):
    after = {n: results[n]["max_abs_error_after_fault"]["z"] for n in ("nptsm2", "ptsm")}
    assert after["nptsm2"] < after["ptsm"]


def test_nptsm2_max_altitude_error_after_the_fault_vs_ntsmc(results):
    after = {n: results[n]["max_abs_error_after_fault"]["z"] for n in ("nptsm2", "ntsmc")}
    assert after["nptsm2"] < after["ntsmc"]


@pytest.mark.parametrize("other", CONTROLLERS[1:])
def test_nptsm2_has_the_lowest_position_ise(results, other):
    mine, theirs = results["nptsm2"]["ise"], results[other]["ise"]
    for axis in POSITION:
        assert mine[axis] < theirs[axis], axis
