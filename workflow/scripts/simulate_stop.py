"""Rule simulate_stop: deceleration of the rig model against the measured stop (Fig 11)."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.simulate.stage import simulate_stop

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p = snakemake.input, snakemake.params  # noqa: F821
    cal = i.calibration if len(i.calibration) else None
    ds = simulate_stop(i.params, i.pre, p.cfg, float(p.temp), p.campaign, cal)
    log.info(
        "T=%s degC: stop %.3g s, %s NRMSE %.4g %% (zero predictor %.4g %%)",
        p.temp,
        ds.attrs["stop_duration"],
        ds.attrs["prediction"],
        ds.attrs["nrmse_range_percent"],
        ds.attrs["nrmse_range_percent_zero_all"],
    )
    write_netcdf(ds, snakemake.output[0], compress=4)  # noqa: F821
