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


# ---------------------------------------------------------------- beyond the schema (issue 30)
def _checked(cfg: dict, workdir: Path) -> str:
    from brakefiv.campaigns import check_campaigns
    from brakefiv.errors import ConfigError

    with pytest.raises(ConfigError) as err:
        check_campaigns(cfg, workdir)
    return str(err.value)


def _files(path: object) -> dict:
    return {"source": "files", "path": str(path)}


CAMPAIGN_CHECKS = {
    "campaign named `plausible` (the sweep's results directory)": (
        {"plausible": "FILES"},
        "key 'campaigns.plausible': the name is taken by the pipeline's own results directory "
        "results/plausible/",
    ),
    "campaign named `PaperB` (paper B's directory, other case)": (
        {"PaperB": "FILES"},
        "key 'campaigns.PaperB': the name is taken by the pipeline's own results directory results/paperB/",
    ),
    "campaigns `Lab` and `lab`": (
        {"Lab": "FILES", "lab": "FILES"},
        "campaigns 'Lab' and 'lab' differ only in case",
    ),
    "campaign `path` inside `results/`": (
        {"lab": "results/lab/rig"},
        "key 'campaigns.lab.path': 'results/lab/rig' is inside the results directory",
    ),
    "campaign `path` containing `results/` (the working directory)": (
        {"lab": "."},
        "key 'campaigns.lab.path': '.' contains the results directory",
    ),
    "campaign `path` with braces": (
        {"lab": "data/{lab}"},
        "key 'campaigns.lab.path': 'data/{lab}' contains '{' or '}'",
    ),
}
"""Config defects found by brakefiv.campaigns.check_campaigns: campaigns added -> message fragment
(``FILES``: a files campaign reading an existing directory)."""


@pytest.mark.parametrize("case", list(CAMPAIGN_CHECKS))
def test_campaign_names_and_paths_are_checked(case: str, tmp_path: Path) -> None:
    added, fragment = CAMPAIGN_CHECKS[case]
    cfg = copy.deepcopy(_base())
    for name, path in added.items():
        cfg["campaigns"][name] = _files(tmp_path / "data" if path == "FILES" else path)
    msg = _checked(cfg, tmp_path)
    assert msg.startswith("invalid config: ") and fragment in msg, msg


def test_a_key_given_twice_is_an_error(tmp_path: Path) -> None:
    from brakefiv.config import check_config_files
    from brakefiv.errors import ConfigError

    text = TEST_CONFIG.read_text()
    twice = text.replace("campaigns:\n", "campaigns:\n  test:\n    source: files\n    path: /data\n", 1)
    path = tmp_path / "twice.yaml"
    path.write_text(twice)
    with pytest.raises(
        ConfigError, match=rf"key 'test' is given twice in one mapping of {path} \(lines 7 and \d+"
    ):
        check_config_files([path])
    (tmp_path / "twice.json").write_text('{"report": {"a": 1, "a": 2}}')
    with pytest.raises(ConfigError, match=r"key 'a' is given twice in one object of .*twice\.json"):
        check_config_files([tmp_path / "twice.json"])
    check_config_files([TEST_CONFIG, REPO / "config" / "config.yaml"])  # the shipped configs are clean
    # and through the workflow, before any job
    proc = run_snakemake(tmp_path / "wd", "-n", config=path, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "key 'test' is given twice in one mapping" in out, out[-3000:]
    assert not (tmp_path / "wd" / "results").exists()


def test_a_campaign_reading_the_results_directory_stops_before_any_job(tmp_path: Path) -> None:
    cfg = copy.deepcopy(_base())
    (tmp_path / "wd" / "results" / "lab").mkdir(parents=True)
    cfg["campaigns"]["lab"] = _files("results/lab")
    path = tmp_path / "loop.yaml"
    path.write_text(yaml.safe_dump(cfg))
    proc = run_snakemake(tmp_path / "wd", "-n", config=path, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "is inside the results directory" in out, out[-3000:]
    assert list((tmp_path / "wd" / "results").iterdir()) == [tmp_path / "wd" / "results" / "lab"]
