"""Validate every rig file of a files campaign, format and plausibility, and write its
index (rule rig_index)."""

from pathlib import Path

import brakefiv.io
import brakefiv.runlog
from brakefiv.campaigns import stale_outputs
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
    for entry in index["files"]["skipped"]:
        log.warning("skipped %s: %s", entry["path"], entry["reason"])
    log.info(
        "%d files read, %d entries skipped; %d conditions validated",
        index["files"]["read"],
        len(index["files"]["skipped"]),
        len(index["conditions"]),
    )
    write_json(snakemake.output[0], index)
    # outputs of conditions that are gone from the directory (their only run was removed)
    results = Path(snakemake.output[0]).parents[2]
    for stale in stale_outputs(results, p.campaign, index):
        log.warning("removed %s: its condition is no longer in the campaign", stale)
        brakefiv.io.remove_output(stale)
