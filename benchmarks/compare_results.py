"""Old against new results of two builds: the conditions under which a faster method may change them.

A method that is faster but not bit-identical may change results only where no conclusion
changes (docs/performance.md): every scorecard status the same, every plausible-space fraction
inside the old fraction's Wilson interval, every recovered parameter within one bootstrap
standard deviation of the old value. This script checks the three on two ``results/``
directories and lists the files whose digests changed (the ``MANIFEST.sha256`` of each
campaign). Usage::

    .venv/bin/python benchmarks/compare_results.py OLD_RESULTS NEW_RESULTS [--markdown FILE]

Exit status 1 when a condition fails.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np


def _manifest(path: Path) -> dict[str, str]:
    out = {}
    if path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                digest, name = line.split("  ", 1)
                out[name] = digest
    return out


def scorecard(old: Path, new: Path) -> tuple[list[dict], int]:
    """Rows of ``REPRODUCTION.csv`` whose status differs (and the number compared)."""

    def rows(p: Path) -> dict[tuple[str, str], str]:
        with open(p / "REPRODUCTION.csv", newline="") as fh:
            return {(r["paper"], r["item"]): r["status"] for r in csv.DictReader(fh)}

    a, b = rows(old), rows(new)
    diff = [
        {"item": f"{k[0]} {k[1]}", "old": a.get(k), "new": b.get(k)}
        for k in sorted(set(a) | set(b))
        if a.get(k) != b.get(k)
    ]
    return diff, len(set(a) | set(b))


def plausible(old: Path, new: Path) -> tuple[list[dict], int, int]:
    """Claims x readings whose new fraction leaves the old Wilson interval; (rows, compared, changed)."""

    def rows(p: Path) -> dict[tuple[str, str], dict]:
        with open(p / "plausible" / "claims.csv", newline="") as fh:
            return {(r["id"], r["reading"]): r for r in csv.DictReader(fh)}

    a, b = rows(old), rows(new)
    out, changed = [], 0
    for k in sorted(set(a) & set(b)):
        fa, fb = float(a[k]["fraction"] or "nan"), float(b[k]["fraction"] or "nan")
        if np.isnan(fa) and np.isnan(fb):
            continue
        if fa != fb:
            changed += 1
        lo, hi = float(a[k]["ci_low"] or "nan"), float(a[k]["ci_high"] or "nan")
        if not (lo - 1e-12 <= fb <= hi + 1e-12) or a[k]["verdict"] != b[k]["verdict"]:
            out.append({"claim": k[0], "reading": k[1], "old": fa, "new": fb, "interval": (lo, hi)})
    return out, len(set(a) & set(b)), changed


def parameters(old: Path, new: Path) -> list[dict]:
    """Every identified parameter (``params.json``: refined and GA best) of every campaign and
    temperature, old and new, and the difference in old bootstrap standard deviations."""
    out = []
    for po in sorted(old.glob("*/identify/T*/params.json")):
        rel = po.relative_to(old)
        pn = new / rel
        so = po.parent / "summary.json"
        if not (pn.exists() and so.exists()):
            continue
        a, b = json.loads(po.read_text()), json.loads(pn.read_text())
        boot = json.loads(so.read_text()).get("bootstrap", {}).get("params", {})
        for key in ("params", "ga_best"):
            for name, va in a.get(key, {}).items():
                vb = b.get(key, {}).get(name)
                samples = boot.get(name, {}).get("samples")
                sd = float(np.std(samples, ddof=1)) if samples else float("nan")
                out.append(
                    {
                        "where": f"{rel.parts[0]} {rel.parts[2]} {key}",
                        "parameter": name,
                        "old": va,
                        "new": vb,
                        "bootstrap_sd": sd,
                        "in_sd": (abs(vb - va) / sd) if (vb is not None and sd > 0) else float("nan"),
                    }
                )
    return out


def calibration(old: Path, new: Path) -> list[dict]:
    """The calibrated mode (``vibration.json``: frequency, structural damping, family, status)."""
    out = []
    for po in sorted(old.glob("*/calibrate/T*/vibration.json")):
        pn = new / po.relative_to(old)
        if not pn.exists():
            continue
        a, b = json.loads(po.read_text()), json.loads(pn.read_text())
        ta, tb = a["tangential"], b["tangential"]
        out.append(
            {
                "where": f"{po.relative_to(old).parts[0]} {po.parent.name}",
                "status": (a["status"], b["status"]),
                "family": (ta["family"], tb["family"]),
                "frequency": (ta["frequency"], tb["frequency"]),
                "structural_damping_ratio": (ta["structural_damping_ratio"], tb["structural_damping_ratio"]),
            }
        )
    return out


def digests(old: Path, new: Path) -> dict[str, dict[str, int]]:
    """Per campaign: files compared, identical, changed, only in one build."""
    out = {}
    for mo in sorted(old.glob("*/MANIFEST.sha256")):
        a, b = _manifest(mo), _manifest(new / mo.relative_to(old))
        common = set(a) & set(b)
        out[mo.parent.name] = {
            "files": len(set(a) | set(b)),
            "identical": sum(a[k] == b[k] for k in common),
            "changed": sum(a[k] != b[k] for k in common),
            "only_one": len(set(a) ^ set(b)),
        }
    return out


def changed_files(old: Path, new: Path) -> dict[str, list[str]]:
    out = {}
    for mo in sorted(old.glob("*/MANIFEST.sha256")):
        a, b = _manifest(mo), _manifest(new / mo.relative_to(old))
        out[mo.parent.name] = sorted(k for k in set(a) & set(b) if a[k] != b[k])
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--markdown", type=Path, default=None, help="write the tables here")
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args()
    sc, n_sc = scorecard(a.old, a.new)
    pl, n_pl, n_pl_changed = plausible(a.old, a.new)
    pa = parameters(a.old, a.new)
    ca = calibration(a.old, a.new)
    dg = digests(a.old, a.new)
    worst = max((p["in_sd"] for p in pa if np.isfinite(p["in_sd"])), default=0.0)
    ok = not sc and not pl and worst <= 1.0
    lines = [
        f"* scorecard: {n_sc - len(sc)} of {n_sc} statuses the same"
        + ("" if not sc else "; changed: " + ", ".join(f"{d['item']} {d['old']} -> {d['new']}" for d in sc)),
        f"* plausible space: {n_pl} claim x reading fractions, {n_pl_changed} changed, "
        f"{len(pl)} outside the old Wilson interval or with another verdict",
        f"* identified parameters: {len(pa)}, largest change {worst:.3g} bootstrap SD",
        "",
        "| campaign T | estimate | parameter | old | new | old bootstrap SD | change / SD |",
        "|---|---|---|---:|---:|---:|---:|",
    ]
    for p in pa:
        w = p["where"].split()
        lines.append(
            f"| {w[0]} {w[1]} | {w[2]} | {p['parameter']} | {p['old']:.6g} | {p['new']:.6g} | "
            f"{p['bootstrap_sd']:.3g} | {p['in_sd']:.3g} |"
        )
    lines += [
        "",
        "| campaign T | status | family | f_n [Hz] old / new | zeta_s old / new |",
        "|---|---|---|---|---|",
    ]
    for c in ca:
        lines.append(
            f"| {c['where']} | {c['status'][0]} / {c['status'][1]} | {c['family'][0]} / {c['family'][1]} | "
            f"{c['frequency'][0]:.6g} / {c['frequency'][1]:.6g} | "
            f"{c['structural_damping_ratio'][0]:.5g} / {c['structural_damping_ratio'][1]:.5g} |"
        )
    lines += [
        "",
        "| MANIFEST | files | identical | changed | in one build only |",
        "|---|---:|---:|---:|---:|",
    ]
    for k, v in dg.items():
        lines.append(f"| {k} | {v['files']} | {v['identical']} | {v['changed']} | {v['only_one']} |")
    text = "\n".join(lines)
    print(text)
    print("conditions hold" if ok else "A CONDITION FAILS")
    if a.markdown:
        a.markdown.write_text(text + "\n")
    if a.json:
        a.json.write_text(
            json.dumps(
                {
                    "scorecard": sc,
                    "plausible": pl,
                    "parameters": pa,
                    "calibration": ca,
                    "digests": dg,
                    "changed_files": changed_files(a.old, a.new),
                },
                indent=1,
                default=str,
            )
        )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
