"""Rule calibrate_friction: the friction law of a stop condition's training runs."""

import os

# one BLAS thread (Snakemake sets OPENBLAS_NUM_THREADS to the rule's threads, which the job uses
# as processes): the calibration's matrices are small and OpenBLAS's threads spin on them, 7x
# the CPU of one thread for the same result (docs/performance.md); set before numpy loads
os.environ["OPENBLAS_NUM_THREADS"] = "1"
import brakefiv.runlog  # noqa: E402
from brakefiv.calibrate.stage import calibrate_friction  # noqa: E402
from brakefiv.io import write_json  # noqa: E402

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p = snakemake.input, snakemake.params  # noqa: F821
    doc = calibrate_friction(i.pre, dict(p.identify), dict(p.cfg), p.campaign)
    log.info(
        "T=%s degC: %s on runs %s, R2 %.4g %%",
        doc["temperature"],
        doc["params"],
        doc["training_runs"],
        doc["fit"]["r2_pct"],
    )
    write_json(snakemake.output[0], doc)  # noqa: F821
