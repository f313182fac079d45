"""Rule simulate_plausible_claims: fraction of the plausible space where each claim holds."""

import brakefiv.runlog
from brakefiv.io import write_csv, write_json, write_text
from brakefiv.simulate.plausible import (
    best_set,
    claim_fractions,
    dropped_claims,
    open_readings,
    reading_summary,
    to_markdown,
)

with brakefiv.runlog.job_log(snakemake.log[0]):  # noqa: F821
    p = snakemake.params  # noqa: F821
    dss = open_readings(list(snakemake.input.readings))  # noqa: F821
    df = claim_fractions(dss, p.cfg)
    best = best_set(dss, p.cfg)
    dropped = dropped_claims(p.cfg, int(dss[0]["temperature"].size))
    write_csv(df, snakemake.output.csv)  # noqa: F821
    write_json(snakemake.output.best, best)  # noqa: F821
    write_text(snakemake.output.md, to_markdown(df, best, reading_summary(dss, p.cfg), dropped))  # noqa: F821
