"""Green's-function verification numbers per pad variant (rule paperb_verify)."""

import brakefiv.runlog
from brakefiv.paperb.stage import run_verification, write_table

with brakefiv.runlog.job_log(snakemake.log[0]):
    i, o = snakemake.input, snakemake.output
    df = run_verification(i.pad, i.points, snakemake.params.cfg)
    write_table(
        df,
        o.csv,
        o.md,
        "Paper B dynamic Green's function: closed form (eq. 14) against the modal sum and conditions",
        "Closed form vs modal sum relative to max |G| per frequency; tests/test_paperb_greens.py "
        "assert these.",
    )
