#!/usr/bin/env python3
"""Regenerate docs/benchmarks.md and docs/figures/*.png from the real bench (`fcsitl bench`).

    python scripts/make_benchmarks.py [--jobs 2] [--out docs/benchmarks.md] [--figures docs/figures]

Flies every section's controllers through its scenario with fcsitl.bench.runner.run_flight (the
code behind `fcsitl bench`), computes the physical ISE floor where the scenario's bench file
names one (configs/bench/), checks the issue 3 claims against the figures, and writes the page.
Sections for seeds 002-004 are filled when their scenario file and controller exist; until then
the page says so. Flights run in --jobs processes (2 by default; each flight is CPU-bound).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fcsitl.bench import report  # noqa: E402
from fcsitl.bench.bench_gains import scenario_floor  # noqa: E402
from fcsitl.bench.runner import run_flight  # noqa: E402
from fcsitl.control.gains import load_controller_config  # noqa: E402
from fcsitl.control.registry import controller_names, gains_file, gains_path_for  # noqa: E402
from sim.scenario import SCENARIO_DIR, load_scenario  # noqa: E402

POSITION = ("x", "y", "z")
CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")
SEED000 = ("nptsm2", "nptsm1", "ptsm", "ntsmc")
SEED001 = ("nftsmc-eso", "nftsmc", "pd-eso", "pid")
TABLE3 = {  # seed 001 Table 3 (ISE, m^2 s)
    "pid": {"x": 1.403, "y": 1.124, "z": 14.61},
    "nftsmc": {"x": 0.8643, "y": 0.7155, "z": 10.41},
    "pd-eso": {"x": 2.092, "y": 0.8809, "z": 7.115},
    "nftsmc-eso": {"x": 0.4713, "y": 0.3208, "z": 1.287},
}
TABLE3_FACTOR = 2.5
NPTSM2_SUM_MAX = 2.4

SECTIONS = [
    {"key": "seed001", "title": "Seed 001 set-up: `paper1-helix`", "scenario": "paper1-helix",
     "controllers": ("nptsm2",) + SEED001},
    {"key": "seed000", "title": "Seed 000 claims: `fault-track`", "scenario": "fault-track",
     "controllers": SEED000 + SEED001},
    {"key": "seed000-hover", "title": "Seed 000 style hover faults: `fault-hover`",
     "scenario": "fault-hover", "controllers": SEED000},
    {"key": "seed002", "title": "Seed 002: `paper2-et`", "scenario": "paper2-et",
     "controllers": ("et-adrc", "nptsm2")},
    {"key": "seed003", "title": "Seed 003: `paper3-awan`", "scenario": "paper3-awan",
     "controllers": ("dsc-nn", "nptsm2")},
    {"key": "seed004", "title": "Seed 004: `paper4-draganfly`", "scenario": "paper4-draganfly",
     "controllers": ("backstepping-ao", "nptsm2")},
]


def _pct(value) -> str:
    return "-" if value is None else f"{value:.1f} %"


def _metric(group: str, channel: str):
    return lambda r: _f((r.get(group) or {}).get(channel))


# Published figures of seeds 002-004 beside ours (label, the paper's figure, how to read ours
# from a bench result); the seeds' own tests assert these claims.
PAPER_FIGURES = {
    "seed002": [
        ("transmission reduction vs continuous sampling", "> 95 %",
         lambda r: _pct(r.get("transmission_reduction_pct"))),
        ("transmissions (events)", "-", lambda r: _f(r.get("transmissions"))),
        ("RMSE x / y / z (m)", "- (figures only)",
         lambda r: " / ".join(_f(r["rmse"][c], 3) for c in POSITION)),
    ],
    "seed003": [
        ("RMSE z (m)", "0.0385", _metric("rmse", "z")),
        ("RMSE roll (rad)", "0.0233", _metric("rmse", "roll")),
        ("RMSE pitch (rad)", "0.0207", _metric("rmse", "pitch")),
        ("RMSE yaw (rad)", "0.0139", _metric("rmse", "yaw")),
    ],
    "seed004": [
        ("altitude error after the faults, max (m)", "< 0.2 (2 % of 10 m)",
         _metric("max_abs_error_after_fault", "z")),
        ("RMS roll / pitch / yaw (rad)", "Table 1 (digits lost)",
         lambda r: " / ".join(_f(r["rmse"][c], 3) for c in ("roll", "pitch", "yaw"))),
        ("RMS z (m)", "Table 1 (digits lost)", _metric("rmse", "z")),
    ],
}


def _paper_table(key: str, controllers: tuple[str, ...], by: dict) -> list[str]:
    """| figure | paper | <controller> ... | for PAPER_FIGURES[key]."""
    rows = [f"| figure | paper | {' | '.join(f'`{c}`' for c in controllers)} |",
            "| --- | --- |" + " --- |" * len(controllers)]
    for label, paper, read in PAPER_FIGURES[key]:
        rows.append(f"| {label} | {paper} | {' | '.join(read(by[c]) for c in controllers)} |")
    return rows


def _fly(job: tuple[str, str]):
    scenario, controller = job
    start = time.perf_counter()
    record = run_flight(scenario, controller)
    return scenario, controller, record, time.perf_counter() - start


def _floor(scenario: str):
    return scenario, scenario_floor(load_scenario(scenario))


def _settle(value) -> str:
    return "never" if value is None or math.isinf(value) else f"{value:.3g}"


def _f(value, digits: int = 4) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if value != 0.0 and (abs(value) < 1e-3 or abs(value) >= 1e4):
        return f"{value:.3e}"
    return f"{value:.{digits}g}"


def _verdict(ok: bool) -> str:
    return "**holds**" if ok else "**does not hold**"


def _ise_table(results: list[dict], floor: dict | None, paper: dict | None) -> list[str]:
    head = "| controller | gains | ISE x | ISE y | ISE z | x+y+z |"
    sep = "| --- | --- | --- | --- | --- | --- |"
    if paper:
        head += " Table 3 x / y / z |"
        sep += " --- |"
    if floor:
        head += " ratio to floor x / y / z / sum |"
        sep += " --- |"
    lines = [head, sep]
    for r in results:
        ise = r["ise"]
        total = sum(ise[a] for a in POSITION)
        row = (f"| {r['controller']} | {r['gains']} | " + " | ".join(_f(ise[a]) for a in POSITION)
               + f" | {_f(total)} |")
        if paper:
            p = paper.get(r["controller"])
            row += (" " + " / ".join(_f(p[a]) for a in POSITION) + " |") if p else " - |"
        if floor:
            q = r["ise_floor_ratio"]
            row += " " + " / ".join(f"{q[k]:.2f}" for k in ("x", "y", "z", "sum")) + " |"
        lines.append(row)
    if floor:
        j, s = floor["joint"], floor["single_axis"]
        lines.append(f"| *floor, jointly* | | {_f(j['x'])} | {_f(j['y'])} | {_f(j['z'])} | "
                     f"{_f(j['sum'])} |" + (" |" if paper else "") + " 1 |")
        lines.append(f"| *floor, one axis at a time* | | {_f(s['x'])} | {_f(s['y'])} | "
                     f"{_f(s['z'])} | {_f(s['x'] + s['y'] + s['z'])} |"
                     + (" |" if paper else "") + " |")
    return lines


def _detail_table(results: list[dict], faults: bool) -> list[str]:
    lines = ["| controller | ISE roll / pitch / yaw | TV thrust / tau_x / tau_y / tau_z (per s) "
             "| observer settle s (x y z roll pitch yaw) | T0 s |"
             + (" max error after fault x / y / z (m), roll / pitch / yaw (rad) |" if faults else ""),
             "| --- | --- | --- | --- | --- |" + (" --- |" if faults else "")]
    for r in results:
        att = " / ".join(_f(r["ise"][c], 3) for c in ("roll", "pitch", "yaw"))
        tv = " / ".join(_f(r["tv_u_per_s"][u], 3) for u in ("thrust", "tau_x", "tau_y", "tau_z"))
        by = r["observer_settle_by_channel_s"]
        settle = " ".join(_settle(by[c]) if c in by else "-" for c in CHANNELS) if by else "-"
        row = f"| {r['controller']} | {att} | {tv} | {settle} | {_f(r['predefined_bound_s'])} |"
        if faults:
            after = r["max_abs_error_after_fault"]
            row += (" " + " / ".join(_f(after[c], 3) for c in POSITION) + ", "
                    + " / ".join(_f(after[c], 3) for c in ("roll", "pitch", "yaw")) + " |")
        lines.append(row)
    return lines


def _figures(scenario: str, fig_dir: Path, page: Path) -> list[str]:
    rel = Path(os.path.relpath(fig_dir.resolve(), page.resolve().parent))
    out = []
    for kind in ("tracking", "errors", "disturbance", "inputs"):
        out.append(f"![{scenario} {kind}]({rel.as_posix()}/{scenario}-{kind}.png)")
    return out


def _command(scenario: str, controllers, floor: bool, fig_dir: str) -> str:
    extra = " --floor" if floor else ""
    return (f"fcsitl bench --scenario {scenario} --controller {','.join(controllers)} --json"
            f"{extra} --plot {fig_dir}")


def _seed001_claims(by: dict[str, dict], floor: dict | None) -> list[str]:
    ise = {n: r["ise"] for n, r in by.items()}
    lines = ["", "Claims (issue 3):", ""]
    n2, ne = ise["nptsm2"], ise["nftsmc-eso"]
    ok = all(n2[a] < ne[a] for a in POSITION)
    lines.append(f"- `nptsm2` beats `nftsmc-eso` on every axis: {_verdict(ok)}.")
    total = sum(n2[a] for a in POSITION)
    lines.append(f"- `nptsm2`'s x+y+z ISE is at most {NPTSM2_SUM_MAX}: {_f(total)}, "
                 f"{_verdict(total <= NPTSM2_SUM_MAX)}"
                 + (f" ({total / floor['joint']['sum']:.2f} x the joint floor)." if floor else "."))
    for other in ("nftsmc", "pid"):
        for a in POSITION:
            ok = ne[a] < ise[other][a]
            lines.append(f"- `nftsmc-eso` below `{other}` on {a} ({_f(ne[a])} vs "
                         f"{_f(ise[other][a])}): {_verdict(ok)}.")
    for a in POSITION:
        bound = TABLE3_FACTOR * TABLE3["nftsmc-eso"][a]
        lines.append(f"- `nftsmc-eso` within {TABLE3_FACTOR} x Table 3 on {a} ({_f(ne[a])} vs "
                     f"{_f(bound)} allowed): {_verdict(ne[a] <= bound)}.")
    return lines


def _seed000_claims(by: dict[str, dict]) -> list[str]:
    lines = ["", "Claims (issue 3, seed 000):", ""]
    r = by["nptsm2"]
    cfg = load_controller_config(gains_file(r["gains"], "bench result") if r["gains"] else gains_path_for("nptsm2"))
    t0 = {"position": cfg.position.observer.t0_s, "attitude": cfg.attitude.observer.t0_s}
    settle = r["observer_settle_by_channel_s"]
    ok = all(settle.get(c) is not None
             and settle[c] <= t0["position" if c in POSITION else "attitude"] for c in CHANNELS)
    worst = {loop: max(math.inf if settle.get(c) is None else settle[c] for c in CHANNELS
                       if (c in POSITION) == (loop == "position")) for loop in t0}
    lines.append(f"- The observer estimate settles within T0 after start and after each fault "
                 f"(longest, position: {_settle(worst['position'])} s vs T0 {t0['position']} s; "
                 f"attitude: {_settle(worst['attitude'])} s vs T0 {t0['attitude']} s): "
                 f"{_verdict(ok)}.")
    tv2, tv1 = r["tv_u_per_s"], by["nptsm1"]["tv_u_per_s"]
    ok = all(tv2[u] < tv1[u] for u in ("tau_x", "tau_y", "tau_z"))
    lines.append("- `nptsm2` has lower total variation than `nptsm1` on tau_x / tau_y / tau_z ("
                 + " / ".join(f"{tv2[u]:.3g} vs {tv1[u]:.3g}" for u in ("tau_x", "tau_y", "tau_z"))
                 + f" per s): {_verdict(ok)}.")
    for other in ("ptsm", "ntsmc"):
        mine, theirs = r["max_abs_error_after_fault"], by[other]["max_abs_error_after_fault"]
        lower = [c for c in CHANNELS if mine[c] < theirs[c]]
        higher = [f"{c} ({_f(mine[c], 3)} vs {_f(theirs[c], 3)})" for c in CHANNELS
                  if c not in lower]
        lines.append(f"- `nptsm2` has a lower max error after the fault than `{other}`: "
                     + (f"{_verdict(True)} on all six channels." if not higher else
                        f"{_verdict(True)} on {', '.join(lower)}; {_verdict(False)} on "
                        + ", ".join(higher) + "."))
    others = [n for n in by if n != "nptsm2"]
    ok = all(r["ise"][a] < by[n]["ise"][a] for n in others for a in POSITION)
    lines.append(f"- `nptsm2` has the lowest ISE on x, y and z of all {len(by)} controllers: "
                 f"{_verdict(ok)}.")
    return lines


STATIC = {}
STATIC["intro"] = """# Benchmarks

Generated by `python scripts/make_benchmarks.py` (do not edit by hand; the prose between the
tables lives in that script). Every figure below is a closed-loop flight of the real plant
(`sim/`) and controllers through `fcsitl.bench.runner.run_flight`, the code behind `fcsitl bench`.
ISE is the integral of the squared tracking error (reference - actual, m^2 s) over the whole
flight; TV is the total variation of an applied input per second (chattering); the observer
settle time is the longest time, after t = 0 and after each fault onset, until the 50 ms
smoothed disturbance estimate stays within 5 % of the true lumped disturbance's range
(`fcsitl/bench/metrics.py`); "never" means it leaves the band again before the next event.
The "gains" column names the gains file flown (`configs/controllers/`); per-scenario choices are
in `configs/bench/`.
"""

STATIC["seed001"] = """### Why the figures differ from the papers'

- **The floor.** `fcsitl/control/seed001/ise_floor.py` bounds the ISE of *any* controller under
  the scenario's limits (tilt <= 30 deg, thrust 0.05..2 x hover): a point mass with
  instantaneous attitude and known disturbances, thrust optimised on a 0.01 s grid (a convex
  QP). All ISE on this scenario comes from the first ~2 s (the vehicle starts at rest, 1 m off in
  x and y and 2 m below the climbing reference), so the ratio to the joint floor says how close a
  controller comes to what the limits allow. Table 3's z (1.287) lies below this floor: no
  controller can reproduce it under these limits (nor the paper's own surface from these initial
  errors, which alone costs about 1.38).
- **`nptsm2` (`configs/controllers/nptsm2-paper1.toml`).** Same law and observers as the default
  file; the changes: the thrust vector is the feasible one nearest to the demand (neither
  altitude nor horizontal priority: altitude priority spends all thrust climbing, x 0.82;
  horizontal priority keeps the tilt while z must brake, z 2.3), a z surface with the shape of a
  constant-deceleration braking curve (L1a with exponent coefficient 0.1, about sqrt(|e|)), and
  the position loop at 250 Hz. What remains above the floor is mostly x: the attitude has to
  swing through +-30 deg twice in the first second, which the point-mass floor does for free.
- **`nftsmc-eso` vs Table 3.** Our readings of seed 001 are in `docs/seed001.md`. With Table 2's
  reaching gains (k1 = 0.2, k2 = 1 on x) the law asks for about 1.4 m/s^2 at the start, and its
  equivalent-control term `sig^(1/3)(e')` brakes as soon as the reference's own motion makes e'
  negative, so x barely moves for the first second. An ideal one-axis double integrator with the
  same law gives x 1.135. Feeding the position ESO the virtual input it issued (ADRC's `u`, so
  the attitude loop's lag is estimated as a coupling term) brings the bench within 1 % of that.
  With the applied thrust along the measured body axis it was 1.55: the slow Table 2 roll/pitch
  law cost about 0.34 and the yaw slew about 0.08. x holds both claims, with little margin
  (about 1.13 against 1.178 allowed and about 1.32 for PID). The literal product surface trades
  x for z (x ~0.99, z ~5.0 on the paper model).
- **The baselines** are tuned by one stated rule each (docs/seed001.md): PID and PD + ESO to
  reproduce their own Table 3 columns on the paper model, NFTSMC with Table 2's gains without
  the observer. They are not detuned to make the proposed method win.
"""

STATIC["seed000"] = """### Notes

- **Same observer for every seed 000 law** (PTDO-B, `configs/controllers/{nptsm2,nptsm1,ptsm,ntsmc}.toml`),
  fed the applied input; the laws differ only by surface and reaching law, so these rows
  isolate the surface and reaching-law claims. Seed 001's controllers fly their Table 2 gains.
- **Observer settling.** The position loop runs at 125 Hz so that the position observer's linear
  band can run at omega_lin = 30 rad/s (at 50 Hz it was capped at 15 rad/s by
  omega_lin * dt <= 0.3). At 15 rad/s its lag on a ramping disturbance, 2 zeta / omega_lin =
  0.12 s, times the y disturbance's rate (~0.27 m/s^3 near t = 38 s) gave a 0.032 m/s^2 error
  against a 5 % band of only 0.040 m/s^2 (the y disturbance spans 0.79 m/s^2): the "late
  excursion" at 18.5 s after the second fault. The gust and the metric were not the cause; the
  observer's bandwidth was. The attitude observers use T0 = 0.35 s (not 0.25): after a motor
  fault the true attitude disturbance rings at ~8 Hz for ~0.3 s (the 12.5 ms motor lag is not in
  the controller's model) and the larger far-field gains of T0 = 0.25 followed and fed that
  ringing. Settling is checked per loop against that loop's own T0; `predefined_bound_s` is the
  larger of the two.
- **Chattering.** `nptsm1`, `ptsm` and `ntsmc` use sign-type switching (Gao's law, the PT
  reaching law, and `ptsm`'s singular surface): their estimates keep leaving the 5 % band
  because their inputs chatter, and their TV is one to two orders of magnitude above `nptsm2`'s.
- **ISE** on this scenario is millimetre-level for `nptsm2`, `nptsm1` and `ntsmc` (the vehicle
  starts on the reference); `nptsm1`'s discontinuous reaching term tracks almost as tightly as
  `nptsm2` on x and y (see the table) at ~40x the torque chattering. `ptsm`'s chattering keeps
  motors saturated, and the allocation lowers the collective thrust to keep roll/pitch
  authority (as PX4's does), which costs it altitude.
"""

STATIC["pending"] = ("*Not yet available:* this section is filled by the same script once "
                     "`configs/scenarios/{scenario}.toml` exists and `{controllers}` are "
                     "registered. Missing now: {missing}.")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    parser.add_argument("--out", default=str(ROOT / "docs" / "benchmarks.md"))
    parser.add_argument("--figures", default=str(ROOT / "docs" / "figures"))
    args = parser.parse_args()
    page, fig_dir = Path(args.out), Path(args.figures)
    known = set(controller_names())
    active, pending = [], []
    for sec in SECTIONS:
        missing = [c for c in sec["controllers"] if c not in known]
        if not (SCENARIO_DIR / f"{sec['scenario']}.toml").is_file():
            missing.insert(0, f"scenario {sec['scenario']}")
        (pending if missing else active).append((sec, missing))
    jobs = [(sec["scenario"], c) for sec, _ in active for c in sec["controllers"]]
    floors, records, cpu = {}, {}, {}
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        floor_futures = [pool.submit(_floor, sec["scenario"]) for sec, _ in active]
        for scenario, controller, record, seconds in pool.map(_fly, jobs):
            records[(scenario, controller)] = record
            cpu[(scenario, controller)] = seconds
            print(f"{scenario:<18} {controller:<16} {seconds:6.1f} s", file=sys.stderr)
        for fut in floor_futures:
            scenario, floor = fut.result()
            floors[scenario] = floor
    elapsed = time.perf_counter() - start

    from fcsitl.bench.plots import write_plots

    out = [STATIC["intro"]]
    out.append(f"Regenerated in {elapsed:.0f} s of wall time with {args.jobs} worker(s). "
               "Commands that produce the same figures one scenario at a time:\n")
    out.append("```")
    for sec, _ in active:
        rel_fig = "docs/figures"
        out.append(_command(sec["scenario"], sec["controllers"], floors.get(sec["scenario"])
                            is not None, rel_fig))
    out.append("python scripts/ise_floor.py --altitude-disturbance-up   # the floor alone")
    out.append("```\n")
    for sec in SECTIONS:
        match = [m for s, m in active + pending if s is sec]
        missing = match[0] if match else []
        out.append(f"## {sec['title']}\n")
        out.append(f"<!-- section {sec['key']}: filled by scripts/make_benchmarks.py -->\n")
        if missing:
            out.append(STATIC["pending"].format(scenario=sec["scenario"],
                                                controllers=", ".join(sec["controllers"]),
                                                missing=", ".join(missing)) + "\n")
            continue
        scenario = load_scenario(sec["scenario"])
        recs = [records[(sec["scenario"], c)] for c in sec["controllers"]]
        doc = report.document(scenario.name, scenario.duration_s, recs)
        floor = floors.get(sec["scenario"])
        if floor is not None:
            report.add_floor(doc, floor)
        by = {r["controller"]: r for r in doc["results"]}
        out.append(f"{scenario.description} ({scenario.duration_s:g} s).\n")
        paper = TABLE3 if sec["key"] == "seed001" else None
        out.extend(_ise_table(doc["results"], floor, paper))
        out.append("")
        out.extend(_detail_table(doc["results"], bool(scenario.faults)))
        diverged = [r["controller"] for r in doc["results"] if r["diverged"] or r["nan"]]
        if diverged:
            out.append(f"\nDiverged or NaN: {', '.join(diverged)}.")
        if sec["key"] == "seed001":
            out.extend(_seed001_claims(by, floor))
            out.append("")
            out.append(STATIC["seed001"])
        elif sec["key"] == "seed000":
            out.extend(_seed000_claims(by))
            out.append("")
            out.append(STATIC["seed000"])
        elif sec["key"].startswith("seed00") and sec["key"] not in ("seed000-hover",):
            seed_ctrl = sec["controllers"][0]
            out.append("\nThe paper's figures beside ours (the seed's claims are asserted in its tests):\n")
            out.extend(_paper_table(sec["key"], sec["controllers"], by))
            ok = all(by["nptsm2"]["ise"][a] < by[seed_ctrl]["ise"][a] for a in POSITION)
            out.append(f"\n`nptsm2` (gains `{by['nptsm2']['gains']}`) below `{seed_ctrl}` on x, y and "
                       f"z ISE: {_verdict(ok)}.\n")
        fig_paths = write_plots(recs, fig_dir)
        print("wrote " + ", ".join(p.name for p in fig_paths), file=sys.stderr)
        out.append("")
        out.extend(_figures(sec["scenario"], fig_dir, page))
        out.append("")
    page.write_text("\n".join(out).rstrip() + "\n")
    print(f"wrote {page}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
