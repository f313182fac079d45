"""Rule simulate_constant: constant-speed run of the train model (paper A Figs 12-15)."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.simulate.stage import simulate_constant

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    p = snakemake.params  # noqa: F821
    ds = simulate_constant(snakemake.input.params, p.cfg, float(p.temp), float(p.speed), p.campaign)  # noqa: F821
    log.info(
        "T=%s degC v=%s km/h: rms_pad=%.4g m s-2, steps=%d",
        p.temp,
        p.speed,
        ds.attrs["rms_pad"],
        ds.attrs["integrator_steps"],
    )
    write_netcdf(ds, snakemake.output[0], compress=4)  # noqa: F821
