"""Rule identify_seed: one GA run (independent seed) on the pooled stop mu-v data."""

from brakefiv.identify.stage import StageConfig, seed_job
from brakefiv.io import write_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    w = snakemake.wildcards
    cfg = StageConfig.from_dict(snakemake.params.settings)
    write_json(snakemake.output[0], seed_job(snakemake.input.cond, cfg, w.campaign, w.temp, int(w.seed)))
