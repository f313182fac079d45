"""The evidence engine: every status has a definition and follows from a record's kind and
outcome; the strongest null must be beaten; chance baselines are certified by a bound; the
claims of paper A over the plausible space use the adopted reading and the per-set variables."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from brakefiv import evidence as E
from brakefiv.evidence import Baseline, Chance, Check, Null, Record, evaluate

REPO = Path(__file__).resolve().parents[1]


def test_every_status_and_kind_is_defined_in_the_docs() -> None:
    """docs/evidence.md defines every status (its definition as in the code) and every kind;
    every kind's statuses are in the vocabulary."""
    doc = (REPO / "docs" / "evidence.md").read_text()
    for status, meaning in E.STATUSES.items():
        assert f"**{status}**" in doc, status
        assert meaning in " ".join(doc.split()), status
    for name, kind in E.KINDS.items():
        assert f"`{name}`" in doc, name
        assert {kind.shown, kind.not_shown} | ({kind.refuted} if kind.refuted else set()) <= set(E.STATUSES)


def _ok(value: float = 1.0) -> Check:
    return Check("x", value, "<=", 2.0, "results/a.csv")


def _bad() -> Check:
    return Check("x", 3.0, "<=", 2.0, "results/a.csv")


@pytest.mark.parametrize(
    ("status", "record", "neighbour", "other"),
    [
        # recomputed from published inputs: holds and beats its null -> reproduced; a stronger null -> differs
        (
            E.REPRODUCED,
            Record("r", "published", (_ok(),), (Null("n", 1.5),)),
            Record("r", "published", (_ok(),), (Null("n", 0.5),)),
            E.DIFFERS,
        ),
        # the same outcome on the virtual rig is self-consistency
        (E.RECOVERED, Record("r", "virtual_rig", (_ok(),)), Record("r", "virtual_rig", (_bad(),)), E.DIFFERS),
        # a fit to printed values that beats chance describes them; one chance does as well is no description
        (
            E.DESCRIPTION,
            Record("r", "printed", (_ok(),), chance=(Chance("t", 0, 200, 0.05),)),
            Record("r", "printed", (_ok(),), chance=(Chance("t", 30, 200, 0.05),)),
            E.DIFFERS,
        ),
        # the paper's claim on its own model: refuted -> not supported; neither shown nor refuted -> differs
        (
            E.NOT_SUPPORTED,
            Record("r", "own_model", (_bad(),), refutes=(Check("upper bound", 0.002, "<=", 0.01),)),
            Record("r", "own_model", (_bad(),), refutes=(Check("upper bound", 0.3, "<=", 0.01),)),
            E.DIFFERS,
        ),
        # the paper against itself: fails -> internally inconsistent; holds -> reproduced
        (
            E.INCONSISTENT,
            Record("r", "consistency", (_bad(),)),
            Record("r", "consistency", (_ok(),)),
            E.REPRODUCED,
        ),
        (E.DIFFERS, Record("r", "measured", (_bad(),)), Record("r", "measured", (_ok(),)), E.REPLICATED),
        (E.CANNOT, Record("r", "schematic", none="a photograph"), None, None),
        (
            E.INPUT,
            Record("r", "input", (_bad(),)),
            None,
            None,
        ),  # an input stays an input, whatever its checks
        (E.ANALOGUE, Record("r", "untestable", none="nothing to compare"), None, None),
    ],
)
def test_each_status_follows_from_kind_and_outcome(status, record, neighbour, other) -> None:
    v = evaluate(record)
    assert v.status == status, v.criterion
    if neighbour is not None:
        assert evaluate(neighbour).status == other


def test_the_strongest_null_must_be_beaten_not_the_weakest() -> None:
    """Fig. 11 at -20 degC as the issue found it: the model (4.2 %) beats the training-mean null
    (5.6 %) and the 3-parameter exponential (6.3 %); a null at 4.0 % is the one to beat."""
    head = Check("held-out RMSE / range", 4.2, "<=", 10.0, "results/v.json", "%")
    shown = evaluate(
        Record("r", "measured", (head,), (Null("training_mean_curve", 5.6), Null("exponential_3p", 6.3)))
    )
    assert shown.status == E.REPLICATED and "strongest null: training_mean_curve = 5.6" in shown.criterion
    lost = evaluate(
        Record("r", "measured", (head,), (Null("zero", 100.0), Null("constant_mean", 20.1), Null("exp", 4.0)))
    )
    assert lost.status == E.DIFFERS and "strongest null: exp = 4" in lost.criterion
    assert lost.criterion.endswith(": fails")
    # '>' criteria: the strongest null is the largest
    r2 = Check("R2", 0.95, ">", 0.9)
    assert evaluate(Record("r", "published", (r2,), (Null("a", 0.5), Null("b", 0.96)))).status == E.DIFFERS
    # an interval criterion: every null must fall outside it
    inside = Check("level", 20.0, "in", (19.0, 21.0))
    assert evaluate(Record("r", "published", (inside,), (Null("stop curve", 25.0),))).status == E.REPRODUCED
    assert evaluate(Record("r", "published", (inside,), (Null("stop curve", 20.5),))).status == E.DIFFERS


def test_a_chance_baseline_is_certified_by_its_clopper_pearson_bound() -> None:
    """0 of 20 draws cannot certify 5 % (one-sided 95 % bound 0.139); 0 of 200 can (0.0149)."""
    assert E.clopper_pearson_upper(0, 20) == pytest.approx(1 - 0.05 ** (1 / 20), rel=1e-9)
    assert not Chance("t", 0, 20, 0.05).beaten
    assert Chance("t", 0, 200, 0.05).beaten
    assert not Chance("t", 5, 200, 0.05).beaten  # 2.5 % observed, bound 5.2 %
    assert not Chance("t", 0, 0, 0.05).beaten
    text = Chance("t", 0, 200, 0.05).text()
    assert (
        "0 of 200 draws" in text and "Clopper-Pearson upper bound 0.0149" in text and text.endswith("holds")
    )


def test_checks_are_element_wise_and_nan_fails() -> None:
    v = np.array([1.0, np.nan, 3.0, np.inf])
    assert np.array_equal(Check("x", v, ">", 0.5).holds, [True, False, True, True])
    assert np.array_equal(
        Check("x", v, ">", np.array([2.0, 0.0, 1.0, 1.0])).holds, [False, False, True, True]
    )
    assert E.holds_all([Check("a", v, ">", 0.5), Check("b", v, "<", 2.5)]).tolist() == [
        True,
        False,
        False,
        False,
    ]
    assert Check("x", float("nan"), "<=", 1.0).text().endswith("not measurable <= 1: fails")
    with pytest.raises(ValueError, match="unknown operator"):
        Check("x", 1.0, "=<", 1.0)
    with pytest.raises(ValueError, match="unknown evidence kind"):
        Record("r", "reproduced", (_ok(),))
    with pytest.raises(ValueError, match="at least one check"):
        evaluate(Record("r", "published"))
    # a baseline written as a check: beaten when it holds
    r = evaluate(
        Record("r", "published", (_ok(),), baselines=(Baseline(Check("half split", 0.3, "<", 0.1)),))
    )
    assert r.status == E.DIFFERS and "null: half split = 0.3 < 0.1: fails" in r.criterion
    assert re.search(r"results/a\.csv", r.source)


# ----------------------------------------------------------------- claims over the plausible space
def _space(
    reading: str, split: str, branch: str, cold_pad: float, warm_pad: float, sustained: int = 1
) -> xr.Dataset:
    """A reading dataset of 40 sets: pad RMS at 8 km/h per temperature, nothing at 30 km/h."""
    from brakefiv.simulate.plausible import MEASURES, PARAMETERS

    n = 40
    temps, speeds = np.array([-20.0, 20.0]), np.array([30.0, 8.0])
    shape = (n, 2, 2)
    rms = np.zeros(shape)
    rms[:, 0, 1], rms[:, 1, 1] = cold_pad, warm_pad
    dims = ("sample", "temperature", "speed")
    data = {k: (dims, rms if k == "rms_pad" else rms / 10) for k in MEASURES}
    data["valid"] = (dims, np.ones(shape, dtype=np.int8))
    data["wheel_lock"] = (dims, np.zeros(shape, dtype=np.int8))
    data["simulated"] = (dims, (rms > 0).astype(np.int8))
    data["sustained"] = (dims, np.full(shape, sustained, dtype=np.int8))
    g = np.random.default_rng(0)
    data.update({p: ("sample", g.uniform(1, 2, n)) for p in PARAMETERS})
    ds = xr.Dataset(data, coords={"sample": np.arange(n), "temperature": temps, "speed": speeds})
    ds.attrs.update(reading=reading, beta_split=split, velocity_reading="sliding_ms", adhesion_branch=branch)
    return ds


def _cfg() -> dict:
    import yaml

    cfg = yaml.safe_load((REPO / "tests" / "config" / "test.yaml").read_text())["simulate"]
    cfg["plausible"]["branches"] = ["adhesion", "sliding"]
    return cfg


def test_headline_is_the_adopted_reading_and_sustained_is_respected() -> None:
    """The adopted reading (primary split, sliding speed in m/s, the train model's branch)
    carries the headline; a rejected reading that says the opposite is sensitivity only; a
    reading whose vibration is not sustained (per-set variable) counts as silent."""
    from brakefiv.simulate import plausible as P

    cfg = _cfg()
    assert P.adopted_reading(cfg) == "primary-sliding_ms-adhesion"
    adopted = _space("primary-sliding_ms-adhesion", "primary", "adhesion", cold_pad=1.0, warm_pad=5.0)
    rejected = _space("primary-sliding_ms-sliding", "primary", "sliding", cold_pad=9.0, warm_pad=5.0)
    df = P.claim_fractions([adopted, rejected], cfg)
    head = df[df["adopted"]].set_index("id")
    assert set(df.loc[df["adopted"], "reading"]) == {"primary-sliding_ms-adhesion"}
    assert head.loc["A4.2-9", "fraction"] == 0.0  # cold 1 < warm 5 under the adopted reading
    assert head.loc["A4.2-9", "verdict"].startswith("not supported")  # and reversed where it vibrates
    other = df[(df["reading"] == "primary-sliding_ms-sliding")].set_index("id")
    assert other.loc["A4.2-9", "fraction"] == 1.0
    assert df[(df["reading"] == "all")].set_index("id").loc["A4.2-9", "fraction"] == 0.5
    assert not any(i.startswith("A5-3") for i in df["id"])  # the repeat of A4.2-9 on two temperatures
    assert P.dropped_claims(cfg) == {"A5-3@30": "A4.2-4", "A5-3@8": "A4.2-9"}
    # the same numbers flagged not sustained (a decaying transient) are no vibration at all
    quiet = _space("primary-sliding_ms-adhesion", "primary", "adhesion", 9.0, 5.0, sustained=0)
    h = P.claim_holds(quiet, cfg)
    assert not h["A4.2-9"].any() and not h["A4.2-7@-20"].any()
    loud = _space("primary-sliding_ms-adhesion", "primary", "adhesion", 9.0, 5.0, sustained=1)
    assert P.claim_holds(loud, cfg)["A4.2-9"].all()
    cfg["train"]["adhesion"]["branch"] = "sliding"
    assert P.adopted_reading(cfg) == "primary-sliding_ms-sliding"
