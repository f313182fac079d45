"""Config validation at parse time: each defect stops the run before any job starts,
with a message that names the key."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml
from conftest import REPO, TEST_CONFIG, run_snakemake


def _base() -> dict:
    return yaml.safe_load(TEST_CONFIG.read_text())


def _mutate_wrong_type(c: dict) -> None:
    c["campaigns"]["test"]["stops"]["runs"] = "three"


def _mutate_out_of_range(c: dict) -> None:
    c["campaigns"]["test"]["stops"]["runs"] = -1


def _mutate_unknown_top(c: dict) -> None:
    c["bogus_section"] = {}


def _mutate_unknown_campaign_key(c: dict) -> None:
    c["campaigns"]["test"]["temperatures"][0]["frobnicate"] = 1


def _mutate_bad_source(c: dict) -> None:
    c["campaigns"]["test"]["source"] = "database"


def _mutate_files_without_path(c: dict) -> None:
    c["campaigns"]["lab"] = {"source": "files"}


CASES = {
    "wrong type": (_mutate_wrong_type, "campaigns.test.stops.runs", "not of type 'integer'"),
    "out of range": (_mutate_out_of_range, "campaigns.test.stops.runs", "less than the minimum"),
    "unknown top-level key": (_mutate_unknown_top, "<top level>", "bogus_section"),
    "unknown campaign key": (_mutate_unknown_campaign_key, "campaigns.test.temperatures.0", "frobnicate"),
    "bad source": (_mutate_bad_source, "campaigns.test.source", "'database' is not one of"),
    "files campaign without path": (_mutate_files_without_path, "campaigns.lab", "path"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_config_defect_is_named_before_any_job(case: str, tmp_path: Path) -> None:
    mutate, key, fragment = CASES[case]
    cfg = copy.deepcopy(_base())
    mutate(cfg)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    proc = run_snakemake(tmp_path / "wd", "-n", config=path, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-3000:]
    assert "invalid config" in out, out[-3000:]
    assert f"key '{key}'" in out, out[-3000:]
    assert fragment in out, out[-3000:]
    # nothing was built
    assert not (tmp_path / "wd" / "results").exists()


def test_default_config_is_valid(tmp_path: Path) -> None:
    proc = run_snakemake(
        tmp_path, "-n", "--quiet", "rules", config=REPO / "config" / "config.yaml", check=False
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
