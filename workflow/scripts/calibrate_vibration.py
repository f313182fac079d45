"""Rule calibrate_vibration: pad mode, damping and stochastic forcing of one stop condition."""

import os

# one BLAS thread (Snakemake sets OPENBLAS_NUM_THREADS to the rule's threads, which the job uses
# as processes): the calibration's matrices are small and OpenBLAS's threads spin on them, 7x
# the CPU of one thread for the same result (docs/performance.md); set before numpy loads
os.environ["OPENBLAS_NUM_THREADS"] = "1"
import brakefiv.runlog  # noqa: E402
from brakefiv.calibrate.stage import calibrate_vibration  # noqa: E402
from brakefiv.io import write_json  # noqa: E402

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p = snakemake.input, snakemake.params  # noqa: F821
    doc = calibrate_vibration(i.pre, i.friction, dict(p.cfg), p.campaign, int(snakemake.threads))  # noqa: F821
    t = doc["tangential"]
    log.info(
        "T=%s degC: %s; f_n %.4g Hz, structural zeta %.3g, family %s, min zeta_eff %.3g",
        doc["ambient_temperature"],
        doc["status"] + ("" if doc["status"] == "ok" else f" ({'; '.join(doc['reasons'])})"),
        t["frequency"],
        t["structural_damping_ratio"],
        t["family"],
        t["min_effective_damping_ratio"],
    )
    write_json(snakemake.output[0], doc)  # noqa: F821
