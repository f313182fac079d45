"""Selection matrix of the friction identifier (docs/identification.md, "Selection matrix").

Writes CSV files of the generator families of ``tests/identify_generators.py`` (every law of the
registry and four curves outside it; velocity profiles; white and AR(1) noise at several R2;
linear and rotary units), runs ``python -m brakefiv identify --compare`` on each in process,
and compares the answer with the truth kept apart from the files (test side only):

* right law: the selected form holds the true curve (the true law's family, with the same
  terms), and its hump / viscous verdicts agree with the curve's physics;
* coverage: the fraction of true parameters inside the selected law's 95 % intervals (registry
  curves whose law was chosen);
* for curves outside the registry: the hump and viscous verdicts, and whether the adequacy
  tests flag the misfit.

Usage: ``.venv/bin/python benchmarks/identify_matrix.py [--quick] [--out results.json]``;
prints the Markdown tables for docs/identification.md. ``--issue-cases DIR`` instead writes the
three records of docs/identification.md's "before and after" (A: a two-sided Stribeck sweep; B:
Coulomb + viscous under positioning moves with AR(1) noise; C: a rotary robot joint at constant
speeds, 18 962 rows) to ``DIR`` and prints the verdict of each.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import identify_generators as gen  # noqa: E402

from brakefiv.identify.cli import main as identify_main  # noqa: E402

#: the law families that hold a registry curve (any of them is the right law)
FAMILY = {
    "stribeck": {"stribeck", "stribeck_viscous", "armstrong"},
    "stribeck_viscous": {"stribeck_viscous", "armstrong"},
    "coulomb_viscous": {"coulomb_viscous", "coulomb_viscous_asym", "stribeck_viscous", "armstrong"},
    "coulomb_viscous_asym": {"coulomb_viscous_asym"},
    "armstrong": {"armstrong", "stribeck_viscous"},
}


def cases(quick: bool) -> list[dict]:
    curves = list(gen.CURVES)
    profiles = ["sweep", "one_sided", "setpoints", "positioning", "sparse"]
    noises = [(0.0, "white"), (0.8, "AR(1) 0.8")]
    r2s = [0.5, 0.9, 0.99, 0.999]
    if quick:
        profiles, r2s = ["sweep", "sparse"], [0.9, 0.999]
    out = []
    for c in curves:
        cur = gen.CURVES[c]
        for prof in profiles:
            if cur.two_sided_only and prof not in gen.TWO_SIDED:
                continue
            for phi, noise in noises:
                if prof == "sparse" and phi > 0:
                    continue  # a hand-made table in random order has no time structure
                for r2 in r2s:
                    out.append({"curve": c, "profile": prof, "phi": phi, "noise": noise, "r2": r2})
    return out


def held_of(form: str) -> dict[str, float | str]:
    """The held parameters of a form's name, ``law[p=0, q=r]`` -> ``{"p": 0.0, "q": "r"}``."""
    if "[" not in form:
        return {}
    out: dict[str, float | str] = {}
    for part in form[form.index("[") + 1 : -1].split(", "):
        k, x = part.split("=")
        try:
            out[k] = float(x)
        except ValueError:
            out[k] = x
    return out


def right_law(selected: dict, curve: gen.Curve, truth_law: str | None) -> bool:
    """The selected form holds the curve's law (family) and states its hump/viscous physics; a form of
    the curve's own law must not hold a parameter away from its true value (F_c = 0 for F_c = 12)."""
    terms = selected["terms"]
    physics = terms["hump"] == curve.hump and terms["viscous"] == curve.viscous
    if truth_law is None:
        return physics
    if selected["model"] == truth_law:
        p = curve.params
        for k, x in selected["held"].items():
            want = p[x] if isinstance(x, str) else x
            if k in p and not math.isclose(p[k], want, abs_tol=1e-12):
                return False
    return physics and selected["model"] in FAMILY[truth_law]


def truth_in_form(selected: dict, curve: gen.Curve) -> dict[str, float] | None:
    """The true values of the selected form's free parameters when the form holds the truth
    exactly (the curve's own law, its held parameters at their true values), else None."""
    if selected["model"] != curve.law:
        return None
    p = dict(curve.params)
    for k, x in selected["held"].items():
        want = p[x] if isinstance(x, str) else x
        if not math.isclose(p[k], want, rel_tol=1e-12, abs_tol=1e-12):
            return None
    return {k: x for k, x in p.items() if k not in selected["held"]}


def run_case(case: dict, root: Path, seed: int) -> dict:
    cur = gen.CURVES[case["curve"]]
    n = 80 if case["profile"] == "sparse" else 1200
    rotary = seed % 2 == 1 and cur.quantity != "mu"
    rec = gen.make_record(cur, case["profile"], n=n, r2=case["r2"], phi=case["phi"], seed=seed, rotary=rotary)
    vu = "deg/s" if rotary else "m/s"
    path = gen.write_csv(rec, root / f"case{seed}.csv", v_unit=vu)
    out = root / f"case{seed}.json"
    t0 = time.perf_counter()
    with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
        code = identify_main(
            ["--input", str(path), "--compare", "--output", str(out), "--quiet", "--seed", str(seed)]
        )
    dt = time.perf_counter() - t0
    res = json.loads(out.read_text())
    row = case | {"seed": seed, "rotary": rotary, "exit": code, "seconds": dt, "law": cur.law}
    pref = res.get("preferred")
    row["selected"] = pref["form"] if pref else None
    row["phi_hat"] = res["selection"]["noise"]["phi"]
    if pref is None:
        row["right"] = row["right_paired"] = False
        return row
    row["right"] = right_law(pref, cur, cur.law)
    other = res["selection"]["rule"].get("with_the_other_standard_error")
    if other:  # the same fits under the paired standard error of the one-standard-error rule
        o = res["selection"]["candidates"][other["selected"]]
        row["selected_paired"] = other["selected"]
        row["right_paired"] = right_law(
            {"terms": o["terms"], "model": o["law"], "held": o["held"]}, cur, cur.law
        )
    row["hump_ok"] = pref["terms"]["hump"] == cur.hump
    row["viscous_ok"] = pref["terms"]["viscous"] == cur.viscous
    truth = truth_in_form(pref, cur) if cur.law is not None and row["right"] else None
    if truth is not None:
        cover = []
        for k, x in truth.items():
            iv = pref["intervals_95"].get(k)
            if iv is None:
                continue
            cover.append(bool(iv["low"] <= x <= iv["high"]))
        row["covered"], row["n_params"] = int(sum(cover)), len(cover)
    return row


def summarise(rows: list[dict]) -> str:
    for r in rows:  # a form of the curve's own law that holds a parameter away from the truth is wrong
        if r["selected"] and r["law"] and r["selected"].split("[")[0] == r["law"]:
            p = gen.CURVES[r["curve"]].params
            for k, x in held_of(r["selected"]).items():
                want = p[x] if isinstance(x, str) else x
                if k in p and not math.isclose(p[k], want, abs_tol=1e-12):
                    r["right"] = False
    lines = []

    def rate(sel: list[dict], key: str) -> str:
        if not sel:
            return "-"
        return f"{sum(bool(r.get(key)) for r in sel)}/{len(sel)}"

    lines += [
        "| curve | law of the registry | right law chosen | hump right | viscous right | no law passed |"
        " truth inside 95 % intervals |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in gen.CURVES:
        sel = [r for r in rows if r["curve"] == c]
        if not sel:
            continue
        cov = [r for r in sel if "covered" in r]
        cv = f"{sum(r['covered'] for r in cov)}/{sum(r['n_params'] for r in cov)}" if cov else "-"
        none = sum(r["selected"] is None for r in sel)
        lines.append(
            f"| {c} | {gen.CURVES[c].law or '(outside)'} | {rate(sel, 'right')} "
            f"({rate(sel, 'right_paired')}) | {rate(sel, 'hump_ok')} | {rate(sel, 'viscous_ok')} | "
            f"{none}/{len(sel)} | {cv} |"
        )
    lines += ["", "| R2 | noise | right law chosen | truth inside 95 % intervals |", "|---|---|---|---|"]
    for r2 in sorted({r["r2"] for r in rows}):
        for noise in sorted({r["noise"] for r in rows}):
            sel = [r for r in rows if r["r2"] == r2 and r["noise"] == noise and r["law"] is not None]
            cov = [r for r in sel if "covered" in r]
            cv = f"{sum(r['covered'] for r in cov)}/{sum(r['n_params'] for r in cov)}" if cov else "-"
            lines.append(f"| {100 * r2:g} % | {noise} | {rate(sel, 'right')} | {cv} |")
    lines += [
        "",
        "| profile | right law chosen (registry curves) | hump and viscous right (outside) |",
        "|---|---|---|",
    ]
    for prof in sorted({r["profile"] for r in rows}):
        reg = [r for r in rows if r["profile"] == prof and r["law"] is not None]
        out = [r for r in rows if r["profile"] == prof and r["law"] is None]
        phys = (
            f"{sum(bool(r.get('hump_ok') and r.get('viscous_ok')) for r in out)}/{len(out)}" if out else "-"
        )
        lines.append(f"| {prof} | {rate(reg, 'right')} | {phys} |")
    secs = [r["seconds"] for r in rows]
    lines += ["", f"{len(rows)} records; {np.median(secs):.1f} s median per record (wall, this machine)."]
    return "\n".join(lines)


#: (curve, the form that holds it exactly) of the coverage study
COVERAGE_FORMS = [
    ("coulomb_viscous", "coulomb_viscous", {}),
    ("exp_stribeck", "armstrong", {"delta": 1.0}),
    ("eq1", "stribeck", {}),
    ("asym", "coulomb_viscous_asym", {}),
]


def coverage(seeds: int, shard: int = 0, shards: int = 1) -> list[dict]:
    """Coverage of the true parameters by the 95 % profile intervals of the true form, fitted alone
    (no selection), over ``seeds`` records per case: sweeps and positioning moves, white and AR(1)
    noise at R2 = 90 % and 99 %."""
    from brakefiv.identify.candidates import Candidate, Scale
    from brakefiv.identify.noise import noise_model
    from brakefiv.identify.select import SelectSettings, fit_candidate, profile_intervals

    rows = []
    k = 0
    for curve, law, held in COVERAGE_FORMS:
        for prof in ("sweep", "positioning"):
            for phi in (0.0, 0.8):
                for r2 in (0.9, 0.99):
                    for _ in range(seeds):
                        k += 1
                        if k % shards != shard:
                            continue
                        rec = gen.make_record(curve, prof, n=1000, r2=r2, phi=phi, seed=50_000 + k)
                        nm = noise_model(rec.v, rec.y)
                        cand = Candidate.of(law, held)
                        sc = Scale.of(rec.v, rec.y)
                        f = fit_candidate(cand, rec.v, rec.y, nm, sc)
                        ivs = profile_intervals(f, rec.v, rec.y, nm, sc, SelectSettings())
                        for name, x in rec.curve.params.items():
                            if name in held:
                                continue
                            iv = ivs[name]
                            rows.append(
                                {"curve": curve, "profile": prof, "phi": phi, "r2": r2, "param": name,
                                 "covered": bool(iv["low"] <= x <= iv["high"])}
                            )  # fmt: skip
    return rows


def coverage_table(rows: list[dict]) -> str:
    lines = ["| form (curve) | noise | R2 | parameters covered | rate |", "|---|---|---|---|---|"]
    for curve, law, held in COVERAGE_FORMS:
        form = Candidate_name(law, held)
        for phi in (0.0, 0.8):
            for r2 in (0.9, 0.99):
                sel = [r for r in rows if r["curve"] == curve and r["phi"] == phi and r["r2"] == r2]
                if sel:
                    c = sum(r["covered"] for r in sel)
                    noise = "white" if phi == 0 else f"AR(1) {phi:g}"
                    lines.append(
                        f"| {form} ({curve}) | {noise} | {100 * r2:g} % | {c}/{len(sel)} | "
                        f"{c / len(sel):.1%} |"
                    )
    c = sum(r["covered"] for r in rows)
    lines.append(f"| all | | | {c}/{len(rows)} | {c / len(rows):.1%} |")
    return "\n".join(lines)


def Candidate_name(law: str, held: dict) -> str:  # noqa: N802 - the form's name as the selection writes it
    from brakefiv.identify.candidates import Candidate

    return Candidate.of(law, held).name


def issue_cases(root: Path) -> int:
    """The issue's three situations on our generators (docs/identification.md, before and after)."""
    import dataclasses

    root.mkdir(parents=True, exist_ok=True)
    a = gen.make_record("exp_stribeck", "sweep", n=1400, r2=0.9995, phi=0.0, seed=11)
    b = gen.make_record("coulomb_viscous", "positioning", n=2480, r2=0.99, phi=0.7, seed=12)
    robot = dataclasses.replace(gen.CURVES["coulomb_viscous"], name="robot", params={"F_c": 0.9, "F_v": 0.5})
    c = gen.make_record(robot, "setpoints", n=18962, r2=0.857, phi=0.3, seed=13, rotary=True, v_max=1.5)
    files = {
        "A": gen.write_csv(a, root / "a.csv", units_row=False),
        "B": gen.write_csv(b, root / "b.csv", units_row=False),
        "C": gen.write_csv(c, root / "c.csv"),
    }
    for name, path in files.items():
        out = root / f"{name}.json"
        with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
            code = identify_main(["--input", str(path), "--compare", "--output", str(out), "--quiet"])
        res = json.loads(out.read_text())
        print(f"{name} ({path.name}): exit {code}: {res['verdict']['line']}")
        for k, cand in res["selection"]["candidates"].items():
            if cand.get("superseded_by"):
                acc = [t for t in cand["reductions"] if t["accepted"]]
                print(f"    {k} superseded by {cand['superseded_by']}: " + "; ".join(t["limit"] for t in acc))
    return 0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--issue-cases", type=Path)
    ap.add_argument("--shard", default="0/1", help="I/N: run every N-th case from the I-th (parallel runs)")
    ap.add_argument("--summarise", type=Path, nargs="*", help="only print the tables of these result files")
    ap.add_argument(
        "--coverage", type=int, metavar="SEEDS", help="the coverage study with SEEDS records per case"
    )
    args = ap.parse_args()
    if args.coverage:
        shard, shards = (int(x) for x in args.shard.split("/"))
        rows = coverage(args.coverage, shard, shards)
        if args.out:
            args.out.write_text(json.dumps(rows))
        print(coverage_table(rows))
        return 0
    if args.summarise and all("param" in r for f in args.summarise for r in json.loads(f.read_text())):
        print(coverage_table([r for f in args.summarise for r in json.loads(f.read_text())]))
        return 0
    if args.summarise:
        print(summarise([r for f in args.summarise for r in json.loads(f.read_text())]))
        return 0
    if args.issue_cases:
        return issue_cases(args.issue_cases)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        todo = cases(args.quick)
        shard, shards = (int(x) for x in args.shard.split("/"))
        for i, case in enumerate(todo):
            if i % shards != shard:
                continue
            for s in range(args.seeds):
                seed = 1000 * s + i
                rows.append(run_case(case, root, seed))
                r = rows[-1]
                print(
                    f"[{len(rows)}/{len(todo) * args.seeds}] {case['curve']} {case['profile']} "
                    f"{case['noise']} R2={case['r2']}: {r['selected']} right={r['right']} "
                    f"{r.get('covered', '-')}/{r.get('n_params', '-')} {r['seconds']:.1f}s",
                    file=sys.stderr,
                    flush=True,
                )
                if args.out:
                    args.out.write_text(json.dumps(rows, indent=1, default=float))
    print(summarise(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
