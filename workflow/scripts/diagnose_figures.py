"""Rule diagnose_figures: diagnosis.json + residuals.nc -> the diagnosis figures."""

import brakefiv.runlog
from brakefiv.figures.diagnosis import draw_all

with brakefiv.runlog.job_log(snakemake.log[0]):
    draw_all(snakemake.input.json, snakemake.input.residuals, dict(snakemake.output))
