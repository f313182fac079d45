"""Linear stability of the virtual rig's pad tangential mode over speed (rule rig_stability, truth side)."""

import brakefiv.runlog
from brakefiv.rig.stability import stability_outputs

with brakefiv.runlog.job_log(snakemake.log[0]):
    stability_outputs(snakemake.params.campaign, snakemake.output[0])
