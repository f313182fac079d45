# common.smk: config validation, wildcard constraints and the input functions of the
# workflow. What a campaign holds (conditions, runs, the rules that build them) is asked of
# brakefiv.campaigns.Campaigns; every output path comes from brakefiv.paths. Stage files
# (rules/<stage>.smk) hold rules only.
import copy
import os
import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate
from snakemake_interface_executor_plugins.settings import ExecMode

from brakefiv import paths
from brakefiv.campaigns import (
    WILDCARDS,
    Campaigns,
    Targets,
    check_campaigns,
    condition_settings,
)
from brakefiv.config import (
    check_config_files,
    check_job_config,
    config_digest,
    criteria_from_config,
    explain_validation_error,
    find_validation_error,
    record_planned_config,
)
from brakefiv.errors import ConfigError
from brakefiv.io import remove_stale_temporaries
from brakefiv.paths import fmt

# ---------------------------------------------------------------- validation
# the files the config came from (the --configfile files, or config/config.yaml)
CONFIG_FILES = [
    str(f) for f in (workflow.overwrite_configfiles or workflow.configfiles)
]
check_config_files(CONFIG_FILES)  # e.g. a key given twice (YAML keeps the last one)
try:
    validate(config, "../schemas/config.schema.yaml")
except WorkflowError as err:
    _verr = find_validation_error(err)
    if _verr is None:
        raise
    raise ConfigError(explain_validation_error(_verr)) from None
check_campaigns(config, os.getcwd())

# One config everywhere: every process that parses this workflow (the planner and, on a
# cluster, every job's own Snakemake) computes the digest of the config it sees. The planner
# records it when it starts its jobs (onstart); a job whose config was never planned stops
# with a named error (docs/cluster.md, "The config of a cluster job").
CONFIG_DIGEST = config_digest(config)
CONFIG_AT_DIGEST = copy.deepcopy(config)  # rig.smk fills campaign defaults in later
if workflow.exec_mode != ExecMode.DEFAULT:  # a job in its own Snakemake process
    print(
        f"brakefiv: job config sha256 {CONFIG_DIGEST} from {CONFIG_FILES}",
        file=sys.stderr,
    )
    check_job_config(config, CONFIG_DIGEST, os.getcwd())

REPO = Path(workflow.basedir)
PKG = REPO / "src" / "brakefiv"
CAMPAIGNS = config["campaigns"]


wildcard_constraints:
    **WILDCARDS,


# Scheduling priority of the chain every temperature's results wait for: its stop
# condition, identification, calibration and stop simulation (a partial rerun of one
# temperature is as long as this chain; docs/performance.md). Order only, never results.
CRITICAL_PATH = 10


def pkg(*modules):
    """Package modules a rule depends on, as input paths. Every rule with a script
    already gets the modules its script imports (declare_script_imports, below); this
    is only for code a rule uses otherwise."""
    return [str(PKG / m) for m in modules]


def resource(path):
    """A shipped input under resources/ (absolute, independent of --directory)."""
    return str(REPO / "resources" / path)


def keep_other_builds_locks():
    """Snakemake 9.27 (FilePersistence._delete_locks) removes the whole .snakemake/locks
    directory when a build ends, the locks of other builds still running in the same
    directory with it: a third build of the first one's targets was then not refused
    (docs/reliability.md). This build removes only its own lock files."""
    p = workflow.persistence
    if not (hasattr(p, "_lockfile") and hasattr(p, "_lockdir")):
        return

    def delete_own_locks():
        for lockfile in p._lockfile.values():
            if os.path.exists(lockfile):
                os.remove(lockfile)
        p._lockfile.clear()
        if os.path.isdir(p._lockdir) and not os.listdir(p._lockdir):
            os.rmdir(p._lockdir)

    p._delete_locks = delete_own_locks


def start_build():
    """The onstart hook: keep other builds' locks, record the planned config, remove the
    temporaries of killed writers."""
    keep_other_builds_locks()
    record_planned_config(CONFIG_AT_DIGEST, CONFIG_DIGEST, os.getcwd())
    print(
        f"brakefiv: planned config sha256 {CONFIG_DIGEST} from {CONFIG_FILES}",
        file=sys.stderr,
    )
    removed, kept = remove_stale_temporaries(paths.RESULTS)
    for p in removed:
        print(f"brakefiv: removed {p} (its writer is gone)", file=sys.stderr)
    if kept:
        print(
            f"brakefiv: kept {len(kept)} temporaries of live or remote writers, e.g. {kept[0]}",
            file=sys.stderr,
        )


# ---------------------------------------------------------------- campaigns
# the data settings of the condition jobs only: figure settings, the plausibility tolerances
# and the condition grouping must not rerun the preprocessing
PRE_SETTINGS = condition_settings(config["preprocess"])


def temperature_tolerance():
    """Half-width [K] of a files campaign's condition temperature (schema default if unset)."""
    from brakefiv.rig.format import TEMPERATURE_TOLERANCE

    return config["preprocess"].get("temperature_tolerance", TEMPERATURE_TOLERANCE)


# A files campaign's conditions and runs are those of its validated index, written by the
# rig_index checkpoint (check_campaign reads every file); parsing only lists names. The
# functions below that need them are called from input and params functions only.
_INDEX_CACHE = {}


def files_index(campaign):
    """The rig_index checkpoint's index.json of a files campaign, as a dict.

    Raises Snakemake's IncompleteCheckpointException until the checkpoint has run: the
    job whose input function asks waits for it (and for nothing else of the campaign).
    """
    import json

    path = Path(checkpoints.rig_index.get(campaign=campaign).output[0])
    st = path.stat()
    key = (str(path), st.st_mtime_ns, st.st_size)
    if key not in _INDEX_CACHE:
        _INDEX_CACHE[key] = json.loads(path.read_text())
    return _INDEX_CACHE[key]


CAMP = Campaigns(CAMPAIGNS, files_index)
FILES_CAMPAIGNS = CAMP.files

# the names other rule files use (brakefiv.campaigns.Campaigns has the documentation)
is_files = CAMP.is_files
files_conditions = CAMP.files_conditions
conditions = CAMP.conditions
temperatures = CAMP.temperatures
condition_runs = CAMP.condition_runs
stop_speed = CAMP.stop_speed
stop_temperatures = CAMP.stop_temperatures
drag_speeds = CAMP.drag_speeds
condition_groups = CAMP.condition_groups
files_condition_groups = CAMP.files_condition_groups
stop_groups = CAMP.stop_groups
condition_files = CAMP.condition_files
sim_stop_temps = CAMP.stop_temperatures


def files_index_ready(wildcards):
    """Input function: no file, but a job of a files campaign whose params (not its
    inputs) come from the index waits for the campaign's rig_index checkpoint."""
    if is_files(wildcards.campaign):
        files_index(wildcards.campaign)
    return []


# ---------------------------------------------------------------- paths
RIG = paths.RIG
TRUTH = paths.TRUTH
RIG_INDEX = paths.RIG_INDEX
PRE_RUN = paths.PRE_RUN
PRE_COND = paths.PRE_COND
CONDITION_LOG = paths.CONDITION_LOG
PRE_RUN_DIR = paths.PRE_RUN_DIR


def files_condition_paths(wildcards):
    """The rig files of one condition of a files campaign, in run order (from its index)."""
    return CAMP.files_condition_paths(
        wildcards.campaign, wildcards.temp, wildcards.mode, wildcards.speed
    )


def run_preprocessed(wildcards):
    """Input function: all per-run preprocessed files of one condition."""
    runs = condition_runs(
        wildcards.campaign, wildcards.temp, wildcards.mode, wildcards.speed
    )
    return [PRE_RUN.format(run=r, **wildcards) for r in runs]


# ------------------------------------------------ condition jobs (docs/performance.md)
# The job unit is the condition: one job generates (synthetic) or reads (files) and
# preprocesses every run of one campaign x temperature x mode x speed; the grouping of
# conditions into rules is Campaigns.condition_groups / files_condition_groups.
def files_condition_inputs(wildcards):
    """Input function: the rig files of one condition of a files campaign, in run order."""
    files = files_condition_paths(wildcards)
    if not files:
        raise ValueError(
            f"campaign {wildcards.campaign!r} has no runs for T={wildcards.temp} degC, "
            f"{wildcards.mode}, {wildcards.speed} km/h (see {RIG_INDEX.format(**wildcards)})"
        )
    return files


def files_runs(wildcards):
    """Params function: the run ids of one condition of a files campaign."""
    return condition_runs(
        wildcards.campaign, wildcards.temp, wildcards.mode, wildcards.speed
    )


def files_run_digests(wildcards):
    """Params function: the content digests of a files condition's rig files (from the
    index): a file replaced by another with an older modification time still reruns it.
    """
    return CAMP.files_run_digests(
        wildcards.campaign, wildcards.temp, wildcards.mode, wildcards.speed
    )


def files_run_outputs(wildcards):
    """Params function: the PRE_RUN files (inside PRE_RUN_DIR) of a files condition."""
    return [PRE_RUN.format(run=r, **wildcards) for r in files_runs(wildcards)]


def condition_run_settings(runs):
    """Params function: the virtual-rig settings of every run of a condition (only
    this temperature's and this mode's settings: editing one reruns only its conditions).
    """

    def fn(wildcards):
        return [
            run_settings(
                CAMPAIGNS[wildcards.campaign],
                float(wildcards.temp),
                wildcards.mode,
                float(wildcards.speed),
                int(r),
            )
            for r in runs
        ]

    return fn


def condition_run_outputs(campaigns=None):
    """Every per-run output of the condition jobs (rig and truth files of synthetic
    campaigns, PRE_RUN files; a files campaign's PRE_RUN_DIR), requested by the default
    target; a job whose outputs change (a new run) reruns only when one of its new outputs
    is requested (Snakemake compares params and inputs only while every output has its
    metadata). Default: the synthetic campaigns (parse time); a files campaign's come
    through its checkpoint (:func:`files_targets`)."""
    return CAMP.condition_run_outputs(campaigns)


# ---------------------------------------------------------------- targets
TARGETS = Targets()
register_targets = TARGETS.register
targets_of = TARGETS.of


def all_targets():
    """Parse-time targets of the default target: the synthetic campaigns' and the
    campaign-independent ones (a files campaign's come from files_targets)."""
    return targets_of(CAMP.synthetic)


def files_targets():
    """Input functions of the default target, one per files campaign (named items, so that an
    unfinished or failed rig_index checkpoint holds back only its own campaign)."""

    def targets(campaign):
        return lambda wildcards: targets_of([campaign], False) + condition_run_outputs(
            [campaign]
        )

    return {f"files_campaign_{i}": targets(c) for i, c in enumerate(FILES_CAMPAIGNS)}


def _dir_targets(directory):
    return targets_of([directory] if directory in CAMPAIGNS else [])


# ---------------------------------------------------------------- report
MANIFEST = paths.MANIFEST


def results_dir_outputs(wildcards):
    """Every registered final output under results/<campaign>/ (manifest excluded)."""
    prefix = f"results/{wildcards.campaign}/"
    return [
        t
        for t in _dir_targets(wildcards.campaign)
        if t.startswith(prefix) and not t.endswith("MANIFEST.sha256")
    ]


def output_patterns():
    """Regular expressions of every output of every rule (the manifest hashes only these)."""
    from snakemake.io import regex_from_filepattern

    return sorted(
        {regex_from_filepattern(str(f)) for r in workflow.rules for f in r.output}
    )


@register_targets
def _manifest_targets(campaigns):
    return [MANIFEST.format(campaign=c) for c in campaigns]


@register_targets
def _manifest_paperb_target():
    if config.get("paperB", {}).get("enabled", False):
        return [paths.PAPERB_MANIFEST]
    return []


def scorecard_stop_files():
    """temperature -> preprocessed stop condition of the scorecard campaign."""
    c = config["report"]["scorecard_campaign"]
    return {
        t: PRE_COND.format(campaign=c, temp=t, mode="stop", speed=stop_speed(c, t))
        for t in stop_temperatures(c)
    }


def scorecard_inputs(wildcards):
    """Every final output of the scorecard campaign and of paper B."""
    c = config["report"]["scorecard_campaign"]
    prefixes = (f"results/{c}/", "results/paperB/", "results/plausible/")
    outs = [
        t
        for t in _dir_targets(c)
        if t.startswith(prefixes) and not t.endswith("MANIFEST.sha256")
    ]
    return outs + list(scorecard_stop_files().values())


@register_targets
def _scorecard_targets():
    return [paths.REPRODUCTION_MD, paths.REPRODUCTION_CSV]


# ---------------------------------------------------------------- simulate
SIM_FRICTION = paths.SIM_FRICTION
SIM_CONST = paths.SIM_CONST
SIM_STOP = paths.SIM_STOP
SIM_VIB = paths.SIM_VIB
SIM_CAMPAIGN = paths.SIM_CAMPAIGN
SIM_FIG = paths.SIM_FIG
SIM_DRAGS = paths.SIM_DRAGS
CAL_FRICTION = paths.CAL_FRICTION
CAL_VALIDATION = paths.CAL_VALIDATION
SIM_SPEEDS = [
    fmt(config["simulate"]["constant"]["high_speed"]),
    fmt(config["simulate"]["constant"]["low_speed"]),
]
SIM_FIGURES = {
    "paperA_fig10": "fig10",
    "paperA_fig11": "fig11",
    "paperA_fig12": "fig12",
    "paperA_fig13": "fig13",
    "paperA_fig14": "fig14",
    "paperA_fig15": "fig15",
    "stability_map": "stability",
    "bifurcation": "bifurcation",
}
SIM_MODULES = (
    "simulate/adhesion.py",
    "simulate/model.py",
    "simulate/kernel.py",
    "simulate/runs.py",
    "paperb/disc.py",  # the model's clamp-force forcing is paper B's travelling wave
    "laws.py",
    "units.py",
)


def sim_cfg(*keys):
    """The parts of the simulate config a rule uses (params changes rerun only what they affect)."""
    return {k: config["simulate"][k] for k in keys}


def sim_stop_condition(wildcards):
    v = stop_speed(wildcards.campaign, wildcards.temp)
    if v is None:
        raise ValueError(
            f"campaign {wildcards.campaign!r} has no stop condition at T={wildcards.temp} degC"
        )
    return PRE_COND.format(
        campaign=wildcards.campaign, temp=wildcards.temp, mode="stop", speed=v
    )


def sim_vibration(wildcards):
    """The stop's vibration calibration, if calibrate.enabled (else no input)."""
    if not config["calibrate"]["enabled"]:
        return []
    return SIM_VIB.format(campaign=wildcards.campaign, temp=wildcards.temp)


def sim_friction_all(wildcards):
    return [
        SIM_FRICTION.format(campaign=wildcards.campaign, temp=t)
        for t in sim_stop_temps(wildcards.campaign)
    ]


def sim_const_all(speed):
    def fn(wildcards):
        return [
            SIM_CONST.format(campaign=wildcards.campaign, temp=t, speed=speed)
            for t in sim_stop_temps(wildcards.campaign)
        ]

    return fn


def sim_stops_all(wildcards):
    return [
        SIM_STOP.format(campaign=wildcards.campaign, temp=t)
        for t in sim_stop_temps(wildcards.campaign)
    ]


def sim_figure_inputs(wildcards, fig):
    """Named inputs of one figure rule (only what the figure draws)."""
    c = wildcards.campaign
    need = {
        "fig10": {},
        "fig11": {"stops": sim_stops_all(wildcards)},
        # Figs 12-15: the most claim-consistent plausible set (docs/plausible-space.md)
        "fig12": {"best": PLAUSIBLE_BEST},
        "fig13": {"best": PLAUSIBLE_BEST},
        "fig14": {"best": PLAUSIBLE_BEST},
        "fig15": {"best": PLAUSIBLE_BEST},
        "stability": {"stability": SIM_CAMPAIGN.format(campaign=c, kind="stability")},
        "bifurcation": {
            "bifurcation": SIM_CAMPAIGN.format(campaign=c, kind="bifurcation")
        },
    }[fig]
    return {
        **need,
        "code": pkg(
            "figures/dynamics.py", "figures/style.py", "simulate/adhesion.py", "laws.py"
        ),
    }


@register_targets
def _calibrate_targets(campaigns):
    """The calibration's validation document of every temperature with a stop."""
    if not config["calibrate"]["enabled"]:
        return []
    return [
        CAL_VALIDATION.format(campaign=c, temp=t)
        for c in campaigns
        for t in sim_stop_temps(c)
    ]


@register_targets
def _simulate_targets(campaigns):
    """Every campaign has identification inputs (one params.json per temperature)."""
    out = []
    for c in campaigns:
        if not sim_stop_temps(c):
            continue
        names = [n for n in SIM_FIGURES if n != "paperA_fig11" or sim_stop_temps(c)]
        out += [SIM_FIG.format(campaign=c, name=n) for n in names]
        out.append(paths.CLAIMS_CSV.format(campaign=c))
        out.append(paths.CLAIMS_MD.format(campaign=c))
    return out


# ------------------------------------------------ simulate: plausible parameter space
# Paper A sec. 4.2 over the plausible space (docs/plausible-space.md); campaign independent
# (paper A's Table 1 laws), one job per reading so that the readings run in parallel and a
# change of one reading's factors reruns only that reading.
PLAUSIBLE = paths.PLAUSIBLE
PLAUSIBLE_READING = paths.PLAUSIBLE_READING
PLAUSIBLE_CLAIMS = paths.PLAUSIBLE_CLAIMS
PLAUSIBLE_CLAIMS_MD = paths.PLAUSIBLE_CLAIMS_MD
PLAUSIBLE_BEST_JSON = paths.PLAUSIBLE_BEST_JSON
PLAUSIBLE_BEST = paths.PLAUSIBLE_BEST
PLAUSIBLE_FIG = paths.PLAUSIBLE_FIG
PLAUSIBLE_MODULES = (*SIM_MODULES, "simulate/plausible.py", "simulate/claims.py")


def plausible_readings():
    """Reading names <beta split>-<velocity reading>-<adhesion branch>, in config order."""
    pc = config["simulate"]["plausible"]
    return [
        f"{s}-{v}-{b}"
        for s in pc["beta_splits"]
        for v in pc["velocity_readings"]
        for b in pc["branches"]
    ]


def plausible_reading_cfg():
    """The config one reading's job uses (a verdict threshold change reruns no reading)."""
    sim = config["simulate"]
    pc = sim["plausible"]
    keep = (
        "seed",
        "samples",
        "beta_splits",
        "velocity_readings",
        "branches",
        "ranges",
        "run",
    )
    return {
        "train": {"discs": sim["train"]["discs"]},
        "numerics": sim["numerics"],
        "constant": sim["constant"],
        "claims": {"rms_floor": sim["claims"]["rms_floor"]},
        "plausible": {k: pc[k] for k in keep},
    }


@register_targets
def _plausible_targets():
    return [
        PLAUSIBLE_CLAIMS,
        PLAUSIBLE_CLAIMS_MD,
        PLAUSIBLE_BEST,
        PLAUSIBLE_FIG,
        paths.PLAUSIBLE_MANIFEST,
    ]


# ---------------------------------------------------------------- diagnose
DIAGNOSIS = paths.DIAGNOSIS
DIAGNOSIS_FIGURES = ("residuals_mu_v", "residuals_vibration", "gains")


def diagnose_params_files(wildcards):
    if not config["diagnose"]["baseline_from_identify"]:
        return []
    return [
        paths.ID_PARAMS.format(campaign=wildcards.campaign, temp=t)
        for t in sim_stop_temps(wildcards.campaign)
    ]


def diagnose_sim_temperatures(campaign):
    """Temperatures whose baseline stop simulation (simulate stage, SIM_STOP) is compared."""
    if not config["diagnose"]["use_simulation"]:
        return []
    return [float(t) for t in stop_temperatures(campaign)]


def diagnose_sim_files(wildcards):
    return [
        SIM_STOP.format(campaign=wildcards.campaign, temp=fmt(t))
        for t in diagnose_sim_temperatures(wildcards.campaign)
    ]


@register_targets
def _diagnose_targets(campaigns):
    out = []
    for c in campaigns:
        out += [
            paths.DIAGNOSIS_JSON.format(campaign=c),
            paths.DIAGNOSIS_MD.format(campaign=c),
        ]
        out += [
            paths.DIAGNOSIS_FIGURE.format(campaign=c, name=n) for n in DIAGNOSIS_FIGURES
        ]
    return out


# ---------------------------------------------------------------- code inputs
def declare_script_imports():
    """Declare, as inputs of every rule with a script, the package modules that script
    imports, transitively (brakefiv.deps): editing a module reruns exactly the rules
    whose code it is part of. Called by the Snakefile after every rule is defined."""
    from brakefiv.deps import module_closure

    for r in workflow.rules:
        if r.script is None:
            continue
        script = Path(r.basedir.get_path_or_uri(secret_free=True)) / r.script
        # a step without inputs has no input modifier yet (cluster.smk sets one likewise)
        if r.input_modifier is None:
            r.input_modifier = workflow.modifier.path_modifier
        r.set_input(imports=module_closure(script, REPO / "src"))
