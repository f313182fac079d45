"""Forensics of paper B's printed frequencies (brakefiv.paperb.forensics): the grid audit, the
line and comb reconstructions on generators of our own (other sample rates, FFT lengths,
modes and speeds than the paper's), and the chance baseline."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from brakefiv.errors import InputDataError
from brakefiv.paperb import forensics as F
from brakefiv.paperb import tables

REPO = Path(__file__).resolve().parents[1]
RES = REPO / "resources"
CFG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["paperB"]["forensics"]


def test_grid_audit_tells_truncation_from_rounding() -> None:
    res = 3000.0 / 2048  # 1.46484375 Hz
    centres = np.array([7, 6, 6]) * res  # 10.25390625, 8.7890625, 8.7890625
    printed = np.array([10.25, 8.79, 8.78, 487.5])  # both, rounded only, truncated only, off grid
    a = F.grid_audit(printed, res, 2, 0.02)
    assert a["bin"].tolist()[:3] == [7, 6, 6]
    assert a["truncated"].tolist() == [True, False, True, False]
    assert a["rounded"].tolist() == [True, True, False, False]
    assert a["on_grid"].tolist() == [True, True, True, False]
    np.testing.assert_allclose(a["bin_centre_hz"][:3], centres)


def test_fold_aliases_into_the_nyquist_band() -> None:
    np.testing.assert_allclose(
        F.fold(np.array([-30.0, 30.0, 520.0, 1030.0, 1500.0]), 1000.0), [30, 30, 480, 30, 500]
    )


def test_digit_swap_detects_a_transposed_print() -> None:
    res = 1050.0 / 1024
    assert F.digit_swap(38.9684, res, 4)  # centre 38.96484 -> 38.9648 printed as 38.9684
    assert not F.digit_swap(38.9648, res, 4)  # on the grid: nothing to explain
    assert not F.digit_swap(120.48, 2100.0 / 1024, 2)  # off the grid, no swap helps


def _table4_from_model(
    scale: float, order: float, fs: float, n_fft: int, seed: int
) -> tuple[pd.DataFrame, ...]:
    """A Table-4-like print made by the line model (the nearest model line to each mode), truncated."""
    rng = np.random.default_rng(seed)
    ema = np.sort(rng.uniform(150.0, 1200.0, size=6))
    omegas = {"S1": 60.0, "S2": 75.0, "S3": 95.0}
    res = fs / n_fft
    cols = {}
    for s, om in omegas.items():
        lines = F.table4_lines(ema, om / (2 * np.pi), scale, order, fs)
        pick = np.array([lines[np.argmin(np.abs(lines - f))] for f in ema])
        cols[f"{s}_hz"] = np.floor(np.round(pick / res) * res * 100) / 100
    paper = pd.DataFrame({"n": np.arange(1, ema.size + 1), "ema_hz": ema, **cols})
    return paper, ema, omegas


def test_compiled_nearest_distance_equals_numpy_bit_for_bit() -> None:
    from brakefiv.paperb.nearest import nearest_distance

    g = np.random.default_rng(7)
    lines = np.round(g.uniform(-50, 900, size=(300, 27)))
    lines[g.random(lines.shape) < 0.2] = -np.inf  # comb lines above fmax
    lines[5, 3] = np.nan
    targets = np.round(g.uniform(0, 1000, size=13))
    ref = np.abs(targets[:, None] - lines[:, None, :]).min(axis=-1)
    got = nearest_distance(targets, lines)
    assert got.shape == (300, 13)
    np.testing.assert_array_equal(got, ref)  # NaN where numpy gives NaN
    assert np.isnan(got[5]).all() and not np.isnan(got[6]).any()
    # match_counts over a (A, B, L) grid: the counts and distances of the numpy formula
    grid = lines[:, :6].reshape(20, 15, 6)
    grid[np.isnan(grid)] = 0.0
    exact = g.random(13) < 0.7
    rep, near, d = F.match_counts(targets + g.uniform(-0.4, 0.4, 13), exact, grid)
    ref = np.abs(targets[:, None] - grid[..., None, :]).min(axis=-1)
    np.testing.assert_array_equal(d, ref)
    np.testing.assert_array_equal(rep, ((ref == 0) & exact).sum(axis=-1))
    np.testing.assert_array_equal(near, (ref <= 1).sum(axis=-1))


def test_sorted_search_equals_the_exhaustive_one() -> None:
    """The binary search over sorted lines gives numpy's distances and match_counts' counts."""
    from brakefiv.paperb.nearest import nearest_distance_sorted, sorted_match_counts

    g = np.random.default_rng(11)
    lines = np.round(g.uniform(-50, 900, size=(400, 21)))
    lines[g.random(lines.shape) < 0.2] = np.inf  # comb lines above fmax
    lines = np.sort(lines, axis=-1)
    targets = np.round(g.uniform(-60, 1000, size=17))
    ref = np.abs(targets[:, None] - lines[:, None, :]).min(axis=-1)
    np.testing.assert_array_equal(nearest_distance_sorted(targets, lines), ref)
    exact = g.random(17) < 0.6
    rep, near = sorted_match_counts(targets, exact, lines)
    r0, w0, _ = F.match_counts(targets, exact, lines)
    np.testing.assert_array_equal(rep, r0)
    np.testing.assert_array_equal(near, w0)


def test_table4_procedure_recovers_a_generated_table() -> None:
    fs, n_fft = 3000.0, 2048
    paper, ema, omegas = _table4_from_model(0.985, 12.4, fs, n_fft, seed=5)
    cfg = dict(
        CFG["table4"], sample_rate=fs, n_fft=n_fft, scale=[0.97, 1.0, 0.0025], order=[10, 15, 0.1], n_null=3
    )
    table, summ = F.table4_forensics(paper, ema, omegas, cfg, np.random.default_rng(1))
    assert summ["reproduced"] == summ["n_values"] == 18
    assert summ["param_scale"] == pytest.approx(0.985, abs=0.0025)
    assert summ["param_order"] == pytest.approx(12.4, abs=0.3)
    assert table["reproduced"].all() and (table["offset_bins"] == 0).all()
    # chance: the same search on random prints reproduces far fewer values
    assert summ["null_max_reproduced"] < summ["reproduced"] / 2
    assert summ["null_fraction_ge"] == 0.0


def test_table4_procedure_on_a_shuffled_table_is_at_chance() -> None:
    """Prints not made by the model: the fit is no better than its own chance baseline."""
    fs, n_fft = 3000.0, 2048
    paper, ema, omegas = _table4_from_model(0.985, 12.4, fs, n_fft, seed=5)
    rng = np.random.default_rng(7)
    for c in ("S1_hz", "S2_hz", "S3_hz"):
        paper[c] = np.sort(np.floor(rng.integers(50, 1000, size=len(paper)) * fs / n_fft * 100) / 100)
    cfg = dict(
        CFG["table4"], sample_rate=fs, n_fft=n_fft, scale=[0.97, 1.0, 0.0025], order=[10, 15, 0.1], n_null=5
    )
    _, summ = F.table4_forensics(paper, ema, omegas, cfg, np.random.default_rng(2))
    assert summ["reproduced"] <= summ["null_max_reproduced"] + 1
    assert summ["null_fraction_ge"] > 0.0


def test_comb_procedure_recovers_generated_combs_on_two_grids() -> None:
    """Speed A on the coarse grid, speed B on the fine one; each speed picks its grid."""
    fine, coarse = 800.0, 1600.0
    n_fft = 512
    rows = []
    for s, fs, d, c0, js in (
        ("A", coarse, 35.3, -1.0, [1, 2, 4, 5, 7, 9, 12]),
        ("B", fine, 35.1, 0.6, [2, 3, 6, 8, 10]),
    ):
        res = fs / n_fft
        for i, j in enumerate(js):
            f = np.round((c0 + j * d) / res) * res
            rows.append({"speed": s, "n": i + 1, "prediction_hz": np.floor(f * 1000) / 1000})
    t = pd.DataFrame(rows)
    cfg = dict(
        CFG["table7"],
        sample_rates=[fine, coarse],
        n_fft=n_fft,
        spacing=[34.5, 36.0, 0.01],
        offset=[-2.0, 2.0, 0.05],
        fmax=450.0,
        n_null=2,
    )
    table, summ = F.table7_forensics(t, cfg, np.random.default_rng(3))
    assert summ["reproduced"] == summ["n_values"] == 12
    chosen = table.groupby("speed")["sample_rate_hz"].first()
    assert chosen["A"] == coarse and chosen["B"] == fine
    # on a 3.1 Hz grid with j <= 12 the spacing trades against the offset: known to ~ 2 x bin / j_max
    assert table.loc[table["speed"] == "A", "comb_spacing_hz"].iloc[0] == pytest.approx(35.3, abs=0.5)


def test_bad_grid_is_named() -> None:
    with pytest.raises(InputDataError, match="stop >= start"):
        F.fit_comb([np.array([40.0])], dict(CFG["table7"], sample_rate=1050.0, spacing=[41.0, 40.0, 0.1]))


def test_paper_tables_beat_the_chance_baseline() -> None:
    """On the transcribed tables the reconstructions reproduce more values than any of a few
    random tables searched the same way (the counts themselves are reported, not asserted)."""
    t4 = tables.load_table4(RES / "paperB_table4.csv")
    om = tables.load_speeds(RES / "paperB_table2.csv")
    _, s4 = F.table4_forensics(
        t4, t4["ema_hz"].to_numpy(), om, dict(CFG["table4"], n_null=2), np.random.default_rng(0)
    )
    assert s4["reproduced"] > s4["null_max_reproduced"]
    assert s4["within_one_bin"] >= s4["bin_matched"] >= s4["reproduced"]
    t7 = tables.load_dynamometer(RES / "paperB_table7.csv")
    v7, s7 = F.table7_forensics(t7, dict(CFG["table7"], n_null=1), np.random.default_rng(0))
    assert s7["reproduced"] > s7["null_max_reproduced"]
    assert len(v7) == len(t7)


class _Recorder:
    """A numpy Generator that records the integer draws asked of it."""

    def __init__(self, seed: int) -> None:
        self.g = np.random.default_rng(seed)
        self.calls: list[tuple[int, int, int]] = []

    def integers(self, lo: int, hi: int, size: int) -> np.ndarray:
        self.calls.append((int(lo), int(hi), int(size)))
        return self.g.integers(lo, hi, size=size)


def test_table7_chance_is_drawn_per_speed_with_its_own_count() -> None:
    """Every draw gives each speed as many random prints as it has, uniform over the whole printed
    range (not one sorted pool split by speed), each searched as the real speed is; a speed with
    no more values than its comb's parameters is flagged as carrying no information."""
    t7 = tables.load_dynamometer(RES / "paperB_table7.csv")
    rng = _Recorder(0)
    _, s = F.table7_forensics(t7, dict(CFG["table7"], n_null=3), rng)
    sizes = t7.groupby("speed").size()
    lo, hi = (int(x) for x in s["null_range_bins"].split("-"))
    assert [c[2] for c in rng.calls] == list(sizes.sort_index().values) * 3
    assert all((a, b) == (lo, hi + 1) for a, b, _ in rng.calls)
    for sp, n in sizes.items():
        assert s[f"speed_{sp}_informative"] == (n > F.COMB_PARAMETERS)
        assert 0 <= s[f"speed_{sp}_null_max"] <= n
    assert s["informative_speeds"].split() == [sp for sp, n in sizes.items() if n > F.COMB_PARAMETERS]
    assert s["informative_parameters"] == F.COMB_PARAMETERS * len(s["informative_speeds"].split())
    assert s["n_parameters"] == F.COMB_PARAMETERS * len(sizes)
