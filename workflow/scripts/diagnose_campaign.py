"""Rule diagnose: preprocessed condition files + baseline outputs -> diagnosis.json/.md + residuals.nc."""

import brakefiv.runlog
from brakefiv.diagnose.document import diagnose_campaign
from brakefiv.io import write_json, write_netcdf, write_text

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    sims = dict(zip(snakemake.params.sim_temperatures, snakemake.input.simulation, strict=True))
    doc, resid, md = diagnose_campaign(
        snakemake.wildcards.campaign,
        list(snakemake.input.conditions),
        list(snakemake.input.params),
        sims,
        dict(snakemake.params.cfg),
        dict(snakemake.params.model),
        dict(zip(snakemake.params.drag_temperatures, snakemake.input.drags, strict=True)),
    )
    log.info("named causes: %s", [f["cause"] for f in doc["findings"]])
    write_netcdf(resid, snakemake.output.residuals)
    write_json(snakemake.output.json, doc)
    write_text(snakemake.output.md, md)
