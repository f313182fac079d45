"""Read and preprocess all runs of one condition of a files campaign (rules condition_*
of files campaigns): the runs come from the campaign's index, the PRE_RUN files go into
the condition's runs directory."""

from brakefiv.preprocess.job import RunFiles, condition_job
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    p = snakemake.params
    runs = [RunFiles(run=int(r), rig=snakemake.input.rig[i], pre=p.pre_runs[i]) for i, r in enumerate(p.runs)]
    condition_job(runs, snakemake.output.cond, p.settings, p.campaign, p.mode, p.speed, p.temperature, False)
