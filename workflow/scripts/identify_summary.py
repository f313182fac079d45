"""Rule identify_summary: spreads, refinement, uncertainty, identifiability, params.json."""

from brakefiv.identify.stage import StageConfig, summary_job
from brakefiv.io import read_json, write_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    w = snakemake.wildcards
    cfg = StageConfig.from_dict(snakemake.params.settings)
    summary, params = summary_job(
        snakemake.input.cond,
        [read_json(p) for p in snakemake.input.seeds],
        [read_json(p) for p in snakemake.input.runs],
        read_json(snakemake.input.de),
        read_json(snakemake.input.compare),
        cfg,
        w.campaign,
        w.temp,
    )
    write_json(snakemake.output.summary, summary)
    write_json(snakemake.output.params, params)
