"""The reproduction scorecard: every paper item has a row, and its numbers are the
pipeline's own outputs (read back from the tables they came from)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from brakefiv import evidence as E
from brakefiv.report.scorecard import EQ1_PARAMETERS, STATUSES

PAPER_A_ITEMS = [f"Fig. {i}" for i in range(1, 16)] + ["Table 1"]
PAPER_B_ITEMS = [f"Fig. {i}" for i in range(1, 12)] + [f"Table {i}" for i in range(1, 8)]


@pytest.fixture(scope="module")
def card(built: Path) -> pd.DataFrame:
    return pd.read_csv(built / "results" / "REPRODUCTION.csv", dtype=str, keep_default_na=False)


def test_every_item_of_both_papers_has_a_row(card: pd.DataFrame) -> None:
    for paper, items in (("A", PAPER_A_ITEMS), ("B", PAPER_B_ITEMS)):
        names = card.loc[card["paper"] == paper, "item"]
        for item in items:
            assert any(n == item or n.startswith(item + " ") for n in names), (paper, item)


def test_no_row_is_missing_and_statuses_are_known(card: pd.DataFrame) -> None:
    assert set(card["status"]) <= set(STATUSES) - {"missing"}, card[card["status"] == "missing"]
    schem = card[card["kind"] == "schematic"]
    assert len(schem) >= 9  # paper A Figs 1, 2, 7, 9; paper B Figs 1, 6, 7, 8, 10
    assert (schem["status"] == "cannot be reproduced").all()
    assert schem["note"].str.contains("stands in").all()


def test_table1_numbers_are_read_from_the_identification_table(built: Path, card: pd.DataFrame) -> None:
    t1 = pd.read_csv(built / "results" / "test" / "tables" / "paperA_table1.csv")
    rows = card[card["item"].str.startswith("Table 1 ") & (card["kind"] == "table")]
    assert len(rows) == len(t1[t1["parameter"].isin(EQ1_PARAMETERS)]) == 8
    readings = card[card["item"].str.startswith("Table 1 beta reading ")]
    assert len(readings) >= 2 and (readings["status"] == E.INPUT).all()
    text = card[card["item"] == "Table 1 against the text (adopted reading)"]
    assert len(text) == 1 and text["evidence"].iloc[0] == "consistency"
    for _, r in rows.iterrows():
        param, temp = r["item"].removeprefix("Table 1 ").split(" (")
        temp = temp.removesuffix(" degC)")
        src = t1[(t1["parameter"] == param) & (t1["temperature"].astype(str) == temp)]
        assert float(r["ours"]) == pytest.approx(float(src["ours"].iloc[0]), rel=1e-3)
        assert float(r["paper_value"]) == pytest.approx(float(src["paper"].iloc[0]), rel=1e-3)


def test_markdown_matches_csv(built: Path, card: pd.DataFrame) -> None:
    md = (built / "results" / "REPRODUCTION.md").read_text()
    assert md.count("\n| A |") + md.count("\n| B |") == len(card)


def test_snakemake_report_embeds_every_annotated_output(built: Path, tmp_path: Path) -> None:
    """``snakemake --report`` works on a complete build and carries the captions."""
    from conftest import run_snakemake

    report = tmp_path / "report.html"
    run_snakemake(built, "--report", str(report))
    html = report.read_text(errors="replace")
    assert report.stat().st_size > 100_000
    for name in (
        "paperA_fig3.png",
        "paperA_fig8.png",
        "paperA_fig11.png",
        "paperB_fig9.png",
        "REPRODUCTION.md",
    ):
        assert name in html, name


# ----------------------------------------------------------------- criteria
def test_every_row_states_a_criterion_and_its_status_follows_from_kind_and_checks(card: pd.DataFrame) -> None:
    """No row without a criterion; each judged row's status is its kind's 'shown' status exactly when
    no check or null of its criterion fails, else the kind's 'not shown' or 'refuted' status."""
    assert (card["criterion"].str.len() > 0).all(), card.loc[card["criterion"] == "", "item"].tolist()
    judged = card[~card["criterion"].str.startswith("none") & ~card["evidence"].isin(E.FIXED_KINDS)]
    assert len(judged) >= 60
    for _, r in judged.iterrows():
        crit = r["criterion"].split("; refuted if any: ")[0]
        holds, fails = crit.count(": holds"), crit.count(": fails")
        assert holds + fails >= 1, r["item"]
        kind = E.KINDS[r["evidence"]]
        if fails == 0:
            assert r["status"] == kind.shown, (r["item"], r["status"], r["criterion"])
        else:
            assert r["status"] in {kind.not_shown, kind.refuted}, (r["item"], r["status"])
        assert r["source"], r["item"]
    assert (card.loc[card["criterion"].str.startswith("none"), "status"] != E.REPRODUCED).all()


def test_a_virtual_rig_row_can_never_be_reproduced(built: Path, card: pd.DataFrame) -> None:
    """Every row computed from the synthetic campaign is virtual-rig evidence and never
    'reproduced', even where all its checks hold; the same outputs read as a files campaign
    are measured evidence; a row forced to 'reproduced' stops the build."""
    from brakefiv.evidence import Check, Record
    from brakefiv.report import scorecard as sc

    # rows computed from the campaign's data (the Table 1 reading rows read the paper's own Table 1)
    data = card["source"].str.contains("results/test/", regex=False)
    camp = card[data & ~card["source"].str.contains("paperA_table1_readings.csv", regex=False)]
    assert len(camp) >= 20 and (camp["evidence"] == "virtual_rig").all()
    assert not (camp["status"] == E.REPRODUCED).any()
    assert (camp["note"].str.contains("self-consistency")).all()
    src, _ = _sources(built)
    ok = Record("forced", "virtual_rig", (Check("x", 1.0, "<=", 2.0, "results/a.csv"),))
    assert sc.row(src, "A", "forced", "figure", "", ok).status == E.RECOVERED
    measured = sc.Sources(**{**vars(src), "campaign_source": "files"})
    rows = {r.item: r for r in sc.build(measured)}
    assert rows["Table 1 mu_s (20 degC)"].evidence == "measured"
    assert rows["Table 1 mu_s (20 degC)"].status in (E.REPLICATED, E.DIFFERS)
    # measured data of our own replicate the paper at best; they never reproduce it
    assert not any(r.status == E.REPRODUCED for r in rows.values() if r.evidence == "measured")

    def forged(_src: sc.Sources) -> list[sc.Row]:
        return [
            sc.Row(
                "A",
                "forged",
                "figure",
                "",
                E.REPRODUCED,
                criterion="x = 1 <= 2: holds",
                evidence="virtual_rig",
            )
        ]

    keep = list(sc.ITEMS)
    try:
        sc.ITEMS.append(forged)
        with pytest.raises(ValueError, match="virtual rig called 'reproduced'"):
            sc.build(src)
    finally:
        sc.ITEMS[:] = keep


def test_chance_baselines_state_their_bound(card: pd.DataFrame) -> None:
    rows = card[card["criterion"].str.contains("chance baseline: ", regex=False)]
    assert len(rows) >= 14  # Table 7 per speed and variant, its headline per speed, the procedures, Fig. 11
    for _, r in rows.iterrows():
        assert "Clopper-Pearson upper bound" in r["criterion"], r["item"]
        if ": fails" in r["criterion"].split("chance baseline: ")[1]:
            assert r["status"] == E.DIFFERS, r["item"]


def test_criterion_sources_are_pipeline_outputs(built: Path, card: pd.DataFrame) -> None:
    for _, r in card[card["source"] != ""].iterrows():
        for p in r["source"].split("; "):
            assert p.startswith("results/"), (r["item"], p)
            assert (built / p).exists(), (r["item"], p)


def test_no_temperature_or_threshold_literal_in_the_scorecard() -> None:
    import re

    import brakefiv.report.scorecard as sc

    text = Path(sc.__file__).read_text()
    assert not re.search(r'"-?20"', text), "temperatures must come from the campaign"
    assert "0.05" not in text and "1.2" not in text, "thresholds belong in config report.criteria"


def _hand_built_output_paths(text: str) -> list[str]:
    """Output paths of ``text`` (Python source) spelled by hand: a ``/`` join with a string
    literal, or a string literal that is an output's file name (a file name of a
    brakefiv.paths template: ``params.json``, ``stop.nc``, ``paperA_fig{n}.png``, ...) or starts
    with ``results/``. Docstrings and joins onto a ``resources`` directory (shipped inputs) are
    not paths built."""
    import ast
    import re

    from brakefiv import paths

    names, patterns = set(), []
    for template in paths.TEMPLATES.values():
        for part in template.split("/")[1:]:
            if "." not in part:
                continue  # a directory: caught by the join
            if "{" in part:
                patterns.append(re.compile(paths.template_regex(part).pattern.removesuffix("$")))
            else:
                names.add(part)

    def onto_resources(node: ast.expr) -> bool:
        while isinstance(node, ast.BinOp):
            node = node.left
        return isinstance(node, ast.Attribute) and node.attr == "resources"

    tree = ast.parse(text)
    exempt = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            exempt.add(id(body[0].value))
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div) and onto_resources(node.left):
            exempt.add(id(node.right))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div) and not onto_resources(node.left):
            if any(isinstance(x, ast.Constant) and isinstance(x.value, str) for x in (node.left, node.right)):
                found.append(f"{node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in exempt:
            v = node.value
            if v in names or v.startswith("results/") or any(p.fullmatch(v) for p in patterns):
                found.append(f"{node.lineno}: {v!r}")
    return found


def test_the_report_takes_every_output_path_from_brakefiv_paths() -> None:
    """The scorecard reads every pipeline output through the brakefiv.paths template its rule
    writes it with (``Sources.at``); no output path is spelled by hand in the report package."""
    import brakefiv.report as report

    caught = _hand_built_output_paths(
        'a = src.camp / "figures" / "paperA_fig3.png"\n'
        'b = root / t / "params.json"\n'
        'c = f"T{t}"\n'
        'd = glob("R1.nc")\n'
        'e = src.resources / "paperA_table1.csv"\n'
    )
    assert {c.split(":")[0] for c in caught} == {"1", "2", "4"}, caught  # the scan sees them
    found = {
        f.name: hits
        for f in sorted(Path(report.__file__).parent.glob("*.py"))
        if (hits := _hand_built_output_paths(f.read_text()))
    }
    assert not found, f"output paths spelled by hand (use brakefiv.paths): {found}"


def _sources(root: Path, criteria: dict | None = None):
    """Scorecard sources of the test build under ``root`` (campaign, stop files from the config)."""
    import yaml
    from conftest import TEST_CONFIG

    from brakefiv.config import criteria_from_config
    from brakefiv.report import scorecard as sc

    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    camp = cfg["report"]["scorecard_campaign"]
    speed = cfg["campaigns"][camp]["stops"]["speed"]
    temps = [str(int(x["ambient"])) for x in cfg["campaigns"][camp]["temperatures"]]
    stops = {t: str(root / f"results/{camp}/preprocessed/T{t}/stop_v{speed}.nc") for t in temps}
    crit = criteria_from_config(cfg) if criteria is None else criteria
    res = Path(sc.__file__).parents[3] / "resources"
    return sc.Sources(camp, root / "results", res, stops, crit, cfg["campaigns"][camp]["source"]), cfg


def _perturb(path: Path) -> None:
    """Change every number of a pipeline output non-uniformly (ratios change too) and flip its
    booleans; integer columns shift by one."""
    if path.suffix == ".csv":
        df = pd.read_csv(path)
        for c in df.columns:
            col = df[c]
            words = set(col.astype(str).str.lower().unique())
            if col.dtype == bool or words <= {"true", "false"}:
                df[c] = ~col.astype(str).str.lower().eq("true")
            elif words <= {"yes", "no"}:
                df[c] = np.where(col.astype(str).str.lower().eq("yes"), "no", "yes")
            elif pd.api.types.is_integer_dtype(col):
                df[c] = col + 1
            else:  # numbers, also inside a column of mixed entries
                num = pd.to_numeric(col, errors="coerce")
                moved = num * (1.0 + 0.3 * np.sin(np.arange(len(col)) + 1.0)) + 0.1
                df[c] = moved.where(num.notna(), col) if num.notna().any() else col
        df.to_csv(path, index=False)
    elif path.suffix == ".json":
        import json

        def move(x, i=[0]):  # noqa: B006 - a running index over the document
            if isinstance(x, bool):
                return not x
            if isinstance(x, int | float):
                i[0] += 1
                return x * (1.0 + 0.3 * np.sin(i[0])) + 0.1
            if isinstance(x, dict):
                return {k: move(v) for k, v in x.items()}
            if isinstance(x, list):
                return [move(v) for v in x]
            return x

        path.write_text(json.dumps(move(json.loads(path.read_text()))))
    else:
        import xarray as xr

        with xr.open_dataset(path) as ds:
            ds = ds.load()
        for v in ds.data_vars:
            a = ds[v].values
            if np.issubdtype(a.dtype, np.floating):
                w = 1.0 + 0.3 * np.sin(np.arange(a.size) + 1.0).reshape(a.shape)
                ds[v].values = (a * w + 0.1 * np.nanmax(np.abs(a))).astype(a.dtype)
        # numbers stored as global attributes (e.g. the Fig. 11 scores of stop.nc) move too
        for i, (k, x) in enumerate(list(ds.attrs.items())):
            if isinstance(x, float | np.floating) and not isinstance(x, bool):
                ds.attrs[k] = float(x) * (1.0 + 0.3 * np.sin(i + 1.0)) + 0.1
        ds.to_netcdf(path)


def test_every_criterion_value_is_computed_from_its_named_sources(
    built: Path, card: pd.DataFrame, tmp_path: Path
) -> None:
    """Perturb each named source in a copy of the build: some criterion naming it changes,
    and every judged row changes when one of its sources does (nothing is typed in)."""
    import shutil

    from brakefiv.report import scorecard as sc

    shutil.copytree(built / "results", tmp_path / "results", ignore=shutil.ignore_patterns("rig", "logs"))
    src, _ = _sources(tmp_path)

    def build() -> dict[str, str]:
        return {f"{r.paper} {r.item}": r.criterion for r in sc.build(src)}

    base = build()
    assert base == {f"{r['paper']} {r['item']}": r["criterion"] for _, r in card.iterrows()}
    judged = card[(card["source"] != "") & ~card["criterion"].str.startswith("none")]
    sources = sorted({p for s in judged["source"] for p in s.split("; ")})
    changed_rows: set[str] = set()
    for p in sources:
        f = tmp_path / p
        keep = f.read_bytes()
        _perturb(f)
        now = build()
        f.write_bytes(keep)
        named = [f"{r['paper']} {r['item']}" for _, r in judged.iterrows() if p in r["source"].split("; ")]
        moved = [k for k in named if now.get(k) != base[k]]
        assert moved, f"perturbing {p} changes no criterion that names it"
        changed_rows.update(moved)
    missing = set(f"{r['paper']} {r['item']}" for _, r in judged.iterrows()) - changed_rows
    assert not missing, f"rows whose criterion no named source moves: {sorted(missing)}"


def test_thresholds_come_from_config(built: Path, card: pd.DataFrame) -> None:
    """Raising a threshold in report.criteria turns the rows that use it to 'differs'."""
    from brakefiv.config import criteria_from_config
    from brakefiv.report import scorecard as sc

    _, cfg = _sources(built)
    strict = dict(criteria_from_config(cfg), table1_sd_factor=0.0, table1_rel_floor=0.0)
    rows = [
        r for r in sc.build(_sources(built, strict)[0]) if r.kind == "table" and r.item.startswith("Table 1 ")
    ]
    assert rows and all(r.status == "differs" for r in rows)
    del strict["split_speed"]
    fig3 = [r for r in sc.build(_sources(built, strict)[0]) if r.paper == "?" and r.item == "_a_fig3"]
    assert fig3 and "report.criteria.split_speed" in fig3[0].note


def test_table1_reading_rows_follow_the_evidence(tmp_path: Path) -> None:
    """A known answer: every reading is an input whose criterion says whether it satisfies the most
    deciding statements (and more than any other); the adopted reading against every statement is a
    consistency row, 'paper internally inconsistent' when one fails."""
    from brakefiv.report import scorecard as sc

    tables = tmp_path / "results" / "camp" / "tables"
    tables.mkdir(parents=True)
    rows = [
        # reading, statement, temperature, holds, decides
        ("primary", "fig6_max", -20, True, True),
        ("primary", "slope", -20, True, True),
        ("primary", "rise", -20, False, False),
        ("variant", "fig6_max", -20, False, True),
        ("variant", "slope", -20, True, True),
        ("variant", "rise", -20, False, False),
    ]
    pd.DataFrame(
        [
            {
                "reading": r,
                "split": f"{r} split",
                "statement": s,
                "temperature": t,
                "quantity": "q",
                "value": 1.0,
                "criterion": "value > 0",
                "holds": h,
                "decides": d,
            }
            for r, s, t, h, d in rows
        ]
    ).to_csv(tables / "paperA_table1_readings.csv", index=False)
    src = sc.Sources("camp", tmp_path / "results", tmp_path, {}, {})
    out = {r.item: r for r in sc._a_table1_readings(src)}
    prim = out["Table 1 beta reading primary (primary split)"]
    var = out["Table 1 beta reading variant (variant split)"]
    assert (prim.status, prim.ours, var.status, var.ours) == (E.INPUT, "2 of 2 hold", E.INPUT, "1 of 2 hold")
    assert prim.criterion.endswith(": holds") and var.criterion.endswith(": fails")
    assert "fig6_max (-20 degC)" in var.note and "rise" not in var.note
    (text,) = sc._a_table1_text(src)
    assert (text.status, text.ours, text.evidence) == (E.INCONSISTENT, "2 of 3 hold", "consistency")
    assert "rise (-20 degC)" in text.note  # fails under every reading
    df = pd.read_csv(tables / "paperA_table1_readings.csv")
    df.loc[df["statement"] == "rise", "holds"] = True
    df.to_csv(tables / "paperA_table1_readings.csv", index=False)
    assert sc._a_table1_text(src)[0].status == E.REPRODUCED


# ----------------------------------------------------------------- Fig. 11: the validation document
def _document(**over) -> dict:
    """A hand-written brakefiv-validation/1 document (the schema the calibration writes)."""
    doc = {
        "schema": "brakefiv-validation/1",
        "campaign": "paper",
        "temperature": -20.0,
        "source": "synthetic",
        "training_runs": [1, 3, 5],
        "heldout_runs": [2, 4, 6],
        "friction": {
            "path": "results/paper/identify/T-20/params_train.json",
            "fitted_on": "training runs only",
        },
        "criteria": [
            {
                "id": "stop_rms_nrmse_range",
                "description": "RMS against speed of the held-out stops, RMSE / range of the measured curve",
                "scored_on": "held-out stops (runs 2, 4, ...)",
                "exchangeable": True,
                "value": 4.2,
                "unit": "%",
                "threshold": 10.0,
                "pass_if": "<=",
                "interval": [3.1, 5.6],
                "nulls": [
                    {"name": "zero", "value": 100.0},
                    {"name": "constant_mean", "value": 20.1},
                    {"name": "training_mean_curve", "value": 5.6},
                    {"name": "exponential_3p", "value": 6.3},
                ],
            },
            {
                "id": "drag_level_v30",
                "description": "measured drag level in the predictive interval",
                "scored_on": "3 drags at 30 km/h",
                "exchangeable": False,
                "value": 17.8,
                "unit": "dB",
                "threshold": None,
                "pass_if": "in",
                "interval": [17.0, 19.0],
                "nulls": [{"name": "zero", "value": -300.0}],
                "p_self_excited": 0.02,
            },
        ],
    }
    doc.update(over)
    return doc


def _validation_rows(doc: dict) -> dict:
    from brakefiv.report import validation as V

    V.validate(doc, "validation.json")
    out = {}
    for rec, c in V.records(doc, "results/paper/calibrate/T-20/validation.json"):
        v = E.evaluate(rec)
        out[V.item_name(c["id"], doc["temperature"])] = (v, V.describe(c, doc))
    return out


def test_validation_rows_beat_the_strongest_null_and_are_out_of_sample() -> None:
    rows = _validation_rows(_document())
    rmse, (ours, note) = rows["Fig. 11 RMSE, range-normalised (-20 degC)"]
    assert rmse.status == E.RECOVERED  # synthetic: a model fitted to our generator's runs
    assert "strongest null: training_mean_curve = 5.6" in rmse.criterion and ours == "4.2 % [3.1, 5.6]"
    assert "exchangeable with the training runs" in note
    drag, (_, dnote) = rows["Fig. 11 drag level at 30 km/h (-20 degC)"]
    assert drag.status == E.RECOVERED and "never fitted" in dnote and "P(self-excited) = 0.02" in dnote
    # measured data of our own: the same rows replicate the paper's statement, never reproduce it
    assert (
        _validation_rows(_document(source="files"))["Fig. 11 RMSE, range-normalised (-20 degC)"][0].status
        == E.REPLICATED
    )
    # a failed calibration fails every row scored with it, whatever its value
    failed = _document()
    failed["calibration"] = {"status": "failed", "reasons": ["pad mode not found in the mode band"]}
    frows = _validation_rows(failed)
    assert all(r.status == E.DIFFERS for r, _ in frows.values())
    assert "failed: pad mode not found" in frows["Fig. 11 RMSE, range-normalised (-20 degC)"][0].criterion
    # a null that beats the model (the issue's -20 degC exponential at 4.0 %) makes it differ
    doc = _document()
    doc["criteria"][0]["nulls"][3]["value"] = 4.0
    assert _validation_rows(doc)["Fig. 11 RMSE, range-normalised (-20 degC)"][0].status == E.DIFFERS
    # a friction law fitted on all runs: the exchangeable criterion is in-sample, the drags are not
    doc = _document(friction={"path": "x", "fitted_on": "all 20 runs"})
    rows = _validation_rows(doc)
    assert rows["Fig. 11 RMSE, range-normalised (-20 degC)"][0].status == E.DIFFERS
    assert "training runs only (1 = yes" in rows["Fig. 11 RMSE, range-normalised (-20 degC)"][0].criterion
    assert rows["Fig. 11 drag level at 30 km/h (-20 degC)"][0].status == E.RECOVERED
    from brakefiv.errors import InputDataError

    bad = _document()
    bad["criteria"][0]["pass_if"] = "=>"
    with pytest.raises(InputDataError, match=r"criteria\[0\] \(stop_rms_nrmse_range\): pass_if"):
        _validation_rows(bad)


def _stop_nc(path: Path, **attrs: float) -> None:
    import json

    import xarray as xr

    a = {
        "campaign": "paper",
        "ambient_temperature": 20.0,
        "prediction": "calibrated",
        "rmse_threshold": 10.0,
        "heldout_runs": json.dumps([2, 4]),
        "published_pad_frequency": 950.0,
        "dominant_frequency_calibrated": 1445.0,
        "dominant_frequency_measured_all": 947.0,
        "dominant_frequency_measured_train": 957.0,
        "dominant_frequency_measured_heldout": 947.0,
    }
    for norm in ("range", "mean"):
        for pred, base in (("calibrated", 9.0), ("zero", 70.0), ("constant", 22.0), ("published", 68.0)):
            for runs, d in (("all", 0.1), ("train", 0.3), ("heldout", 0.0)):
                a[f"nrmse_{norm}_percent_{pred}_{runs}"] = base + d
    a.update(attrs)
    v = np.array([5.0, 30.0, 60.0])
    xr.Dataset(
        {"rms_acc_tangential_exp": ("speed_bin", np.array([20.0, 10.0, 8.0]))},
        coords={"speed_bin": v},
        attrs=a,
    ).to_netcdf(path)


def test_the_headline_is_the_held_out_score(tmp_path: Path) -> None:
    """From today's stop.nc: the RMSE rows take the held-out score; changing it moves the row,
    changing the training or all-runs score (what the fit saw) does not; the document is in-sample."""
    from brakefiv.report import validation as V

    crit = {"frequency_tolerance": 10.0, "psd_band_tolerance_db": 6.0}

    def headline(**attrs: float) -> tuple[float, str]:
        p = tmp_path / "stop.nc"
        _stop_nc(p, **attrs)
        doc = V.legacy_document(p, None, crit, "synthetic")
        (rec, c), *_ = V.records(doc, "stop.nc")
        return float(c["value"]), E.evaluate(rec).status

    base, status = headline()
    assert base == 9.0 and status == E.DIFFERS  # in-sample: the friction law saw every run
    assert headline(nrmse_range_percent_calibrated_heldout=7.5)[0] == 7.5
    assert (
        headline(nrmse_range_percent_calibrated_train=1.0, nrmse_range_percent_calibrated_all=1.0)[0] == base
    )
    p = tmp_path / "stop.nc"
    _stop_nc(p)
    doc = V.legacy_document(p, None, crit, "synthetic")
    assert doc["legacy"] and not V.out_of_sample(doc)
    ids = [c["id"] for c in doc["criteria"]]
    assert ids[:3] == ["stop_rms_nrmse_range", "stop_rms_nrmse_mean", "stop_dominant_frequency"]
    freq = doc["criteria"][2]
    assert freq["value"] == pytest.approx(100 * (1445 - 947) / 947) and freq["nulls"][0][
        "value"
    ] == pytest.approx(100 * 3 / 947)


# ----------------------------------------------------------------- paper B: descriptions of printed values
def _summary(tmp_path: Path, draws: int, hits: int) -> object:
    from brakefiv.report import scorecard as sc

    t = tmp_path / "results" / "paperB" / "tables"
    t.mkdir(parents=True, exist_ok=True)
    speeds = {"R1": (2, 1), "R2": (13, 11), "R3": (19, 18), "R4": (3, 3)}
    row = {
        "table": "Table 7",
        "procedure": "one comb per speed",
        "free_continuous": "spacing and offset per speed",
        "free_discrete": "the grid per speed",
        "n_parameters": 12,
        "n_values": 37,
        "reproduced": 33,
        "within_one_bin": 36,
        "null_draws": draws,
        "null_hits_ge": hits,
        "null_range_bins": "6-865",
        "speeds": " ".join(speeds),
        "informative_speeds": "R2 R3",
        "informative_values": 32,
        "informative_reproduced": 29,
        "informative_parameters": 6,
        "null_hits_ge_informative": hits,
    }
    for s, (n, k) in speeds.items():
        row.update({f"speed_{s}_values": n, f"speed_{s}_reproduced": k, f"speed_{s}_parameters": 3,
                    f"speed_{s}_null_mean": 1.0, f"speed_{s}_null_max": 2})  # fmt: skip
    pd.DataFrame([row]).to_csv(t / "paperB_paper_procedure_summary.csv", index=False)
    crit = {"chance_fraction": 0.05, "chance_confidence": 0.95, "procedure_min_fraction": 0.9}
    return sc.Sources("camp", tmp_path / "results", tmp_path, {}, crit)


def test_a_procedure_row_is_a_description_of_printed_values(tmp_path: Path) -> None:
    """At best a description, never a reproduction, however many values it matches; its free
    parameters are listed, R1 and R4 carry no information; 20 chance draws certify nothing."""
    from brakefiv.report import scorecard as sc

    (r,) = sc._b_procedure("Table 7")(_summary(tmp_path, 200, 0))
    assert (r.status, r.evidence) == (E.DESCRIPTION, "printed")
    assert "R1 and R4 carry no information: 5 values against 6 parameters" in r.note
    assert "29 of 32 matched" in r.criterion and "0 of 200 draws" in r.criterion
    (r,) = sc._b_procedure("Table 7")(_summary(tmp_path, 20, 0))
    assert r.status == E.DIFFERS and "upper bound 0.139" in r.criterion
