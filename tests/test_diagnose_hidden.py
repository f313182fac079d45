"""Hidden-effect tests of the diagnosis (issues 6 and 7).

The cases ``ci_cases`` of ``tests/config/diagnose_matrix.yaml`` become small synthetic campaigns
of one generated config, built with ONE snakemake call up to the diagnose outputs (module
fixture); ``benchmarks/diagnose_matrix.py`` builds every case over three master seeds in-process
for docs/diagnosis.md.
Each test reads the diagnosis (analysis side) and the truth files (test side only) and asserts
that exactly the hidden causes are named (nothing on the null cases), that the estimates are
within tolerance of the truth and that the held-out gains exceed their thresholds.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest
import yaml
from conftest import TEST_CONFIG, background, prebuilt, run_snakemake

from brakefiv.seeds import rng

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from diagnose_matrix import confusion  # noqa: E402

HERE = Path(__file__).resolve().parent
MATRIX = yaml.safe_load((HERE / "config" / "diagnose_matrix.yaml").read_text())
SEED = int(os.environ.get("BRAKEFIV_DIAGNOSE_SEED", MATRIX["master_seed"]))
CASES = {name: effects for name, effects, _ in MATRIX["cases"] if name in MATRIX["ci_cases"]}
N_TEMPS = {name: n for name, _, n in MATRIX["cases"]}

#: tolerances of the estimates against the truth
TOL = {
    "c_v": 0.3,  # relative
    "gamma": 0.35,  # relative
    "tau": 0.25,  # relative
    # relative: fade per dissipated energy without the disc-temperature channel; kappa trades
    # off against the cooling time tau_thermal in 20 s drags (docs/diagnosis.md: profile)
    "kappa": 0.6,
    "stiffness_ratio": 0.03,  # relative
    "amplitude": 0.25,  # relative
    "frequency": 1.5,  # Hz
}
MIN_GAIN = 0.05  # held-out relative reduction every named cause must reach


def _draw(case: str, effect: str) -> dict:
    g = rng(SEED, "diagnose-matrix", case, effect)
    out = {"name": effect}
    for key, (lo, hi) in MATRIX["ranges"][effect].items():
        out[key] = (
            int(g.integers(lo, hi + 1))
            if isinstance(lo, int) and isinstance(hi, int)
            else float(g.uniform(lo, hi))
        )
    return out


def matrix_config(path: Path) -> dict:
    """Write the generated config (test.yaml with the matrix campaigns) to ``path``."""
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    template = next(iter(cfg["campaigns"].values()))
    prog = MATRIX["programme"]
    campaigns = {}
    for case, effects in CASES.items():
        c = json.loads(json.dumps(template))
        c.update({k: json.loads(json.dumps(v)) for k, v in prog.items()})
        c["seed"] = int(rng(SEED, "diagnose-matrix-seed", case).integers(0, 2**31))
        c["effects"] = [_draw(case, e) for e in effects]
        c["temperatures"] = c["temperatures"][: N_TEMPS[case]]
        c["record_disc_temperature"] = case in MATRIX["record_disc_temperature"]
        campaigns[f"dm_{case}"] = c
    # keep the test config's own campaigns (other stages may refer to them at parse time);
    # only the matrix campaigns are targeted, so they are not built
    cfg["campaigns"] = {**cfg["campaigns"], **campaigns}
    cfg["diagnose"]["use_simulation"] = False
    # the GA baseline is tested by the `built` fixture; here the baseline is the least-squares
    # refit of the fit runs, which saves the identification jobs of every campaign
    cfg["diagnose"]["baseline_from_identify"] = False
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return cfg


@pytest.fixture(scope="module")
def matrix_build(tmp_path_factory):
    return prebuilt("matrix_build", tmp_path_factory)


@background("matrix_build")
def _build_matrix(work: Path):
    cfg_path = work / "matrix.yaml"
    cfg = matrix_config(cfg_path)
    targets = [f"results/{c}/diagnosis/diagnosis.json" for c in cfg["campaigns"] if c.startswith("dm_")]
    run_snakemake(work, *targets, config=cfg_path, timeout=3000)
    return work, cfg


def _truth(work: Path, campaign: str) -> dict:
    files = sorted((work / "results" / campaign / "truth").rglob("*.json"))
    assert files, f"no truth files for {campaign}"
    return json.loads(files[0].read_text())


def _truth_ratio(work: Path, campaign: str) -> float:
    """Cold/warm stiffness ratio from the truth files."""
    ratios = {}
    for f in (work / "results" / campaign / "truth").rglob("*.json"):
        t = json.loads(f.read_text())
        ratios[t["ambient_temperature"]] = t["derived"].get("stiffness_ratio", 1.0)
    return ratios[min(ratios)] / ratios[max(ratios)]


@pytest.mark.slow
@pytest.mark.workflow
@pytest.mark.parametrize("case", list(CASES))
def test_hidden_effects_are_named_estimated_and_gain(matrix_build, case):
    work, cfg = matrix_build
    campaign = f"dm_{case}"
    doc = json.loads((work / "results" / campaign / "diagnosis" / "diagnosis.json").read_text())
    assert doc["format"] == "brakefiv-diagnosis/1"
    truth = _truth(work, campaign)
    hidden = {e["name"]: e["params"] for e in truth["effects"]}
    named = {f["cause"]: f for f in doc["findings"]}
    assert set(named) == set(hidden), f"{case}: hidden {sorted(hidden)}, named {sorted(named)}"
    for cause, f in named.items():
        p, est = hidden[cause], f["estimate"]
        assert f["gain"]["relative_reduction"] >= MIN_GAIN
        assert f["gain"]["extended"] < f["gain"]["baseline"]
        if cause == "viscous_friction":
            assert est["c_v"] == pytest.approx(p["c_v"], rel=TOL["c_v"])
        elif cause == "thermal_fade":
            if doc["uses_disc_temperature"]:
                assert est["gamma"] == pytest.approx(p["gamma"], rel=TOL["gamma"])
            else:
                kappa = truth["derived"]["fade_per_energy_kJ"]
                assert est["kappa"] == pytest.approx(kappa, rel=TOL["kappa"])
        elif cause == "friction_memory":
            assert est["tau"] == pytest.approx(p["tau"], rel=TOL["tau"])
        elif cause == "pad_stiffness_temperature":
            assert est["stiffness_ratio"] == pytest.approx(
                _truth_ratio(work, campaign), rel=TOL["stiffness_ratio"]
            )
        elif cause == "disc_runout":
            assert est["order"] == p["order"]
            assert est["amplitude"] == pytest.approx(p["amplitude"], rel=TOL["amplitude"])
        elif cause == "sensor_hum":
            assert est["frequency"] == pytest.approx(p["frequency"], abs=TOL["frequency"])
            assert f["evidence"]["artefact"] is True
    if len(hidden) >= 2:
        # the gain of each extension alone and of both together, on every named cause's metric
        comb = doc["combined"]
        assert set(comb["causes"]) == set(hidden)
        assert {c for r in comb["metrics"] for c in r["of"]} == set(hidden)
        for r in comb["metrics"]:
            assert r["together"]["relative_reduction"] >= MIN_GAIN
            assert set(r["alone"]) == set(hidden)


def _cases(work: Path, cfg: dict) -> list[tuple[list[str], list[str]]]:
    out = []
    for campaign in (c for c in cfg["campaigns"] if c.startswith("dm_")):
        truth = _truth(work, campaign)
        doc = json.loads((work / "results" / campaign / "diagnosis" / "diagnosis.json").read_text())
        out.append(([e["name"] for e in truth["effects"]], [f["cause"] for f in doc["findings"]]))
    return out


@pytest.mark.slow
@pytest.mark.workflow
def test_null_cases_name_nothing_and_report_confusion(matrix_build):
    work, cfg = matrix_build
    cases = _cases(work, cfg)
    table = confusion(cases)
    (work / "confusion.json").write_text(json.dumps(table, indent=1, sort_keys=True))
    print(json.dumps(table, sort_keys=True))
    nulls = [named for hidden, named in cases if not hidden]
    assert len(nulls) >= 2, "the matrix needs several null seeds (the benchmark runs nine)"
    assert all(not n for n in nulls), f"false positives on null cases: {nulls}"
    assert set(table["null case"]) == {"nothing"}
    # no miss, misattribution or extra cause anywhere in the matrix
    assert "(not hidden)" not in table
    for h, row in table.items():
        if h != "null case":
            assert set(row) == {h}, f"{h}: {row}"
