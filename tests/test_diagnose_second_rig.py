"""Hidden-effect matrix of the diagnosis on a second, structurally different generator (issue 19).

Campaigns of ``tests/second_rig.py`` (its own friction law, rig dynamics, pad modes and noise,
no code shared with :mod:`brakefiv.rig`) are written as ``brakefiv-rig/1`` files, preprocessed
and diagnosed in-process with the package functions the workflow rules call (cheaper than many
small snakemake jobs). Cases and rigs: ``second_rig`` of ``tests/config/diagnose_matrix.yaml``
(temperatures 15 and -30 degC, 10 kHz and 4 kHz, one and two pads, other radii, speeds and
forces, with and without the disc-temperature channel, one and two clamp forces).

Asserted, per case: no cause is named that was not hidden (no wrong attribution); a hidden
cause that is not named is either in an ``unresolved`` "one of" set, or its truth lies below
the campaign's own detection limit (``detectability``), or its direct test cannot run with the
programme (limit null). Truth stays in the test; the analysis never sees it.
"""

from __future__ import annotations

import json
import os
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml

from brakefiv.diagnose.document import diagnose_campaign
from brakefiv.preprocess.condition import aggregate_condition_files
from brakefiv.preprocess.run import preprocess_run_file
from brakefiv.preprocess.settings import Settings
from brakefiv.seeds import rng

sys.path.insert(0, str(Path(__file__).resolve().parent))
import second_rig  # noqa: E402

HERE = Path(__file__).resolve().parent
MATRIX = yaml.safe_load((HERE / "config" / "diagnose_matrix.yaml").read_text())["second_rig"]
TEST_CONFIG = yaml.safe_load((HERE / "config" / "test.yaml").read_text())
N_SEEDS = int(os.environ.get("BRAKEFIV_SECOND_RIG_SEEDS", "1"))
SEEDS = MATRIX["master_seeds"][:N_SEEDS]
CASES = {name: (rig, effects, over) for name, rig, effects, over in MATRIX["cases"]}


def _merge(a: dict, b: dict) -> dict:
    out = json.loads(json.dumps(a))
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _effects(seed: int, case: str, names: list[str]) -> dict:
    out = {}
    for name in names:
        g = rng(seed, "second-rig", case, name)
        out[name] = {k: float(g.uniform(lo, hi)) for k, (lo, hi) in MATRIX["ranges"][name].items()}
    return out


def build_case(work: Path, seed: int, case: str) -> dict:
    """Write, preprocess and diagnose one case; returns the diagnosis and the truth."""
    rig_name, names, over = CASES[case]
    rig = _merge(MATRIX["rigs"][rig_name], over)
    effects = _effects(seed, case, names)
    camp = work / f"{case}_{seed}"
    truth = second_rig.write_campaign(
        camp / "rig",
        rig,
        rig["temperatures"],
        rig["programme"],
        effects,
        int(rng(seed, "second-rig-seed", case).integers(0, 2**31)),
    )
    settings = Settings.from_config(TEST_CONFIG["preprocess"])
    groups: dict[str, list[Path]] = defaultdict(list)
    for f in sorted((camp / "rig").rglob("*.nc")):
        out = camp / "pre" / f.relative_to(camp / "rig")
        out.parent.mkdir(parents=True, exist_ok=True)
        preprocess_run_file(f, out, settings, case)
        groups[str(out.parent / out.name.rsplit("_run", 1)[0])].append(out)
    conds = []
    for key, paths in sorted(groups.items()):
        conds.append(Path(key + ".nc"))
        aggregate_condition_files(paths, conds[-1], case)
    cfg = {
        **TEST_CONFIG["diagnose"],
        "heldout_every": TEST_CONFIG["calibrate"]["heldout_every"],  # the split is the calibration's key
        "baseline_from_identify": False,
        "use_simulation": False,
    }
    doc, _, _ = diagnose_campaign(case, conds, [], {}, cfg)
    for c in truth["effects"]:
        if c["name"] == "thermal_fade":
            # fade per dissipated energy [kJ-1] for a campaign without the channel
            c["params"]["kappa"] = c["params"]["gamma"] * 1e3 / rig["heat_capacity"]
    return {"doc": doc, "truth": truth, "rig": rig_name}


@pytest.fixture(scope="module")
def second_matrix(tmp_path_factory):
    work = tmp_path_factory.mktemp("second_rig")
    return {(case, seed): build_case(work, seed, case) for seed in SEEDS for case in CASES}


def _verdict(res: dict) -> tuple[list[str], list[str], dict[str, str]]:
    """(hidden, named, why each miss is allowed or 'NOT ALLOWED')."""
    doc, truth = res["doc"], res["truth"]
    hidden = [e["name"] for e in truth["effects"]]
    named = [f["cause"] for f in doc["findings"]]
    why = {}
    for e in truth["effects"]:
        n = e["name"]
        if n in named:
            continue
        det = doc["detectability"][n]
        value = e["params"].get(det["parameter"])
        if any(n in u["one_of"] for u in doc["unresolved"]):
            why[n] = "unresolved: " + " / ".join(
                next(u["one_of"] for u in doc["unresolved"] if n in u["one_of"])
            )
        elif det["limit"] is None or not np.isfinite(det["limit"]):
            why[n] = "direct test not possible with this programme"
        elif value is not None and value < det["limit"]:
            why[n] = f"below the detection limit ({value:.3g} < {det['limit']:.3g} {det['units']})"
        else:
            why[n] = f"NOT ALLOWED: {det['parameter']} = {value} above the limit {det['limit']:.3g}"
    return hidden, named, why


@pytest.mark.slow
@pytest.mark.parametrize("case", list(CASES))
def test_second_rig_names_no_wrong_cause(second_matrix, case):
    for seed in SEEDS:
        res = second_matrix[(case, seed)]
        hidden, named, why = _verdict(res)
        wrong = sorted(set(named) - set(hidden))
        assert not wrong, f"{case} seed {seed}: wrong attribution {wrong} (hidden {hidden})"
        bad = {k: v for k, v in why.items() if v.startswith("NOT ALLOWED")}
        assert not bad, f"{case} seed {seed}: missed above the detection limit: {bad}"
        doc = res["doc"]
        for f in doc["findings"]:
            if f["cause"] in ("viscous_friction", "thermal_fade", "friction_memory"):
                assert f["gain"]["significant"]
                assert f["evidence"]["tests"]["named_by"] in {"direct test", "elimination"}
                assert not f["evidence"]["tests"]["contradicted_by"]
        for n in ("viscous_friction", "thermal_fade", "friction_memory"):
            d = doc["detectability"][n]
            assert d["parameter"] in {"c_v", "gamma", "kappa", "tau"}
            # a finite positive limit, or none with the reason (no direct test possible)
            assert (np.isfinite(d["limit"]) and d["limit"] > 0) or d["reason"]


@pytest.mark.slow
def test_second_rig_confusion_matrix(second_matrix, tmp_path):
    rows: dict[str, dict[str, int]] = defaultdict(lambda: defaultdict(int))
    wrong = 0
    tests = 0
    lines = []
    for (case, seed), res in sorted(second_matrix.items()):
        hidden, named, why = _verdict(res)
        key = "+".join(hidden) or "null case"
        for n in named:
            rows[key][n] += 1
        if not named:
            rows[key]["nothing"] += 1
        wrong += len(set(named) - set(hidden))
        tests += 6 - len(hidden)
        lines.append({"case": case, "seed": seed, "hidden": hidden, "named": named, "misses": why})
    print(json.dumps({"wrong_attributions": wrong, "tests_of_causes_not_hidden": tests, "cases": lines}))
    assert wrong == 0
