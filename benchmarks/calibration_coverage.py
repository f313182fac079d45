"""Coverage of the calibrated baseline's predictive intervals over seeds (docs/calibration.md).

Campaigns of the second generator (``tests/second_rig.py``: its own rational friction law, rig
dynamics and noise) with its pad mode held by the friction contact (``feedback``: it
self-excites at low speed at 15 degC, nowhere at -30 degC) and a band-limited excitation (not
a family of the calibration), no hidden effect; per seed a new campaign (rig files, runs,
scatter). Each goes through the calibration's own functions (preprocessing, the training-run
friction law, the calibration, the calibrated stops and drags, the validation document) and
the benchmark counts how often the measurement lies inside its predictive interval
(``calibrate.predictive.level``, nominal 90 %):

* ``stop bin``: the held-out runs' mean RMS per speed bin (every bin of every stop);
* ``drag level``: the drag runs' mean of 20 log10 RMS against the interval of the branch that
  holds it (the measured drag counted once, at every speed and temperature);
* ``stop RMSE``: the held-out RMSE / range inside the predictive interval of that score (and how
  often it lies below, above it);
* ``PSD band``: |measured - predicted| band level below its predictive bound;
* ``dominant frequency, stop`` / ``drag``: the measured dominant frequency within
  ``frequency_tolerance`` of a plausible predicted peak; its nominal coverage (``nominal`` in the
  summary) is the predicted probability mass of those peaks, averaged over the cases;
* ``stability``: the self-excited drags (measured 15 dB above the quiet ones at the same
  temperature) predicted with P(self-excited) >= 0.5, and the quiet ones with P < 0.5.

Coverage is reported with its Wilson 95 % interval (the stop bins of one campaign are not
independent: read their interval as a lower bound on the uncertainty). Run::

    .venv/bin/python benchmarks/calibration_coverage.py [--seeds 12] [--out benchmarks/out/coverage.json]
    .venv/bin/python benchmarks/calibration_coverage.py --splits results/paper --seeds 4

(``--splits``: random held-out splits of a built campaign's stop conditions instead, the run
numbers permuted per seed: the virtual rig's own run-to-run scatter, about 1 dB of a run's level
as a whole, which the second generator lacks.) The document is rewritten after every seed.
"""

from __future__ import annotations

import os

# one BLAS thread (before numpy loads; an explicit setting is kept): the in-process fits multiply
# small matrices, on which a second OpenBLAS thread only spins (docs/performance.md)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import math
import resource
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
import second_rig  # noqa: E402

from brakefiv.calibrate.condition import read_calibration  # noqa: E402
from brakefiv.calibrate.stage import calibrate_friction, calibrate_vibration  # noqa: E402
from brakefiv.calibrate.validate import validation  # noqa: E402
from brakefiv.io import write_json, write_netcdf  # noqa: E402
from brakefiv.preprocess.condition import aggregate_condition_files  # noqa: E402
from brakefiv.preprocess.run import preprocess_run_file  # noqa: E402
from brakefiv.preprocess.settings import Settings  # noqa: E402
from brakefiv.simulate.stop import simulate_drags, simulate_stop  # noqa: E402

RIG = {
    "sample_rate": 8000,
    "dt_int": 0.001,
    "friction_radius": 0.15,
    "wheel_radius": 0.40,
    "pads": 2,
    "inertia": 15.0,
    "actuator_tau": 0.05,
    "preload": 5.0,
    "lead": 0.3,
    "modes": [[410.0, 0.03], [1150.0, 0.03]],
    "heat_capacity": 2500.0,
    "cooling": 8.0,
    "scatter": 0.03,
    "wander": 0.003,
    "record_disc_temperature": False,
    "feedback": {"mass": 1.0, "forcing": 4.0, "gain": 1.0, "substeps": 16, "second": 2.0e-4},
    "excitation": {"kind": "band", "low": 100.0, "high": 2000.0},
}
TEMPS = [
    {"ambient": 15.0, "mu_0": 0.75, "mu_d": 0.40, "v_s": 1.2, "v_e": 0.01},
    {"ambient": -30.0, "mu_0": 0.62, "mu_d": 0.42, "v_s": 1.5, "v_e": 0.02},
]
PROGRAMME = {
    "stops": {"runs": 8, "speed": 60, "normal_force": 1000},
    "drags": {"runs": 3, "speeds": [6, 12, 40], "duration": 3.0, "normal_force": 1000},
}


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    if n == 0:
        return math.nan, math.nan
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return c - h, c + h


def campaign(work: Path, seed: int, cfg_all: dict) -> tuple[dict, dict]:
    second_rig.write_campaign(work / "rig", RIG, TEMPS, PROGRAMME, {}, seed)
    settings = Settings.from_config(cfg_all["preprocess"])
    groups = defaultdict(list)
    for f in sorted((work / "rig").rglob("*.nc")):
        out = work / "pre" / f.relative_to(work / "rig")
        out.parent.mkdir(parents=True, exist_ok=True)
        preprocess_run_file(f, out, settings, "cov")
        groups[str(out.parent / out.name.rsplit("_run", 1)[0])].append(out)
    conds = []
    for key, paths in sorted(groups.items()):
        conds.append(Path(key + ".nc"))
        aggregate_condition_files(paths, conds[-1], "cov")
    cal_cfg = {**cfg_all["calibrate"], "pad_mass": RIG["feedback"]["mass"]}
    sim_cfg = {k: cfg_all["simulate"][k] for k in ("rig", "numerics", "constant", "stop")}
    sim_cfg["rig"] = {**sim_cfg["rig"], "pad_mass": RIG["feedback"]["mass"]}
    sim_cfg["calibrate"] = cal_cfg
    docs, cpu = {}, defaultdict(float)
    for stop in [c for c in conds if c.name.startswith("stop_")]:
        t = stop.parent.name
        drags = sorted(str(c) for c in conds if c.parent.name == t and c.name.startswith("drag_"))
        docs[t] = one_condition(stop, drags, work / "out" / t, cfg_all, cal_cfg, sim_cfg, cpu)
    return docs, dict(cpu)


def one_condition(
    stop: Path, drags: list[str], d: Path, cfg_all: dict, cal_cfg: dict, sim_cfg: dict, cpu: dict
) -> dict:
    """The calibration chain of one stop condition (and its drags) into ``d``: the validation
    document and the stop dataset."""
    d.mkdir(parents=True, exist_ok=True)
    temp = float(stop.parent.name[1:])
    c0 = time.process_time()
    fd = calibrate_friction(str(stop), cfg_all["identify"], cal_cfg, "cov")
    write_json(d / "params_train.json", fd)
    c1 = time.process_time()
    write_json(
        d / "vibration.json", calibrate_vibration(str(stop), str(d / "params_train.json"), cal_cfg, "cov")
    )
    c2 = time.process_time()
    ds = simulate_stop(
        str(d / "params_train.json"), str(stop), sim_cfg, temp, "cov", str(d / "vibration.json")
    )
    write_netcdf(ds, d / "stop.nc")
    dr = simulate_drags(
        str(d / "params_train.json"), drags, sim_cfg, temp, "cov", str(d / "vibration.json"), str(stop)
    )
    write_netcdf(dr, d / "drags.nc")
    c3 = time.process_time()
    v = validation(
        read_calibration(d / "vibration.json"),
        str(d / "params_train.json"),
        str(stop),
        str(d / "stop.nc"),
        str(d / "drags.nc"),
        {**cal_cfg, "rmse_threshold": float(cfg_all["simulate"]["claims"]["rmse_threshold"])},
        "cov",
        "files",
    )
    cpu["friction"] += c1 - c0
    cpu["calibrate"] += c2 - c1
    cpu["simulate"] += c3 - c2
    with xr.open_dataset(d / "stop.nc") as s:
        s = s.load()
    return {"validation": v, "stop": s}


def relabelled(src: Path, dst: Path, seed: int) -> Path:
    """``src`` (a preprocessed stop condition) with its run numbers permuted (seeded): the
    held-out split (every other run) then takes another half of the same runs."""
    with xr.open_dataset(src) as ds:
        ds = ds.load()
    runs = ds["run"].values
    perm = np.random.default_rng(seed).permutation(runs)
    out = ds.assign_coords(run=perm).sortby("run")
    dst.parent.mkdir(parents=True, exist_ok=True)
    write_netcdf(out, dst)
    return dst


def splits(results: Path, campaign_name: str, seed: int, cfg_all: dict, work: Path) -> tuple[dict, dict]:
    """One random held-out split of every temperature of a built campaign (its preprocessed
    stop and drag conditions under ``results/<campaign>/preprocessed``): the virtual rig's own
    run-to-run scatter, which the second generator lacks."""
    cal_cfg = {**cfg_all["calibrate"], "pad_mass": cfg_all["simulate"]["rig"]["pad_mass"]}
    sim_cfg = {k: cfg_all["simulate"][k] for k in ("rig", "numerics", "constant", "stop")}
    sim_cfg["calibrate"] = cal_cfg
    docs, cpu = {}, defaultdict(float)
    for tdir in sorted((results / campaign_name / "preprocessed").glob("T*")):
        stops = sorted(tdir.glob("stop_*.nc"))
        if not stops:
            continue
        stop = relabelled(stops[0], work / "pre" / tdir.name / stops[0].name, seed)
        drags = sorted(str(p) for p in tdir.glob("drag_*.nc"))
        docs[tdir.name] = one_condition(stop, drags, work / "out" / tdir.name, cfg_all, cal_cfg, sim_cfg, cpu)
    return docs, dict(cpu)


def _set_mass(c: dict, v: dict) -> float:
    """Predicted probability that the measured dominant frequency is one of the plausible peaks
    of criterion ``c`` (the nominal coverage of that prediction set)."""
    p_min = float(v["branch_min_probability"])
    pks = c.get("predicted") or []
    if "p_self_excited" not in c:
        return float(sum(p["probability"] for p in pks if p["probability"] >= p_min))
    pse = float(c["p_self_excited"] or 0.0)
    w = {"self-excited": pse, "quiet": 1.0 - pse}
    tot = 0.0
    for p in pks:
        m = p["probability"] * w.get(p.get("branch"), 1.0)
        tot += m if m >= p_min else 0.0
    return float(tot)


masses: dict[str, list[float]] = defaultdict(list)


def score(docs: dict) -> dict[str, list[bool]]:
    hits: dict[str, list[bool]] = defaultdict(list)
    for d in docs.values():
        s, v = d["stop"], d["validation"]
        held, lo, hi = (
            s[k].values
            for k in (
                "rms_acc_tangential_exp_heldout",
                "rms_acc_tangential_pred_lower",
                "rms_acc_tangential_pred_upper",
            )
        )
        ok = np.isfinite(held) & np.isfinite(lo) & np.isfinite(hi)
        hits["stop bin"] += [bool(a <= x <= b) for x, a, b in zip(held[ok], lo[ok], hi[ok], strict=True)]
        crit = {c["id"]: c for c in v["criteria"]}
        head = crit["stop_rms_nrmse_range"]
        hits["stop RMSE"].append(bool(head["interval"][0] <= head["value"] <= head["interval"][1]))
        hits["stop RMSE, below its interval"].append(bool(head["value"] < head["interval"][0]))
        hits["stop RMSE, above its interval"].append(bool(head["value"] > head["interval"][1]))
        for cid, c in crit.items():
            if cid == "stop_dominant_frequency" or cid.startswith("drag_frequency_v"):
                # the prediction set: the plausible peaks (probability of being dominant, times the
                # branch's for a drag, >= branch_min_probability) within frequency_tolerance; its
                # nominal coverage is its predicted probability mass
                kind = "stop" if cid.startswith("stop") else "drag"
                hits[f"dominant frequency, {kind}"].append(bool(c["inside_interval"]))
                masses[f"dominant frequency, {kind}"].append(_set_mass(c, v))
        for cid, c in crit.items():
            if cid.startswith("stop_psd_band_"):
                hits["PSD band"].append(bool(c["value"] <= c["interval"][1]))
        levels = {cid: c for cid, c in crit.items() if cid.startswith("drag_level_v")}
        quiet = min(c["measured"] for c in levels.values())
        for c in levels.values():
            hits["drag level"].append(
                bool(c["interval"] and c["interval"][0] <= c["measured"] <= c["interval"][1])
            )
            excited = c["measured"] > quiet + 15.0
            hits["stability"].append(bool((c["p_self_excited"] >= 0.5) == excited))
            hits[f"drag level, {'self-excited' if excited else 'quiet'}"].append(hits["drag level"][-1])
    return hits


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=12)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--out", default=str(REPO / "benchmarks" / "out" / "coverage.json"))
    ap.add_argument(
        "--splits",
        default=None,
        help="instead of new campaigns of the second generator: random held-out splits (one per seed) of "
        "the built campaign RESULTS/CAMPAIGN (e.g. results/paper), the virtual rig's own scatter",
    )
    args = ap.parse_args()
    cfg_all = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    level = float(cfg_all["calibrate"]["predictive"]["level"])
    hits: dict[str, list[bool]] = defaultdict(list)
    cpu: dict[str, float] = defaultdict(float)
    per_seed = []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        t0 = time.time()
        with tempfile.TemporaryDirectory() as d:
            if args.splits:
                res = Path(args.splits)
                docs, c = splits(res.parent, res.name, seed, cfg_all, Path(d))
            else:
                docs, c = campaign(Path(d), seed, cfg_all)
        h = score(docs)
        for k, v in h.items():
            hits[k] += v
        for k, v in c.items():
            cpu[k] += v
        per_seed.append({k: {"covered": int(np.sum(v)), "n": len(v)} for k, v in h.items()})
        print(
            f"seed {seed}: "
            + ", ".join(f"{k} {int(np.sum(v))}/{len(v)}" for k, v in sorted(h.items()))
            + f" ({time.time() - t0:.0f} s)",
            flush=True,
        )
        write(args, level, hits, per_seed, cpu, final=seed == args.first_seed + args.seeds - 1)


def write(args: argparse.Namespace, level: float, hits: dict, per_seed: list, cpu: dict, final: bool) -> None:
    """The coverage document so far (written after every seed: a long run can be stopped)."""
    summary = {}
    for k, v in sorted(hits.items()):
        n, m = len(v), int(np.sum(v))
        lo, hi = wilson(m, n)
        summary[k] = {"covered": m, "n": n, "coverage": m / n if n else math.nan, "wilson95": [lo, hi]}
        if masses.get(k):
            summary[k]["nominal"] = float(np.mean(masses[k]))
        if final:
            print(f"{k}: {m}/{n} = {m / n:.3f} (Wilson 95 % {lo:.3f}-{hi:.3f}), nominal {level:g}")
    done = len(per_seed)
    out = {
        "nominal": level,
        "seeds": done,
        "generator": f"held-out splits of {args.splits}"
        if args.splits
        else "second generator (tests/second_rig.py)",
        "summary": summary,
        "per_seed": per_seed,
        "cpu_s_per_temperature": {k: v / (2 * done) for k, v in cpu.items()},
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1))
    if final:
        print("CPU per temperature [s]:", {k: round(v, 1) for k, v in out["cpu_s_per_temperature"].items()})


if __name__ == "__main__":
    main()
