"""Rule simulate_stop: deceleration of the rig model against the measured stop (Fig 11)."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.simulate.stage import simulate_stop

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    p = snakemake.params  # noqa: F821
    ds = simulate_stop(snakemake.input.params, snakemake.input.pre, p.cfg, float(p.temp), p.campaign)  # noqa: F821
    log.info(
        "T=%s degC: stop %.3g s, NRMSE %.4g %%",
        p.temp,
        ds.attrs["stop_duration"],
        ds.attrs["nrmse_range_percent"],
    )
    write_netcdf(ds, snakemake.output[0], compress=4)  # noqa: F821
