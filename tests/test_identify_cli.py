"""``python -m brakefiv identify``: results, units, the verdict line, and the CLI's safety.

Every CSV here is written by the test from ``tests/identify_generators.py`` (known answers,
kept apart from the file).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import identify_generators as gen
import numpy as np
import pytest

from brakefiv.__main__ import main as dispatch
from brakefiv.errors import ConfigError, InputDataError, OutputError
from brakefiv.identify.cli import EXIT_POOR_FIT, parse_bounds, parse_units, read_table
from brakefiv.identify.cli import main as identify_main

FAST = ["--population", "20", "--generations", "30", "--folds", "3", "--blocks", "9", "--quiet"]


def _csv(tmp_path, curve="coulomb_viscous", profile="positioning", n=400, name="d.csv", **kw):
    units = {k: kw.pop(k) for k in ("v_unit", "y_unit", "units_row") if k in kw}
    rec = gen.make_record(curve, profile, n=n, **kw)
    return gen.write_csv(rec, tmp_path / name, **units), rec


def _run(args, capsys):
    code = identify_main([*args, *FAST])
    cap = capsys.readouterr()
    return code, (json.loads(cap.out) if cap.out.strip() else None), cap.err


# ------------------------------------------------------------------ results and the verdict line
def test_compare_selects_coulomb_viscous_and_states_units_and_verdict(tmp_path, capsys):
    p, rec = _csv(tmp_path, r2=0.99, phi=0.6, seed=1, n=600)
    out = tmp_path / "r.json"
    code, _, err = _run(["--input", str(p), "--compare", "--output", str(out)], capsys)
    assert code == 0, err
    res = json.loads(out.read_text())
    pref = res["preferred"]
    assert pref["form"] == "coulomb_viscous" and pref["units"] == {"F_c": "N", "F_v": "N s m-1"}
    for k in ("F_c", "F_v"):
        iv = pref["intervals_95"][k]
        assert iv["low"] <= rec.curve.params[k] <= iv["high"]
    line = res["verdict"]["line"]
    assert line.startswith("coulomb_viscous: F_c = ") and " N s m-1" in line
    assert "hump absent; viscous present; adequate (lack of fit p = " in line and "R2 = " in line
    assert f"verdict: {line}" in err
    assert pref["friction"]["model"] == "coulomb_viscous" and pref["friction"]["quantity"] == "force"
    cands = res["selection"]["candidates"]
    assert cands["armstrong"].get("superseded_by") == "coulomb_viscous"  # F_s -> F_c: no hump (a finding)
    assert {"aic", "bic", "heldout"} <= set(cands["coulomb_viscous"])


def test_model_at_its_sign_limit_is_a_finding_not_a_failure(tmp_path, capsys):
    """eq. (1) + viscous on a record with a sharp (sign) Coulomb jump: beta runs to its limit, which is
    the finding 'the sign function', the law reduces to Armstrong-Helouvry's map, and it passes."""
    p, rec = _csv(tmp_path, "exp_stribeck", "sweep", n=700, r2=0.999, seed=2)
    code, res, err = _run(["--input", str(p), "--model", "stribeck_viscous"], capsys)
    assert code == 0, err
    assert res["preferred"]["form"] == "armstrong[delta=1]"
    assert any(
        "beta -> infinity" in f and "reduces to armstrong[delta=1]" in f for f in res["verdict"]["findings"]
    )
    assert res["verdict"]["reasons"] == []
    assert res["preferred"]["params"]["F_s"] == pytest.approx(32.0, rel=0.03)


def test_wrong_model_exits_3_with_the_lack_of_fit_named(tmp_path, capsys):
    p, _ = _csv(tmp_path, "exp_stribeck", "sweep", n=500, r2=0.999, seed=3)
    code, res, err = _run(["--input", str(p), "--model", "coulomb_viscous"], capsys)
    assert code == EXIT_POOR_FIT
    assert "preferred" not in res and not res["verdict"]["passed"]
    assert "lack of fit" in " ".join(res["verdict"]["reasons"])
    assert "exit status 3" in err
    code, _, _ = _run(["--input", str(p), "--model", "coulomb_viscous", "--allow-poor-fit"], capsys)
    assert code == 0


def test_r2_decides_nothing_a_noisy_record_of_the_right_law_passes(tmp_path, capsys):
    """The issue's robot joint: R2 = 50 % of pure sensor noise on the right law is no misfit."""
    p, rec = _csv(tmp_path, "coulomb_viscous", "setpoints", n=800, r2=0.5, phi=0.3, seed=4)
    code, res, err = _run(["--input", str(p), "--model", "coulomb_viscous"], capsys)
    assert code == 0, err
    assert res["preferred"]["fit"]["r2_pct"] < 60 and res["preferred"]["form"] == "coulomb_viscous"


# ------------------------------------------------------------------ units
def test_rotary_data_in_deg_per_s_and_torque(tmp_path, capsys):
    cur = gen.CURVES["coulomb_viscous"]
    rec = gen.make_record(cur, "setpoints", n=500, r2=0.95, seed=5, rotary=True, v_max=1.5)
    p = gen.write_csv(rec, tmp_path / "r.csv", v_unit="deg/s")
    t = read_table(p)
    assert t["quantity"] == "friction_torque" and t["velocity_kind"] == "rotary"
    np.testing.assert_allclose(t["velocity"], rec.v, rtol=1e-8)  # converted to rad/s
    code, res, err = _run(["--input", str(p), "--model", "coulomb_viscous"], capsys)
    assert code == 0, err
    assert res["preferred"]["units"] == {"F_c": "N m", "F_v": "N m s rad-1"}
    assert res["input"]["units"] == {"velocity": "rad s-1", "friction": "N m"}
    assert res["preferred"]["params"]["F_v"] == pytest.approx(150.0, rel=0.05)
    # no units row: --units states them (and must agree with a file that states them)
    q = gen.write_csv(rec, tmp_path / "q.csv", v_unit="rad/s", units_row=False)
    code, res2, err = _run(["--input", str(q), "--model", "coulomb_viscous", "--units", "rad/s,N m"], capsys)
    assert code == 0, err
    assert res2["preferred"]["params"]["F_v"] == pytest.approx(res["preferred"]["params"]["F_v"], rel=1e-6)
    with pytest.raises(InputDataError, match=r"--units says 'm/s', the file states 'deg/s'"):
        identify_main(["--input", str(p), "--units", "m/s", *FAST])
    assert parse_units("km/h,kN") == {"velocity": "km/h", "y": "kN"}
    with pytest.raises(ConfigError, match="not a velocity unit"):
        parse_units("N m")


def test_kmh_without_a_unit_is_a_named_error_and_units_state_it(tmp_path, capsys):
    """Issue 30: km/h accepted as m/s (alpha 0.300 for 1.080). Without a stated unit a velocity range of
    km/h is refused; --units km/h converts."""
    cur = gen.CURVES["eq1"]
    rec = gen.make_record(cur, "stop", n=300, r2=0.99, seed=6)
    p = gen.write_csv(rec, tmp_path / "k.csv", v_unit="km/h", units_row=False)
    code = dispatch(["identify", "--input", str(p), *FAST])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("error: InputDataError: ")
    assert "states no unit and reaches 21.6" in err and "--units km/h or --units m/s" in err
    code, res, err = _run(["--input", str(p), "--units", "km/h", "--model", "stribeck"], capsys)
    assert code == 0, err
    assert res["preferred"]["params"]["alpha"] == pytest.approx(1.1, rel=0.1)


# ------------------------------------------------------------------ issue 30: safety of the CLI
def test_output_equal_to_the_input_or_a_directory_is_refused_before_any_work(tmp_path, capsys):
    p, _ = _csv(tmp_path)
    before = p.read_bytes()
    for out in (str(p), str(tmp_path / "." / "d.csv")):
        assert dispatch(["identify", "--input", str(p), "--output", out]) == 2
        err = capsys.readouterr().err
        assert "error: ConfigError: --output" in err and "is the input file" in err
    assert p.read_bytes() == before
    assert dispatch(["identify", "--input", str(p), "--output", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err
    assert dispatch(["identify", "--input", str(p), "--plot", str(p)]) == 2
    assert "is the input file" in capsys.readouterr().err
    blocker = tmp_path / "afile"
    blocker.write_text("x")
    assert dispatch(["identify", "--input", str(p), "--plot", str(blocker / "fit.png")]) == 2
    assert "is not a directory" in capsys.readouterr().err
    assert p.read_bytes() == before


def test_a_plot_that_cannot_be_written_is_a_named_error_after_the_json(tmp_path, capsys, monkeypatch):
    p, _ = _csv(tmp_path)
    out = tmp_path / "r.json"

    def broken(*a, **k):
        raise OSError(28, "No space left on device")

    import brakefiv.identify.plot as plot

    monkeypatch.setattr(plot, "plot_fit", broken)
    code = dispatch(["identify", "--input", str(p), "--model", "coulomb_viscous", "--output", str(out),
                     "--plot", str(tmp_path / "fit.png"), *FAST])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and "error: OutputError: --plot" in err and "No space left on device" in err
    assert f"the JSON result is in {out}" in err
    assert json.loads(out.read_text())["preferred"]["form"] == "coulomb_viscous"
    monkeypatch.undo()
    png = tmp_path / "ok.png"
    assert (
        dispatch(["identify", "--input", str(p), "--model", "coulomb_viscous", "--plot", str(png), *FAST])
        == 0
    )
    capsys.readouterr()
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert OutputError.__mro__[1].__name__ == "BrakefivError"


@pytest.mark.parametrize("column", ["velocity", "mu"])
def test_values_times_1e300_are_a_named_error(tmp_path, capsys, column):
    rec = gen.make_record("eq1", "stop", n=60, r2=0.99, seed=7)
    if column == "velocity":
        rec.v = rec.v * 1e300
    else:
        rec.y = rec.y * 1e300
    p = gen.write_csv(rec, tmp_path / "big.csv")
    assert dispatch(["identify", "--input", str(p), *FAST]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: InputDataError: {p}: line 3, column '{column}': value ")
    assert "beyond any physical magnitude" in err and "Traceback" not in err


def test_negative_mu_names_the_sign_convention(tmp_path, capsys):
    rec = gen.make_record("eq1", "stop", n=80, r2=0.99, seed=8)
    rec.y = -rec.y
    p = gen.write_csv(rec, tmp_path / "neg.csv")
    assert dispatch(["identify", "--input", str(p), *FAST]) == 2
    err = capsys.readouterr().err
    assert "column 'mu': the friction opposes the velocity's sign in 100 % of the rows" in err
    assert "multiply it by -1" in err


def test_quoted_header_is_read(tmp_path):
    p = tmp_path / "q.csv"
    p.write_text('"velocity","mu"\n"m/s",""\n0.1,0.41\n0.2,"0.42"\n')
    t = read_table(p)
    assert t["columns"] == ["velocity", "mu"] and t["y"].tolist() == [0.41, 0.42]


def test_every_row_repeated_is_read_once_and_intervals_do_not_shrink(tmp_path, capsys):
    """Issue 30: every row repeated 5 x gave standard errors 2.2 x too small."""
    rec = gen.make_record("coulomb_viscous", "positioning", n=300, r2=0.99, seed=9)
    p = gen.write_csv(rec, tmp_path / "once.csv")
    lines = p.read_text().splitlines()
    rep = tmp_path / "five.csv"
    rep.write_text("\n".join(lines[:2] + [row for row in lines[2:] for _ in range(5)]) + "\n")
    args = ["--model", "coulomb_viscous"]
    _, once, _ = _run(["--input", str(p), *args], capsys)
    code, five, err = _run(["--input", str(rep), *args], capsys)
    assert code == 0 and "every row appears 5 times" in err
    assert five["input"]["n_used"] == 300 and five["input"]["repeated_rows"]["every_row_times"] == 5
    assert five["preferred"]["intervals_95"] == once["preferred"]["intervals_95"]
    # kept, the copies are no independent measurements: their agreement looks like a noise level
    # below the residual, and the lack-of-fit test refuses the fit instead of narrowing its intervals
    code, kept, _ = _run(["--input", str(rep), *args, "--keep-duplicates"], capsys)
    assert code == EXIT_POOR_FIT and "lack of fit" in " ".join(kept["verdict"]["reasons"])


# ------------------------------------------------------------------ arguments and entry points
def test_bounds_option_and_bad_arguments(tmp_path, capsys):
    assert parse_bounds(["mu_k=0.1:0.2", "mu_s=1:2"]) == {"mu_k": (0.1, 0.2), "mu_s": (1.0, 2.0)}
    with pytest.raises(ConfigError, match="NAME=LOW:HIGH"):
        parse_bounds(["beta:1:50"])
    p, _ = _csv(tmp_path)
    with pytest.raises(ConfigError, match="unknown parameter 'gamma'"):
        identify_main(["--input", str(p), "--bounds", "gamma=0:1", *FAST])
    # a bound the user sets below the truth binds: the fit fails and says so
    code, res, _ = _run(["--input", str(p), "--model", "coulomb_viscous", "--bounds", "F_v=0:50"], capsys)
    assert code == EXIT_POOR_FIT and "(--bounds)" in " ".join(res["verdict"]["reasons"])
    for args, match in (
        (["--alpha", "0.7"], "--alpha must be in (0, 0.5)"),
        (["--seed", "-5"], "--seed must be >= 0"),
        (["--sep", "x"], "--sep must be one of"),
    ):
        assert dispatch(["identify", "--input", str(p), *args]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: ConfigError: ") and match in err


def test_python_dash_m_entry_point(tmp_path):
    p, _ = _csv(tmp_path, n=200)
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "brakefiv",
            "identify",
            "--input",
            str(p),
            "--model",
            "coulomb_viscous",
            *FAST,
        ],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["preferred"]["model"] == "coulomb_viscous"
