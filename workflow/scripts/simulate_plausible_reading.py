"""Rule simulate_plausible_reading: stability and two-start response of every plausible set of one reading."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.simulate.plausible import evaluate_reading, read_table1

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    p = snakemake.params  # noqa: F821
    table1 = snakemake.input.table1  # noqa: F821
    ds = evaluate_reading(read_table1(table1), p.cfg, p.reading, table1)
    log.info(
        "%s: %d sets, %d cells integrated from two starts (%d steps, %.0f s integrated), %d valid, "
        "%d sustained, %d bistable",
        p.reading,
        ds.sizes["sample"],
        int(ds["simulated"].sum()),
        int(ds["steps_perturbed"].sum() + ds["steps_stuck"].sum()),
        float(ds["run_time_perturbed"].sum() + ds["run_time_stuck"].sum()),
        int(ds["valid"].sum()),
        int(ds["sustained"].sum()),
        int(ds["bistable"].sum()),
    )
    write_netcdf(ds, snakemake.output[0], compress=4)  # noqa: F821
