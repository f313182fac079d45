"""Rule identify_compare: held-out comparison of the friction-model family."""

from brakefiv.identify.stage import StageConfig, compare_job
from brakefiv.io import write_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    w = snakemake.wildcards
    cfg = StageConfig.from_dict(snakemake.params.settings)
    write_json(snakemake.output[0], compare_job(snakemake.input.cond, cfg, w.campaign, w.temp))
