"""Generate one virtual-rig run: the rig file and its separate truth file (rule rig_run)."""

import brakefiv.runlog
from brakefiv.io import write_json
from brakefiv.rig.format import write_rig
from brakefiv.rig.virtual import simulate_run

with brakefiv.runlog.job_log(snakemake.log[0]) as log:
    p = snakemake.params
    ds, truth = simulate_run(p.settings, p.mode, p.speed, p.run, p.campaign)
    log.info("%s run %d: %d samples, %.2f s", p.mode, p.run, truth["samples"], truth["duration"])
    write_rig(ds, snakemake.output.rig)
    write_json(snakemake.output.truth, truth)
