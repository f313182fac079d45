"""Paper B disc model (eqs 1-5), pad model (eqs 6-20), matching and tables."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brakefiv.errors import InputDataError
from brakefiv.paperb import audit, disc, matching, pad, tables

RES = Path(__file__).resolve().parents[1] / "resources"


@pytest.fixture(scope="module")
def inputs():
    ema = tables.load_ema(RES / "paperB_table1.csv")
    modes = tables.load_modes(RES / "paperB_table3.csv")
    k = disc.wave_table(modes["mode"].to_numpy(), 0.237)["wavenumber_rad_m"].to_numpy()
    return ema, modes, k


# ---------------------------------------------------------------- tables
def test_table3_reproduced_by_hand_computation(inputs):
    _, modes, _ = inputs
    t3 = disc.table3_check(modes, 0.237, 3.142)
    assert t3["wavenumber_match_hand"].all()
    assert t3["wavelength_match_truncated"].all()
    assert t3["waves_match"].all()
    # exact pi differs from the print by at most one unit of the last printed digit
    assert np.abs(t3["wavenumber_rounded"] - t3["wavenumber_printed"]).max() <= 0.0100001
    assert not t3["wavenumber_match_rounded"].all()


def test_table_loader_names_file_and_column(tmp_path):
    bad = tmp_path / "t6.csv"
    bad.write_text("key,value\nx_a,0.023\n")
    with pytest.raises(tables.PaperBTableError, match=r"t6\.csv.*lacks"):
        tables.load_pad(bad)
    bad.write_text("n,frequency_hz,amplitude_m\n1,abc,1e-5\n")
    with pytest.raises(InputDataError, match="frequency_hz"):
        tables.load_ema(bad)


# ---------------------------------------------------------------- disc
def test_disc_lines_where_the_mathematics_puts_them(inputs):
    ema, _, k = inputs
    f, a = ema["frequency_hz"].to_numpy(), ema["amplitude_m"].to_numpy()
    fs, dur, om1 = 8192.0, 4.0, 104.72
    t = np.arange(int(fs * dur)) / fs
    w = disc.disc_response(0.01, t, a, k, f, om1)
    freq, amp = disc.amplitude_spectrum(w, fs)
    pk = disc.spectral_peaks(freq, amp, 0.05, 1000.0)
    lines = disc.analytic_lines(f, a, om1)
    assert len(pk) == 16
    np.testing.assert_allclose(np.sort(pk["frequency_hz"]), np.sort(lines["frequency_hz"]), atol=0.05)
    fr = om1 / (2 * np.pi)
    for fn in f:  # no line at the EMA frequency itself
        assert np.abs(pk["frequency_hz"] - fn).min() > 0.9 * fr
    order = np.argsort(pk["frequency_hz"].to_numpy())
    np.testing.assert_allclose(
        pk["amplitude"].to_numpy()[order], lines.sort_values("frequency_hz")["amplitude_m"], rtol=0.02
    )


def test_disc_velocity_is_time_derivative(inputs):
    ema, _, k = inputs
    f, a = ema["frequency_hz"].to_numpy(), ema["amplitude_m"].to_numpy()
    t = np.linspace(0, 0.01, 201)
    h = 1e-8
    x = np.array([0.0, 0.03])
    num = (disc.disc_response(x, t + h, a, k, f, 83.77) - disc.disc_response(x, t - h, a, k, f, 83.77)) / (
        2 * h
    )
    np.testing.assert_allclose(disc.disc_velocity(x, t, a, k, f, 83.77), num, rtol=1e-5, atol=1e-9)


# ---------------------------------------------------------------- pad
def _model(**kw) -> pad.PadModel:
    base = dict(
        length=0.068,
        rho_a=2.378,
        ei=49.8,
        k_p=9e8,
        c_d=2e4,
        k_g=1e3,
        c_ds=0.5,
        mu=0.35,
        x_a=0.023,
        x_b=0.053,
        piston_force=0.0,
        points=tuple(np.linspace(0, 0.068, 18)),
    )
    base.update(kw)
    return pad.PadModel(**base)


def test_time_simulation_equals_greens_function_solution():
    """Closed loop in time (Fig. 7) converges to the closed-form Green's-function fixed point."""
    m = _model()
    u = m.u
    big_w, k, amp = 2 * np.pi * 300.0, 50.0, 1e-5
    c = 0.5j * amp * np.exp(-1j * k * u)
    xo = np.array([0.0, 0.03, 0.068])
    h = pad.line_response_full(m, big_w, c, -(k**2) * c, xo)
    system = pad.modal_system(m, 24)
    fs = 65536.0
    t = np.arange(0, 0.05, 1 / fs)
    e = np.exp(1j * big_w * t)
    wd, wdt = np.real(c[:, None] * e), np.real(1j * big_w * c[:, None] * e)
    y = pad.simulate(m, system, t, wd, wdt, -(k**2) * wd, -(k**2) * wdt, xo)
    ref = np.real(h[:, None] * e)
    tail = t > 0.035
    assert np.abs(y[:, tail] - ref[:, tail]).max() < 2e-4 * np.abs(ref).max()


def test_friction_operator_and_conservative_limit():
    m = _model(mu=0.0, c_d=0.0, c_ds=0.0)
    np.testing.assert_array_equal(pad.friction_operator(m), np.eye(18))
    ev = pad.closed_loop_eigenvalues(pad.modal_system(m, 6))
    assert np.abs(ev.real).max() < 1e-6 * np.abs(ev.imag).max()  # no friction, no damping: undamped
    m = _model()
    r = pad.friction_operator(m)
    assert np.allclose(np.tril(r, -1), 0.0)  # friction at u_j integrates the loads on [u_j, L]
    np.testing.assert_allclose(np.triu(r, 1)[0, 1:], -m.mu / m.length * m.weights[1:])


def test_printed_table6_loop_is_unstable_and_variant_is_stable():
    t6 = tables.load_pad(RES / "paperB_table6.csv")
    u = tables.load_points(RES / "paperB_table5.csv")
    printed = audit.build_model(t6, u, {"cross_section": "table6"}, 0.0, 0.0)
    cons = audit.build_model(
        t6,
        u,
        {
            "cross_section": "rectangle",
            "width": 0.05,
            "thickness": 0.017,
            "foundation": "per_area",
            "damping": "total",
        },
        0.0,
        0.0,
    )
    ev_p = pad.closed_loop_eigenvalues(pad.modal_system(printed, 4))
    ev_c = pad.closed_loop_eigenvalues(pad.modal_system(cons, 4))
    assert ev_p.real.max() > 0  # friction-coupled heave/pitch flutter
    assert ev_c.real.max() < 0
    # the flutter pair sits near the foundation heave sqrt(k_p / rho A)
    f_flutter = abs(ev_p[np.argmax(ev_p.real)].imag) / (2 * np.pi)
    assert 800 < f_flutter < 1200


def test_pad_model_rejects_bad_parameters():
    with pytest.raises(pad.PadModelError, match="k_p"):
        _model(k_p=-1.0)
    with pytest.raises(pad.PadModelError, match="points"):
        _model(points=(0.0, 0.1))


def test_audit_of_printed_table6():
    t6 = tables.load_pad(RES / "paperB_table6.csv")
    u = tables.load_points(RES / "paperB_table5.csv")
    m = audit.build_model(t6, u, {"cross_section": "table6"}, 0.0, 0.0)
    a = audit.audit("printed", m, t6, np.array([40.0, 900.0]))
    assert a["rho_A_L_kg"] == pytest.approx(2798 * 0.157 * 0.068)
    assert a["mass_ratio"] > 30  # 29.9 kg of beam for a 0.8 kg pad
    assert a["flexural_1_hz"] > 1e5  # hundreds of kHz, not 40-900 Hz
    assert not a["flexural_in_measured_range"]


# ---------------------------------------------------------------- matching
def test_nearest_peak_rule_reproduces_paper_errors():
    t7 = tables.load_dynamometer(RES / "paperB_table7.csv")
    for _, g in t7.groupby("speed"):
        _, err = matching.nearest_peak(g["experiment_hz"].to_numpy(), g["prediction_hz"].to_numpy())
        # the paper's own predictions are the nearest of its own list except where it
        # matched a farther one; its printed error column is |p - e| / e
        recomputed = np.abs(g["prediction_hz"] - g["experiment_hz"]) / g["experiment_hz"] * 100
        assert np.all(err <= recomputed + 1e-9)
    r = t7.groupby("speed").apply(
        lambda g: (np.abs(g["prediction_hz"] - g["experiment_hz"]) / g["experiment_hz"] * 100).mean(),
        include_groups=False,
    )
    printed = t7.groupby("speed")["average_percent_printed"].first()
    assert abs(r["R1"] - printed["R1"]) < 0.01 and abs(r["R2"] - printed["R2"]) < 0.01
    assert abs(r["R4"] - printed["R4"]) < 0.01
    assert r["R3"] - printed["R3"] > 0.1  # printed R3 average 5.310 != mean of its rows 5.44


def test_comb_and_random_baselines():
    e = np.array([100.0, 200.0, 300.0])
    harm, mean_off, worst = matching.comb_baseline(e, 100.0, (0.0, 1000.0), 8)
    assert harm == 0.0 and worst >= mean_off > 0
    d1 = matching.random_baseline(e, 10, (0.0, 1000.0), 500, np.random.default_rng(1))
    d2 = matching.random_baseline(e, 10, (0.0, 1000.0), 500, np.random.default_rng(1))
    np.testing.assert_array_equal(d1, d2)
    assert d1.shape == (500,) and np.all(d1 >= 0)
    # batch equals the single evaluation
    lines = np.random.default_rng(2).uniform(0, 1000, (3, 10))
    single = [matching.nearest_peak(e, ln)[1].mean() for ln in lines]
    np.testing.assert_allclose(matching.mean_error_batch(e, lines), single)
    with pytest.raises(InputDataError):
        matching.nearest_peak(e, np.array([]))


def test_paper_predictions_form_a_40hz_comb():
    t7 = tables.load_dynamometer(RES / "paperB_table7.csv")
    sp = matching.paper_comb_spacing(t7)
    assert 38 < sp < 42


def test_paper_numbers_lie_on_fft_bin_grids():
    """Finding documented in docs/greens-function.md: the paper's Table 4 values are (29 of 32)
    multiples of 2100/1024 Hz and all Table 7 predictions multiples of 1050/1024 Hz."""
    t4 = tables.load_table4(RES / "paperB_table4.csv")
    v = t4[[f"{s}_hz" for s in tables.SPEEDS]].to_numpy().ravel() / (2100 / 1024)
    assert (np.abs(v - np.round(v)) < 0.02).sum() == 29
    t7 = tables.load_dynamometer(RES / "paperB_table7.csv")
    b = t7["prediction_hz"].to_numpy() / (1050 / 1024)
    assert np.abs(b - np.round(b)).max() < 0.01
