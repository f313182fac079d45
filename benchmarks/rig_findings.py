"""Which of paper A's Figs 3-5 findings the virtual rig shows, per Table 1 beta reading.

Usage::

    .venv/bin/python benchmarks/rig_findings.py [--runs N] [--sample-rate HZ] [--config FILE]

Runs ``--runs`` stops per temperature of campaign ``paper`` (its rig, ``sample_rate``
reduced for speed) once with the campaign's own -20 degC law and once with each named beta
variant of ``resources/paperA_table1.csv``, and prints the tangential RMS (0.1 s windows,
mean per speed band), the -20/20 degC and low/high speed ratios, the sound ratio and the
dominant frequency per band (the table of docs/virtual-rig.md, "Which of the paper's
experimental findings appear").
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np
import scipy.signal
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from brakefiv.identify.tables import paper_value, read_paper_table, table_readings  # noqa: E402
from brakefiv.rig.virtual import run_settings, simulate_run  # noqa: E402

BANDS = {
    "<5": (0.5, 5.0),
    "<10": (0.5, 10.0),
    "<30": (0.5, 30.0),
    "20-30": (20.0, 30.0),
    ">=30": (30.0, 71.0),
}


def stops(campaign: dict, temp: float, runs: int, fs: float) -> dict[str, float]:
    """Band statistics of ``runs`` stops at ``temp``."""
    speeds, rms, wins, sound = [], [], [], []
    for r in range(1, runs + 1):
        ds, _ = simulate_run(run_settings(campaign, temp, "stop", 70.0, r), "stop", 70.0, r, "findings")
        n = int(0.1 * fs)
        a = ds.acc_tangential.values.astype(float)
        m = a.size // n
        w = a[: m * n].reshape(m, n)
        w = w - w.mean(axis=1, keepdims=True)
        speeds.append(ds.speed.values[: m * n].reshape(m, n).mean(axis=1))
        rms.append(np.sqrt((w**2).mean(axis=1)))
        wins.append(w)
        sound.append(float(np.sqrt(np.mean(ds.sound_pressure.values.astype(float) ** 2))))
    s, q, w = np.concatenate(speeds), np.concatenate(rms), np.concatenate(wins)
    out: dict[str, float] = {
        "max": float(q.max()),
        "sound": float(np.mean(sound)),
        "sound_sd": float(np.std(sound)),
    }
    for name, (lo, hi) in BANDS.items():
        sel = (s >= lo) & (s < hi)
        out[f"rms{name}"] = float(q[sel].mean())
        f, p = scipy.signal.welch(w[sel], fs=fs, nperseg=w.shape[1], axis=1)
        p = p.mean(axis=0)
        keep = f >= 100.0
        out[f"f{name}"] = float(f[keep][np.argmax(p[keep])])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=6)
    ap.add_argument("--sample-rate", type=float, default=5000.0)
    ap.add_argument("--config", default=str(REPO / "config" / "config.yaml"))
    args = ap.parse_args()
    paper = yaml.safe_load(Path(args.config).read_text())["campaigns"]["paper"]
    table = read_paper_table(REPO / "resources" / "paperA_table1.csv")
    base = copy.deepcopy(paper)
    base["sample_rate"] = args.sample_rate
    temps = sorted((float(t["ambient"]) for t in base["temperatures"]), reverse=True)
    warm, cold = temps[0], temps[-1]
    res = {"campaign": {t: stops(base, t, args.runs, args.sample_rate) for t in (warm, cold)}}
    for rd in table_readings(table):
        beta = paper_value(table, cold, "beta", rd)
        if rd == "primary" or not 0.1 <= beta <= 30.0:  # outside the GA box: not simulated
            continue
        c = copy.deepcopy(base)
        for t in c["temperatures"]:
            if float(t["ambient"]) == cold:
                t["friction"]["beta"] = beta
        res[rd] = {cold: stops(c, cold, args.runs, args.sample_rate), warm: res["campaign"][warm]}
    for name, r in res.items():
        w, c = r[warm], r[cold]
        print(f"== {name}: cold beta law {'(campaign)' if name == 'campaign' else name}")
        for t, d in ((warm, w), (cold, c)):
            print(f"  {t:g} degC: " + ", ".join(f"{k} {v:.3g}" for k, v in d.items()))
        ratios = {b: c[f"rms{b}"] / w[f"rms{b}"] for b in BANDS}
        print(
            "  cold/warm RMS: "
            + ", ".join(f"{b} {v:.2f}" for b, v in ratios.items())
            + f", sound {c['sound'] / w['sound']:.2f}"
        )
        for t, d in ((warm, w), (cold, c)):
            print(
                f"  low/high {t:g} degC: <10/>=30 {d['rms<10'] / d['rms>=30']:.2f}, <30/>=30 "
                f"{d['rms<30'] / d['rms>=30']:.2f}, 20-30/>=30 {d['rms20-30'] / d['rms>=30']:.2f}"
            )


if __name__ == "__main__":
    main()
