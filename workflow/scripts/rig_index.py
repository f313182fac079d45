"""Validate every rig file of a files campaign, format and plausibility, and write its
index (rule rig_index)."""

import brakefiv.runlog
from brakefiv.io import write_json
from brakefiv.preprocess.plausibility import Limits, accept_campaign
from brakefiv.preprocess.settings import Settings

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    p = snakemake.params
    index = accept_campaign(
        p.path,
        Settings.from_config(p.settings),
        Limits.from_config(p.plausibility),
        dict(p.accept),
        p.temperature_tolerance,
    )
    index["campaign"] = p.campaign
    index["path"] = str(p.path)
    for w in index["plausibility"]["accepted"]:
        log.warning(
            "accepted implausible data [%s] %s: %s (reason: %s)",
            w["check"],
            w["file"],
            w["found"],
            w["accepted_because"],
        )
    log.info("%d conditions validated", len(index["conditions"]))
    write_json(snakemake.output[0], index)
