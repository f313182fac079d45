"""Rule simulate_stop: deceleration of the rig model against the measured stop (Fig 11), and
the calibrated drags of the same temperature against the measured drags."""

import os

# one BLAS thread (Snakemake sets OPENBLAS_NUM_THREADS to the rule's threads, which the job uses
# as processes): the calibration's matrices are small and OpenBLAS's threads spin on them, 7x
# the CPU of one thread for the same result (docs/performance.md); set before numpy loads
os.environ["OPENBLAS_NUM_THREADS"] = "1"
import brakefiv.runlog  # noqa: E402
from brakefiv.io import write_netcdf  # noqa: E402
from brakefiv.simulate.stop import no_drags, simulate_drags, simulate_stop  # noqa: E402

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p, o = snakemake.input, snakemake.params, snakemake.output  # noqa: F821
    cal = i.calibration if len(i.calibration) else None
    workers = int(snakemake.threads)  # noqa: F821
    ds = simulate_stop(i.params, i.pre, p.cfg, float(p.temp), p.campaign, cal, workers)
    log.info(
        "T=%s degC: stop %.3g s, %s NRMSE %.4g %% (zero predictor %.4g %%)",
        p.temp,
        ds.attrs["stop_duration"],
        ds.attrs["prediction"],
        ds.attrs["nrmse_range_percent"],
        ds.attrs["nrmse_range_percent_zero_all"],
    )
    if cal is not None and len(i.drags):
        dr = simulate_drags(i.params, list(i.drags), p.cfg, float(p.temp), p.campaign, cal, i.pre, workers)
        for v, d, pse, fm, fs in zip(
            dr["drag_speed"].values,
            dr["level_difference_db"].values,
            dr["p_self_excited"].values,
            dr["dominant_frequency_exp"].values,
            dr["dominant_frequency_sim"].values,
            strict=True,
        ):
            log.info(
                "T=%s degC, drag %g km/h: measured - calibrated %.2f dB, P(self-excited) %.2f, "
                "f_dom %.1f / %.1f Hz",
                p.temp,
                v,
                d,
                pse,
                fm,
                fs,
            )
    else:
        reason = "no calibration" if cal is None else "no drag condition (or calibrate.drags = 0)"
        dr = no_drags(float(p.temp), p.campaign, reason)
    # the drags first: stop.nc, the figures' input, is written last
    write_netcdf(dr, o.drags, compress=4)
    write_netcdf(ds, o.stop, compress=4)
