"""Rule identify_table1: paper A Table 1 reproduction (paper, ours with spread, truth) and methods table."""

from brakefiv.identify.tables import read_paper_table, table1_outputs
from brakefiv.io import read_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    summaries = {
        t: read_json(p) for t, p in zip(snakemake.params.temps, snakemake.input.summaries, strict=True)
    }
    table1_outputs(
        summaries,
        read_paper_table(snakemake.input.paper),
        list(snakemake.input.truth),
        dict(snakemake.output),
        snakemake.wildcards.campaign,
    )
