"""Rule calibrate_vibration: pad mode and stochastic forcing of one stop condition."""

import brakefiv.runlog
from brakefiv.io import write_json
from brakefiv.simulate.stage import calibrate_vibration

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p = snakemake.input, snakemake.params  # noqa: F821
    doc = calibrate_vibration(
        i.params,
        i.pre,
        dict(p.cfg),
        p.campaign,
        int(p.heldout_every),
        int(snakemake.threads),  # noqa: F821
    )
    t = doc["tangential"]
    log.info(
        "T=%s degC: f_n %.4g Hz, zeta %.3g (structural %.3g), S0 %.3g m2 s-4 Hz-1, b %.3g",
        doc["ambient_temperature"],
        t["frequency"],
        t["damping_ratio"],
        t["structural_damping_ratio"],
        t["forcing_level"],
        t["speed_exponent"],
    )
    write_json(snakemake.output[0], doc)  # noqa: F821
