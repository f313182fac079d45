"""Rule simulate_plausible_best: time signals of the most claim-consistent plausible set (Figs 12-15)."""

import brakefiv.runlog
from brakefiv.io import read_json, write_netcdf
from brakefiv.simulate.plausible import best_runs, read_table1

with brakefiv.runlog.job_log(snakemake.log[0]):  # noqa: F821
    p = snakemake.params  # noqa: F821
    table1 = snakemake.input.table1  # noqa: F821
    ds = best_runs(read_table1(table1), p.cfg, read_json(snakemake.input.best), table1)  # noqa: F821
    write_netcdf(ds, snakemake.output[0], compress=4)  # noqa: F821
