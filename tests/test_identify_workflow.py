"""Identification stage outputs of the full test build (session fixture ``built``)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import REPO, TEST_CONFIG, run_snakemake

from brakefiv.identify.tables import paper_value, read_paper_table, table1

CONF = yaml.safe_load(TEST_CONFIG.read_text())
CAMP = CONF["campaigns"]["test"]
TEMPS = [str(int(t["ambient"])) for t in CAMP["temperatures"]]
PNG = b"\x89PNG\r\n\x1a\n"

pytestmark = pytest.mark.workflow


def _truth(t: str) -> dict:
    """Ground truth as configured for the virtual rig (tests may read it)."""
    for tc in CAMP["temperatures"]:
        if str(int(tc["ambient"])) == t:
            return tc["friction"]
    raise KeyError(t)


@pytest.mark.parametrize("temp", TEMPS)
def test_params_contract_and_recovery(built: Path, temp: str) -> None:
    d = built / f"results/test/identify/T{temp}"
    p = json.loads((d / "params.json").read_text())
    assert p["model"] == "stribeck"
    assert p["velocity"] == "linear" and p["velocity_meaning"] == "sliding speed at the friction radius, m/s"
    assert set(p["params"]) == {"mu_s", "mu_k", "alpha", "beta"}
    truth = _truth(temp)
    # the virtual rig scatters friction run to run by a few per cent: loose tolerances
    assert p["params"]["mu_k"] == pytest.approx(truth["mu_k"], rel=0.05)
    assert p["params"]["alpha"] == pytest.approx(truth["alpha"], rel=0.25)
    assert p["fit"]["r2_pct"] > 90
    # quality gate of the fit (identify/quality.py), for the diagnosis and the scorecard
    assert set(p["quality"]) == {"passed", "reasons"} and p["quality"]["passed"] is True
    n_seeds, n_runs = CONF["identify"]["seeds"], CAMP["stops"]["runs"]
    seeds, runs = (json.loads((d / f).read_text()) for f in ("seeds.json", "runs.json"))
    assert len(seeds) == n_seeds and len(runs) == n_runs
    assert [s["seed_index"] for s in seeds] == list(range(1, n_seeds + 1))
    assert not list(d.glob("seed[0-9]*.json")) and not list(d.glob("run[0-9]*.json"))
    s = json.loads((d / "summary.json").read_text())
    assert s["quality"]["criteria"]["r2_pct"]["value"] == pytest.approx(p["fit"]["r2_pct"])
    assert s["seed_spread"]["n"] == n_seeds and s["run_spread"]["n"] == n_runs
    for name in ("mu_s", "mu_k", "alpha", "beta"):
        st = s["seed_spread"]["params"][name]
        assert st["min"] <= st["best"] <= st["max"]
        assert s["identifiability"][name]["identifiable"] in (True, False)
    assert s["refined"]["ssr"] <= s["ga_best"]["fit"]["ssr"] + 1e-15
    assert s["model_comparison"]["preferred"] in ("stribeck", "stribeck_viscous")
    assert s["differential_evolution"]["evaluations"] > 0


def test_table1_paper_ours_truth_differences(built: Path) -> None:
    tab = pd.read_csv(built / "results/test/tables/paperA_table1.csv")
    assert set(tab["temperature"]) == {float(t) for t in TEMPS}
    assert len(tab) == 7 * len(TEMPS)  # four parameters and three fit measures per temperature
    paper = read_paper_table(REPO / "resources" / "paperA_table1.csv")
    for t in TEMPS:
        for name in ("mu_s", "mu_k", "alpha", "beta"):
            row = tab[(tab.temperature == float(t)) & (tab.parameter == name)].iloc[0]
            assert row["paper"] == paper_value(paper, float(t), name)  # the primary reading
            assert row["truth"] == pytest.approx(_truth(t)[name])
            assert row["ours_minus_truth"] == pytest.approx(row["ours"] - row["truth"])
            assert row["ours_minus_paper"] == pytest.approx(row["ours"] - row["paper"])
            assert row["seed_std"] >= 0 and row["run_std"] >= 0
    md = (built / "results/test/tables/paperA_table1.md").read_text()
    assert md.startswith("## Paper A Table 1 reproduction") and "| mu_s |" in md
    methods = pd.read_csv(built / "results/test/tables/identify_methods.csv")
    assert {"GA best of seeds", "differential_evolution", "model stribeck_viscous"} <= set(methods["item"])


def test_table1_truth_column_empty_without_truth() -> None:
    """A files campaign has no truth files: the truth column stays empty (NaN)."""
    paper = read_paper_table(REPO / "resources" / "paperA_table1.csv")
    fake = {
        "refined": {"params": dict.fromkeys(("mu_s", "mu_k", "alpha", "beta"), 1.0)},
        "ga_best": {
            "params": dict.fromkeys(("mu_s", "mu_k", "alpha", "beta"), 1.0),
            "fit": {"e_pct": 1.0, "e_sum_pct": 1.0, "r2_pct": 99.0},
        },
        "refined_fit": {"e_pct": 1.0, "e_sum_pct": 1.0, "r2_pct": 99.0},
        "seed_spread": {"params": {}, "e_pct": {}, "e_sum_pct": {}, "r2_pct": {}},
        "run_spread": {"params": {}},
        "identifiability": {k: {"identifiable": True} for k in ("mu_s", "mu_k", "alpha", "beta")},
    }
    fake["seed_spread"]["params"] = {k: {"mean": 1.0} for k in ("mu_s", "mu_k", "alpha", "beta")}
    tab = table1({"20": fake}, paper, {"20": None})
    assert tab["truth"].isna().all()
    assert tab.loc[tab.parameter == "mu_s", "ours_minus_paper"].iloc[0] == pytest.approx(1.0 - 0.8965)


def test_figures_and_consistency_written(built: Path) -> None:
    for name in ("paperA_fig8.png", "ga_convergence.png"):
        data = (built / "results/test/figures" / name).read_bytes()
        assert data.startswith(PNG) and len(data) > 10_000
    cons = pd.read_csv(built / "results/test/tables/paperA_consistency.csv")
    assert {"check", "temperature", "reading", "value", "reference", "holds"} <= set(cons.columns)
    assert cons["check"].str.contains("30 km/h").any()


def test_changing_seed_count_plans_only_identify_reruns(built: Path, tmp_path: Path) -> None:
    conf = yaml.safe_load(TEST_CONFIG.read_text())
    conf["identify"]["seeds"] = conf["identify"]["seeds"] + 1
    cfg = tmp_path / "more_seeds.yaml"
    cfg.write_text(yaml.safe_dump(conf, sort_keys=False))  # key order is part of the params hash
    target = f"results/test/identify/T{TEMPS[0]}/summary.json"
    proc = run_snakemake(built, "-n", target, config=cfg)
    planned = set()
    for line in proc.stdout.splitlines():
        line = line.strip()
        if line.startswith("rule ") or line.startswith("localrule "):
            planned.add(line.split()[1].rstrip(":"))
    # the identification of that temperature (one job: seeds, runs, DE, comparison, summary),
    # nothing upstream and no other temperature
    assert planned == {"identify_temperature_test"}, planned
    assert proc.stdout.count("rule identify_temperature_test:") == 1
    assert "Params have changed since last execution" in proc.stdout, proc.stdout[-3000:]
    assert f"wildcards: campaign=test, temp={TEMPS[0]}" in proc.stdout
    assert not {r for r in planned if r.startswith(("rig_", "preprocess_"))}, planned


def test_files_campaign_table_needs_no_truth(built: Path, tmp_path: Path) -> None:
    """A files campaign (rig files from elsewhere) plans the identification without any truth file."""
    lab = tmp_path / "lab"
    for src in sorted((built / "results/test/rig").glob("T*/stop_v*/run*.nc")):
        dst = lab / src.parent.parent.name / src.parent.name / src.name
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_bytes(src.read_bytes())
    conf = yaml.safe_load(TEST_CONFIG.read_text())
    conf["campaigns"]["lab"] = {"source": "files", "path": str(lab)}
    cfg = tmp_path / "lab.yaml"
    cfg.write_text(yaml.safe_dump(conf, sort_keys=False))
    work = tmp_path / "work"
    # the identification jobs of a files campaign are planned from its index (rig_index checkpoint)
    proc = run_snakemake(work, "-n", "--", "results/lab/tables/paperA_table1.csv", config=cfg)
    assert "checkpoint rig_index:" in proc.stdout and "rule identify_temperature_lab:" not in proc.stdout
    run_snakemake(work, "results/lab/rig/index.json", config=cfg, cores=1)
    proc = run_snakemake(work, "-n", "--", "results/lab/tables/paperA_table1.csv", config=cfg)
    assert "rule identify_table1:" in proc.stdout and "rule identify_temperature_lab:" in proc.stdout
    assert proc.stdout.count("rule identify_temperature_lab:") == 2  # both stop temperatures
    assert "results/lab/truth" not in proc.stdout
    assert "results/lab/rig/T" not in proc.stdout
