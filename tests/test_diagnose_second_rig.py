"""Hidden-effect matrix of the diagnosis on a second, structurally different generator.

Campaigns of ``tests/second_rig.py`` (its own friction law, rig dynamics, pad modes and noise,
no code shared with :mod:`brakefiv.rig`) are written as ``brakefiv-rig/1`` files, preprocessed
and diagnosed in-process with the package functions the workflow rules call (the builder of
``benchmarks/diagnose_matrix.py``, which runs every case over three seeds for
docs/diagnosis.md). The suite runs the cases of ``second_rig.ci_cases`` of
``tests/config/diagnose_matrix.yaml`` for the first master seed (``BRAKEFIV_SECOND_RIG_SEEDS``
seeds; ``BRAKEFIV_SECOND_RIG_CASES=all`` every case): other rigs' temperatures, sample rates,
pads, radii, speeds and forces, with and without the disc-temperature channel, one and two
clamp forces, and the campaigns of issue 29 (rig c: drags on the falling branch of the law,
stick-slipping at 15 degC).

Asserted, per case: no cause is named that was not hidden (no wrong attribution); a hidden
cause that is not named is in an ``unresolved`` "one of" set, or its truth lies below the
campaign's detection limit; every named friction cause says how (direct test or elimination)
and with what confidence; no separating test asks for a channel the campaign already has.
Truth stays in the test; the analysis never sees it.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import diagnose_matrix as dm  # noqa: E402

MATRIX = dm.matrix()["second_rig"]
N_SEEDS = int(os.environ.get("BRAKEFIV_SECOND_RIG_SEEDS", "1"))
SEEDS = MATRIX["master_seeds"][:N_SEEDS]
CASES = (
    list(dm.second_cases()) if os.environ.get("BRAKEFIV_SECOND_RIG_CASES") == "all" else MATRIX["ci_cases"]
)
FRICTION = dm.FRICTION


@pytest.fixture(scope="module")
def second_matrix(tmp_path_factory):
    work = tmp_path_factory.mktemp("second_rig")
    out = {}
    for seed in SEEDS:
        for case in CASES:
            d = dm.build_case(work, "second", seed, case)
            out[(case, seed)] = {
                "doc": dm.diagnose_case(d, case),
                "truth": json.loads((d / "truth.json").read_text()),
            }
    return out


def _misses(res: dict) -> dict[str, str]:
    """Why each hidden cause that is not named may be missed, or 'NOT ALLOWED'."""
    doc, truth = res["doc"], res["truth"]
    named = {f["cause"] for f in doc["findings"]}
    why = {}
    for e in truth["effects"]:
        n = e["name"]
        if n in named:
            continue
        det = doc["detectability"][n]
        value = e["params"].get(det["parameter"])
        sets = [u for u in doc["unresolved"] if n in u["one_of"]]
        if sets:
            why[n] = "unresolved: " + " / ".join(sets[0]["one_of"] + sets[0]["or"])
        elif det["limit"] is None or not np.isfinite(det["limit"]):
            why[n] = "no test can detect it with this programme: " + str(det.get("reason"))
        elif value is not None and value < det["limit"]:
            why[n] = f"below the detection limit ({value:.3g} < {det['limit']:.3g} {det['units']})"
        else:
            why[n] = f"NOT ALLOWED: {det['parameter']} = {value} above the limit {det['limit']:.3g}"
    return why


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES)
def test_second_rig_names_no_wrong_cause(second_matrix, case):
    for seed in SEEDS:
        res = second_matrix[(case, seed)]
        doc = res["doc"]
        hidden = {e["name"] for e in res["truth"]["effects"]}
        named = {f["cause"] for f in doc["findings"]}
        assert not named - hidden, f"{case} seed {seed}: wrong attribution {named - hidden} (hidden {hidden})"
        bad = {k: v for k, v in _misses(res).items() if v.startswith("NOT ALLOWED")}
        assert not bad, f"{case} seed {seed}: missed above the detection limit: {bad}"
        for f in doc["findings"]:
            if f["cause"] in FRICTION:
                ev = f["evidence"]
                assert f["gain"]["significant"]
                assert ev["named_by"] in {"direct test", "elimination"}
                assert not ev["tests"]["contradicted_by"]
                # the confidence follows from the tests: every link of the argument is a test
                assert 0.95 <= ev["confidence"]["value"] <= 1.0
                assert ev["confidence"]["limited_by"] in ev["confidence"]["p_values"]
                if ev["named_by"] == "elimination":
                    assert all(r["eliminated"] for r in ev["elimination"]["rivals"].values())
                    assert ev["verdict"].startswith("by elimination; ")
        for n in FRICTION:
            d = doc["detectability"][n]
            # a limit for the cause as a whole (its strongest test), or the reason there is none
            assert (np.isfinite(d["limit"]) and d["limit"] > 0) or d["reason"]
            if np.isfinite(d["limit"]):
                assert d["limit"] == min(d["limits"].values())
        # the separating tests ask only for what the campaign lacks
        texts = [u["separating_test"] for u in doc["unresolved"]] + [
            x["separating_test"] for x in doc["lookalikes"]
        ]
        if doc["uses_disc_temperature"]:
            assert not any("disc_temperature" in t for t in texts), texts


def _case(second_matrix, case):
    if (case, SEEDS[0]) not in second_matrix:
        pytest.skip(f"case {case} not built (BRAKEFIV_SECOND_RIG_CASES)")
    return second_matrix[(case, SEEDS[0])]["doc"]


@pytest.mark.slow
def test_viscous_named_by_elimination_when_the_drags_cannot_test_it(second_matrix):
    """Issue 29: viscous friction c_v = 0.025 s/m, drags on the falling branch (12 km/h, which
    stick-slip at 15 degC) and at 40 km/h: the drag-level test has no two usable speeds and says
    so; every rival is eliminated by a test, so viscous friction is named by elimination."""
    doc = _case(second_matrix, "viscous_c")
    (f,) = [f for f in doc["findings"] if f["cause"] == "viscous_friction"]
    assert f["evidence"]["named_by"] == "elimination"
    assert f["estimate"]["c_v"] == pytest.approx(0.025, rel=0.4)
    direct = next(t for t in f["evidence"]["signature"]["tests"] if t["name"] == "drag_levels")
    assert not direct["testable"] and "Stribeck region" in direct["reason"]
    for temp in ("15", "-30"):
        assert "drag_v12" in direct["runs"][temp]["excluded"]
        assert "falling branch" in direct["runs"][temp]["excluded"]["drag_v12"]
    rivals = f["evidence"]["elimination"]["rivals"]
    assert set(rivals) >= {"thermal_fade", "friction_memory", "baseline_shape"}
    # the limit of the cause as a whole comes from a test that can see it here, below the truth
    det = doc["detectability"]["viscous_friction"]
    assert det["limit_test"] in {"heldout_gain", "stop_slope"} and det["limit"] < 0.025


@pytest.mark.slow
@pytest.mark.parametrize("case", ["fadestrong_c", "fadestrongnc_c"])
def test_strong_fade_is_not_blocked_by_an_untestable_rival(second_matrix, case):
    """Issue 29: strong fade, with and without the disc-temperature channel: its direct test
    agrees, so viscous friction (whose direct test cannot run) cannot block it."""
    doc = _case(second_matrix, case)
    (f,) = [f for f in doc["findings"] if f["cause"] == "thermal_fade"]
    assert f["evidence"]["named_by"] == "direct test"
    assert "viscous_friction" not in {x["cause"] for x in doc["findings"]}
