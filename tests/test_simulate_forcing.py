"""Clamp-force forcing (paper B's travelling-wave disc as the normal-force forcing of paper A's model)."""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from brakefiv.errors import ConfigError
from brakefiv.laws import Friction
from brakefiv.paperb.disc import disc_response
from brakefiv.simulate import forcing, runs
from brakefiv.simulate import kernel as K
from brakefiv.simulate.model import ForcingError, rhs_reference, rig_model, runout_wave, train_model

# explicit parameters (the values of config/config.yaml simulate.train / simulate.rig), so that
# the golden digests below do not depend on a config file
TRAIN = {
    "rolling_radius": 0.46,
    "axle_load": 14000.0,
    "discs": 3,
    "disc_inertia": 7.5,
    "wheelset_inertia": 100.0,
    "pad_mass": 12.0,
    "pad_stiffness": 1.0e7,
    "pad_damping": 440.0,
    "torsional_stiffness": 2.0e6,
    "torsional_damping": 240.0,
    "friction_radius": 0.245,
    "clamp_force": 12000.0,
    "adhesion": {"mu_m": 0.25, "s_m": 0.02, "k_mu": -0.1, "branch": "adhesion"},
}
RIG = {
    "pad_mass": 0.5,
    "pad_stiffness": 1.78e7,
    "pad_damping": 300.0,
    "disc_inertia": 0.3,
    "flywheel_inertia": 25.0,
    "shaft_stiffness": 5.0e4,
    "shaft_damping": 5.0,
}
ATTRS = {"friction_radius": 0.13, "wheel_radius": 0.46, "pads": 2, "nominal_normal_force": 500.0}
FALLING = Friction.of("stribeck", {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0, "beta": 15.0})
IDENT = {"mu_s": 0.893, "mu_k": 0.405, "alpha": 1.05, "beta": 16.0}  # identified 20 degC law (docs)
NUM = runs.Numerics(1e-6, 1e-6, 1e-4, 1e-4)

# sha256 of (t, y, dydt) of the unforced kernel, produced by the kernel of commit 86dda04 (before
# the forcing slots existed) on this machine's locked environment (numba 0.68, numpy 2.4)
GOLDEN = {
    "train8": "7937b4886c1e72b95acbedb0c459c495706e8fd2d0a77d8df08efbbdce7147b3",
    "rig30": "774f537cee344b59c11ef121edb64b23faaf9097a9600f4d5a1d6568ede4cf56",
    "rig3": "aa2a01796df60c78d0f42ed7c893a43d72c2ae2af80e3305d8f915a01e8503e6",
    "stop": "209130e19b8f08cc69ba1602ce8c4d426bd7355df29a40d686ee750ae858fc8b",
}


def _digest(t, y, f):
    b = b"".join(np.ascontiguousarray(a).tobytes() for a in (t, y, f))
    return hashlib.sha256(b).hexdigest()


@pytest.fixture(scope="module")
def rig():
    return rig_model(RIG, ATTRS)


@pytest.fixture(scope="module")
def train():
    return train_model(TRAIN)


def _frot(speed_kmh):
    return speed_kmh / 3.6 / ATTRS["wheel_radius"] / (2 * math.pi)


def _cpu_model() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "?"


#: numba compiles for the host CPU, so the golden digests hold for the machine type they were
#: recorded on (with the locked numba/numpy); elsewhere the A = 0 path is still tied to the
#: reference right-hand side and to the forcing-free arithmetic by the tests below
GOLDEN_CPU = "AMD EPYC"


# ------------------------------------------------------------------ A = 0: unchanged kernel
@pytest.mark.skipif(_cpu_model() != GOLDEN_CPU, reason=f"golden digests recorded on {GOLDEN_CPU}")
def test_unforced_kernel_bit_identical_to_before(rig, train):
    atol = NUM.atol_vector()
    for name, model, speed in (("train8", train, 8.0), ("rig30", rig, 30.0), ("rig3", rig, 3.0)):
        y0 = model.equilibrium(speed, FALLING)
        y0[1] += 1e-3
        t, y, f, *_ = K.integrate(y0, model.to_array(FALLING), 0.3, 1e-4, 1e-6, atol, 1e-4)
        assert _digest(t, y, f) == GOLDEN[name], name
    mu0 = float(FALLING.mu(20 / 3.6 / 0.46 * 0.13))
    jt = rig.disc_inertia + rig.wheel_inertia
    torque = 2 * 500 * 0.13 * mu0
    y0 = np.array(
        [
            500 * mu0 / rig.pad_stiffness,
            1e-3,
            -torque * rig.wheel_inertia / jt / rig.torsional_stiffness,
            0.0,
            0.0,
            20 / 3.6 / 0.46,
        ]
    )
    p = rig.to_array(FALLING, deceleration=True, omega_end=5 / 3.6 / 0.46)
    t, y, f, *_ = K.integrate(y0, p, 2.0, 2e-4, 1e-6, atol, 1e-4)
    assert _digest(t, y, f) == GOLDEN["stop"]


def test_zero_amplitude_ignores_order_and_phase(rig, train):
    """A = 0 is off whatever n and phi hold: the arithmetic is the unforced one, bit for bit."""
    rng = np.random.default_rng(3)
    o1, o2 = np.empty(K.NSTATE), np.empty(K.NSTATE)
    for model in (rig, train):
        p0 = model.to_array(FALLING)
        p1 = p0.copy()
        p1[K.P_RO_ORDER], p1[K.P_RO_PHASE] = 7.0, 1.3
        for _ in range(50):
            y = model.equilibrium(rng.uniform(2, 70), FALLING)
            y[:5] += rng.normal(0, 1, 5) * np.array([1e-4, 1.0, 1e-4, 2.0, 0.5])
            tt = rng.uniform(0, 5)
            K.rhs(tt, y, p0, o1)
            K.rhs(tt, y, p1, o2)
            assert o1.tobytes() == o2.tobytes()
        assert model.with_runout(3, 0.0, 1.0).to_array(FALLING).tobytes() == p0.tobytes()


# ------------------------------------------------------------------ forcing on: kernel = reference
@pytest.mark.parametrize("which", ["rig", "train"])
def test_compiled_rhs_equals_reference_with_forcing(which, rig, train):
    base = rig if which == "rig" else train
    rng = np.random.default_rng(11)
    out = np.empty(K.NSTATE)
    for case in range(60):
        model = base.with_runout(
            int(rng.integers(1, 12)), float(rng.uniform(0.01, 0.5)), float(rng.uniform(-4, 8))
        )
        p = model.to_array(FALLING)
        y = model.equilibrium(rng.uniform(2, 70), FALLING)
        y[:5] += rng.normal(0, 1, 5) * np.array([1e-4, 1.0, 1e-4, 2.0, 0.5])
        tt = float(rng.uniform(0, 5))
        K.rhs(tt, y, p, out)
        ref = rhs_reference(tt, y, model, FALLING)
        assert np.allclose(out, ref, rtol=1e-11, atol=1e-9), case
        # the forcing really acts: the unforced reference differs in the pad equation
        unforced = rhs_reference(tt, y, base, FALLING)
        fb_mod = model.clamp_force * model.runout_amplitude
        if abs(math.cos(model.runout_order * y[5] * tt + model.runout_phase)) > 0.1 and fb_mod > 1:
            assert abs(ref[1] - unforced[1]) > 1e-6


def test_runout_wave_is_paper_b_eq5():
    t = np.linspace(0.0, 3.0, 3001)
    for n, om, a, ph in ((1, 5.0, 0.1, 0.0), (4, 40.0, 2e-5, 2.5), (9, 17.0, 0.05, -1.2)):
        w = runout_wave(t, n, om, a, ph, 0.13)
        assert np.max(np.abs(w - a * np.cos(n * om * t + ph))) < 1e-12 * max(1.0, a * 1e3)
        # eq. 5 with k = n / r, f = n f_rot, w1 = 0 at the pad position x
        k = n / 0.13
        x = ((0.5 * math.pi - ph) % (2 * math.pi)) / k
        direct = disc_response(x, t, np.array([a]), np.array([k]), np.array([n * om / (2 * math.pi)]), 0.0)
        assert np.array_equal(w, direct)


def test_forcing_rejected_in_deceleration(rig):
    forced = rig.with_runout(2, 0.05)
    with pytest.raises(ForcingError, match="constant"):
        forced.to_array(FALLING, deceleration=True)
    with pytest.raises(ForcingError, match="constant speed"):
        rhs_reference(0.0, rig.equilibrium(30.0, FALLING), forced, FALLING, deceleration=True)
    p = rig.to_array(FALLING, deceleration=True, omega_end=1.0)
    p[K.P_RO_AMP], p[K.P_RO_ORDER] = 0.05, 2.0
    y0 = rig.equilibrium(30.0, FALLING)
    with pytest.raises(ValueError, match="constant speed"):
        K.integrate(y0, p, 0.01, 1e-4, 1e-6, NUM.atol_vector(), 1e-4)


# ------------------------------------------------------------------ physics of the response
def test_quasi_static_limit_ripple_equals_amplitude(rig):
    """Forcing at 2.9 Hz, far below the torsion (65 Hz) and pad (950 Hz) modes: ripple = A."""
    a = 0.08
    r = forcing.runout_response(rig, IDENT, 30.0, 1, a, NUM, 1.2, 0.3, phase=0.7)
    assert r["frequency"] == pytest.approx(_frot(30.0), rel=1e-12)
    assert r["quasi_static_ripple"] == a
    assert r["torque_ripple"] == pytest.approx(a, rel=1e-4)
    assert abs(r["torque_phase"]) < 1e-3
    assert abs(r["shaft_torque_phase"]) < 1e-2
    assert r["power_ripple"] == pytest.approx(a, rel=1e-3)
    # shaft: 1 / (1 - (f/f0)^2) with f/f0 = 2.9/65 -> 1.002
    assert r["shaft_torque_ripple"] == pytest.approx(a, rel=5e-3)
    assert r["pad_acceleration_amplitude"] == pytest.approx(r["quasi_static_pad_acceleration"], rel=1e-3)
    assert r["mean_torque"] == pytest.approx(
        2 * 0.13 * 500 * float(Friction.of("stribeck", IDENT).mu(30 / 3.6 * 0.13 / 0.46)), rel=1e-6
    )
    assert r["linearly_stable"] and r["torque_residual"] < 1e-4


def test_line_is_at_n_times_rotation_frequency(rig):
    n, a, speed = 3, 0.1, 40.0
    r = forcing.runout_response(rig, IDENT, speed, n, a, NUM, 1.5, 0.3, series=True)
    om0 = speed / 3.6 / ATTRS["wheel_radius"]
    assert r["frequency"] == pytest.approx(n * om0 / (2 * math.pi), rel=1e-12)
    assert r["omega0"] == pytest.approx(om0, rel=1e-12)
    sel = r["t"] >= 0.3
    sel &= r["t"] < 0.3 + 4 * 2 * math.pi / om0 - 1e-9  # four whole revolutions
    ts, tq = r["t"][sel], r["torque"][sel]
    mean, right = forcing.line_fit(ts, tq, n * om0)
    assert abs(right) / mean == pytest.approx(a, rel=1e-3)
    for wrong in (n - 1, n + 1, 2 * n):
        _, amp = forcing.line_fit(ts, tq, wrong * om0)
        assert abs(amp) / mean < 2e-3 * a, wrong
    # the clamp force series is the forcing itself
    assert np.allclose(r["clamp_force"], 500 * (1 + a * np.cos(n * om0 * r["t"])), rtol=1e-14)


def _torsion_sdof(model, friction, speed, n):
    """Independent closed form: disc torsion on the shaft with the pad quasi-static (z' = 0).

    J1 W' + (c2 + n_f F_b r^2 mu') W + k2 Q = -T0 A exp(i Omega t): shaft torque ripple
    (k2 + i Omega c2) Q / (T0 A), friction torque ripple 1 + (mu'/mu0) r W / A.
    """
    om0 = speed / 3.6 / model.rolling_radius
    r, fb, nf = model.friction_radius, model.clamp_force, model.faces
    vr0 = om0 * r
    mu0, slope = float(friction.mu(vr0)), float(friction.slope(vr0))
    t0 = nf * r * fb * mu0
    w = n * om0
    c = model.torsional_damping + nf * fb * r * r * slope
    q = -t0 / (model.torsional_stiffness - model.disc_inertia * w**2 + 1j * w * c)
    shaft = -(model.torsional_stiffness + 1j * w * model.torsional_damping) * q / t0
    torque = 1 + slope / mu0 * r * (1j * w * q)
    return abs(shaft), abs(torque), w / (2 * math.pi)


@pytest.mark.parametrize("order", [80, 88])
def test_amplification_near_torsion_mode_matches_linear_model(rig, order):
    """8 km/h (falling friction, mu' = -0.14 s/m): orders 80 / 88 put n f_rot at 61.5 / 67.7 Hz,
    either side of the disc-shaft mode sqrt(k2/J1)/2pi = 65 Hz."""
    fr = Friction.of("stribeck", IDENT)
    a = 0.02
    r = forcing.runout_response(rig, IDENT, 8.0, order, a, NUM, 1.5, 0.5)
    f0 = math.sqrt(rig.torsional_stiffness / rig.disc_inertia) / (2 * math.pi)
    assert abs(r["frequency"] - f0) < 4.0
    shaft_sdof, torque_sdof, freq = _torsion_sdof(rig, fr, 8.0, order)
    assert r["frequency"] == pytest.approx(freq, rel=1e-12)
    # the linear model agrees with the closed form (the pad mode at 950 Hz is far away)
    assert r["linear_shaft_torque_ripple"] / a == pytest.approx(shaft_sdof, rel=0.02)
    assert r["linear_torque_ripple"] / a == pytest.approx(torque_sdof, rel=0.02)
    # and the nonlinear simulation agrees with the linear model (small A)
    assert r["shaft_torque_ripple"] == pytest.approx(r["linear_shaft_torque_ripple"], rel=0.01)
    assert r["torque_ripple"] == pytest.approx(r["linear_torque_ripple"], rel=0.005)
    assert r["power_ripple"] == pytest.approx(r["linear_power_ripple"], rel=0.01)
    assert r["pad_acceleration_amplitude"] == pytest.approx(r["linear_pad_acceleration_amplitude"], rel=0.01)
    # direction: resonant amplification well above the quasi-static ripple A
    assert r["shaft_torque_ripple"] > 5 * a
    assert r["torque_ripple"] > 1.03 * a
    # the shaft torque is within 90 degrees of the forcing below the mode, in anti-phase above it
    if r["frequency"] < f0:
        assert abs(r["shaft_torque_phase"]) < math.pi / 2
    else:
        assert abs(r["shaft_torque_phase"]) > math.pi / 2


def test_forced_kernel_matches_independent_solve_ivp(rig):
    """Kernel vs scipy DOP853 on the pure-Python reference (forcing via paper B's eq. 5)."""
    model = rig.with_runout(84, 0.05, 0.4)
    y0 = model.equilibrium(8.0, FALLING)
    p = model.to_array(FALLING)
    t_end = 0.08
    t, y, *_ = K.integrate(y0, p, t_end, 1e-4, 1e-10, 1e-10 * runs.ATOL_SCALE, 1e-4)
    sol = solve_ivp(
        lambda tt, yy: rhs_reference(tt, yy, model, FALLING),
        (0, t_end),
        y0,
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        t_eval=t,
    )
    assert sol.success
    for i in (1, 2, 3):
        scale = np.abs(sol.y[i]).max()
        assert scale > 0
        assert np.max(np.abs(y[:, i] - sol.y[i])) < 1e-5 * scale, i


def test_phase_of_forcing_is_reference_of_phases(rig):
    r1 = forcing.runout_response(rig, IDENT, 50.0, 8, 0.05, NUM, 0.8, 0.3, phase=0.0)
    r2 = forcing.runout_response(rig, IDENT, 50.0, 8, 0.05, NUM, 0.8, 0.3, phase=2.0)
    for k in ("torque", "shaft_torque", "pad_acceleration", "power"):
        assert r1[f"{k}_phase"] == pytest.approx(r2[f"{k}_phase"], abs=1e-3), k
        assert r1[f"{k}_phase"] == pytest.approx(r1[f"linear_{k}_phase"], abs=5e-3), k
    # pad mode far above: the pad follows the force, acceleration in anti-phase with displacement
    assert abs(abs(r1["pad_acceleration_phase"]) - math.pi) < 0.05


# ------------------------------------------------------------------ named errors
@pytest.mark.parametrize(
    ("kw", "word"),
    [
        ({"order": 0}, "order"),
        ({"order": -2}, "order"),
        ({"order": 1.5}, "order"),
        ({"order": float("nan")}, "order"),
        ({"amplitude": -0.01}, "amplitude"),
        ({"amplitude": 1.0}, "amplitude"),
        ({"amplitude": float("nan")}, "amplitude"),
        ({"amplitude": float("inf")}, "amplitude"),
        ({"phase": float("inf")}, "phase"),
        ({"speed_kmh": 0.0}, "speed_kmh"),
        ({"speed_kmh": float("nan")}, "speed_kmh"),
        ({"duration": float("nan")}, "duration"),
        ({"discard": 1.0}, "discard"),
        ({"discard": -0.1}, "discard"),
        ({"duration": 0.35, "speed_kmh": 5.0, "order": 1}, "forcing period"),
        ({"friction": {"mu_s": 0.9, "mu_k": 0.4, "alpha": 1.0}}, "beta"),
        ({"numerics": runs.Numerics(1e-6, 1e-6, float("nan"), 1e-4)}, "h_max"),
    ],
)
def test_bad_inputs_are_named_value_errors(rig, kw, word):
    args = {
        "model": rig,
        "friction": IDENT,
        "speed_kmh": 30.0,
        "order": 2,
        "amplitude": 0.05,
        "numerics": NUM,
        "duration": 1.0,
        "discard": 0.3,
        "phase": 0.0,
    }
    args.update(kw)
    with pytest.raises(ForcingError, match=word) as exc:
        forcing.runout_response(**args)
    assert isinstance(exc.value, ValueError) and isinstance(exc.value, ConfigError)


@pytest.mark.parametrize(
    "bad",
    [
        (0, 0.05, 0.0),
        (2.5, 0.05, 0.0),
        (2, -0.1, 0.0),
        (2, 1.0, 0.0),
        (2, 0.05, float("nan")),
        (True, 0.1, 0),
    ],
)
def test_with_runout_rejects_bad_parameters(rig, bad):
    with pytest.raises(ValueError, match="runout (order|amplitude|phase)"):
        rig.with_runout(*bad)
    with pytest.raises(ValueError, match="runout"):
        forcing.linear_response(rig, IDENT, 30.0, bad[0], bad[1]) if bad[2] == 0 else rig.with_runout(*bad)
