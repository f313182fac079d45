"""Paper B disc model: the brake disc as a travelling sinusoidal wave (Hassan et al. 2016, eqs 1-5).

    w_d(x, t) = sum_n A_n sin(k_n x - w2_n t) cos(w1 t)                      (eq. 5)

with A_n [m] and w2_n = 2 pi f_n [rad/s] the EMA amplitudes and frequencies (Table 1),
k_n = 2 pi / lambda_n [rad/m] (eq. 4) and w1 [rad/s] the rotational frequency (Table 2).

Mathematics of the spectrum: sin(a - w2 t) cos(w1 t) = 1/2 [sin(a - (w2 - w1) t)
+ sin(a - (w2 + w1) t)], so every EMA line f_n splits into two lines of amplitude
A_n / 2 at f_n - w1/(2 pi) and f_n + w1/(2 pi); no line remains at f_n itself.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = [
    "wave_table",
    "table3_check",
    "disc_response",
    "disc_velocity",
    "analytic_lines",
    "amplitude_spectrum",
    "spectral_peaks",
    "table4_analogue",
]


def wave_table(modes: np.ndarray, diameter: float, pi: float = np.pi) -> pd.DataFrame:
    """Table 3 from the disc diameter [m] and the mode orders (paper B, text before Table 3).

    The number of waves is half the mode order; the wavelength is the diameter divided
    by the number of waves (mode 1: half a wave, lambda = 2 D); k = 2 pi / lambda (eq. 4).
    ``pi`` lets the caller reproduce a hand computation with a rounded pi.
    """
    modes = np.asarray(modes, dtype=float)
    waves = modes / 2.0
    lam = diameter / waves
    k = 2.0 * pi / lam
    return pd.DataFrame(
        {"mode": modes.astype(int), "waves": waves, "wavelength_m": lam, "wavenumber_rad_m": k}
    )


def table3_check(printed: pd.DataFrame, diameter: float, pi_hand: float) -> pd.DataFrame:
    """Recompute Table 3 and compare with the printed values at their precision (2 decimals).

    Columns: ours with exact pi (full precision, rounded to 2 decimals, truncated to 2
    decimals), the wavenumber with ``pi_hand`` truncated to 2 decimals (the computation that
    reproduces the print), the printed values, and whether each agrees with the print.
    The printed wavelengths are truncated, not rounded (0.158 is printed 0.15).
    """
    ours = wave_table(printed["mode"].to_numpy(), diameter)
    hand = wave_table(printed["mode"].to_numpy(), diameter, pi=pi_hand)
    out = pd.DataFrame(
        {
            "n": printed["n"].to_numpy(),
            "mode": ours["mode"],
            "waves": ours["waves"],
            "waves_printed": printed["waves"].to_numpy(),
            "wavelength_m": ours["wavelength_m"],
            "wavelength_rounded": np.round(ours["wavelength_m"], 2),
            "wavelength_truncated": np.floor(ours["wavelength_m"] * 100.0 + 1e-9) / 100.0,
            "wavelength_printed": printed["wavelength_m"].to_numpy(),
            "wavenumber_rad_m": ours["wavenumber_rad_m"],
            "wavenumber_rounded": np.round(ours["wavenumber_rad_m"], 2),
            "wavenumber_hand_truncated": np.floor(hand["wavenumber_rad_m"] * 100.0 + 1e-9) / 100.0,
            "wavenumber_printed": printed["wavenumber_rad_m"].to_numpy(),
        }
    )
    out["waves_match"] = np.isclose(out["waves"], out["waves_printed"])
    out["wavelength_match_rounded"] = np.isclose(out["wavelength_rounded"], out["wavelength_printed"])
    out["wavelength_match_truncated"] = np.isclose(out["wavelength_truncated"], out["wavelength_printed"])
    out["wavenumber_match_rounded"] = np.isclose(out["wavenumber_rounded"], out["wavenumber_printed"])
    out["wavenumber_match_hand"] = np.isclose(out["wavenumber_hand_truncated"], out["wavenumber_printed"])
    out["wavenumber_diff_rad_m"] = out["wavenumber_rad_m"] - out["wavenumber_printed"]
    return out


def disc_response(
    x: float | np.ndarray,
    t: np.ndarray,
    amplitudes: np.ndarray,
    wavenumbers: np.ndarray,
    freqs_hz: np.ndarray,
    omega1: float,
) -> np.ndarray:
    """Disc displacement w_d(x, t) [m] of eq. 5, vectorised.

    ``x`` [m] scalar or shape (X,), ``t`` [s] shape (T,); returns shape (T,) or (X, T).
    ``omega1`` [rad/s] is the rotational frequency, ``freqs_hz`` the EMA frequencies.

    Parameters
    ----------
    x : float or numpy.ndarray
        Position(s) [m].
    t : numpy.ndarray
        Time [s].
    amplitudes : numpy.ndarray
        Modal amplitudes [m].
    wavenumbers : numpy.ndarray
        Wavenumbers [1/m].
    freqs_hz : numpy.ndarray
        EMA frequencies [Hz].
    omega1 : float
        Rotational frequency [rad/s].

    Returns
    -------
    numpy.ndarray
        w_d [m], shape (T,) or (X, T).
    """
    x_arr = np.atleast_1d(np.asarray(x, dtype=float))
    t = np.asarray(t, dtype=float)
    w2 = 2.0 * np.pi * np.asarray(freqs_hz, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    k = np.asarray(wavenumbers, dtype=float)
    phase = k[None, :, None] * x_arr[:, None, None] - w2[None, :, None] * t[None, None, :]
    w = np.einsum("n,xnt->xt", a, np.sin(phase)) * np.cos(omega1 * t)[None, :]
    return w[0] if np.ndim(x) == 0 else w


def disc_velocity(
    x: np.ndarray,
    t: np.ndarray,
    amplitudes: np.ndarray,
    wavenumbers: np.ndarray,
    freqs_hz: np.ndarray,
    omega1: float,
) -> np.ndarray:
    """Time derivative of eq. 5, dw_d/dt [m/s], shape (X, T)."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    w2 = 2.0 * np.pi * np.asarray(freqs_hz, dtype=float)
    phase = wavenumbers[None, :, None] * x[:, None, None] - w2[None, :, None] * t[None, None, :]
    c1, s1 = np.cos(omega1 * t), np.sin(omega1 * t)
    term1 = np.einsum("n,xnt->xt", -amplitudes * w2, np.cos(phase)) * c1[None, :]
    term2 = np.einsum("n,xnt->xt", amplitudes, np.sin(phase)) * (-omega1 * s1)[None, :]
    return term1 + term2


def analytic_lines(freqs_hz: np.ndarray, amplitudes: np.ndarray, omega1: float) -> pd.DataFrame:
    """Where the mathematics puts the lines of eq. 5: f_n -/+ w1/(2 pi), amplitude A_n/2."""
    fr = omega1 / (2.0 * np.pi)
    f = np.asarray(freqs_hz, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    n = np.arange(1, f.size + 1)
    lower = pd.DataFrame({"n": n, "side": "lower", "frequency_hz": f - fr, "amplitude_m": a / 2})
    upper = pd.DataFrame({"n": n, "side": "upper", "frequency_hz": f + fr, "amplitude_m": a / 2})
    return pd.concat([lower, upper], ignore_index=True).sort_values("frequency_hz")


def amplitude_spectrum(y: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum of ``y`` (last axis) with a Hann window.

    Scaled so that a sinusoid of amplitude a on a bin gives a peak of height a.
    Returns (frequency [Hz], amplitude [units of y]).
    """
    from scipy import signal as sps

    y = np.asarray(y, dtype=float)
    n = y.shape[-1]
    win = sps.windows.hann(n, sym=False)
    spec = np.fft.rfft((y - y.mean(axis=-1, keepdims=True)) * win, axis=-1)
    amp = 2.0 * np.abs(spec) / win.sum()
    return np.fft.rfftfreq(n, 1.0 / fs), amp


def spectral_peaks(
    freq: np.ndarray,
    amp: np.ndarray,
    rel_height: float,
    fmax: float,
    fmin: float = 0.0,
) -> pd.DataFrame:
    """Local maxima of an amplitude spectrum above ``rel_height`` x max in [fmin, fmax].

    The peak frequency is refined by parabolic interpolation of the log amplitude over
    the three bins around the maximum (exact to a small fraction of a bin for a Hann
    window). Returns columns ``frequency_hz`` and ``amplitude``.
    """
    from scipy import signal as sps

    band = (freq >= fmin) & (freq <= fmax)
    a = np.where(band, amp, 0.0)
    if not np.any(a > 0):
        return pd.DataFrame({"frequency_hz": [], "amplitude": []})
    idx, _ = sps.find_peaks(a, height=rel_height * a.max())
    df = freq[1] - freq[0]
    fpk, apk = [], []
    for i in idx:
        if 0 < i < a.size - 1 and a[i - 1] > 0 and a[i + 1] > 0:
            la, lb, lc = np.log(a[i - 1]), np.log(a[i]), np.log(a[i + 1])
            den = la - 2 * lb + lc
            d = 0.5 * (la - lc) / den if den != 0 else 0.0
            fpk.append(freq[i] + d * df)
            apk.append(np.exp(lb - 0.25 * (la - lc) * d))
        else:
            fpk.append(freq[i])
            apk.append(a[i])
    return pd.DataFrame({"frequency_hz": np.array(fpk), "amplitude": np.array(apk)})


def table4_analogue(
    ema_hz: np.ndarray,
    peaks: dict[str, np.ndarray],
    omegas: dict[str, float],
    paper: pd.DataFrame,
) -> pd.DataFrame:
    """Table 4 analogue: for every speed and EMA mode, our nearest spectral peak below and
    above f_n, the nearest overall, its error against EMA, the sideband prediction
    f_n -/+ w1/2pi, and the paper's Table 4 value with its error against EMA.

    Errors are |f - f_EMA| / f_EMA x 100 [%].
    """
    rows = []
    for s, pk in peaks.items():
        pk = np.sort(np.asarray(pk, dtype=float))
        fr = omegas[s] / (2.0 * np.pi)
        for i, f in enumerate(ema_hz):
            below = pk[pk <= f]
            above = pk[pk > f]
            lo = below[-1] if below.size else np.nan
            hi = above[0] if above.size else np.nan
            near = pk[np.argmin(np.abs(pk - f))] if pk.size else np.nan
            pv = float(paper[f"{s}_hz"].iloc[i])
            rows.append(
                {
                    "speed": s,
                    "n": i + 1,
                    "ema_hz": f,
                    "rotation_hz": fr,
                    "sideband_lower_hz": f - fr,
                    "sideband_upper_hz": f + fr,
                    "ours_lower_hz": lo,
                    "ours_upper_hz": hi,
                    "ours_nearest_hz": near,
                    "ours_error_percent": abs(near - f) / f * 100.0,
                    "sideband_error_percent": fr / f * 100.0,
                    "paper_hz": pv,
                    "paper_error_percent": abs(pv - f) / f * 100.0,
                    "ours_minus_paper_hz": near - pv,
                    "paper_minus_lower_sideband_hz": pv - (f - fr),
                    "paper_minus_upper_sideband_hz": pv - (f + fr),
                }
            )
    return pd.DataFrame(rows)
