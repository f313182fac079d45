"""Rule simulate_plausible_figure: the claims' fractions across the plausible space."""

import pandas as pd

import brakefiv.runlog
from brakefiv.figures.plausible import fig_claim_fractions
from brakefiv.figures.style import save_figure

with brakefiv.runlog.job_log(snakemake.log[0]):  # noqa: F821
    fig = fig_claim_fractions(pd.read_csv(snakemake.input.csv), snakemake.params.cfg["plausible"])  # noqa: F821
    save_figure(fig, snakemake.output[0])  # noqa: F821
