"""Tests of ``python -m brakefiv identify``: results, options and named input errors."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from brakefiv.__main__ import main as dispatch
from brakefiv.errors import ConfigError, InputDataError
from brakefiv.identify.cli import main as identify_main
from brakefiv.identify.cli import parse_bounds, read_table
from brakefiv.identify.models import MODELS, stribeck

TRUE = [0.40, 0.90, 1.1, 15.0]
FAST = ["--population", "40", "--generations", "150", "--bootstrap", "10"]


def write_csv(path, header, rows):
    path.write_text(",".join(header) + "\n" + "".join(",".join(str(x) for x in r) + "\n" for r in rows))
    return path


@pytest.fixture
def mu_csv(tmp_path):
    rng = np.random.default_rng(0)
    v = np.tile(np.geomspace(0.01, 6.5, 25), 6)
    run = np.repeat(np.arange(1, 7), 25)
    mu = stribeck(TRUE, v) + rng.normal(0, 0.01, v.size)
    return write_csv(tmp_path / "mu.csv", ["velocity", "mu", "run"], zip(v, mu, run, strict=True))


def test_cli_writes_parameters_uncertainty_and_fit_measures(mu_csv, tmp_path, capsys):
    out = tmp_path / "res.json"
    assert identify_main(["--input", str(mu_csv), "--output", str(out), "--seed", "3", *FAST]) == 0
    res = json.loads(out.read_text())
    p = res["refined"]["params"]
    assert p["mu_k"] == pytest.approx(0.40, abs=0.01)
    assert p["mu_s"] == pytest.approx(0.90, rel=0.05)
    assert set(res["refined"]["se"]) == {"mu_k", "mu_s", "alpha", "beta"}
    assert {"e_pct", "r2_pct", "ssr"} <= set(res["refined_fit"])
    assert res["bootstrap"]["unit"] == "run"
    assert res["profile"]["mu_k"]["low"] < p["mu_k"] < res["profile"]["mu_k"]["high"]
    # same seed, same result; stdout when no --output
    assert identify_main(["--input", str(mu_csv), "--seed", "3", *FAST]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["refined"]["params"] == res["refined"]["params"]


def test_cli_compare_and_model_choice(mu_csv, capsys):
    args = ["--input", str(mu_csv), "--model", "stribeck_viscous", "--compare", *FAST, "--folds", "3"]
    assert identify_main(args) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["model"] == "stribeck_viscous"
    assert "c_v" in res["refined"]["params"]
    assert res["comparison"]["preferred"] == "stribeck"  # no viscous term in the data
    assert set(res["comparison"]["heldout_rmse"]) == set(MODELS)  # every law of the registry
    assert res["comparison"]["unit"] == "run" and res["preferred"]["model"] == "stribeck"


def test_cli_friction_force_with_and_without_normal_force(tmp_path, capsys):
    v = np.tile(np.geomspace(0.01, 6.5, 25), 4)
    fn = np.full(v.size, 500.0)
    ff = stribeck(TRUE, v) * fn
    p = write_csv(
        tmp_path / "f.csv", ["velocity", "friction_force", "normal_force"], zip(v, ff, fn, strict=True)
    )
    assert identify_main(["--input", str(p), *FAST, "--bootstrap", "0"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["input"]["quantity"] == "mu"
    assert res["refined"]["params"]["mu_k"] == pytest.approx(0.40, abs=1e-3)
    p2 = write_csv(tmp_path / "f2.csv", ["velocity", "friction_force"], zip(v, ff, strict=True))
    assert identify_main(["--input", str(p2), *FAST, "--bootstrap", "0"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["input"]["quantity"] == "friction_force" and res["input"]["level_units"] == "N"
    assert res["refined"]["params"]["mu_k"] == pytest.approx(200.0, rel=0.01)  # 0.4 x 500 N
    assert res["bounds"]["mu_s"][1] == pytest.approx(4.0 * ff.max())  # box from the data's scale
    assert res["units"]["mu_k"] == "N"


def test_cli_bounds_option(mu_csv, capsys):
    assert identify_main(["--input", str(mu_csv), "--bounds", "beta=1:50,alpha=0.5:3", *FAST]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["bounds"]["beta"] == [1.0, 50.0] and res["bounds"]["alpha"] == [0.5, 3.0]
    assert parse_bounds(["mu_k=0.1:0.2", "mu_s=1:2"]) == {"mu_k": (0.1, 0.2), "mu_s": (1.0, 2.0)}
    with pytest.raises(ConfigError, match="NAME=LOW:HIGH"):
        parse_bounds(["beta:1:50"])
    with pytest.raises(ConfigError, match="unknown parameter 'gamma'"):
        identify_main(["--input", str(mu_csv), "--bounds", "gamma=0:1", *FAST])


@pytest.mark.parametrize(
    ("header", "rows", "match"),
    [
        (["speed", "mu"], [[1, 0.5]] * 5, r"missing column 'velocity'"),
        (["velocity", "torque"], [[1, 0.5]] * 5, r"missing column 'mu' or 'friction_force'"),
        (
            ["velocity", "mu"],
            [[1, 0.5], [2, "nan"], [3, 0.4], [4, 0.4], [5, 0.4]],
            r"line 3, column 'mu': NaN",
        ),
        (
            ["velocity", "mu"],
            [[1, 0.5], [2, 0.5], ["fast", 0.4], [4, 0.4], [5, 0.4]],
            r"line 4, column 'velocity': non-numeric value 'fast'",
        ),
        (
            ["velocity", "mu"],
            [[1, 0.5], [2, ""], [3, 0.4], [4, 0.4], [5, 0.4]],
            r"line 3, column 'mu': missing value",
        ),
        (["velocity", "mu"], [[1, 0.5], [2, 0.5], [3, 0.4]], r"3 data rows are fewer than the 4 parameters"),
        (
            ["velocity", "friction_force", "normal_force"],
            [[1, 200, 500], [2, 200, 0]] + [[3, 1, 1]] * 4,
            r"line 3, column 'normal_force': not positive",
        ),
        (["velocity", "mu"], [[1, 0.5, 7]] + [[2, 0.5]] * 4, r"line 2 has 3 fields"),
    ],
)
def test_cli_bad_input_named_errors(tmp_path, header, rows, match):
    p = write_csv(tmp_path / "bad.csv", header, rows)
    with pytest.raises(InputDataError, match=match) as exc:
        identify_main(["--input", str(p), *FAST])
    assert str(p) in str(exc.value)


def test_cli_missing_file_named_error(tmp_path):
    with pytest.raises(InputDataError, match="cannot read input file"):
        read_table(tmp_path / "nope.csv")


def test_dispatcher_exit_codes_and_message(tmp_path, capsys):
    p = write_csv(tmp_path / "bad.csv", ["velocity", "mu"], [[1, "x"]] * 5)
    assert dispatch(["identify", "--input", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: InputDataError:") and "column 'mu'" in err
    assert dispatch(["nosuch"]) == 2
    assert dispatch(["--help"]) == 0
    assert "identify" in capsys.readouterr().out


def test_python_dash_m_entry_point(mu_csv):
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "brakefiv",
            "identify",
            "--input",
            str(mu_csv),
            "--generations",
            "20",
            "--population",
            "20",
            "--bootstrap",
            "0",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["model"] == "stribeck"
