"""Rule calibrate_validation: the calibrated baseline scored out of sample (validation.json)."""

import os

# one BLAS thread (Snakemake sets OPENBLAS_NUM_THREADS to the rule's threads, which the job uses
# as processes): the calibration's matrices are small and OpenBLAS's threads spin on them, 7x
# the CPU of one thread for the same result (docs/performance.md); set before numpy loads
os.environ["OPENBLAS_NUM_THREADS"] = "1"
import brakefiv.runlog  # noqa: E402
from brakefiv.calibrate.condition import read_calibration  # noqa: E402
from brakefiv.calibrate.validate import validation  # noqa: E402
from brakefiv.io import write_json  # noqa: E402

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p = snakemake.input, snakemake.params  # noqa: F821
    cal = read_calibration(i.calibration)
    doc = validation(cal, i.friction, i.pre, i.stop, i.drags, dict(p.cfg), p.campaign, p.source)
    for c in doc["criteria"]:
        log.info(
            "%s: %s %s (threshold %s; nulls %s)", c["id"], c["value"], c["unit"], c["threshold"], c["nulls"]
        )
    write_json(snakemake.output[0], doc)  # noqa: F821
