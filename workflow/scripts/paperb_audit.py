"""Parameter audit of paper B Table 6 (rule paperb_audit)."""

import brakefiv.runlog
from brakefiv.paperb.stage import run_audit, write_table

with brakefiv.runlog.job_log(snakemake.log[0]):
    i, o = snakemake.input, snakemake.output
    df = run_audit(i.pad, i.points, i.table7, snakemake.params.cfg)
    write_table(
        df,
        o.csv,
        o.md,
        "Paper B Table 6 parameter audit (printed values and the physically consistent variant)",
        "Measured range = Table 7 experiment lines. Flexural frequencies from beta_n L = 4.730, 7.853, "
        "10.996; foundation heave = sqrt(k_p / (rho A)) / 2 pi.",
    )
