"""Identification stage on synthetic per-condition files (PRE_COND contract): the package functions.

The identification rules in the workflow are tested on the session build of the test config
(``tests/test_identify_workflow.py``), their determinism by its rebuild (``tests/test_reliability.py``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from conftest import REPO, TEST_CONFIG

from brakefiv.errors import InputDataError
from brakefiv.identify.models import stribeck
from brakefiv.identify.stage import (
    StageConfig,
    TemperatureFiles,
    compare_job,
    de_job,
    load_mu_v,
    run_job,
    seed_job,
    summary_job,
    temperature_job,
)
from brakefiv.identify.tables import (
    _find_params,
    beta_splits,
    consistency,
    eq1_max,
    read_paper_table,
    reading_evidence,
    truth_friction,
)

TRUTH = {
    "20": [0.4012, 0.8965, 1.0803, 15.62],
    "-20": [0.4223, 0.8367, 2.1402, 2.3361],
}  # mu_k, mu_s, alpha, beta


def make_condition(path: Path, theta, runs=3, bins=25, noise=0.01, seed=0) -> Path:
    rng = np.random.default_rng(seed)
    edges = np.geomspace(0.01, 6.5, bins + 1)
    centres = np.sqrt(edges[:-1] * edges[1:])
    vmean = centres[None, :] * (1 + 0.02 * rng.standard_normal((runs, bins)))
    mu = stribeck(theta, vmean) + rng.normal(0, noise, (runs, bins))
    mu[0, 0] = np.nan  # an empty bin
    ds = xr.Dataset(
        {
            "mu_v": (
                ("run", "sliding_speed"),
                mu,
                {"units": "1", "long_name": "binned mean friction coefficient"},
            ),
            "mu_v_sliding_speed": (("run", "sliding_speed"), vmean, {"units": "m s-1"}),
        },
        coords={
            "run": np.arange(1, runs + 1),
            "sliding_speed": ("sliding_speed", centres, {"units": "m s-1"}),
        },
        attrs={
            "ambient_temperature": 20.0,
            "test_mode": "stop",
            "nominal_speed": 70.0,
            "friction_radius": 0.13,
            "wheel_radius": 0.43,
            "pads": 2,
            "campaign": "test",
        },
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path)
    return path


@pytest.fixture(scope="module")
def cfg() -> StageConfig:
    d = yaml.safe_load(TEST_CONFIG.read_text())["identify"]
    return StageConfig.from_dict(d)


def test_load_mu_v_pools_finite_points(tmp_path):
    p = make_condition(tmp_path / "c.nc", TRUTH["20"], runs=3)
    d = load_mu_v(p)
    assert d["v"].size == d["mu"].size == d["runs"].size == 3 * 25 - 1
    assert np.all(np.isfinite(d["mu"])) and d["run_ids"] == [1, 2, 3]
    c = load_mu_v(p, "bin_centre")
    assert set(np.round(c["v"], 12)) <= set(np.round(d["centres"], 12))


def test_temperature_job_equals_the_separate_steps_and_ignores_workers(tmp_path, cfg):
    """One job per temperature writes what the separate steps give, whatever its process count."""
    p = make_condition(tmp_path / "c.nc", TRUTH["20"], runs=3)
    configs = {k: cfg for k in ("fit", "de", "compare", "summary")}
    out = {}
    for workers in (1, 2):
        d = tmp_path / f"w{workers}"
        names = ("seeds", "runs", "de", "compare", "summary", "params")
        files = TemperatureFiles(*(str(d / f"{n}.json") for n in names))
        temperature_job(str(p), configs, "test", "20", 2, [1, 3], files, workers)
        out[workers] = {n: (d / f"{n}.json").read_bytes() for n in ("seeds", "runs", "summary", "params")}
    assert out[1] == out[2]
    from brakefiv.io import write_json

    write_json(tmp_path / "separate.json", [seed_job(p, cfg, "test", "20", s) for s in (1, 2)])
    assert out[1]["seeds"] == (tmp_path / "separate.json").read_bytes()
    runs = json.loads(out[1]["runs"])
    assert [r["run"] for r in runs] == [1, 3]


def test_stage_jobs_and_params_contract(tmp_path, cfg):
    p = make_condition(tmp_path / "c.nc", TRUTH["20"], runs=3)
    seeds = [seed_job(p, cfg, "test", "20", s) for s in range(1, cfg.seeds + 1)]
    assert seed_job(p, cfg, "test", "20", 1) == seeds[0]  # same seed, same result
    assert seeds[0]["params"] != seeds[1]["params"]  # independent seeds
    runs = [run_job(p, cfg, "test", "20", r) for r in (1, 2, 3)]
    assert runs[0]["n_points"] == 24 and runs[1]["n_points"] == 25
    # a stop with fewer points than parameters is recorded as skipped, not fatal
    short = make_condition(tmp_path / "short.nc", TRUTH["20"], runs=2, bins=3)
    skipped = run_job(short, cfg, "test", "20", 1)
    assert skipped["n_points"] == 2 and "fewer than the 4 parameters" in skipped["skipped"]
    de = de_job(p, cfg, "test", "20")
    assert "wall_time_s" not in de
    cmp_ = compare_job(p, cfg, "test", "20")
    summary, params = summary_job(p, seeds, [*runs, {**skipped, "run": 9}], de, cmp_, cfg, "test", "20")
    assert summary["run_spread"]["skipped_runs"] == [9]
    assert params["model"] == "stribeck"
    assert params["velocity"] == "linear" and params["quantity"] == "mu"  # laws.Friction.to_document()
    assert params["velocity_meaning"] == "sliding speed at the friction radius, m/s"
    from brakefiv.laws import Friction

    assert Friction.from_document(params, "params.json").as_dict() == params["params"]
    assert set(params["params"]) == {"mu_s", "mu_k", "alpha", "beta"}
    assert params["units"] == {"mu_k": "1", "mu_s": "1", "alpha": "s m-1", "beta": "s m-1"}
    assert params["params"]["mu_k"] == pytest.approx(0.4012, abs=0.01)
    assert params["params"]["mu_s"] == pytest.approx(0.8965, rel=0.05)
    sp = summary["seed_spread"]["params"]["mu_k"]
    assert set(sp) == {"n", "mean", "std", "min", "max", "best"} and sp["n"] == cfg.seeds
    assert sp["min"] <= sp["best"] <= sp["max"]
    assert summary["run_spread"]["params"]["alpha"]["n"] == 3
    assert summary["refined"]["ssr"] <= min(s["ssr"] for s in seeds) + 1e-15
    assert 0 < summary["refined_fit"]["e_pct"] < 10 and summary["refined_fit"]["r2_pct"] > 80


def test_truth_lookup_is_tolerant_of_layout(tmp_path):
    a = tmp_path / "a.json"
    a.write_text(
        json.dumps(
            {
                "run": 1,
                "friction": {"law": "stribeck", "mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0},
                "effects": [],
            }
        )
    )
    b = tmp_path / "b.json"
    b.write_text(json.dumps({"params": {"stribeck": {"mu_s": 0.8, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0}}}))
    t = truth_friction([a, b])
    assert t["params"]["mu_s"] == pytest.approx(0.85) and t["n_files"] == 2
    assert _find_params({"x": 1}) is None
    assert truth_friction([]) is None


def test_consistency_of_the_paper():
    paper = read_paper_table(REPO / "resources" / "paperA_table1.csv")
    m20, _ = eq1_max([0.8965, 0.4012, 1.0803, 15.62])
    assert m20 == pytest.approx(0.807, abs=1e-3)  # paper: 0.81 measured at 20 degC
    # unit independence of the maximum: v -> c v with alpha, beta -> alpha/c, beta/c
    m20b, _ = eq1_max([0.8965, 0.4012, 1.0803 / 3.6, 15.62 / 3.6])
    assert m20b == pytest.approx(m20, abs=1e-6)
    df, info = consistency(paper, 0.13, 0.43)
    assert info["supported_velocity_reading"] == "sliding speed at friction radius [m/s]"
    maxima = df[(df["check"].str.startswith("max of eq")) & (df["temperature"] == -20)]
    value = {r.split(" (")[0]: v for r, v in zip(maxima["reading"], maxima["value"], strict=True)}
    assert value["beta primary"] == pytest.approx(0.740, abs=2e-3)  # adopted 22.3361
    assert value["beta split_15.62_2.3361"] == pytest.approx(0.477, abs=2e-3)  # the named variant
    err = info["beta_reading_mean_abs_max_error"]
    assert err["primary"] == min(err.values())


CONSISTENCY = {
    "friction_radius": 0.13,
    "wheel_radius": 0.46,
    "top_speed": 70.0,
    "max_tolerance": 0.03,
    "rise_fraction": 0.1,
    "rise_factor": 1.5,
    "beta_cell": "15.622.3361",
}


def test_beta_splits_enumerates_every_reading():
    assert beta_splits("15.622.3361") == [("15.", "622.3361"), ("15.6", "22.3361"), ("15.62", "2.3361"),
                                          ("15.622", ".3361")]  # fmt: skip
    assert beta_splits("1.52.5") == [("1.", "52.5"), ("1.5", "2.5"), ("1.52", ".5")]
    assert beta_splits("12") == [("1", "2")]


def test_reading_evidence_decides_from_the_text():
    """Every split is evaluated on every statement; the adopted reading is the resource's primary."""
    paper = read_paper_table(REPO / "resources" / "paperA_table1.csv")
    ev, info = reading_evidence(paper, CONSISTENCY, (0.1, 30.0))
    assert set(ev["split"]) == {"15. / 622.3361", "15.6 / 22.3361", "15.62 / 2.3361", "15.622 / .3361"}
    per = ev.groupby("reading")["statement"].apply(lambda s: tuple(sorted(s)))
    assert per.nunique() == 1  # the same statements for every reading
    assert info["adopted"] == "primary" and info["adopted_split"] == "15.6 / 22.3361"
    assert info["holds"]["primary"] > max(v for k, v in info["holds"].items() if k != "primary")

    def get(reading: str, statement: str, temp: float = -20.0) -> pd.Series:
        sel = ev[(ev["reading"] == reading) & (ev["statement"] == statement) & (ev["temperature"] == temp)]
        assert len(sel) == 1, (reading, statement, temp)
        return sel.iloc[0]

    assert get("split_15.62_2.3361", "fig6_max")["value"] == pytest.approx(0.477, abs=2e-3)
    assert not get("split_15.62_2.3361", "slope_cold_steepest")["holds"]
    assert get("primary", "slope_cold_steepest")["holds"]
    assert get("primary", "slope_cold_steepest")["value"] == pytest.approx(0.584 / 0.389, rel=0.01)
    assert not get("split_15._622.3361", "ga_box")["holds"]
    assert not get("split_15.622_0.3361", "negative_slope")["holds"]  # tanh(0.34 v) rises over the stop
    # statements that hold for every reading or for none do not decide
    assert {"fig8_fit", "fig12_high_speed_mu", "table_decimals"} <= set(ev.loc[~ev["decides"], "statement"])
    assert get("primary", "fig6_max")["decides"] and get("primary", "abstract_high_speed_mu")["decides"]


def test_reading_evidence_names_a_table_without_the_split():
    paper = read_paper_table(REPO / "resources" / "paperA_table1.csv")
    short = paper[paper["reading"] != "split_15.622_0.3361"]
    with pytest.raises(InputDataError, match=r"15\.622 / \.3361"):
        reading_evidence(short, CONSISTENCY, (0.1, 30.0))
    with pytest.raises(InputDataError, match="not a split"):
        reading_evidence(paper, {**CONSISTENCY, "beta_cell": "15.622.3362"}, (0.1, 30.0))
