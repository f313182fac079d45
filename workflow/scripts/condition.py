"""Generate (or read) and preprocess all runs of one condition (rules condition_*)."""

from brakefiv.preprocess.job import RunFiles, condition_job
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    p = snakemake.params
    out = snakemake.output
    runs = [
        RunFiles(
            run=int(r),
            rig=out.rig[i] if p.generate else snakemake.input.rig[i],
            pre=out.runs[i],
            truth=out.truth[i] if p.generate else None,
            settings=p.run_settings[i] if p.generate else None,
        )
        for i, r in enumerate(p.runs)
    ]
    condition_job(runs, out.cond, p.settings, p.campaign, p.mode, p.speed, p.temperature, p.generate)
