"""Identify one stop temperature in one job (rules identify_*): GA seeds, per-run fits, DE,
model comparison, summary and params.json."""

from brakefiv.identify.stage import StageConfig, TemperatureFiles, temperature_job
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    w, p, out = snakemake.wildcards, snakemake.params, snakemake.output
    configs = {k: StageConfig.from_dict(v) for k, v in p.settings.items()}
    files = TemperatureFiles(
        seeds=out.seeds,
        runs=out.runs,
        de=out.de,
        compare=out.compare,
        summary=out.summary,
        params=out.params,
    )
    run_ids = [int(r) for r in p.runs]
    temperature_job(
        snakemake.input.cond, configs, w.campaign, w.temp, len(p.seeds), run_ids, files, snakemake.threads
    )
