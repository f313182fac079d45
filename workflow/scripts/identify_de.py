"""Rule identify_de: scipy differential_evolution on the pooled data (same SSR and bounds)."""

from brakefiv.identify.stage import StageConfig, de_job
from brakefiv.io import write_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    w = snakemake.wildcards
    cfg = StageConfig.from_dict(snakemake.params.settings)
    write_json(snakemake.output[0], de_job(snakemake.input.cond, cfg, w.campaign, w.temp))
