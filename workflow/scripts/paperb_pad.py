"""Closed-loop pad simulation (paper B eqs 6-20, Fig. 7) for one variant and speed (rule paperb_pad)."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.paperb.stage import run_pad

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    i, w = snakemake.input, snakemake.wildcards
    ds = run_pad(i.ema, i.speeds, i.modes, i.points, i.pad, w.rspeed, w.variant, snakemake.params.cfg)
    log.info(
        "%s %s: %d peaks, max growth rate %.4g 1/s",
        w.variant,
        w.rspeed,
        ds.sizes["peak"],
        ds.attrs["max_growth_rate_s-1"],
    )
    write_netcdf(ds, snakemake.output[0])
