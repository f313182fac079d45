"""Paper B Table 3 recomputed and the Table 4 analogue (rule paperb_disc_tables)."""

import brakefiv.runlog
from brakefiv.paperb.stage import disc_tables, write_table

with brakefiv.runlog.job_log(snakemake.log[0]):
    i, o = snakemake.input, snakemake.output
    files = {s: i[s] for s in snakemake.params.speeds}
    t3, t4 = disc_tables(i.ema, i.modes, i.table4, files, snakemake.params.cfg)
    write_table(
        t3,
        o.t3,
        o.t3md,
        "Paper B Table 3 recomputed from D = 0.237 m and the mode orders",
        "`wavenumber_hand_truncated`: 2 pi / lambda with pi = 3.142 truncated to 2 decimals, "
        "the computation that reproduces the printed column; the printed wavelengths are "
        "truncated (not rounded) to 2 decimals.",
    )
    write_table(
        t4,
        o.t4,
        o.t4md,
        "Paper B Table 4 analogue: disc peak frequencies per speed against EMA and the paper",
        "Errors are |f - f_EMA| / f_EMA x 100. Eq. 5 puts two lines at f_n -/+ w1/2pi and none at f_n.",
    )
