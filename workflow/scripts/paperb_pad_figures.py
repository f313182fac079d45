"""Paper B Figs 6-11 (analogues and stand-ins) and the null-baseline figure (rule paperb_pad_figures)."""

import pandas as pd
import xarray as xr

import brakefiv.runlog
from brakefiv.figures import paperb as fig
from brakefiv.paperb.tables import load_dynamometer, load_pad, load_points, load_speeds

with brakefiv.runlog.job_log(snakemake.log[0]):
    i, o, p = snakemake.input, snakemake.output, snakemake.params
    pads = {(v, s): xr.load_dataset(i[f"{v}__{s}"]) for v in p.variants for s in p.speeds}
    t7 = load_dynamometer(i.table7)
    fig.fig6_schematic(load_pad(i.pad), load_points(i.points), o.fig6)
    fig.fig7_loop(pads, o.fig7)
    fig.fig8_conditions(load_speeds(i.speeds), o.fig8)
    fig.fig9_pad_spectra(pads, t7, o.fig9)
    fig.fig10_experiment(t7, o.fig10)
    fig.fig11_accuracy(pd.read_csv(i.match), o.fig11)
    fig.fig_null_baseline(xr.load_dataset(i.dist), pd.read_csv(i.summary), list(p.variants), o.null)
