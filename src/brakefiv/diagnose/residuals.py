"""Step 1 of the diagnosis: what the baseline gets wrong, judged against run-to-run scatter.

Residuals of the baseline (the law identified by the identification stage, any law of the
registry, e.g. Wang et al. 2026 eq. 1) against the measurements, per ambient temperature:

* the mu-v curve of the stops: ``mu_v(run, sliding_speed) - S(v)``; per bin the across-run
  mean residual, its standard error (across-run std / sqrt(n)) and z = mean / se; overall
  a chi-square of the z over bins with at least two runs;
* mu(t) of the drag runs: per run the mean residual and its drift over the run;
* vibration RMS against speed: measured across-run mean of ``rms_acc_tangential`` against
  the baseline simulation's, as a level difference in dB with its across-run spread.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from brakefiv.laws import Friction

__all__ = ["drag_residuals", "drag_summary", "mu_v_residuals", "rms_residuals"]


def mu_v_residuals(stop: xr.Dataset, law: Friction) -> tuple[xr.Dataset, dict]:
    """Binned mu-v residuals of the stops of one temperature against the baseline ``law``."""
    from scipy import stats

    v = stop["sliding_speed"].values.astype(float)
    pred = law(v)
    res = stop["mu_v"].transpose("run", "sliding_speed").values - pred[None, :]
    n = np.sum(np.isfinite(res), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.nanmean(np.where(n[None, :] > 0, res, 0.0), axis=0)
        mean = np.where(n > 0, mean, np.nan)
        std = np.array(
            [np.std(c[np.isfinite(c)], ddof=1) if np.isfinite(c).sum() > 1 else np.nan for c in res.T]
        )
        se = std / np.sqrt(n)
        z = mean / se
    ok = (n > 1) & np.isfinite(z)
    chi2 = float(np.sum(z[ok] ** 2))
    dof = int(ok.sum())
    ds = xr.Dataset(
        {
            "mu_v_residual_mean": (
                "sliding_speed",
                mean,
                {"units": "1", "long_name": "across-run mean mu-v residual (measured - baseline)"},
            ),
            "mu_v_residual_se": (
                "sliding_speed",
                se,
                {"units": "1", "long_name": "standard error of the mean residual (run-to-run scatter)"},
            ),
            "mu_v_baseline": (
                "sliding_speed",
                pred,
                {"units": "1", "long_name": f"baseline mu ({law.name})"},
            ),
            "mu_v_measured": (
                "sliding_speed",
                stop["mu_v"].mean("run").values,
                {"units": "1", "long_name": "across-run mean measured mu"},
            ),
        },
        coords={
            "sliding_speed": (
                "sliding_speed",
                v,
                {"units": "m s-1", "long_name": "sliding speed (bin centre)"},
            )
        },
    )
    summary = {
        "rms_residual": float(np.sqrt(np.nanmean(mean**2))) if np.isfinite(mean).any() else float("nan"),
        "max_abs_z": float(np.nanmax(np.abs(z[ok]))) if dof else float("nan"),
        "chi2": chi2,
        "dof": dof,
        "p_value": float(stats.chi2.sf(chi2, dof)) if dof else float("nan"),
    }
    return ds, summary


def drag_residuals(drags: Sequence[xr.Dataset], law: Friction) -> list[dict]:
    """Mean residual against the baseline ``law`` and drift of mu(t) in every drag run of one temperature."""
    out = []
    for ds in drags:
        mu = ds["mu_t"].transpose("run", "t").values
        v = ds["sliding_speed_t"].transpose("run", "t").values
        t = ds["t"].values
        pred = law(np.nan_to_num(v))
        for i, run in enumerate(ds["run"].values):
            m = np.isfinite(mu[i]) & np.isfinite(v[i])
            if m.sum() < 3:
                continue
            r = mu[i, m] - pred[i, m]
            drift = float(np.polyfit(t[m], mu[i, m], 1)[0])
            out.append(
                {
                    "speed": float(ds.attrs["nominal_speed"]),
                    "run": int(run),
                    "mean_residual": float(np.mean(r)),
                    "rms_residual": float(np.sqrt(np.mean(r**2))),
                    "drift_per_s": drift,
                }
            )
    return out


def drag_summary(rows: Sequence[dict]) -> dict:
    """Significance of the drag-run residual levels and drifts against run-to-run scatter."""
    if not rows:
        return {"runs": 0}
    r = np.array([x["mean_residual"] for x in rows])
    d = np.array([x["drift_per_s"] for x in rows])
    n = r.size
    se_r = r.std(ddof=1) / np.sqrt(n) if n > 1 else np.nan
    se_d = d.std(ddof=1) / np.sqrt(n) if n > 1 else np.nan
    return {
        "runs": int(n),
        "mean_residual": float(r.mean()),
        "z_mean_residual": float(r.mean() / se_r) if n > 1 and se_r > 0 else float("nan"),
        "mean_drift_per_s": float(d.mean()),
        "z_drift": float(d.mean() / se_d) if n > 1 and se_d > 0 else float("nan"),
    }


def rms_residuals(
    stop: xr.Dataset, sim_speed: np.ndarray | None, sim_rms: np.ndarray | None, signal: str = "acc_tangential"
) -> tuple[xr.Dataset, dict]:
    """Measured vs baseline-simulated RMS of ``signal`` against speed, as a level in dB.

    ``sim_speed`` [km/h] / ``sim_rms`` are the baseline simulation's RMS against speed
    (None when no simulation is available: only the measured curve is kept).
    """
    sb = stop["speed_bin"].values.astype(float)
    runs = stop[f"rms_{signal}"].transpose("run", "speed_bin").values
    with np.errstate(invalid="ignore", divide="ignore"):
        meas_db = 20 * np.log10(runs)
    n = np.sum(np.isfinite(meas_db), axis=0)
    meas_db = np.where(np.isfinite(meas_db), meas_db, np.nan)
    mean_db = np.full(sb.shape, np.nan)
    std_db = np.full(sb.shape, np.nan)
    for j in range(sb.size):
        col = meas_db[:, j][np.isfinite(meas_db[:, j])]
        if col.size:
            mean_db[j] = col.mean()
        if col.size > 1:
            std_db[j] = col.std(ddof=1)
    sim_db = np.full(sb.shape, np.nan)
    if sim_speed is not None and sim_rms is not None and len(sim_speed) > 1:
        order = np.argsort(sim_speed)
        with np.errstate(divide="ignore"):
            s_db = 20 * np.log10(np.asarray(sim_rms, float)[order])
        ok = np.isfinite(s_db)
        if ok.sum() > 1:
            sim_db = np.interp(
                sb, np.asarray(sim_speed, float)[order][ok], s_db[ok], left=np.nan, right=np.nan
            )
    diff = mean_db - sim_db
    with np.errstate(invalid="ignore", divide="ignore"):
        z = diff / (std_db / np.sqrt(n))
    ds = xr.Dataset(
        {
            f"rms_{signal}_measured_db": (
                "speed_bin",
                mean_db,
                {"units": "dB re 1 m s-2", "long_name": f"measured RMS of {signal}"},
            ),
            f"rms_{signal}_measured_std_db": (
                "speed_bin",
                std_db,
                {"units": "dB", "long_name": "across-run std of the measured RMS"},
            ),
            f"rms_{signal}_baseline_db": (
                "speed_bin",
                sim_db,
                {"units": "dB re 1 m s-2", "long_name": f"baseline-simulated RMS of {signal}"},
            ),
        },
        coords={"speed_bin": ("speed_bin", sb, {"units": "km/h", "long_name": "speed (bin centre)"})},
    )
    ok = np.isfinite(diff)
    summary = {
        "signal": signal,
        "bins_compared": int(ok.sum()),
        "mean_level_difference_db": float(np.mean(diff[ok])) if ok.any() else float("nan"),
        "rms_level_difference_db": float(np.sqrt(np.mean(diff[ok] ** 2))) if ok.any() else float("nan"),
        "max_abs_z": float(np.nanmax(np.abs(z[ok & np.isfinite(z)])))
        if (ok & np.isfinite(z)).any()
        else float("nan"),
        "run_to_run_std_db": float(np.nanmedian(std_db)) if np.isfinite(std_db).any() else float("nan"),
    }
    return ds, summary
