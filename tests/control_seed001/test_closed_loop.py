"""Seed 001's controllers flown on the paper's own six-channel model (paper_model.py)."""

from __future__ import annotations

import math

import pytest

from .paper_model import Flight, reference

CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")


def _max_error_after(flight: Flight, t0: float) -> float:
    worst = 0.0
    for t, x in zip(flight.t_s, flight.state):
        if t >= t0:
            r = reference(t).position_ned_m
            worst = max(worst, *(abs(r[i] - x[i]) for i in range(3)))
    return worst


@pytest.mark.parametrize("name", ["nftsmc-eso", "nftsmc", "pd-eso", "pid"])
def test_every_controller_tracks_the_helix_without_nan(limited_flights, name) -> None:
    flight = limited_flights[name]
    assert flight.finite
    assert all(math.isfinite(v) for v in flight.ise.values())
    assert _max_error_after(flight, 5.0) < 1.0


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_proposed_beats_nftsmc_and_pd_eso_on_every_axis(limited_flights, axis) -> None:
    proposed = limited_flights["nftsmc-eso"].ise[axis]
    assert proposed < limited_flights["nftsmc"].ise[axis]
    assert proposed < limited_flights["pd-eso"].ise[axis]


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_proposed_beats_pid_on_every_axis(limited_flights, axis) -> None:
    assert limited_flights["nftsmc-eso"].ise[axis] < limited_flights["pid"].ise[axis]


def test_eso_estimates_the_lumped_disturbance_within_3_s(limited_flights) -> None:
    """From 3 s after start and after each disturbance change (the paper: "within about 3 s"):
    position loop within 5 % of d1's range, attitude loop RMS within 10 % of d4's range.

    The position ESO is fed the virtual input its law issued, so its estimate holds the
    attitude loop's realisation error too; the truth here is seed 001's D_x (realised input),
    and the two agree once the attitude has caught up."""
    flight = limited_flights["nftsmc-eso"]
    onsets = (0.0, 10.0, 20.0, 30.0)
    settled = [t - max(o for o in onsets if o <= t) >= 3.0 for t in flight.t_s]
    for k in range(len(flight.t_s)):
        if not settled[k]:
            continue
        for i, name in enumerate(CHANNELS[:3]):
            assert abs(flight.disturbance_estimate[k][name] - flight.lumped_truth[k][i]) < 0.05
    for i, name in enumerate(CHANNELS[3:], start=3):
        squares = [
            (flight.disturbance_estimate[k][name] - flight.lumped_truth[k][i]) ** 2
            for k in range(len(flight.t_s))
            if settled[k]
        ]
        assert math.sqrt(sum(squares) / len(squares)) < 0.04  # 10 % of d4's range
