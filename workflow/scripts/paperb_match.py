"""Table 7 analogue, per-speed errors and null baselines (rule paperb_match)."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.paperb.stage import long_summary, run_matching, write_table

with brakefiv.runlog.job_log(snakemake.log[0]):
    i, o = snakemake.input, snakemake.output
    files = {tuple(k.split("__")): i[k] for k in i.keys() if "__" in k}
    match, summary, dist = run_matching(i.table7, files, snakemake.params.cfg)
    variants = list(snakemake.params.variants)
    write_table(
        match,
        o.t7,
        o.t7md,
        "Paper B Table 7 analogue: nearest-peak matching to the dynamometer lines",
        "Rule: each experimental line is paired with the closest predicted peak; error "
        "|f_p - f_e| / f_e x 100. The paper's columns are reference values (resources/paperB_table7.csv).",
    )
    write_table(
        long_summary(summary, variants),
        o.summary,
        o.summary_md,
        "Paper B per-speed average errors: ours beside the paper's and the null baselines",
        "paper_average_printed_percent is the paper's printed average (43.09, 5.886, 5.310, 4.796); "
        "paper_average_recomputed_percent is the mean of its own rows.",
    )
    write_table(
        summary,
        o.baseline,
        o.baseline_md,
        "Paper B null baseline: equally spaced combs and random lines against Table 7",
        "comb_*_harmonic: lines at j x spacing; comb_*_offset_mean: mean over comb offsets; random_*: "
        "uniform random lines of the same count (distribution over draws); fraction_le: share of random "
        "draws that do at least as well.",
    )
    write_netcdf(dist, o.dist)
