"""The sensor facts behind the channel checks of issue 30 (``brakefiv.preprocess.sensors`` and
``brakefiv.preprocess.duplicates``), each tested on signals that must pass and signals that must
fail; the campaign-level cases are in tests/reliability_cases.py."""

from __future__ import annotations

import numpy as np
import pytest

from brakefiv.preprocess import duplicates, sensors

FS = 20000.0
N = 40000
T = np.arange(N) / FS


def _adc(x: np.ndarray, step: float) -> np.ndarray:
    return (np.round(x / step) * step).astype(np.float32).astype(np.float64)


@pytest.mark.parametrize("step", [2000 / 2**15, 0.0123])
def test_a_pure_tone_is_not_a_clipped_one(step: float) -> None:
    """A tone's samples crowd towards its peaks: at most ~2.4 x the next level at the top."""
    tone = _adc(300 * np.sin(2 * np.pi * 2300.37 * T + 0.3), step)  # phases do not repeat
    for sat in sensors.saturation(tone):
        assert sat.pileup < 5 or sat.fraction < 1e-3, sat
    clipped = np.clip(tone, -150, 150)
    upper = sensors.saturation(clipped)[0]
    assert upper.fraction > 0.2 and upper.pileup > 100 and upper.stretches > 50


def test_held_stretches_find_a_dropout_and_not_noise() -> None:
    g = np.random.default_rng(0)
    noise = _adc(0.12 * g.standard_normal(N), 0.061)  # noise of two converter steps
    assert sensors.held_stretches(noise, 32)[0] == 0
    dropped = noise.copy()
    dropped[10000:13000] = 0.0
    held, count, longest, value = sensors.held_stretches(dropped, 32)
    assert (count, value) == (1, 0.0) and 3000 <= longest <= 3010 and held == longest


def test_resolution_names_a_stuck_bit_on_any_grid() -> None:
    g = np.random.default_rng(1)
    x = 300 * np.sin(2 * np.pi * 2300 * T) + 5 * g.standard_normal(N)
    for step in (2000 / 2**15, 0.0123):
        codes = np.round(x / step).astype(np.int64)
        assert sensors.resolution(_adc(x, step)).stuck_bit is None
        for bit in (2, 5):
            stuck = ((codes & ~np.int64(1 << bit)) * step).astype(np.float32).astype(np.float64)
            assert sensors.resolution(stuck).stuck_bit == bit, (step, bit)
    assert sensors.resolution(x).stuck_bit is None and sensors.resolution(x).q == 0.0  # continuous data
    toggling = np.random.default_rng(2).integers(-1, 2, N) * 0.061
    assert sensors.resolution(toggling).levels == 3


def test_the_spectral_floor_ignores_a_tone_and_scales_with_the_units() -> None:
    from scipy.signal import welch

    g = np.random.default_rng(3)
    noise = 2.0 * g.standard_normal(N)
    f, p = welch(noise, fs=FS, nperseg=1024)
    band = (f >= 0.02 * FS) & (f <= 0.4 * FS)
    assert sensors.spectral_floor(noise, FS) == pytest.approx(np.median(p[band]), rel=0.02)
    squeal = noise + 300 * np.sin(2 * np.pi * 2300 * T)
    assert sensors.spectral_floor(squeal, FS) == pytest.approx(sensors.spectral_floor(noise, FS), rel=0.1)
    g_units = sensors.spectral_floor(squeal / 9.80665, FS) / sensors.spectral_floor(squeal, FS)
    assert np.sqrt(g_units) == pytest.approx(1 / 9.80665, rel=1e-6)


def _run(seed: int, amp: float) -> np.ndarray:
    g = np.random.default_rng(seed)
    return (
        amp * np.sin(2 * np.pi * 2300 * T)
        + 2 * np.sin(2 * np.pi * 4600 * T + 1)
        + 0.05 * g.standard_normal(N)
    )


@pytest.mark.parametrize("amp", [5.0, 500.0])
def test_genuine_runs_share_their_tones_but_not_their_noise(amp: float) -> None:
    a, b = _run(1, amp), _run(2, amp)
    coef = duplicates.predictor(_run(0, amp))
    rho, lag = duplicates.best_match(duplicates.fingerprint(a, coef), duplicates.fingerprint(b, coef))
    assert abs(rho) < 0.1  # the predictor removed the identical tones
    assert duplicates.shared_noise(a, b, lag)[0] < 0.05
    for shift in (1234, -777, 8):
        c = np.roll(a, shift)
        rho, lag = duplicates.best_match(duplicates.fingerprint(a, coef), duplicates.fingerprint(c, coef))
        assert lag == shift and rho > 0.9
        assert duplicates.shared_noise(a, c, lag)[0] > 0.99
    scaled = 1.5 * a + 0.2  # a copy converted to other units
    assert duplicates.shared_noise(a, scaled, 0)[0] > 0.99
