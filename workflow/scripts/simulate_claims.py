"""Rule simulate_claims: table of paper A claims (secs 4.2, 5) tested on our runs."""

import brakefiv.runlog
from brakefiv.io import write_csv, write_text
from brakefiv.simulate.stage import claims_table

with brakefiv.runlog.job_log(snakemake.log[0]):  # noqa: F821
    p = snakemake.params  # noqa: F821
    df, md = claims_table(
        dict(snakemake.input.items()), p.cfg, [float(t) for t in p.temps], [float(t) for t in p.stop_temps]
    )  # noqa: F821
    write_csv(df, snakemake.output.csv)  # noqa: F821
    write_text(snakemake.output.md, md)  # noqa: F821
