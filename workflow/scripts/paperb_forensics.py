"""Paper B Tables 4 and 7 traced to an FFT-grid procedure (rule paperb_forensics)."""

import brakefiv.runlog
from brakefiv.paperb.stage import run_forensics, write_table

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    i, o = snakemake.input, snakemake.output
    v4, v7, summary = run_forensics(i.table4, i.speeds, i.table7, snakemake.params.cfg)
    notes = "docs/greens-function.md sections 1.1 (Table 4) and 5.1 (Table 7) explain the procedure."
    write_table(v4, o.t4, o.t4md, "Paper B Table 4: the paper procedure (FFT-grid line model)", notes)
    write_table(v7, o.t7, o.t7md, "Paper B Table 7 predictions: FFT grid and comb", notes)
    write_table(summary, o.summary, o.summary_md, "Paper B Tables 4 and 7: the paper procedure", notes)
    for _, r in summary.iterrows():
        log.info(
            "%s: %d of %d reproduced (chance max %d)",
            r["table"],
            r["reproduced"],
            r["n_values"],
            r["null_max_reproduced"],
        )
