"""Rules simulate_sweep / simulate_stability / simulate_bifurcation: one dataset per campaign."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.simulate import stage

with brakefiv.runlog.job_log(snakemake.log[0]):  # noqa: F821
    p = snakemake.params  # noqa: F821
    paths = {float(t): f for t, f in zip(p.temps, snakemake.input.params, strict=True)}  # noqa: F821
    fn = {
        "sweep": stage.temperature_sweep,
        "stability": stage.stability_maps,
        "bifurcation": stage.bifurcation,
    }[p.kind]
    write_netcdf(fn(paths, p.cfg, p.campaign), snakemake.output[0])  # noqa: F821
