"""Validate every rig file of a files campaign and write its index (rule rig_index)."""

import brakefiv.runlog
from brakefiv.io import write_json
from brakefiv.rig.format import check_campaign

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    index = check_campaign(snakemake.params.path)
    index["campaign"] = snakemake.params.campaign
    index["path"] = str(snakemake.params.path)
    log.info("%d conditions validated", len(index["conditions"]))
    write_json(snakemake.output[0], index)
