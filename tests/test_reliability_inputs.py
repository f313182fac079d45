"""Bad-input matrix and untrusted input (issue 8, "Reliability").

Every case gives a named error (class from :mod:`brakefiv.errors`, message naming the
file, variable, column or key) and leaves no partial output. The case definitions are in
``tests/reliability_cases.py``; the table of cases and messages in ``docs/reliability.md``
is generated from them and checked here (regenerate with ``BRAKEFIV_REGEN_DOCS=1``).

Rig-file and campaign defects are tested twice: directly (``read_rig`` /
``check_campaign``) and through the workflow, where one config holds a valid files
campaign ``good`` and one broken files campaign per case. ``good`` is built first, on
its own; then every broken campaign is targeted in one ``--keep-going`` build and each
campaign's ``rig_index`` log must carry its named error. Config defects of the JSON
schema (wrong type, out of range, unknown key) are run through snakemake in
``tests/test_config.py``; here they are only rendered into the docs table.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import io
import os
import re
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import pytest
import xarray as xr
import yaml
from conftest import REPO, TEST_CONFIG, run_snakemake
from reliability_cases import (
    ANALYSIS_CASES,
    CAMPAIGN_CASES,
    CLI_CASES,
    CODE,
    CSV_CASES,
    MODE,
    OTHER_CASES,
    PLAUSIBILITY_CASES,
    RIG_CASES,
    SPEED,
    TEMP,
    campaign_name,
    normalise,
    valid_run,
    write_valid_runs,
)

from brakefiv.errors import BrakefivError, CampaignError, RigFormatError
from brakefiv.preprocess.condition import aggregate_runs
from brakefiv.preprocess.plausibility import Limits, accept_campaign
from brakefiv.preprocess.run import preprocess_run
from brakefiv.preprocess.settings import Settings
from brakefiv.rig import format as rf

DOC = REPO / "docs" / "reliability.md"
BEGIN = "<!-- BEGIN GENERATED: bad-input matrix (tests/test_reliability_inputs.py) -->"
END = "<!-- END GENERATED: bad-input matrix -->"
COND = f"T{TEMP:g}/{MODE}_v{SPEED:g}"
WORKFLOW_RIG_CASES = [c for c in RIG_CASES if c.workflow]
WORKFLOW_PLAUSIBILITY_CASES = [c for c in PLAUSIBILITY_CASES if c.workflow]
WORKFLOW_CAMPAIGN_CASES = [c for c in CAMPAIGN_CASES if c.workflow]
GOOD_RUNS = (5, 7)
"""``run`` attributes of the valid campaign: outputs are numbered run1, run2 regardless."""


def _index(c: str) -> str:
    return f"results/{c}/rig/index.json"


def _pre_cond(c: str) -> str:
    return f"results/{c}/preprocessed/{COND}.nc"


def _tmp_files(root: Path) -> list[Path]:
    """Temporary files of atomic writes left behind (``brakefiv.io.atomic_path``)."""
    return sorted(root.rglob(".*.tmp*")) if root.exists() else []


def _outputs(wd: Path, campaign: str) -> list[Path]:
    """Every file a job of ``campaign`` wrote, logs excepted."""
    base = wd / "results" / campaign
    if not base.exists():
        return []
    return sorted(p for p in base.rglob("*") if p.is_file() and "logs" not in p.relative_to(base).parts)


# ---------------------------------------------------------------- the workflow matrix
@dataclass
class Matrix:
    wd: Path
    data: Path
    good_returncode: int
    good_output: str
    good_hashes: dict[str, str]
    bad_returncode: int
    bad_output: str


def _hashes(wd: Path, campaign: str) -> dict[str, str]:
    return {
        str(p.relative_to(wd)): hashlib.sha256(p.read_bytes()).hexdigest() for p in _outputs(wd, campaign)
    }


def _make_good(root: Path, outside: Path) -> None:
    """Valid campaign: runs with ``run`` = 5 and 7 (one carrying Python code in an extra
    attribute), plus a symlinked directory pointing outside that must not be followed."""
    root.mkdir(parents=True)
    rf.write_rig(valid_run(GOOD_RUNS[0]), root / "a" / "first.nc")
    rf.write_rig(valid_run(GOOD_RUNS[1], comment=CODE), root / "b" / "second.nc")
    other = valid_run(1)
    other.attrs["ambient_temperature"] = -20.0
    rf.write_rig(other, outside / "linked" / "cold.nc")
    os.symlink(outside / "linked", root / "linked", target_is_directory=True)


@pytest.fixture(scope="module")
def matrix(tmp_path_factory: pytest.TempPathFactory) -> Matrix:
    top = tmp_path_factory.mktemp("matrix")
    data, wd = top / "data", top / "wd"
    campaigns: dict[str, dict[str, str]] = {}
    _make_good(data / "good", data / "_outside")
    campaigns["good"] = {"source": "files", "path": str(data / "good")}
    for case in WORKFLOW_RIG_CASES:
        name = campaign_name("rig", case.name)
        write_valid_runs(data / name)
        case.write(data / name / "run3.nc")
        campaigns[name] = {"source": "files", "path": str(data / name)}
    for ccase in WORKFLOW_CAMPAIGN_CASES:
        name = campaign_name("campaign", ccase.name)
        ccase.make(data / name)
        campaigns[name] = {"source": "files", "path": str(data / name)}
    for acase in ANALYSIS_CASES:
        name = campaign_name("analysis", acase.name)
        write_valid_runs(data / name)
        rf.write_rig(acase.run3(), data / name / "run3.nc")
        campaigns[name] = {"source": "files", "path": str(data / name)}
        if acase.accept:
            campaigns[name]["accept"] = dict(acase.accept)
    for pcase in WORKFLOW_PLAUSIBILITY_CASES:
        name = campaign_name("plausibility", pcase.name)
        pcase.make(data / name)
        campaigns[name] = {"source": "files", "path": str(data / name)}
        if pcase.accept:
            campaigns[name]["accept"] = dict(pcase.accept)
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"].update(campaigns)
    config = top / "matrix.yaml"
    config.write_text(yaml.safe_dump(cfg, sort_keys=False))

    good = run_snakemake(wd, _index("good"), _pre_cond("good"), config=config, check=False)
    hashes = _hashes(wd, "good")
    no_condition = {campaign_name("campaign", c.name) for c in CAMPAIGN_CASES if not c.has_condition}
    no_condition |= {campaign_name("plausibility", c.name) for c in PLAUSIBILITY_CASES if c.error}
    # accepted campaigns: the condition is built (an accepted check: its index only)
    accepted = {
        campaign_name("plausibility", c.name): c.condition
        for c in PLAUSIBILITY_CASES
        if not c.error and not c.accept
    }
    no_condition |= {campaign_name("plausibility", c.name) for c in PLAUSIBILITY_CASES if c.accept}
    # the good campaign was built while every broken one was in the config: one bad entry
    # (a symlink loop, a dangling link, braces in a name) stops only its own campaign
    targets = []
    for name in campaigns:
        if name == "good":
            continue
        targets.append(_index(name))
        if name in accepted:
            targets.append(f"results/{name}/preprocessed/{accepted[name]}.nc")
        elif name not in no_condition:
            targets.append(_pre_cond(name))
    bad = run_snakemake(wd, "--keep-going", *targets, config=config, check=False)
    return Matrix(
        wd,
        data,
        good.returncode,
        good.stdout + good.stderr,
        hashes,
        bad.returncode,
        bad.stdout + bad.stderr,
    )


def _log(m: Matrix, campaign: str) -> str:
    path = m.wd / "results" / campaign / "logs" / "rig_index" / "index.log"
    assert path.exists(), f"no rig_index log for {campaign}\n{m.bad_output[-3000:]}"
    return path.read_text()


@pytest.mark.workflow
def test_valid_campaign_beside_broken_ones_builds_on_its_own(matrix: Matrix) -> None:
    m = matrix
    assert m.good_returncode == 0, m.good_output[-6000:]
    index = json_load(m.wd / _index("good"))
    assert [(c["ambient_temperature"], c["test_mode"], c["nominal_speed"]) for c in index["conditions"]] == [
        (TEMP, MODE, SPEED)
    ], "the symlinked directory pointing outside the campaign must not be followed"
    assert [r["run"] for r in index["conditions"][0]["runs"]] == list(GOOD_RUNS)
    assert all(
        str(m.data / "good") in r["path"] and "linked" not in r["path"]
        for r in index["conditions"][0]["runs"]
    )
    # outputs are numbered by the workflow (run1, run2), not named from the run attribute
    runs = sorted(p.name for p in (m.wd / "results" / "good" / "preprocessed" / "runs" / COND).glob("*.nc"))
    assert runs == ["run1.nc", "run2.nc"]
    assert (m.wd / _pre_cond("good")).exists()
    # the broken campaigns did not stop the build of the good one, nor touched it afterwards
    assert m.bad_returncode != 0
    assert _hashes(m.wd, "good") == m.good_hashes
    assert _tmp_files(m.wd / "results") == []


def json_load(path: Path) -> dict:
    import json

    return json.loads(path.read_text())


@pytest.mark.workflow
@pytest.mark.parametrize("case", WORKFLOW_RIG_CASES, ids=lambda c: c.name)
def test_rig_defect_fails_its_campaign_build_with_named_error(matrix: Matrix, case) -> None:
    name = campaign_name("rig", case.name)
    log = _log(matrix, name)
    bad = str(matrix.data / name / "run3.nc")
    assert f"brakefiv.errors.{case.error}: {bad}: " in log, log[-3000:]
    assert case.fragment in log, log[-3000:]
    assert _outputs(matrix.wd, name) == [], "no output of the failing job or of its dependants"
    assert _tmp_files(matrix.wd / "results" / name) == []


@pytest.mark.workflow
@pytest.mark.parametrize("case", WORKFLOW_CAMPAIGN_CASES, ids=lambda c: c.name)
def test_campaign_defect_fails_its_build_with_named_error(matrix: Matrix, case) -> None:
    name = campaign_name("campaign", case.name)
    log = _log(matrix, name)
    assert f"brakefiv.errors.{case.error}: " in log, log[-3000:]
    assert case.fragment in log, log[-3000:]
    if case.name == "friction-radius":  # names both files
        assert str(matrix.data / name / "run1.nc") in log and str(matrix.data / name / "run3.nc") in log
    elif case.name != "empty":
        assert str(matrix.data / name) in log
    assert _outputs(matrix.wd, name) == []
    assert _tmp_files(matrix.wd / "results" / name) == []


@pytest.mark.workflow
@pytest.mark.parametrize("case", ANALYSIS_CASES, ids=lambda c: c.name)
def test_unusable_content_fails_its_preprocessing_job_with_named_error(matrix: Matrix, case) -> None:
    name = campaign_name("analysis", case.name)
    log_path = (matrix.wd / "results" / name / "logs" / "condition" / COND).with_suffix(".log")
    assert log_path.exists(), matrix.bad_output[-3000:]
    log = log_path.read_text()
    assert f"brakefiv.errors.{case.error}: " in log, log[-3000:]
    assert case.fragment in log, log[-3000:]
    if case.rule == "preprocess_run":
        assert f"{matrix.data / name / 'run3.nc'}: " in log
    # the failing condition job left none of its outputs (not even the runs it had
    # preprocessed before the failure); only the campaign's index remains
    assert _outputs(matrix.wd, name) == [matrix.wd / _index(name)]
    assert not (matrix.wd / _pre_cond(name)).exists()
    assert _tmp_files(matrix.wd / "results" / name) == []


@pytest.mark.workflow
def test_nothing_in_the_matrix_executed_code_from_the_inputs(matrix: Matrix) -> None:
    for root in (matrix.wd, matrix.data, REPO):
        assert not list(root.rglob("PWNED")), f"code from an input was executed (PWNED under {root})"


@pytest.mark.workflow
@pytest.mark.parametrize("case", WORKFLOW_PLAUSIBILITY_CASES, ids=lambda c: c.name)
def test_implausible_campaign_fails_its_rig_index_alone(matrix: Matrix, case) -> None:
    name = campaign_name("plausibility", case.name)
    log = _log(matrix, name)
    if case.error:
        assert f"brakefiv.errors.{case.error}: " in log, log[-3000:]
        assert case.fragment in log, log[-3000:]
        if case.check:
            assert f"implausible [{case.check}]" in log
        assert _outputs(matrix.wd, name) == []
    elif case.accept:  # an accepted check: the index carries the warning for the report
        index = json_load(matrix.wd / _index(name))
        accepted = index["plausibility"]["accepted"]
        assert [w["check"] for w in accepted] == [case.check] * 2, accepted
        assert all(w["accepted_because"] == case.accept[case.check] for w in accepted)
        assert f"accepted implausible data [{case.check}]" in log
    else:  # valid data: the index and the condition are built
        index = json_load(matrix.wd / _index(name))
        assert len(index["conditions"]) == 1
        cond = matrix.wd / "results" / name / "preprocessed" / f"{case.condition}.nc"
        assert cond.exists(), matrix.bad_output[-3000:]
        with xr.open_dataset(cond) as ds:
            assert f"T{ds.attrs['ambient_temperature']:g}/" in case.condition
            assert ds.sizes["run"] == len(index["conditions"][0]["runs"])
        assert index["plausibility"]["accepted"] == []
    assert _tmp_files(matrix.wd / "results" / name) == []


@functools.cache
def _test_config() -> dict:
    """The test config, read once (PyYAML is slow enough to matter here)."""
    return yaml.safe_load(TEST_CONFIG.read_text())


def _acceptance(root: Path, accept: dict[str, str] | None = None) -> dict:
    cfg = copy.deepcopy(_test_config()["preprocess"])
    return accept_campaign(
        root,
        Settings.from_config(cfg),
        Limits.from_config(cfg["plausibility"]),
        accept,
        cfg["temperature_tolerance"],
    )


@dataclass(frozen=True)
class Outcome:
    """What ``accept_campaign`` did with one plausibility case: the index, or the error."""

    root: Path
    index: dict | None
    error: BaseException | None


_OUTCOMES: dict[str, Outcome] = {}
_SCRATCH: list[Path] = []


def outcome(case) -> Outcome:  # noqa: ANN001
    """The case built and accepted once per session (the tests and the docs table share it)."""
    if case.name not in _OUTCOMES:
        import tempfile

        if not _SCRATCH:
            _SCRATCH.append(Path(tempfile.mkdtemp(prefix="plausibility-cases-")))
        root = _SCRATCH[0] / case.name
        case.make(root)
        try:
            _OUTCOMES[case.name] = Outcome(root, _acceptance(root, case.accept), None)
        except BrakefivError as exc:
            _OUTCOMES[case.name] = Outcome(root, None, exc)
    return _OUTCOMES[case.name]


@pytest.mark.parametrize("case", PLAUSIBILITY_CASES, ids=lambda c: c.name)
def test_plausibility_case_named_by_rig_index(case) -> None:  # noqa: ANN001
    """Every plausibility case (issues 20 and 30) at the rig_index stage, in process: a named error
    with the catalogue code, the file, the variable, the expected value and the value found; valid
    data accepted into the one expected condition."""
    out = outcome(case)
    root = out.root
    if not case.error:
        assert out.error is None, str(out.error)
        index = out.index
        assert len(index["conditions"]) == 1
        cond = index["conditions"][0]
        temp, rest = case.condition.removeprefix("T").split("/")
        mode, speed = rest.split("_v")
        assert (cond["ambient_temperature"], cond["test_mode"], cond["nominal_speed"]) == (
            float(temp),
            mode,
            float(speed),
        )
        rates = {r["sample_rate"] for r in cond["runs"]}
        assert len(rates) == 1 and rates.pop() in (2000.0, 20000.0)
        accepted = index["plausibility"]["accepted"]
        if case.accept:
            assert {w["check"] for w in accepted} == set(case.accept)
            assert all(w["accepted_because"] == case.accept[w["check"]] and w["file"] for w in accepted)
        else:
            assert accepted == []
        return
    assert out.error is not None, f"{case.name}: accepted"
    msg = str(out.error)
    assert type(out.error).__name__ == case.error, msg
    assert case.fragment in msg, msg
    if case.check:
        assert out.error.check == case.check and f"implausible [{case.check}]: " in msg
    if case.error == "ImplausibleDataError":
        assert msg.startswith(str(root)) and ": expected " in msg and ", found " in msg


# ---------------------------------------------------------------- direct (library) checks
@pytest.mark.parametrize("case", RIG_CASES, ids=lambda c: c.name)
def test_rig_defect_named_by_read_rig(tmp_path: Path, case) -> None:
    path = tmp_path / "run3.nc"
    case.write(path)
    with pytest.raises(BrakefivError) as err:
        rf.read_rig(path)
    assert type(err.value).__name__ == case.error
    assert str(err.value).startswith(f"{path}: ")
    assert case.fragment in str(err.value)
    # and write_rig refuses the same in-memory defect without leaving anything
    if case.mutate is not None:
        out = tmp_path / "out"
        with pytest.raises(RigFormatError):
            rf.write_rig(case.mutate(valid_run(3)), out / "run3.nc")
        assert not out.exists() or list(out.iterdir()) == []
    assert not list(Path.cwd().glob("PWNED"))


@pytest.mark.parametrize("case", CAMPAIGN_CASES, ids=lambda c: c.name)
def test_campaign_defect_named_by_check_campaign(tmp_path: Path, case) -> None:
    root = tmp_path / "camp"
    case.make(root)
    with pytest.raises((CampaignError, RigFormatError)) as err:
        rf.check_campaign(root)
    assert type(err.value).__name__ == case.error
    assert case.fragment in str(err.value)


def test_symlinked_directory_is_not_followed(tmp_path: Path) -> None:
    _make_good(tmp_path / "good", tmp_path / "outside")
    assert rf.list_rig_files(tmp_path / "good") == [
        str(tmp_path / "good" / "a" / "first.nc"),
        str(tmp_path / "good" / "b" / "second.nc"),
    ]
    assert list(rf.scan_directory(tmp_path / "good")) == [(TEMP, MODE, SPEED)]


def test_attribute_with_code_is_data(tmp_path: Path) -> None:
    path = tmp_path / "run1.nc"
    rf.write_rig(valid_run(1, comment=CODE), path)
    ds = rf.read_rig(path)
    assert ds.attrs["comment"] == CODE
    assert not list(tmp_path.glob("PWNED")) and not list(Path.cwd().glob("PWNED"))


FORBIDDEN = re.compile(
    r"\bimport pickle\b|\bpickle\.|\bcloudpickle\b|\bdill\b|(?<![\w.])eval\(|(?<![\w.])exec\(|"
    r"allow_pickle\s*=\s*True|yaml\.load\(|yaml\.unsafe_load|read_pickle|\bmarshal\.|\bshelve\."
)


def test_package_parses_inputs_as_data_only() -> None:
    """No pickle/eval/exec/unsafe YAML anywhere in the package or the rule scripts."""
    hits = []
    for path in sorted(
        [*(REPO / "src" / "brakefiv").rglob("*.py"), *(REPO / "workflow" / "scripts").glob("*.py")]
    ):
        for i, line in enumerate(path.read_text().splitlines(), 1):
            if FORBIDDEN.search(line):
                hits.append(f"{path.relative_to(REPO)}:{i}: {line.strip()}")
    assert hits == []
    # rig files are opened with the netCDF4 engine only (never a pickle-capable backend)
    src = (REPO / "src" / "brakefiv" / "rig" / "format.py").read_text()
    assert re.findall(r"engine=\"(\w+)\"", src) and set(re.findall(r"engine=\"(\w+)\"", src)) == {"netcdf4"}


# ---------------------------------------------------------------- CSV defects of the CLI
def _identify(csv: Path, out: Path) -> tuple[int, str]:
    from brakefiv.__main__ import main as dispatch

    err, std = io.StringIO(), io.StringIO()
    with redirect_stderr(err), redirect_stdout(std):
        code = dispatch(
            [
                "identify",
                "--input",
                str(csv),
                "--output",
                str(out),
                "--population",
                "10",
                "--generations",
                "5",
                "--bootstrap",
                "0",
            ]
        )
    return code, err.getvalue()


@pytest.mark.parametrize("case", CSV_CASES, ids=lambda c: c.name)
def test_csv_defect_named_by_identify(tmp_path: Path, case) -> None:
    csv = tmp_path / "data.csv"
    case.write(csv)
    out = tmp_path / "out" / "result.json"
    code, err = _identify(csv, out)
    assert code == 2
    assert err.startswith(f"error: {case.error}: {csv}: "), err
    assert case.fragment in err, err
    assert not out.exists() and _tmp_files(tmp_path) == []
    assert not list(tmp_path.glob("PWNED")) and not list(Path.cwd().glob("PWNED"))


def test_csv_with_byte_order_mark_is_read(tmp_path: Path) -> None:
    from brakefiv.identify.cli import read_table

    csv = tmp_path / "excel.csv"
    csv.write_bytes(b"\xef\xbb\xbfvelocity,mu\n0.1,0.4\n0.2,0.5\n")
    table = read_table(csv)
    assert table["columns"] == ["velocity", "mu"] and table["y"].tolist() == [0.4, 0.5]


def test_csv_defect_through_python_dash_m(tmp_path: Path) -> None:
    import subprocess
    import sys

    case = next(c for c in CSV_CASES if c.name == "code-cell")
    csv = tmp_path / "data.csv"
    case.write(csv)
    out = tmp_path / "result.json"
    proc = subprocess.run(
        [sys.executable, "-m", "brakefiv", "identify", "--input", str(csv), "--output", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"error: InputDataError: {csv}: ") and case.fragment in proc.stderr
    assert not out.exists() and not (tmp_path / "PWNED").exists() and _tmp_files(tmp_path) == []


# ---------------------------------------------------------------- CLI safety and units (issue 30)
def _cli(case, tmp: Path) -> tuple[int, str, Path, bytes]:
    from brakefiv.__main__ import main as dispatch

    csv = tmp / "data.csv"
    case.write(csv)
    out = tmp / "out" / "result.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    fast = ["--population", "10", "--generations", "5", "--folds", "3", "--blocks", "6", "--quiet"]
    err = io.StringIO()
    with redirect_stderr(err), redirect_stdout(io.StringIO()):
        code = dispatch(["identify", *case.args(csv, out), *fast])
    return code, err.getvalue(), out, csv.read_bytes()


@pytest.mark.parametrize("case", CLI_CASES, ids=lambda c: c.name)
def test_cli_case(tmp_path: Path, case) -> None:
    code, err, out, after = _cli(case, tmp_path)
    assert after == case.text.encode(), "the input file was changed"
    if case.error:
        assert code == 2 and err.startswith(f"error: {case.error}: "), err
        assert case.fragment in err and "Traceback" not in err, err
        assert not out.exists() and _tmp_files(tmp_path) == []
    else:
        assert code == 0, err
        assert case.fragment in err and out.exists()


# ---------------------------------------------------------------- config defects (rendered only)
def _config_message(cfg: dict) -> str:
    """The parse-time message of common.smk for a config (same validation call)."""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    from brakefiv.config import explain_validation_error, find_validation_error

    try:
        validate(cfg, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))
    except WorkflowError as exc:
        verr = find_validation_error(exc)
        assert verr is not None
        return explain_validation_error(verr)
    raise AssertionError("config unexpectedly valid")


def _config_rows(tmp: Path | None = None) -> list[tuple[str, str, str, str]]:
    import tempfile

    import test_config

    from brakefiv.campaigns import check_campaigns
    from brakefiv.config import check_config_files
    from brakefiv.errors import ConfigError

    base = _test_config()
    rows = []
    scratch = Path(tempfile.mkdtemp()) if tmp is None else tmp / "config"
    scratch.mkdir(parents=True, exist_ok=True)
    for name, (added, fragment) in test_config.CAMPAIGN_CHECKS.items():
        cfg = copy.deepcopy(base)
        for c, path in added.items():
            cfg["campaigns"][c] = {
                "source": "files",
                "path": str(scratch / "data" if path == "FILES" else path),
            }
        try:
            check_campaigns(cfg, scratch)
        except ConfigError as exc:
            msg = str(exc)
        else:
            raise AssertionError(f"{name}: no error")
        assert fragment in msg, msg
        msg = normalise(msg, {str(scratch): "<workdir>"})
        rows.append((name, "tests/test_config.py (check_campaigns)", "ConfigError", msg))
    twice = scratch / "twice.yaml"
    twice.write_text(
        TEST_CONFIG.read_text().replace("campaigns:\n", "campaigns:\n  test:\n    source: files\n", 1)
    )
    try:
        check_config_files([twice])
    except ConfigError as exc:
        msg = normalise(str(exc), {str(scratch): "<dir>"})
    else:
        raise AssertionError("duplicate key: no error")
    rows.append(("a campaign key given twice", "tests/test_config.py (snakemake -n)", "ConfigError", msg))
    for name, (mutate, key, fragment) in test_config.CASES.items():
        cfg = copy.deepcopy(base)
        mutate(cfg)
        msg = _config_message(cfg)
        assert f"key '{key}'" in msg and fragment in msg
        rows.append((name, "tests/test_config.py (snakemake -n)", "ConfigError", msg))
    for name, campaigns, key, fragment in CONFIG_CASES:
        cfg = copy.deepcopy(base)
        cfg["campaigns"].update(copy.deepcopy(campaigns))
        msg = _config_message(cfg)
        assert f"key '{key}'" in msg and fragment in msg, msg
        rows.append((name, "this file (schema)", "ConfigError", msg))
    return rows


CONFIG_CASES = [
    (
        "files campaign `path` not a string",
        {"lab": {"source": "files", "path": 5}},
        "campaigns.lab.path",
        "5 is not of type 'string'",
    ),
    (
        "files campaign `path` empty",
        {"lab": {"source": "files", "path": ""}},
        "campaigns.lab.path",
        "should be non-empty",
    ),
    (
        "unknown key in a files campaign (`seed`)",
        {"lab": {"source": "files", "path": "/x", "seed": 1}},
        "campaigns.lab",
        "'seed' was unexpected",
    ),
    (
        "campaign name with a path (`../escape`)",
        {"../escape": {"source": "files", "path": "/tmp"}},
        "campaigns",
        "'../escape' does not match",
    ),
]
"""Config defects of files campaigns and campaign names: (case, campaigns added, key, fragment)."""


def test_config_defects_of_files_campaigns_are_named() -> None:
    rows = _config_rows()
    assert len(rows) >= len(CONFIG_CASES)


@pytest.mark.workflow
def test_campaign_name_with_a_path_stops_before_any_job(tmp_path: Path) -> None:
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"]["../escape"] = {"source": "files", "path": str(tmp_path / "data")}
    path = tmp_path / "escape.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    proc = run_snakemake(tmp_path / "wd", "-n", config=path, check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "invalid config: key 'campaigns': '../escape' does not match" in out, out[-3000:]
    assert not (tmp_path / "wd" / "results").exists() and not (tmp_path / "escape").exists()


# ---------------------------------------------------------------- docs/reliability.md
def _table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out + [""]


def _test_names() -> set[str]:
    """Every test function of the suite (``def test_...``)."""
    return {
        m.group(1)
        for p in (REPO / "tests").glob("test_*.py")
        for m in re.finditer(r"^def (test_\w+)", p.read_text(), re.M)
    }


def generated_block(tmp: Path) -> str:
    """The generated part of docs/reliability.md: every case with its error and message."""
    roots = {str(tmp): "<dir>"}
    lines = [
        BEGIN,
        "",
        "### Rig-file defects",
        "",
        "Input: a files campaign with two valid runs and one defective `run3.nc`. Checked with "
        "`read_rig` (every case) and, where *build* is listed, by building "
        "`results/<campaign>/rig/index.json` and "
        f"`results/<campaign>/preprocessed/{COND}.nc` (`rig_index` fails; no output, no "
        "`.*.tmp*`). The cases checked with `read_rig` only go through the same validation "
        "code as a listed one (same check, another variable or attribute).",
        "",
    ]
    rows = []
    for case in RIG_CASES:
        path = tmp / case.name / "run3.nc"
        case.write(path)
        try:
            rf.read_rig(path)
        except BrakefivError as exc:
            rows.append(
                (
                    f"`{case.name}`",
                    case.description,
                    "read_rig, build" if case.workflow else "read_rig",
                    type(exc).__name__,
                    normalise(str(exc), {str(tmp / case.name): "<campaign>"}),
                )
            )
        else:
            raise AssertionError(f"{case.name}: no error")
    lines += _table(("case", "defect", "checked by", "error", "message"), rows)

    lines += [
        "### Campaign defects",
        "",
        "Input: a files campaign directory. Checked with `check_campaign` and, where *build* is "
        "listed, by building the campaign's `rig/index.json` (no output, no `.*.tmp*`).",
        "",
    ]
    rows = []
    for ccase in CAMPAIGN_CASES:
        root = tmp / "campaigns" / ccase.name
        ccase.make(root)
        try:
            rf.check_campaign(root)
        except BrakefivError as exc:
            rows.append(
                (
                    f"`{ccase.name}`",
                    ccase.description,
                    "check_campaign, build" if ccase.workflow else "check_campaign",
                    type(exc).__name__,
                    normalise(str(exc), {str(root): "<campaign>", **roots}),
                )
            )
        else:
            raise AssertionError(f"{ccase.name}: no error")
    lines += _table(("case", "defect", "checked by", "error", "message"), rows)

    lines += [
        "### Valid format, unusable content",
        "",
        "Input: a files campaign with two valid runs and a `run3.nc` that passes the format but cannot "
        f"be analysed (settings of `tests/config/test.yaml`). Checked by building "
        f"`results/<campaign>/preprocessed/{COND}.nc`: the named job fails, its output and the "
        "condition file are not written (the runs that could be preprocessed are).",
        "",
    ]
    rows = []
    settings = Settings.from_config(_test_config()["preprocess"])
    pre = f"results/<campaign>/preprocessed/runs/{COND}"
    for acase in ANALYSIS_CASES:
        try:
            third = preprocess_run(acase.run3(), settings, "<campaign>/run3.nc")
            good = [preprocess_run(valid_run(r), settings, f"<campaign>/run{r}.nc") for r in (1, 2)]
            aggregate_runs([*good, third], [f"{pre}/run{r}.nc" for r in (1, 2, 3)], "<campaign>")
        except BrakefivError as exc:
            rows.append(
                (
                    f"`{acase.name}`",
                    acase.description,
                    f"`{acase.rule}`",
                    type(exc).__name__,
                    normalise(str(exc), {}),
                )
            )
        else:
            raise AssertionError(f"{acase.name}: no error")
    lines += _table(("case", "content", "failing job", "error", "message"), rows)

    for issue, base, title, intro in (
        (
            20,
            "bf680a1",
            "### Physical plausibility, conditions and directory entries (issue 20): before and after",
            "Input: a files campaign directory (usually two valid runs and a third one with the defect).",
        ),
        (
            30,
            "738376d",
            "### Vibration and geometry channels, near-duplicates, nominal values (issue 30): before, after",
            "Input: a files campaign of three runs made by `tests/reliability_generators.py` (a stick-slip "
            "drag of a one-degree-of-freedom pad, a squealing stop; 16-bit converter model, 20 kHz) or by "
            "the format fixture; the first seven are valid data that must be accepted.",
        ),
    ):
        lines += [
            title,
            "",
            f"{intro} *After*: `accept_campaign` of the `rig_index` job with the settings of "
            "`tests/config/test.yaml` (every case in process; the ones marked *build* also through "
            f"snakemake, beside the other campaigns of the matrix). *Before*: the code of the base commit "
            f"{base} (`tests/reliability_before.py` runs the same stages in process; the effect further "
            "downstream of an input that went through is the one measured by the issue or, for issue 30, "
            "with the preprocessing of the base commit). `silent` = turned into a number without a word, "
            "`named` = a named error of the right cause, `named (wrong cause)`, `crash` = a traceback of "
            "an unnamed exception; valid data must be `accepted`. The catalogue of checks is in "
            "`docs/rig-data-format.md`.",
            "",
        ]
        rows = []
        for pcase in (c for c in PLAUSIBILITY_CASES if c.issue == issue):
            out = outcome(pcase)
            index = out.index
            if out.error is not None:
                after, cls = "named", type(out.error).__name__
                msg = normalise(str(out.error), {str(out.root): "<campaign>"})
            else:
                after, cls = "accepted", "-"
                conds = ", ".join(
                    f"T{c['ambient_temperature']:g} {c['test_mode']} {c['nominal_speed']:g} km/h "
                    f"({len(c['runs'])} runs, {c['runs'][0]['sample_rate']:g} Hz)"
                    for c in index["conditions"]
                )
                warned = sorted({w["check"] for w in index["plausibility"]["accepted"]})
                msg = f"{conds}" + (f"; warnings in index.json: {', '.join(warned)}" if warned else "")
            assert (after == "named") == bool(pcase.error), pcase.name
            rows.append(
                (
                    f"`{pcase.name}`",
                    pcase.description + (f" (accepts `{', '.join(pcase.accept)}`)" if pcase.accept else ""),
                    f"{pcase.before}: {pcase.before_detail}",
                    after + (", build" if pcase.workflow else ""),
                    cls + (f" `{pcase.check}`" if pcase.check and pcase.error else ""),
                    msg.replace("|", "\\|"),
                )
            )
        lines += _table(("case", "input", f"before ({base})", "after", "error [check]", "message"), rows)

    lines += [
        "### Files, builds, cluster jobs and outputs (issue 30): before and after",
        "",
        "*Before*: the base commit 738376d. *After*: where the message is shown in full it is computed "
        "here, in process; every row is checked by the tests named (`tests/test_reliability_*.py`).",
        "",
    ]
    rows = []
    names = _test_names()
    for ocase in OTHER_CASES:
        assert set(ocase.tests) <= names, sorted(set(ocase.tests) - names)
        after = ocase.after(tmp / "other" / ocase.name) if callable(ocase.after) else ocase.after
        rows.append(
            (
                f"`{ocase.name}`",
                ocase.description,
                ocase.before,
                after.replace("|", "\\|"),
                ", ".join(f"`{t}`" for t in ocase.tests),
            )
        )
    lines += _table(("case", "input", "before (738376d)", "after", "tests"), rows)

    lines += [
        "### CSV defects of `python -m brakefiv identify`",
        "",
        "Command: `python -m brakefiv identify --input data.csv --output result.json`; exit status 2, "
        "one line `error: <class>: <message>` on stderr, no `result.json`.",
        "",
    ]
    rows = []
    for csv_case in CSV_CASES:
        csv = tmp / "csv" / csv_case.name / "data.csv"
        csv.parent.mkdir(parents=True)
        csv_case.write(csv)
        code, err = _identify(csv, csv.parent / "result.json")
        assert code == 2, err
        cls, msg = err.strip().removeprefix("error: ").split(": ", 1)
        rows.append((f"`{csv_case.name}`", csv_case.description, cls, normalise(msg, {str(csv): "data.csv"})))
    lines += _table(("case", "defect", "error", "message"), rows)

    lines += [
        "### CLI safety and units of `python -m brakefiv identify` (issue 30): before and after",
        "",
        "Command: `python -m brakefiv identify --input data.csv --output result.json` with the arguments "
        "shown. *Before*: the CLI of commit 738376d on the same input. *After*: the named error (exit 2, "
        "nothing written, the input unchanged) or the accepted run (exit 0) and what it says.",
        "",
    ]
    rows = []
    for cli_case in CLI_CASES:
        d = tmp / "cli" / cli_case.name
        d.mkdir(parents=True)
        code, err, _, _ = _cli(cli_case, d)
        if cli_case.error:
            assert code == 2, err
            cls, msg = err.strip().splitlines()[0].removeprefix("error: ").split(": ", 1)
            after = f"named ({cls})"
        else:
            assert code == 0, err
            msg = next(line for line in err.splitlines() if cli_case.fragment in line)
            after = "accepted"
        msg = normalise(msg, {str(d / "data.csv"): "data.csv", str(d / "out"): "out", str(d): "<dir>"})
        rows.append((f"`{cli_case.name}`", cli_case.description, cli_case.before, after, msg))
    lines += _table(("case", "input", "before (738376d)", "after", "message"), rows)

    lines += [
        "### Config defects (parse time, before any job)",
        "",
        "The workflow stops while it is parsed, with `brakefiv.errors.ConfigError` carrying this message "
        "(schema violations and the checks beyond the schema alike); `results/` is not created.",
        "",
    ]
    lines += _table(
        ("case", "tested in", "error", "message"),
        [(name, where, cls, msg.replace("|", "\\|")) for name, where, cls, msg in _config_rows(tmp)],
    )
    lines.append(END)
    return "\n".join(lines)


def test_docs_table_is_current(tmp_path: Path) -> None:
    block = generated_block(tmp_path)
    text = DOC.read_text() if DOC.exists() else ""
    if os.environ.get("BRAKEFIV_REGEN_DOCS") == "1":
        if BEGIN in text and END in text:
            head, rest = text.split(BEGIN, 1)
            text = head + block + rest.split(END, 1)[1]
        else:
            text = text.rstrip("\n") + "\n\n" + block + "\n"
        DOC.write_text(text)
    assert BEGIN in text and END in text, f"{DOC} lacks the generated block; run BRAKEFIV_REGEN_DOCS=1 pytest"
    current = BEGIN + text.split(BEGIN, 1)[1].split(END, 1)[0] + END
    assert current == block, (
        f"{DOC.relative_to(REPO)} is out of date with tests/reliability_cases.py; regenerate with "
        "BRAKEFIV_REGEN_DOCS=1 .venv/bin/pytest tests/test_reliability_inputs.py -k docs"
    )


# ---------------------------------------------------------------- atomic writes
def test_atomic_write_failing_midway_leaves_the_old_file_and_no_temporary(tmp_path: Path) -> None:
    """A writer that fails after writing part of its output (as a killed or crashing job
    would) leaves neither a file under the final name nor a temporary file."""
    from brakefiv.io import atomic_path, write_text

    target = tmp_path / "out" / "result.json"
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text('{"half": ')
        assert tmp.name.startswith(".result.") and ".tmp" in tmp.name and tmp.parent == target.parent
        raise RuntimeError("crash while writing")
    assert not target.exists() and _tmp_files(tmp_path) == []
    write_text(target, "old\n")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("new, incomplete")
        raise RuntimeError("crash while writing")
    assert target.read_text() == "old\n" and _tmp_files(tmp_path) == []


# ---------------------------------------------------------------- known gaps (strict xfail: fix -> update)
def _dry_run_with(tmp_path: Path, runs: list) -> tuple[int, str]:
    """``snakemake -n`` (rule all) of the test config plus a files campaign ``lab``, once
    ``lab``'s index (its rig_index checkpoint) is built: the plan holds every job of ``lab``."""
    for i, ds in enumerate(runs, 1):
        rf.write_rig(ds, tmp_path / "lab" / f"run{i}.nc")
    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"]["lab"] = {"source": "files", "path": str(tmp_path / "lab")}
    path = tmp_path / "lab.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    run_snakemake(tmp_path / "wd", _index("lab"), config=path, cores=1)
    proc = run_snakemake(tmp_path / "wd", "-n", "--quiet", "rules", config=path, check=False)
    out = proc.stdout + proc.stderr
    assert "condition_lab_" in out and "diagnose" in out, out[-3000:]
    return proc.returncode, out


@pytest.mark.workflow
def test_drag_only_files_campaign_does_not_block_the_default_build(tmp_path: Path) -> None:
    code, out = _dry_run_with(tmp_path, [valid_run(1), valid_run(2)])
    assert code == 0, out[-3000:]


@pytest.mark.workflow
def test_tiny_attribute_values_give_buildable_paths(tmp_path: Path) -> None:
    runs = []
    for r in (1, 2):
        ds = valid_run(r)
        ds.attrs["ambient_temperature"] = 1e-7
        runs.append(ds)
    code, out = _dry_run_with(tmp_path, runs)
    assert code == 0, out[-3000:]
    index = json_load(tmp_path / "wd" / _index("lab"))
    assert [c["ambient_temperature"] for c in index["conditions"]] == [0.0]
