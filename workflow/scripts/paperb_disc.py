"""Disc oscillation (paper B eq. 5), spectrum and peaks for one speed (rule paperb_disc)."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.paperb.stage import run_disc

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    i = snakemake.input
    ds = run_disc(i.ema, i.speeds, i.modes, snakemake.wildcards.rspeed, snakemake.params.cfg)
    log.info("%s: %d spectral peaks", snakemake.wildcards.rspeed, ds.sizes["peak"])
    write_netcdf(ds, snakemake.output[0])
