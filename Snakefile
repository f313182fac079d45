# brakefiv: friction-induced vibration of brakes, reproduced end to end.
# Paper A: Wang et al. (2026), Lubricants 14(6) 236. Paper B: Hassan et al. (2016), ARPN JEAS 11(17).
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")


# The config is the --configfile files of the command line (merged in their order), or
# config/config.yaml when none is given: a job that a cluster executor starts in its own
# Snakemake process gets the same --configfile files, so it sees the planner's config
# (docs/cluster.md). Absolute, so that --directory elsewhere still finds the default.
if not workflow.overwrite_configfiles:

    configfile: str(Path(workflow.basedir) / "config" / "config.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/rig.smk"
include: "workflow/rules/preprocess.smk"
include: "workflow/rules/identify.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/paperb.smk"
include: "workflow/rules/diagnose.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/cluster.smk"


# every rule's code inputs, derived from what its script imports (common.smk)
declare_script_imports()


onstart:
    start_build()


rule all:
    default_target: True
    input:
        all_targets(),
        condition_run_outputs(),
        # a files campaign's targets, once its rig_index checkpoint has grouped its runs
        **files_targets(),
