"""Aggregate the preprocessed runs of one condition into PRE_COND (rule preprocess_condition)."""

import brakefiv.runlog
from brakefiv.preprocess.condition import aggregate_condition_files

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    out = aggregate_condition_files(
        list(snakemake.input.runs), snakemake.output[0], snakemake.params.campaign
    )
    log.info("%d runs aggregated into %s", out.sizes["run"], snakemake.output[0])
