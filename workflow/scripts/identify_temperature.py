"""Identify one stop temperature in one job (rules identify_*): GA seeds, per-run fits, DE,
model comparison, summary and params.json."""

import os

# one BLAS thread (Snakemake sets OPENBLAS_NUM_THREADS to the rule's threads, which the job uses
# as processes): the fits' matrices are small and a second OpenBLAS thread only spins on them
# (the test config's job 3.3 -> 2.9 s of CPU, every output byte-identical); set before numpy loads
os.environ["OPENBLAS_NUM_THREADS"] = "1"
from brakefiv.identify.stage import StageConfig, TemperatureFiles, temperature_job  # noqa: E402
from brakefiv.runlog import job_log  # noqa: E402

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
