"""Multi-seed confusion matrix of the diagnosis on both generators (docs/diagnosis.md).

Every case of ``tests/config/diagnose_matrix.yaml`` is built in-process, as the workflow's rules
build it (generator -> ``brakefiv-rig/1`` files -> ``preprocess_run_file`` ->
``aggregate_condition_files`` -> ``diagnose_campaign``), for several master seeds:

* generator ``virtual``: the project's virtual rig (:mod:`brakefiv.rig`, the cases of
  ``cases`` with the programme of ``programme``), the cases of the snakemake build of
  ``tests/test_diagnose_hidden.py``;
* generator ``second``: the independent generator ``tests/second_rig.py`` (the cases of
  ``second_rig.cases``), the cases of ``tests/test_diagnose_second_rig.py``.

The preprocessed condition files are cached under ``<work>/<generator>/<seed>/<case>/`` and
re-diagnosed on every call (``--rebuild`` regenerates them). The truth is kept apart
(``truth.json`` of each case) and read only here, to score the diagnosis.

Usage::

    .venv/bin/python benchmarks/diagnose_matrix.py run <work> [--generator virtual|second|both]
        [--seeds N] [--cases a,b] [--label NAME] [--jobs 2]
    .venv/bin/python benchmarks/diagnose_matrix.py report <work> [--label NAME]
    .venv/bin/python benchmarks/diagnose_matrix.py build-dir <snakemake build dir>

``run`` writes ``<work>/<label>.json`` (every case: hidden and named causes, the verdicts of the
named causes, misses and their reasons); ``report`` prints the Markdown of docs/diagnosis.md
(confusion per generator, the wrong attributions per generator and seed, the cases).
``build-dir`` reads a snakemake build of campaigns ``dm_*`` (the hidden-effect test's).
"""

from __future__ import annotations

import os

# one BLAS thread (before numpy loads; an explicit setting is kept): the in-process fits multiply
# small matrices, on which a second OpenBLAS thread only spins (docs/performance.md)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import sys
import time
from collections import defaultdict
from collections.abc import Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import yaml

REPO = Path(__file__).resolve().parents[1]
MATRIX_FILE = REPO / "tests" / "config" / "diagnose_matrix.yaml"
TEST_CONFIG_FILE = REPO / "tests" / "config" / "test.yaml"

VOCAB = [
    "viscous_friction",
    "thermal_fade",
    "friction_memory",
    "pad_stiffness_temperature",
    "disc_runout",
    "sensor_hum",
]
FRICTION = ("viscous_friction", "thermal_fade", "friction_memory")


def confusion(cases) -> dict[str, dict[str, int]]:
    """Multi-label confusion counts over cases of (hidden causes, named causes).

    Per hidden cause h: column h when it is named; otherwise every wrongly named cause of that
    case (misattribution) or "nothing". A null case counts its named causes (or "nothing") in
    row "null case"; causes named in addition to all hidden ones go to row "(not hidden)".
    """
    conf: dict[str, dict[str, int]] = {}

    def add(r: str, c: str) -> None:
        conf.setdefault(r, {})
        conf[r][c] = conf[r].get(c, 0) + 1

    for hidden, named in cases:
        hidden, named = set(hidden), set(named)
        wrong = named - hidden
        if not hidden:
            for n in sorted(named) or ["nothing"]:
                add("null case", n)
            continue
        for h in sorted(hidden):
            if h in named:
                add(h, h)
            else:
                for n in sorted(wrong) or ["nothing"]:
                    add(h, n)
        if hidden <= named:
            for n in sorted(wrong):
                add("(not hidden)", n)
    return conf


# ----------------------------------------------------------------------------- building
def matrix() -> dict:
    """The matrix definition (``tests/config/diagnose_matrix.yaml``)."""
    return yaml.safe_load(MATRIX_FILE.read_text())


def test_config() -> dict:
    """The small test config (``tests/config/test.yaml``)."""
    return yaml.safe_load(TEST_CONFIG_FILE.read_text())


def virtual_campaign(seed: int, case: str) -> dict:
    """The virtual-rig campaign of one matrix case (as ``tests/test_diagnose_hidden.py`` makes it),
    with the schema defaults of ``workflow/schemas/campaign.schema.yaml`` filled in."""
    from snakemake.utils import validate

    from brakefiv.seeds import rng

    m = matrix()
    cases = {name: (effects, n) for name, effects, n in m["cases"]}
    effects, n_temps = cases[case]
    cfg = test_config()
    c = json.loads(json.dumps(next(iter(cfg["campaigns"].values()))))
    c.update(json.loads(json.dumps(m["programme"])))
    c["seed"] = int(rng(seed, "diagnose-matrix-seed", case).integers(0, 2**31))
    drawn = []
    for e in effects:
        g = rng(seed, "diagnose-matrix", case, e)
        d: dict[str, Any] = {"name": e}
        for key, (lo, hi) in m["ranges"][e].items():
            d[key] = (
                int(g.integers(lo, hi + 1))
                if isinstance(lo, int) and isinstance(hi, int)
                else float(g.uniform(lo, hi))
            )
        drawn.append(d)
    c["effects"] = drawn
    c["temperatures"] = c["temperatures"][:n_temps]
    c["record_disc_temperature"] = case in m["record_disc_temperature"]
    validate(c, str(REPO / "workflow" / "schemas" / "campaign.schema.yaml"))
    return c


def _build_virtual(case_dir: Path, seed: int, case: str) -> dict:
    """Generate and preprocess one virtual-rig case; returns its truth (effects, derived)."""
    from brakefiv.preprocess.job import RunFiles, condition_job
    from brakefiv.rig.settings import run_settings

    c = virtual_campaign(seed, case)
    pre = test_config()["preprocess"]
    name = f"dm_{case}"
    truth: dict[str, Any] = {
        "effects": [],
        "derived": {},
        "uses_disc_temperature": c["record_disc_temperature"],
    }
    for t in c["temperatures"]:
        amb = float(t["ambient"])
        conds = [("stop", float(c["stops"]["speed"]), c["stops"]["runs"])]
        conds += [("drag", float(v), c["drags"]["runs"]) for v in c["drags"]["speeds"]]
        for mode, speed, n in conds:
            d = case_dir / "work" / f"T{amb:g}" / f"{mode}_v{speed:g}"
            d.mkdir(parents=True, exist_ok=True)
            runs = [
                RunFiles(
                    run=r,
                    rig=str(d / f"rig_{r}.nc"),
                    pre=str(d / f"pre_{r}.nc"),
                    truth=str(d / f"truth_{r}.json"),
                    settings=run_settings(c, amb, mode, speed, r),
                )
                for r in range(1, n + 1)
            ]
            cond = case_dir / "pre" / f"T{amb:g}_{mode}_v{speed:g}.nc"
            cond.parent.mkdir(parents=True, exist_ok=True)
            condition_job(runs, cond, pre, name, mode, speed, amb, True)
            t0 = json.loads(Path(runs[0].truth).read_text())
            truth["effects"] = [{"name": e["name"], "params": e["params"]} for e in t0["effects"]]
            truth["derived"][f"{amb:g}"] = t0["derived"]
            for rf in runs:  # keep only the preprocessed condition files
                Path(rf.rig).unlink()
                Path(rf.pre).unlink()
    derived = truth["derived"]
    ratios = {float(k): v.get("stiffness_ratio", 1.0) for k, v in derived.items()}
    for e in truth["effects"]:
        if e["name"] == "pad_stiffness_temperature" and len(ratios) > 1:
            e["params"]["stiffness_ratio"] = ratios[min(ratios)] / ratios[max(ratios)]
        if e["name"] == "thermal_fade":
            first = next(iter(derived.values()))
            e["params"]["kappa"] = first["fade_per_energy_kJ"]
    return truth


def second_cases() -> dict[str, tuple]:
    """The second generator's cases: name -> (rig, effects, rig overrides, fixed parameters)."""
    out = {}
    for row in matrix()["second_rig"]["cases"]:
        name, rig, effects, over = row[:4]
        out[name] = (rig, effects, over, row[4] if len(row) > 4 else {})
    return out


def _merge(a: Mapping, b: Mapping) -> dict:
    out = json.loads(json.dumps(a))
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else v
    return out


def second_campaign(seed: int, case: str) -> tuple[dict, dict]:
    """(rig settings, effects with drawn magnitudes) of one case of the second generator."""
    from brakefiv.seeds import rng

    m = matrix()["second_rig"]
    rig_name, names, over, fixed = second_cases()[case]
    rig = _merge(m["rigs"][rig_name], over)
    effects = {}
    for name in names:
        g = rng(seed, "second-rig", case, name)
        ranges = m["ranges"][name]
        effects[name] = {
            k: (
                int(g.integers(lo, hi + 1))
                if isinstance(lo, int) and isinstance(hi, int)
                else float(g.uniform(lo, hi))
            )
            for k, (lo, hi) in ranges.items()
        }
        effects[name].update(fixed.get(name, {}))
    return rig, effects


def _build_second(case_dir: Path, seed: int, case: str) -> dict:
    """Write, preprocess and aggregate one case of the second generator; returns its truth."""
    sys.path.insert(0, str(REPO / "tests"))
    import second_rig

    from brakefiv.preprocess.condition import aggregate_condition_files
    from brakefiv.preprocess.run import preprocess_run_file
    from brakefiv.preprocess.settings import Settings
    from brakefiv.seeds import rng

    rig, effects = second_campaign(seed, case)
    truth = second_rig.write_campaign(
        case_dir / "rig",
        rig,
        rig["temperatures"],
        rig["programme"],
        effects,
        int(rng(seed, "second-rig-seed", case).integers(0, 2**31)),
    )
    settings = Settings.from_config(test_config()["preprocess"])
    groups: dict[str, list[Path]] = defaultdict(list)
    for f in sorted((case_dir / "rig").rglob("*.nc")):
        out = case_dir / "work" / f.relative_to(case_dir / "rig")
        out.parent.mkdir(parents=True, exist_ok=True)
        preprocess_run_file(f, out, settings, case)
        groups[out.parent.name + "_" + out.name.rsplit("_run", 1)[0]].append(out)
    for key, paths in sorted(groups.items()):
        cond = case_dir / "pre" / f"{key}.nc"
        cond.parent.mkdir(parents=True, exist_ok=True)
        aggregate_condition_files(paths, cond, case)
        for p in paths:
            p.unlink()
    for f in (case_dir / "rig").rglob("*.nc"):
        f.unlink()
    temps = [float(t["ambient"]) for t in rig["temperatures"]]
    for e in truth["effects"]:
        if e["name"] == "thermal_fade":
            e["params"]["kappa"] = e["params"]["gamma"] * 1e3 / rig["heat_capacity"]
        if e["name"] == "pad_stiffness_temperature" and len(temps) > 1:
            ref = e["params"].get("reference_temperature", 15.0)
            k = e["params"]["coefficient"]
            e["params"]["stiffness_ratio"] = (1 + k * (ref - min(temps))) / (1 + k * (ref - max(temps)))
    return {
        "effects": truth["effects"],
        "rig": rig_name_of(case),
        "uses_disc_temperature": bool(rig["record_disc_temperature"]),
        "max_disc_rise": max(r["max_disc_rise"] for r in truth["runs"]),
    }


def rig_name_of(case: str) -> str:
    return second_cases()[case][0]


def build_case(work: Path, generator: str, seed: int, case: str, rebuild: bool = False) -> Path:
    """Build (or reuse) the preprocessed condition files of one case; returns its directory."""
    case_dir = work / generator / str(seed) / case
    done = case_dir / "truth.json"
    if done.exists() and not rebuild:
        return case_dir
    import shutil

    if case_dir.exists():
        shutil.rmtree(case_dir)
    case_dir.mkdir(parents=True)
    truth = (_build_virtual if generator == "virtual" else _build_second)(case_dir, seed, case)
    for d in ("work", "rig"):
        if (case_dir / d).exists():
            shutil.rmtree(case_dir / d)
    done.write_text(json.dumps(truth, indent=1))
    return case_dir


def diagnosis_config() -> dict:
    """The diagnose settings of the matrices: the test config's, baseline refitted (no GA)."""
    full = test_config()
    return {
        **full["diagnose"],
        "heldout_every": full["calibrate"]["heldout_every"],  # the split is the calibration's key
        "baseline_from_identify": False,
        "use_simulation": False,
    }


def diagnose_case(case_dir: Path, case: str) -> dict:
    """Diagnose one built case; returns the diagnosis document."""
    from brakefiv.diagnose.document import diagnose_campaign

    conds = sorted((case_dir / "pre").glob("*.nc"))
    doc, _, _ = diagnose_campaign(case, conds, [], {}, diagnosis_config())
    return doc


def _summary(doc: Mapping, truth: Mapping) -> dict:
    """The scored verdict of one case: hidden, named, how each was named, and every miss's reason."""
    hidden = {e["name"]: e["params"] for e in truth["effects"]}
    named = {f["cause"]: f for f in doc["findings"]}
    out: dict[str, Any] = {
        "hidden": sorted(hidden),
        "named": sorted(named),
        "wrong": sorted(set(named) - set(hidden)),
        "how": {},
        "misses": {},
        "estimates": {n: f["estimate"] for n, f in named.items()},
        "truth": hidden,
    }
    for n, f in named.items():
        ev = f.get("evidence", {})
        t = ev.get("tests", {})
        out["how"][n] = {
            "named_by": t.get("named_by"),
            "confidence": ev.get("confidence"),
            "gain": f["gain"].get("relative_reduction"),
        }
    for n in hidden:
        if n in named:
            continue
        det = doc.get("detectability", {}).get(n, {})
        cand = doc.get("candidates", {}).get(n, {})
        value = hidden[n].get(det.get("parameter"))
        lim = det.get("limit")
        why = {
            "limit": lim,
            "parameter": det.get("parameter"),
            "value": value,
            "gain": (cand.get("gain") or {}).get("relative_reduction"),
            "verdict": (cand.get("tests") or {}).get("verdict"),
            "unresolved": [u["one_of"] for u in doc.get("unresolved", []) if n in u["one_of"]],
        }
        out["misses"][n] = why
    return out


def _one(args: tuple) -> tuple:
    work, generator, seed, case, rebuild = args
    t0 = time.perf_counter()
    case_dir = build_case(work, generator, seed, case, rebuild)
    t1 = time.perf_counter()
    doc = diagnose_case(case_dir, case)
    t2 = time.perf_counter()
    (case_dir / "diagnosis.json").write_text(json.dumps(doc, indent=1, default=float))
    truth = json.loads((case_dir / "truth.json").read_text())
    s = _summary(doc, truth)
    s.update({"generator": generator, "seed": seed, "case": case, "build_s": t1 - t0, "diagnose_s": t2 - t1})
    return s


def cases_of(generator: str) -> list[str]:
    if generator == "virtual":
        return [row[0] for row in matrix()["cases"]]
    return list(second_cases())


def seeds_of(generator: str, n: int) -> list[int]:
    m = matrix()
    seeds = m["master_seeds"] if generator == "virtual" else m["second_rig"]["master_seeds"]
    return list(seeds)[:n]


def run(
    work: Path,
    generators: Iterable[str],
    n_seeds: int,
    cases: list[str] | None,
    label: str,
    jobs: int,
    rebuild: bool,
) -> None:
    work.mkdir(parents=True, exist_ok=True)
    tasks = [
        (work, g, s, c, rebuild)
        for g in generators
        for s in seeds_of(g, n_seeds)
        for c in cases_of(g)
        if cases is None or c in cases
    ]
    results = []
    with ProcessPoolExecutor(max_workers=jobs) as ex:
        for s in ex.map(_one, tasks):
            results.append(s)
            flag = " WRONG " + ",".join(s["wrong"]) if s["wrong"] else ""
            hidden, named = ",".join(s["hidden"]) or "-", ",".join(s["named"]) or "-"
            print(
                f"{s['generator']:8s} {s['seed']:>9} {s['case']:18s} hidden {hidden:40s} named {named:40s} "
                f"({s['build_s']:.0f}+{s['diagnose_s']:.0f} s){flag}",
                flush=True,
            )
    out = work / f"{label}.json"
    old = json.loads(out.read_text()) if out.exists() else []
    keys = {(r["generator"], r["seed"], r["case"]) for r in results}
    merged = [r for r in old if (r["generator"], r["seed"], r["case"]) not in keys] + results
    out.write_text(json.dumps(merged, indent=1, default=float))


# ----------------------------------------------------------------------------- reporting
def _table(conf: Mapping[str, Mapping[str, int]]) -> list[str]:
    cols = [*VOCAB, "nothing"]
    lines = ["| hidden \\ named | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for h in [*VOCAB, "null case", "(not hidden)"]:
        if h in conf:
            lines.append(f"| {h} | " + " | ".join(str(conf[h].get(n, 0)) for n in cols) + " |")
    return lines


def report(work: Path, label: str) -> str:
    rows = json.loads((work / f"{label}.json").read_text())
    lines = []
    for gen in sorted({r["generator"] for r in rows}):
        sub = [r for r in rows if r["generator"] == gen]
        seeds = sorted({r["seed"] for r in sub})
        wrong = sum(len(r["wrong"]) for r in sub)
        tests = sum(len(VOCAB) - len(r["hidden"]) for r in sub)
        lines.append(f"#### Generator `{gen}`: {len(sub)} campaigns, seeds {', '.join(map(str, seeds))}")
        lines.append("")
        lines.append(f"Wrong attributions: **{wrong}** of {tests} tests of a cause that was not hidden.")
        lines.append("")
        lines += _table(confusion([(r["hidden"], r["named"]) for r in sub]))
        lines.append("")
        lines.append("| case | " + " | ".join(f"seed {s}" for s in seeds) + " |")
        lines.append("|---" * (len(seeds) + 1) + "|")
        for case in dict.fromkeys(r["case"] for r in sub):
            cells = []
            for s in seeds:
                r = next((x for x in sub if x["case"] == case and x["seed"] == s), None)
                if r is None:
                    cells.append("")
                    continue
                parts = []
                for n in r["named"]:
                    how = r["how"].get(n, {})
                    tag = "" if how.get("named_by") in (None, "direct test") else f" ({how['named_by']})"
                    parts.append(("**WRONG** " if n in r["wrong"] else "") + n + tag)
                for n in r["misses"]:
                    parts.append(f"missed {n}")
                cells.append("; ".join(parts) or "nothing")
            hidden = next(x["hidden"] for x in sub if x["case"] == case)
            lines.append(f"| {case} ({'+'.join(hidden) or 'null'}) | " + " | ".join(cells) + " |")
        lines.append("")
        lines.append("| seed | wrong attributions | exact cases |")
        lines.append("|---|---|---|")
        for s in seeds:
            ss = [r for r in sub if r["seed"] == s]
            exact = sum(set(r["hidden"]) == set(r["named"]) for r in ss)
            lines.append(f"| {s} | {sum(len(r['wrong']) for r in ss)} | {exact} / {len(ss)} |")
        lines.append("")
    return "\n".join(lines)


def build_dir(work: Path) -> None:
    """Confusion matrix and cases of a snakemake build of campaigns ``dm_*``."""
    rows = []
    for d in sorted((work / "results").glob("dm_*")):
        diag = d / "diagnosis" / "diagnosis.json"
        truths = sorted((d / "truth").rglob("*.json"))
        if not diag.exists() or not truths:
            continue
        doc = json.loads(diag.read_text())
        t0 = json.loads(truths[0].read_text())
        rows.append(([e["name"] for e in t0["effects"]], [f["cause"] for f in doc["findings"]]))
    print("\n".join(_table(confusion(rows))))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("work", type=Path)
    r.add_argument("--generator", default="both", choices=["virtual", "second", "both"])
    r.add_argument("--seeds", type=int, default=3)
    r.add_argument("--cases", default=None)
    r.add_argument("--label", default="matrix")
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--rebuild", action="store_true")
    p = sub.add_parser("report")
    p.add_argument("work", type=Path)
    p.add_argument("--label", default="matrix")
    b = sub.add_parser("build-dir")
    b.add_argument("work", type=Path)
    a = ap.parse_args(argv)
    if a.cmd == "run":
        gens = ["virtual", "second"] if a.generator == "both" else [a.generator]
        cases = a.cases.split(",") if a.cases else None
        run(a.work, gens, a.seeds, cases, a.label, a.jobs, a.rebuild)
    elif a.cmd == "report":
        print(report(a.work, a.label))
    else:
        build_dir(a.work)


if __name__ == "__main__":
    main()
