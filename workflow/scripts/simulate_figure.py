"""Rules simulate_fig*: draw one paper A dynamics figure from simulation outputs."""

import brakefiv.runlog
from brakefiv.figures.dynamics import draw
from brakefiv.figures.style import save_figure

with brakefiv.runlog.job_log(snakemake.log[0]):  # noqa: F821
    p = snakemake.params  # noqa: F821
    fig = draw(p.figure, dict(snakemake.input.items()), p.cfg, [float(t) for t in p.temps])  # noqa: F821
    save_figure(fig, snakemake.output[0])  # noqa: F821
