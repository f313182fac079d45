"""Workflow-level behaviour: job plans, partial reruns, code-change reruns."""

from __future__ import annotations

import collections
import os
import re
from pathlib import Path

import pytest
import yaml
from conftest import REPO, TEST_CONFIG, run_snakemake


def planned_jobs(stdout: str) -> list[tuple[str, dict[str, str]]]:
    """(rule, wildcards) of every job in the output of ``snakemake -n``."""
    jobs: list[tuple[str, dict[str, str]]] = []
    for block in re.split(r"\n(?=(?:local)?rule \S+:)", stdout):
        m = re.match(r"(?:local)?rule (\S+):", block.strip())
        if not m:
            continue
        wc: dict[str, str] = {}
        w = re.search(r"wildcards: (.*)", block)
        if w:
            for item in w.group(1).split(", "):
                k, _, v = item.partition("=")
                wc[k.strip()] = v.strip()
        jobs.append((m.group(1), wc))
    return jobs


def job_counts(stdout: str) -> dict[str, int]:
    """The 'Job stats' table of ``snakemake -n``: rule -> count."""
    counts: dict[str, int] = {}
    m = re.search(r"Job stats:\n(.*?)\n\n", stdout + "\n\n", re.S)
    assert m, stdout[-2000:]
    for line in m.group(1).splitlines()[2:]:
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] != "total":
            counts[parts[0]] = int(parts[1])
    return counts


def _default_config() -> dict:
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


def test_default_plan_has_expected_job_counts(tmp_path: Path) -> None:
    """``snakemake -n`` on the default config plans one job per condition and per stop temperature."""
    cfg = _default_config()
    proc = run_snakemake(tmp_path, "-n", config=REPO / "config" / "config.yaml")
    counts = job_counts(proc.stdout)
    syn = {n: c for n, c in cfg["campaigns"].items() if c["source"] == "synthetic"}
    n_runs = sum(
        len(c["temperatures"]) * (c["stops"]["runs"] + c["drags"]["runs"] * len(c["drags"]["speeds"]))
        for c in syn.values()
    )
    n_cond = sum(
        len(c["temperatures"])
        * ((c["stops"]["runs"] > 0) + len(c["drags"]["speeds"]) * (c["drags"]["runs"] > 0))
        for c in syn.values()
    )
    assert n_runs > n_cond  # one job per condition, not per run
    # one job per condition generates and preprocesses all its runs; no per-run jobs
    assert sum(n for r, n in counts.items() if r.startswith("condition_")) == n_cond
    assert not {"rig_run", "preprocess_run", "preprocess_condition"} & set(counts)
    # one identification job per stop temperature (seeds, per-run fits, DE, comparison, summary)
    n_stop_temps = sum(len(c["temperatures"]) for c in syn.values() if c["stops"]["runs"] > 0)
    assert sum(n for r, n in counts.items() if r.startswith("identify_temperature_")) == n_stop_temps
    assert not {"identify_seed", "identify_run", "identify_de", "identify_compare", "identify_summary"} & set(
        counts
    )
    # one calibration chain per stop temperature (issue 28): the training runs' friction law, the
    # vibration calibration, the calibrated stops and drags, the validation document
    for rule in ("calibrate_friction", "calibrate_vibration", "simulate_stop", "calibrate_validation"):
        assert counts.get(rule, 0) == n_stop_temps, (rule, counts)
    # no rule is planned per run: the largest rule has at most one job per condition. (The job
    # count itself, 128 against the 120 of issue 16, is a performance goal measured by
    # `make bench` and reported in docs/performance.md, not met since issues 26/28 added the
    # calibration stage's rules.)
    assert max(counts.values()) <= n_cond, counts
    n_dirs = len(cfg["campaigns"]) + bool(cfg["paperB"].get("enabled", False)) + 1  # + results/plausible
    assert counts["manifest"] == n_dirs
    assert counts["all"] == 1


def test_targeting_one_temperature_builds_only_that_branch(tmp_path: Path) -> None:
    proc = run_snakemake(tmp_path, "-n", "results/test/preprocessed/T-20/stop_v70.nc")
    jobs = planned_jobs(proc.stdout)
    rules = collections.Counter(r for r, _ in jobs)
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    assert cfg["campaigns"]["test"]["stops"]["runs"] > 1
    assert rules == {"condition_test_stop": 1}, rules
    for rule, wc in jobs:
        assert wc.get("temp") == "-20", (rule, wc)
        assert wc.get("mode") == "stop", (rule, wc)


def _changed_temperature_config(tmp_path: Path) -> Path:
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    tcfg = next(t for t in cfg["campaigns"]["test"]["temperatures"] if t["ambient"] == -20)
    tcfg["friction"]["mu_s"] = round(tcfg["friction"]["mu_s"] + 0.01, 6)
    path = tmp_path / "changed.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def test_changing_one_temperature_reruns_only_that_branch(built: Path, tmp_path: Path) -> None:
    proc = run_snakemake(built, "-n", config=_changed_temperature_config(tmp_path))
    jobs = planned_jobs(proc.stdout)
    assert jobs, proc.stdout[-2000:]
    cond = [wc for r, wc in jobs if r.startswith("condition_")]
    assert cond, "changing a rig setting must regenerate that temperature's runs"
    # exactly that temperature's conditions (its stop and every drag speed) and its identification
    c = yaml.safe_load(TEST_CONFIG.read_text())["campaigns"]["test"]
    assert len(cond) == 1 + len(c["drags"]["speeds"]), cond
    assert [r for r, _ in jobs].count("identify_temperature_test") == 1
    for rule, wc in jobs:
        if "temp" in wc:
            assert wc["temp"] == "-20", (rule, wc)


def test_up_to_date_build_plans_nothing(built: Path) -> None:
    proc = run_snakemake(built, "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr, proc.stdout[-2000:]


@pytest.mark.parametrize(
    ("module", "rule"),
    [("preprocess/signals.py", "condition_test_stop"), ("report/manifest.py", "manifest")],
)
def test_editing_a_package_module_reruns_its_rules(built: Path, module: str, rule: str) -> None:
    """An edit (new content, not only a new mtime: Snakemake compares input checksums)
    of a module a rule declares as input plans that rule again."""
    path = REPO / "src" / "brakefiv" / module
    original = path.read_bytes()
    st = path.stat()
    try:
        path.write_bytes(original + b"\n# edited by test_editing_a_package_module_reruns_its_rules\n")
        proc = run_snakemake(built, "-n")
    finally:
        path.write_bytes(original)
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))
    rules = {r for r, _ in planned_jobs(proc.stdout)}
    assert rule in rules, proc.stdout[-3000:]


def test_one_more_drag_run_reruns_only_the_drag_conditions(built: Path, tmp_path: Path) -> None:
    """A condition job's outputs grow with its runs: the default target requests every run,
    so a new run reruns the drag conditions (and what reads them), no stop condition."""
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    c = cfg["campaigns"]["test"]
    c["drags"]["runs"] += 1
    path = tmp_path / "more_drags.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    jobs = planned_jobs(run_snakemake(built, "-n", config=path).stdout)
    cond = [wc for r, wc in jobs if r.startswith("condition_")]
    assert len(cond) == len(c["temperatures"]) * len(c["drags"]["speeds"]), cond
    assert {wc["mode"] for wc in cond} == {"drag"}
    assert not [r for r, _ in jobs if r.startswith("identify_temperature_")]
