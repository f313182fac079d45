"""Rule identify_consistency: paper A Table 1 checked against the paper's own statements."""

from brakefiv.identify.tables import consistency_outputs, read_paper_table
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    consistency_outputs(
        read_paper_table(snakemake.input.paper),
        snakemake.params.settings,
        dict(snakemake.output),
        tuple(snakemake.params.beta_box),
    )
