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
    """``snakemake -n`` on the default config plans one job per run, condition, seed, ..."""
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
    assert counts["rig_run"] == n_runs
    assert counts["preprocess_run"] == n_runs
    assert counts["preprocess_condition"] == n_cond
    n_temps = sum(len(c["temperatures"]) for c in syn.values())
    if "identify_seed" in counts:
        assert counts["identify_seed"] == n_temps * cfg["identify"]["seeds"]
    if "identify_run" in counts:
        assert counts["identify_run"] == sum(
            len(c["temperatures"]) * c["stops"]["runs"] for c in syn.values()
        )
    n_dirs = len(cfg["campaigns"]) + bool(cfg["paperB"].get("enabled", False)) + 1  # + results/plausible
    assert counts["manifest"] == n_dirs
    assert counts["all"] == 1


def test_targeting_one_temperature_builds_only_that_branch(tmp_path: Path) -> None:
    proc = run_snakemake(tmp_path, "-n", "results/test/preprocessed/T-20/stop_v70.nc")
    jobs = planned_jobs(proc.stdout)
    rules = collections.Counter(r for r, _ in jobs)
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    assert rules["rig_run"] == cfg["campaigns"]["test"]["stops"]["runs"]
    assert rules["preprocess_condition"] == 1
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
    rig = [wc for r, wc in jobs if r == "rig_run"]
    assert rig, "changing a rig setting must regenerate that temperature's runs"
    for rule, wc in jobs:
        if "temp" in wc:
            assert wc["temp"] == "-20", (rule, wc)


def test_up_to_date_build_plans_nothing(built: Path) -> None:
    proc = run_snakemake(built, "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr, proc.stdout[-2000:]


@pytest.mark.parametrize(
    ("module", "rule"),
    [("preprocess/signals.py", "preprocess_run"), ("report/manifest.py", "manifest")],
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
