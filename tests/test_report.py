"""The reproduction scorecard: every paper item has a row, and its numbers are the
pipeline's own outputs (read back from the tables they came from)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from brakefiv.report.scorecard import STATUSES, STRIBECK_PARAMETERS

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
    assert len(rows) == len(t1[t1["parameter"].isin(STRIBECK_PARAMETERS)]) == 8
    readings = card[card["kind"] == "reading"]
    assert len(readings) >= 2 and (readings["item"].str.startswith("Table 1 beta reading ")).all()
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
def test_every_row_states_a_criterion_and_reproduced_means_all_checks_hold(card: pd.DataFrame) -> None:
    """No row without a criterion; 'reproduced' exactly when no check (or chance baseline) fails."""
    assert (card["criterion"].str.len() > 0).all(), card.loc[card["criterion"] == "", "item"].tolist()
    judged = card[card["status"].isin(["reproduced", "differs"]) & ~card["criterion"].str.startswith("none")]
    assert len(judged) >= 40
    for _, r in judged.iterrows():
        holds = r["criterion"].count(": holds")
        fails = r["criterion"].count(": fails")
        assert holds + fails >= 1, r["item"]
        assert (r["status"] == "reproduced") == (fails == 0), (r["item"], r["status"], r["criterion"])
        assert r["source"], r["item"]
    rep = card[card["status"] == "reproduced"]
    assert not rep["criterion"].str.startswith("none").any()
    # rows without a testable statement are analogues, never 'reproduced'
    assert (card.loc[card["criterion"].str.startswith("none"), "status"] != "reproduced").all()


def test_a_chance_baseline_that_passes_makes_a_row_differ(card: pd.DataFrame) -> None:
    rows = card[card["criterion"].str.contains("chance baseline: ", regex=False)]
    assert len(rows) >= 8  # Table 7 per speed and variant, the two paper-procedure rows
    for _, r in rows.iterrows():
        if r["criterion"].split("chance baseline: ")[1].endswith("fails"):
            assert r["status"] == "differs", r["item"]


def test_criterion_sources_are_pipeline_outputs(built: Path, card: pd.DataFrame) -> None:
    for _, r in card[card["source"] != ""].iterrows():
        for p in r["source"].split("; "):
            assert p.startswith("results/"), (r["item"], p)
            assert (built / p).exists(), (r["item"], p)


def test_judge_needs_checks_and_a_failing_baseline() -> None:
    from brakefiv.report.scorecard import Check, judge

    ok = Check("x", 1.0, "<=", 2.0, "results/a.csv")
    null_fails = Check("chance share", 0.01, "<=", 0.05, "results/b.csv")
    null_passes = Check("chance share", 0.2, "<=", 0.05, "results/b.csv")
    assert judge([ok])[0] == "reproduced"
    assert judge([ok], null_fails)[0] == "reproduced"
    status, text, srcs = judge([ok], null_passes)
    assert status == "differs" and "chance baseline" in text and srcs == "results/a.csv; results/b.csv"
    assert judge([Check("y", float("nan"), ">", 0.0, "results/a.csv")])[0] == "differs"
    assert judge([Check("z", 3.0, "in", (1.0, 2.0), "results/a.csv")])[0] == "differs"
    with pytest.raises(ValueError, match="at least one check"):
        judge([])


def test_no_temperature_or_threshold_literal_in_the_scorecard() -> None:
    import re

    import brakefiv.report.scorecard as sc

    text = Path(sc.__file__).read_text()
    assert not re.search(r'"-?20"', text), "temperatures must come from the campaign"
    assert "0.05" not in text and "1.2" not in text, "thresholds belong in config report.criteria"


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
    return sc.Sources(camp, root / "results", Path(sc.__file__).parents[3] / "resources", stops, crit), cfg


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
    """A known answer: the reading that satisfies more deciding statements is 'reproduced', the
    other 'differs' and names what fails under it; non-deciding rows do not count."""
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
        ("variant", "rise", -20, True, False),
    ]
    pd.DataFrame(
        [
            {"reading": r, "split": f"{r} split", "statement": s, "temperature": t, "holds": h, "decides": d}
            for r, s, t, h, d in rows
        ]
    ).to_csv(tables / "paperA_table1_readings.csv", index=False)
    src = sc.Sources("camp", tmp_path / "results", tmp_path, {}, {})
    out = {r.item: r for r in sc._a_table1_readings(src)}
    prim = out["Table 1 beta reading primary (primary split)"]
    var = out["Table 1 beta reading variant (variant split)"]
    assert (prim.status, prim.ours) == ("reproduced", "2 of 2 hold")
    assert (var.status, var.ours) == ("differs", "1 of 2 hold")
    assert "fig6_max (-20 degC)" in var.note and "rise" not in var.note
    assert prim.criterion.endswith(": holds") and "chance baseline" in prim.criterion
    # a tie: the adopted reading no longer beats its alternative, so it is not 'reproduced'
    df = pd.read_csv(tables / "paperA_table1_readings.csv")
    df.loc[(df["reading"] == "variant") & (df["statement"] == "fig6_max"), "holds"] = True
    df.to_csv(tables / "paperA_table1_readings.csv", index=False)
    out = {r.item: r for r in sc._a_table1_readings(src)}
    assert out["Table 1 beta reading primary (primary split)"].status == "differs"
