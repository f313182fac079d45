# common.smk: config validation, campaign enumeration, wildcard constraints and
# every input function of the workflow. Stage files (rules/<stage>.smk) hold rules only.
import math
import re
from pathlib import Path

import numpy as np

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from brakefiv.config import (
    criteria_from_config,
    explain_validation_error,
    find_validation_error,
)
from brakefiv.errors import ConfigError
from brakefiv.io import remove_stale_temporaries

try:
    validate(config, "../schemas/config.schema.yaml")
except WorkflowError as err:
    _verr = find_validation_error(err)
    if _verr is None:
        raise
    raise ConfigError(explain_validation_error(_verr)) from None

REPO = Path(workflow.basedir)
PKG = REPO / "src" / "brakefiv"
CAMPAIGNS = config["campaigns"]
if config["report"]["scorecard_campaign"] not in CAMPAIGNS:
    raise ConfigError(
        f"invalid config: key 'report.scorecard_campaign': campaign "
        f"{config['report']['scorecard_campaign']!r} is not in 'campaigns' "
        f"({', '.join(CAMPAIGNS)})"
    )


wildcard_constraints:
    campaign=r"[A-Za-z][A-Za-z0-9_\-]*",
    temp=r"-?\d+(\.\d+)?",
    speed=r"\d+(\.\d+)?",
    mode=r"stop|drag",
    run=r"\d+",
    seed=r"\d+",


# Scheduling priority of the chain every temperature's results wait for: its stop
# condition, identification, calibration and stop simulation (a partial rerun of one
# temperature is as long as this chain; docs/performance.md). Order only, never results.
CRITICAL_PATH = 10


def fmt(x):
    """Number -> wildcard string: 20 -> '20', -20.0 -> '-20', 12.5 -> '12.5', 1e-7 -> '0.0000001'."""
    x = float(x)
    if x.is_integer():
        return str(int(x))
    return np.format_float_positional(x, trim="-")


def pkg(*modules):
    """Package modules a rule depends on, as input paths. Every rule with a script
    already gets the modules its script imports (declare_script_imports, below); this
    is only for code a rule uses otherwise."""
    return [str(PKG / m) for m in modules]


def resource(path):
    """A shipped input under resources/ (absolute, independent of --directory)."""
    return str(REPO / "resources" / path)


# ---------------------------------------------------------------- campaigns
# the data settings of the condition jobs only: figure settings, the plausibility tolerances
# and the condition grouping must not rerun the preprocessing
PRE_SETTINGS = {
    k: v
    for k, v in config["preprocess"].items()
    if k not in ("figures", "plausibility", "temperature_tolerance")
}


def temperature_tolerance():
    """Half-width [K] of a files campaign's condition temperature (schema default if unset)."""
    from brakefiv.rig.format import TEMPERATURE_TOLERANCE

    return config["preprocess"].get("temperature_tolerance", TEMPERATURE_TOLERANCE)


def is_files(campaign):
    return CAMPAIGNS[campaign]["source"] == "files"


FILES_CAMPAIGNS = [c for c in CAMPAIGNS if is_files(c)]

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


def files_index_ready(wildcards):
    """Input function: no file, but a job of a files campaign whose params (not its
    inputs) come from the index waits for the campaign's rig_index checkpoint."""
    if is_files(wildcards.campaign):
        files_index(wildcards.campaign)
    return []


def files_conditions(campaign):
    """[(temp, mode, speed, [rig file paths in run order])] of a files campaign's index."""
    return [
        (
            fmt(c["ambient_temperature"]),
            c["test_mode"],
            fmt(c["nominal_speed"]),
            [r["path"] for r in c["runs"]],
        )
        for c in files_index(campaign)["conditions"]
    ]


def conditions(campaign):
    """List of (temp, mode, speed, [run ids]) of a campaign, all as wildcard strings."""
    c = CAMPAIGNS[campaign]
    if is_files(campaign):
        return [
            (t, mode, v, [str(i) for i in range(1, len(files) + 1)])
            for t, mode, v, files in files_conditions(campaign)
        ]
    out = []
    for tcfg in c["temperatures"]:
        t = fmt(tcfg["ambient"])
        stops = c["stops"]
        if stops["runs"] > 0:
            out.append(
                (
                    t,
                    "stop",
                    fmt(stops["speed"]),
                    [str(r) for r in range(1, stops["runs"] + 1)],
                )
            )
        drags = c["drags"]
        for v in drags["speeds"]:
            if drags["runs"] > 0:
                out.append(
                    (t, "drag", fmt(v), [str(r) for r in range(1, drags["runs"] + 1)])
                )
    return out


def temperatures(campaign):
    """Ambient temperatures of a campaign (wildcard strings), in config/file order."""
    seen = []
    for t, _, _, _ in conditions(campaign):
        if t not in seen:
            seen.append(t)
    return seen


def condition_runs(campaign, temp, mode, speed):
    for t, m, v, runs in conditions(campaign):
        if (t, m, v) == (temp, mode, speed):
            return runs
    return []


def stop_speed(campaign, temp):
    """Nominal speed (wildcard string) of the stops at a temperature, or None."""
    for t, m, v, _ in conditions(campaign):
        if t == temp and m == "stop":
            return v
    return None


def stop_temperatures(campaign):
    """Temperatures (wildcard strings) that have a stop condition: what is identified,
    simulated and compared with the rig's stops."""
    return [t for t in temperatures(campaign) if stop_speed(campaign, t) is not None]


def drag_speeds(campaign, temp):
    return [v for t, m, v, _ in conditions(campaign) if t == temp and m == "drag"]


# ---------------------------------------------------------------- paths
RIG = "results/{campaign}/rig/T{temp}/{mode}_v{speed}/run{run}.nc"
TRUTH = "results/{campaign}/truth/T{temp}/{mode}_v{speed}/run{run}.json"
RIG_INDEX = "results/{campaign}/rig/index.json"
PRE_RUN = "results/{campaign}/preprocessed/runs/T{temp}/{mode}_v{speed}/run{run}.nc"
PRE_COND = "results/{campaign}/preprocessed/T{temp}/{mode}_v{speed}.nc"


def files_condition_paths(wildcards):
    """The rig files of one condition of a files campaign, in run order (from its index)."""
    for t, m, v, files in files_conditions(wildcards.campaign):
        if (t, m, v) == (wildcards.temp, wildcards.mode, wildcards.speed):
            return files
    return []


def run_preprocessed(wildcards):
    """Input function: all per-run preprocessed files of one condition."""
    runs = condition_runs(
        wildcards.campaign, wildcards.temp, wildcards.mode, wildcards.speed
    )
    return [PRE_RUN.format(run=r, **wildcards) for r in runs]


# ------------------------------------------------ condition jobs (docs/performance.md)
# The job unit is the condition: one job generates (synthetic) or reads (files) and
# preprocesses every run of one campaign x temperature x mode x speed. A rule's outputs
# are fixed lists, so the conditions of a synthetic campaign are grouped into rules whose
# conditions have the same runs; each rule's wildcard constraints select exactly its
# conditions. A files campaign's runs are known only after its rig_index checkpoint: one
# rule per campaign and mode writes the condition's runs into a directory (PRE_RUN_DIR).
CONDITION_LOG = "results/{campaign}/logs/condition/T{temp}/{mode}_v{speed}.log"
PRE_RUN_DIR = "results/{campaign}/preprocessed/runs/T{temp}/{mode}_v{speed}"


def _rule_part(s):
    return re.sub(r"\W", "_", str(s).replace("-", "m").replace(".", "p"))


def _unique(name, names):
    while name in names:
        name = f"{name}_"
    names.add(name)
    return name


# names of the condition rules of the files campaigns (taken first, the synthetic ones yield)
_FILES_CONDITION_RULES = {}
for _c in FILES_CAMPAIGNS:
    for _mode in ("stop", "drag"):
        _FILES_CONDITION_RULES[
            _unique(
                f"condition_{_rule_part(f'{_c}_{_mode}')}", set(_FILES_CONDITION_RULES)
            )
        ] = (_c, _mode)


def condition_groups():
    """Rules of the condition jobs of the synthetic campaigns: [(rule name, campaign,
    wildcard constraints, run ids)].

    One rule per campaign and mode when all its conditions have the same runs, else one
    rule per condition (for files campaigns see files_condition_groups).
    """
    groups, names = [], set(_FILES_CONDITION_RULES)
    for c in CAMPAIGNS:
        if is_files(c):
            continue
        conds = conditions(c)
        for mode in ("stop", "drag"):
            cm = [x for x in conds if x[1] == mode]
            runsets = {tuple(x[3]) for x in cm}
            if len(runsets) == 1:
                parts = [(f"{c}_{mode}", {"mode": mode}, list(runsets.pop()))]
            else:
                parts = [
                    (
                        f"{c}_T{t}_{mode}_v{v}",
                        {"temp": re.escape(t), "mode": mode, "speed": re.escape(v)},
                        list(runs),
                    )
                    for t, _, v, runs in cm
                ]
            for label, constraints, runs in parts:
                name = _unique(f"condition_{_rule_part(label)}", names)
                constraints = {"campaign": re.escape(c), **constraints}
                groups.append((name, c, constraints, runs))
    return groups


def files_condition_groups():
    """Rules of the condition jobs of the files campaigns: [(rule name, wildcard
    constraints)], one per campaign and mode (the runs come from the index at job time).
    """
    return [
        (name, {"campaign": re.escape(c), "mode": mode})
        for name, (c, mode) in _FILES_CONDITION_RULES.items()
    ]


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


def stop_groups():
    """Rules of the identification jobs: [(rule name, campaign, wildcard constraints, stop runs)].

    Synthetic campaigns: one rule per campaign when the stops of all its temperatures
    have the same runs, else one rule per temperature. A files campaign has one rule,
    with stop runs ``None`` (from the campaign's index at job time).
    """
    groups, names = [], set()
    for c in CAMPAIGNS:
        if is_files(c):
            name = _unique(f"identify_temperature_{_rule_part(c)}", names)
            groups.append((name, c, {"campaign": re.escape(c)}, None))
            continue
        temps = stop_temperatures(c)
        runs = {t: condition_runs(c, t, "stop", stop_speed(c, t)) for t in temps}
        if not temps:
            continue
        if len({tuple(r) for r in runs.values()}) == 1:
            parts = [(c, {}, runs[temps[0]])]
        else:
            parts = [(f"{c}_T{t}", {"temp": re.escape(t)}, runs[t]) for t in temps]
        for label, constraints, rr in parts:
            name = _unique(f"identify_temperature_{_rule_part(label)}", names)
            groups.append((name, c, {"campaign": re.escape(c), **constraints}, rr))
    return groups


def condition_run_outputs(campaigns=None):
    """Every per-run output of the condition jobs (rig and truth files of synthetic
    campaigns, PRE_RUN files; a files campaign's PRE_RUN_DIR), requested by the default
    target; a job whose outputs change (a new run) reruns only when one of its new outputs
    is requested (Snakemake compares params and inputs only while every output has its
    metadata). Default: the synthetic campaigns (parse time); a files campaign's come
    through its checkpoint (:func:`files_targets`)."""
    out = []
    if campaigns is None:
        campaigns = [c for c in CAMPAIGNS if not is_files(c)]
    for c in campaigns:
        for t, m, v, runs in conditions(c):
            if is_files(c):
                out.append(PRE_RUN_DIR.format(campaign=c, temp=t, mode=m, speed=v))
                continue
            for r in runs:
                wc = dict(campaign=c, temp=t, mode=m, speed=v, run=r)
                out += [PRE_RUN.format(**wc), RIG.format(**wc), TRUTH.format(**wc)]
    return out


def condition_files(campaign, mode=None):
    """All per-condition preprocessed files of a campaign (optionally one mode)."""
    return [
        PRE_COND.format(campaign=campaign, temp=t, mode=m, speed=v)
        for t, m, v, _ in conditions(campaign)
        if mode is None or m == mode
    ]


# ---------------------------------------------------------------- targets
_TARGETS = []


def register_targets(fn):
    """Register a target function of the default target (one per stage): ``fn()`` ->
    paths independent of the campaigns, or ``fn(campaigns)`` -> the paths of those
    campaigns (a function of one argument)."""
    _TARGETS.append((fn.__code__.co_argcount == 1, fn))
    return fn


def targets_of(campaigns, independent=True):
    """The registered targets of ``campaigns`` (and the campaign-independent ones),
    in registration order. A files campaign's need its index: input functions only."""
    out = []
    for per_campaign, fn in _TARGETS:
        if per_campaign:
            out.extend(fn(campaigns))
        elif independent:
            out.extend(fn())
    return out


def all_targets():
    """Parse-time targets of the default target: the synthetic campaigns' and the
    campaign-independent ones (a files campaign's come from files_targets)."""
    return targets_of([c for c in CAMPAIGNS if not is_files(c)])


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
def results_dir_outputs(wildcards):
    """Every registered final output under results/<campaign>/ (manifest excluded)."""
    prefix = f"results/{wildcards.campaign}/"
    return [
        t
        for t in _dir_targets(wildcards.campaign)
        if t.startswith(prefix) and not t.endswith("MANIFEST.sha256")
    ]


@register_targets
def _manifest_targets(campaigns):
    return [f"results/{c}/MANIFEST.sha256" for c in campaigns]


@register_targets
def _manifest_paperb_target():
    if config.get("paperB", {}).get("enabled", False):
        return ["results/paperB/MANIFEST.sha256"]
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
    return ["results/REPRODUCTION.md", "results/REPRODUCTION.csv"]


# ---------------------------------------------------------------- simulate
SIM_FRICTION = "results/{campaign}/identify/T{temp}/params.json"
SIM_CONST = "results/{campaign}/simulate/T{temp}/v{speed}.nc"
SIM_STOP = "results/{campaign}/simulate/T{temp}/stop.nc"
SIM_VIB = "results/{campaign}/calibrate/T{temp}/vibration.json"
SIM_DRAGS = "results/{campaign}/simulate/T{temp}/drags.nc"
CAL_FRICTION = "results/{campaign}/calibrate/T{temp}/params_train.json"
CAL_VALIDATION = "results/{campaign}/calibrate/T{temp}/validation.json"
SIM_CAMPAIGN = "results/{campaign}/simulate/{kind}.nc"
SIM_FIG = "results/{campaign}/figures/{name}.png"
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


def sim_stop_temps(campaign):
    """Temperatures of a campaign that have a stop condition (Fig 11 needs one)."""
    return stop_temperatures(campaign)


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
        out.append(f"results/{c}/tables/paperA_claims.csv")
        out.append(f"results/{c}/tables/paperA_claims.md")
    return out


# ------------------------------------------------ simulate: plausible parameter space
# Paper A sec. 4.2 over the plausible space (docs/plausible-space.md); campaign independent
# (paper A's Table 1 laws), one job per reading so that the readings run in parallel and a
# change of one reading's factors reruns only that reading.
PLAUSIBLE = "results/plausible"
PLAUSIBLE_READING = "results/plausible/readings/{reading}.nc"
PLAUSIBLE_CLAIMS = "results/plausible/claims.csv"
PLAUSIBLE_CLAIMS_MD = "results/plausible/claims.md"
PLAUSIBLE_BEST_JSON = "results/plausible/best.json"
PLAUSIBLE_BEST = "results/plausible/best.nc"
PLAUSIBLE_FIG = "results/plausible/figures/claim_fractions.png"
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
        "results/plausible/MANIFEST.sha256",
    ]


# ---------------------------------------------------------------- diagnose
DIAGNOSIS = "results/{campaign}/diagnosis"
DIAGNOSIS_FIGURES = ("residuals_mu_v", "residuals_vibration", "gains")


def diagnose_params_files(wildcards):
    if not config["diagnose"]["baseline_from_identify"]:
        return []
    return [
        f"results/{wildcards.campaign}/identify/T{t}/params.json"
        for t in sim_stop_temps(wildcards.campaign)
    ]


def diagnose_sim_temperatures(campaign):
    """Temperatures whose baseline stop simulation (simulate stage, SIM_STOP) is compared."""
    if not config["diagnose"]["use_simulation"]:
        return []
    return [float(t) for t in stop_temperatures(campaign)]


def diagnose_sim_files(wildcards):
    return [
        f"results/{wildcards.campaign}/simulate/T{fmt(t)}/stop.nc"
        for t in diagnose_sim_temperatures(wildcards.campaign)
    ]


@register_targets
def _diagnose_targets(campaigns):
    out = []
    for c in campaigns:
        out += [
            f"results/{c}/diagnosis/diagnosis.json",
            f"results/{c}/diagnosis/diagnosis.md",
        ]
        out += [f"results/{c}/diagnosis/{n}.png" for n in DIAGNOSIS_FIGURES]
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
