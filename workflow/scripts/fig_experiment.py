"""Draw one of paper A's experimental Figures 3-6 from PRE_COND files (rules fig_experiment_N)."""

import brakefiv.runlog
from brakefiv.figures.experiment import experiment_figure

with brakefiv.runlog.job_log(snakemake.log[0]):
    experiment_figure(
        int(snakemake.params.figure),
        list(snakemake.input.conditions),
        snakemake.output[0],
        dict(snakemake.params.settings),
    )
