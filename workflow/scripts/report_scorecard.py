"""Rule scorecard: results/REPRODUCTION.md + .csv from the pipeline's outputs."""

from pathlib import Path

from brakefiv.io import write_csv, write_text
from brakefiv.report import scorecard
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]) as log:
    src = scorecard.Sources(
        campaign=snakemake.params.campaign,
        results=Path(snakemake.output.md).parent,
        resources=Path(snakemake.params.resources),
        stop_files=dict(snakemake.params.stop_files),
        criteria=dict(snakemake.params.criteria),
        campaign_source=snakemake.params.campaign_source,
    )
    rows = scorecard.build(src)
    write_csv(scorecard.to_frame(rows), snakemake.output.csv)
    write_text(snakemake.output.md, scorecard.to_markdown(rows, src.campaign))
    log.info("%d scorecard rows", len(rows))
