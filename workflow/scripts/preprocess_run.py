"""Preprocess one rig run into PRE_RUN (rule preprocess_run)."""

import brakefiv.runlog
from brakefiv.preprocess.run import preprocess_run_file
from brakefiv.preprocess.settings import Settings

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    settings = Settings.from_config(snakemake.params.settings)
    out = preprocess_run_file(
        snakemake.input.rig,
        snakemake.output[0],
        settings,
        snakemake.params.campaign,
        snakemake.params.temperature,
    )
    log.info(
        "%s: run %s, brake onset %.3f s, analysed %.3f-%.3f s",
        snakemake.input.rig,
        out.attrs["run"],
        float(out.brake_onset_time),
        float(out.analysis_start_time),
        float(out.analysis_end_time),
    )
