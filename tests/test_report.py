"""The reproduction scorecard: every paper item has a row, and its numbers are the
pipeline's own outputs (read back from the tables they came from)."""

from __future__ import annotations

from pathlib import Path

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
    rows = card[card["item"].str.startswith("Table 1 ")]
    assert len(rows) == len(t1[t1["parameter"].isin(STRIBECK_PARAMETERS)]) == 8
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
