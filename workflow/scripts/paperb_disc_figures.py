"""Paper B Figs 1 (stand-in) and 2-5 analogues from the disc results (rule paperb_disc_figures)."""

import pandas as pd
import xarray as xr

import brakefiv.runlog
from brakefiv.figures import paperb as fig
from brakefiv.paperb.tables import load_ema

with brakefiv.runlog.job_log(snakemake.log[0]):
    i, o = snakemake.input, snakemake.output
    disc = {s: xr.load_dataset(i[s]) for s in snakemake.params.speeds}
    ema = load_ema(i.ema)
    fig.fig1_ema(ema, o.fig1)
    fig.fig2_oscillation(disc, snakemake.params.cfg["disc"]["plot_duration"], o.fig2)
    fig.fig3_spectra(disc, o.fig3)
    fig.fig4_combined(disc, ema, o.fig4)
    fig.fig5_accuracy(pd.read_csv(i.t4), o.fig5)
