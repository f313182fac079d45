"""Where the workflow writes its results: one home for every output path.

Every path is a template relative to the working directory, with the workflow's wildcards
in braces: ``{campaign}``, ``{temp}`` (ambient temperature [degC]), ``{mode}`` (``stop`` or
``drag``), ``{speed}`` (nominal speed [km/h]) and ``{run}`` (run number, 1..n), plus a few
stage-specific ones (``{reading}``, ``{kind}``, ``{name}``, ``{rspeed}``, ``{variant}``).
The rules of ``workflow/rules/*.smk`` take their output paths from here (through
``common.smk``), and readers of results (the scorecard, tests, notebooks) resolve them
with :func:`at`, so that a path is spelled once::

    from brakefiv import paths
    paths.at("results", paths.ID_PARAMS, campaign="paper", temp=-20.0)
    # PosixPath('results/paper/identify/T-20/params.json')

Numbers become wildcard strings through :func:`fmt` (``20.0`` -> ``"20"``, ``-20.0`` ->
``"-20"``, ``12.5`` -> ``"12.5"``, ``1e-7`` -> ``"0.0000001"``), the same function the
workflow uses, so a reader finds exactly the file a rule wrote.

To add an output: add its template here, use it in the rule, and (if it has a directory of
its own under ``results/`` that is not a campaign's) nothing else: the directory names
campaigns must not take are derived from these templates (:func:`reserved_names`).
"""

from __future__ import annotations

import os
import re
import string
from collections.abc import Iterable
from pathlib import Path

import numpy as np

__all__ = [
    "CAL_FRICTION",
    "CAL_VALIDATION",
    "CLAIMS_CSV",
    "CLAIMS_MD",
    "CONDITION_LOG",
    "DIAGNOSIS",
    "DIAGNOSIS_FIGURE",
    "DIAGNOSIS_JSON",
    "DIAGNOSIS_MD",
    "FIG_EXPERIMENT",
    "ID_COMPARE",
    "ID_CONVERGENCE_FIG",
    "ID_DE",
    "ID_FIG8",
    "ID_PARAMS",
    "ID_RUNS_JSON",
    "ID_SEEDS_JSON",
    "ID_SUMMARY",
    "ID_TABLE1",
    "ID_TABLE1_READINGS",
    "LOGS",
    "MANIFEST",
    "PAPERB",
    "PAPERB_AUDIT",
    "PAPERB_DISC",
    "PAPERB_FIG",
    "PAPERB_FIGURE",
    "PAPERB_MANIFEST",
    "PAPERB_NULL_BASELINE",
    "PAPERB_PAD",
    "PAPERB_PROCEDURE_SUMMARY",
    "PAPERB_RANDOM_BASELINE",
    "PAPERB_TABLE",
    "PAPERB_TABLE3",
    "PAPERB_TABLE4",
    "PAPERB_TABLE7_SUMMARY",
    "PLAUSIBLE",
    "PLAUSIBLE_BEST",
    "PLAUSIBLE_BEST_JSON",
    "PLAUSIBLE_CLAIMS",
    "PLAUSIBLE_CLAIMS_MD",
    "PLAUSIBLE_FIG",
    "PLAUSIBLE_MANIFEST",
    "PLAUSIBLE_READING",
    "PRE_COND",
    "PRE_RUN",
    "PRE_RUN_DIR",
    "REPRODUCTION_CSV",
    "REPRODUCTION_MD",
    "RESULTS",
    "RIG",
    "RIG_INDEX",
    "RIG_INDEX_LOG",
    "SIM_CAMPAIGN",
    "SIM_CONST",
    "SIM_DRAGS",
    "SIM_FIG",
    "SIM_FRICTION",
    "SIM_STOP",
    "SIM_VIB",
    "TABLE",
    "TEMPLATES",
    "TRUTH",
    "at",
    "fmt",
    "pattern",
    "reserved_names",
    "template_fields",
    "template_regex",
]

RESULTS = "results"
"""The results directory, relative to the working directory."""

# ---------------------------------------------------------------- rig and preprocess
RIG = "results/{campaign}/rig/T{temp}/{mode}_v{speed}/run{run}.nc"
"""A synthetic campaign's rig file (``brakefiv-rig/1``)."""
TRUTH = "results/{campaign}/truth/T{temp}/{mode}_v{speed}/run{run}.json"
"""The ground truth of a synthetic run (read by tests and scorecards only)."""
RIG_INDEX = "results/{campaign}/rig/index.json"
"""A files campaign's validated index (the ``rig_index`` checkpoint)."""
RIG_INDEX_LOG = "results/{campaign}/logs/rig_index/index.log"
PRE_RUN = "results/{campaign}/preprocessed/runs/T{temp}/{mode}_v{speed}/run{run}.nc"
"""One preprocessed run."""
PRE_RUN_DIR = "results/{campaign}/preprocessed/runs/T{temp}/{mode}_v{speed}"
"""The preprocessed runs of one condition of a files campaign (a ``directory()`` output)."""
PRE_COND = "results/{campaign}/preprocessed/T{temp}/{mode}_v{speed}.nc"
"""One preprocessed condition (all its runs)."""
CONDITION_LOG = "results/{campaign}/logs/condition/T{temp}/{mode}_v{speed}.log"
FIG_EXPERIMENT = "results/{campaign}/figures/paperA_fig{n}.png"
"""Paper A Figs 3-6 of a campaign."""

# ---------------------------------------------------------------- identify
ID_SEEDS_JSON = "results/{campaign}/identify/T{temp}/seeds.json"
ID_RUNS_JSON = "results/{campaign}/identify/T{temp}/runs.json"
ID_DE = "results/{campaign}/identify/T{temp}/de.json"
ID_COMPARE = "results/{campaign}/identify/T{temp}/compare.json"
ID_SUMMARY = "results/{campaign}/identify/T{temp}/summary.json"
ID_PARAMS = "results/{campaign}/identify/T{temp}/params.json"
"""The identified friction law of one stop temperature (the simulation's input)."""
TABLE = "results/{campaign}/tables/{name}"
"""A campaign table by file name, e.g. ``name="identify_methods.csv"``."""
ID_TABLE1 = "results/{campaign}/tables/paperA_table1.csv"
"""Paper A Table 1: the identified Stribeck parameters against the paper's."""
ID_TABLE1_READINGS = "results/{campaign}/tables/paperA_table1_readings.csv"
"""The readings of paper A's Table 1 (the consistency stage)."""
ID_FIG8 = "results/{campaign}/figures/paperA_fig8.png"
ID_CONVERGENCE_FIG = "results/{campaign}/figures/ga_convergence.png"

# ---------------------------------------------------------------- simulate
SIM_FRICTION = ID_PARAMS
SIM_CONST = "results/{campaign}/simulate/T{temp}/v{speed}.nc"
SIM_STOP = "results/{campaign}/simulate/T{temp}/stop.nc"
SIM_DRAGS = "results/{campaign}/simulate/T{temp}/drags.nc"
SIM_VIB = "results/{campaign}/calibrate/T{temp}/vibration.json"
"""The vibration calibration of one stop temperature (the calibrate stage)."""
CAL_FRICTION = "results/{campaign}/calibrate/T{temp}/params_train.json"
"""The friction law identified from the training runs only (the calibration's input)."""
CAL_VALIDATION = "results/{campaign}/calibrate/T{temp}/validation.json"
"""The held-out validation of the calibrated model (``brakefiv-validation/1``)."""
SIM_CAMPAIGN = "results/{campaign}/simulate/{kind}.nc"
SIM_FIG = "results/{campaign}/figures/{name}.png"
CLAIMS_CSV = "results/{campaign}/tables/paperA_claims.csv"
CLAIMS_MD = "results/{campaign}/tables/paperA_claims.md"

# ---------------------------------------------------------------- plausible parameter space
PLAUSIBLE = "results/plausible"
PLAUSIBLE_READING = "results/plausible/readings/{reading}.nc"
PLAUSIBLE_CLAIMS = "results/plausible/claims.csv"
PLAUSIBLE_CLAIMS_MD = "results/plausible/claims.md"
PLAUSIBLE_BEST_JSON = "results/plausible/best.json"
PLAUSIBLE_BEST = "results/plausible/best.nc"
PLAUSIBLE_FIG = "results/plausible/figures/claim_fractions.png"
PLAUSIBLE_MANIFEST = "results/plausible/MANIFEST.sha256"

# ---------------------------------------------------------------- diagnose
DIAGNOSIS = "results/{campaign}/diagnosis"
DIAGNOSIS_JSON = "results/{campaign}/diagnosis/diagnosis.json"
DIAGNOSIS_MD = "results/{campaign}/diagnosis/diagnosis.md"
DIAGNOSIS_FIGURE = "results/{campaign}/diagnosis/{name}.png"

# ---------------------------------------------------------------- paper B
PAPERB = "results/paperB"
PAPERB_DISC = "results/paperB/disc/{rspeed}.nc"
PAPERB_PAD = "results/paperB/pad/{variant}/{rspeed}.nc"
PAPERB_TABLE = "results/paperB/tables/{name}"
PAPERB_FIGURE = "results/paperB/figures/{name}"
PAPERB_FIG = "results/paperB/figures/paperB_fig{n}.png"
"""Paper B Figs 1-11."""
PAPERB_TABLE3 = "results/paperB/tables/paperB_table3.csv"
PAPERB_TABLE4 = "results/paperB/tables/paperB_table4.csv"
PAPERB_TABLE7_SUMMARY = "results/paperB/tables/paperB_table7_summary.csv"
PAPERB_NULL_BASELINE = "results/paperB/tables/paperB_null_baseline.csv"
PAPERB_RANDOM_BASELINE = "results/paperB/matching/random_baseline.nc"
PAPERB_AUDIT = "results/paperB/tables/paperB_audit.csv"
PAPERB_PROCEDURE_SUMMARY = "results/paperB/tables/paperB_paper_procedure_summary.csv"
PAPERB_MANIFEST = "results/paperB/MANIFEST.sha256"

# ---------------------------------------------------------------- report
MANIFEST = "results/{campaign}/MANIFEST.sha256"
REPRODUCTION_MD = "results/REPRODUCTION.md"
REPRODUCTION_CSV = "results/REPRODUCTION.csv"
LOGS = "results/logs"
"""Logs of jobs that belong to no campaign (manifests, scorecard)."""

TEMPLATES: dict[str, str] = {
    name: value
    for name, value in globals().items()
    if name.isupper() and name != "RESULTS" and isinstance(value, str) and value.startswith(RESULTS + "/")
}
"""Every template above by its name."""


def fmt(x: float | str) -> str:
    """Number -> wildcard string: 20 -> '20', -20.0 -> '-20', 12.5 -> '12.5', 1e-7 -> '0.0000001'.

    Positional decimals only (an exponent such as ``1e-07`` would give a path that no
    wildcard constraint of the workflow matches).
    """
    x = float(x)
    if x.is_integer():
        return str(int(x))
    return np.format_float_positional(x, trim="-")


_NUMERIC = ("temp", "speed")


def template_fields(template: str) -> list[str]:
    """The wildcard names of a template, in order (``RIG`` -> campaign, temp, mode, speed, run)."""
    return [f for _, f, _, _ in string.Formatter().parse(template) if f]


def at(results: str | os.PathLike[str] | None, template: str, **wildcards: object) -> Path:
    """A result path: ``template`` with its wildcards filled, under ``results``.

    Parameters
    ----------
    results
        The results directory (``"results"`` of the working directory, or wherever a copy
        of it lives); ``None`` keeps the template's own ``results/`` prefix.
    template
        One of the templates of this module.
    **wildcards
        Its wildcards; ``temp`` and ``speed`` may be numbers (formatted by :func:`fmt`).

    Returns
    -------
    pathlib.Path
        ``results / <template filled, without its results/ prefix>``, or the filled template
        when ``results`` is ``None``.

    Raises
    ------
    KeyError
        A wildcard of the template is missing (named).
    """
    missing = [f for f in template_fields(template) if f not in wildcards]
    if missing:
        raise KeyError(f"path template {template!r} needs wildcard(s) {missing}")
    values = {k: fmt(v) if k in _NUMERIC and not isinstance(v, str) else str(v) for k, v in wildcards.items()}
    rel = template.format(**values)
    if results is None:
        return Path(rel)
    return Path(results) / Path(rel).relative_to(RESULTS)


def pattern(template: str, **wildcards: object) -> str:
    """A rule's file pattern: ``template`` with some of its wildcards filled and the others
    kept in braces (``pattern(FIG_EXPERIMENT, n=3)`` ->
    ``"results/{campaign}/figures/paperA_fig3.png"``); numbers as in :func:`at`.

    Parameters
    ----------
    template : str
        One of the templates of this module.
    **wildcards
        The wildcards to fill; ``temp`` and ``speed`` may be numbers (formatted by :func:`fmt`).

    Returns
    -------
    str
        The template with those wildcards filled and the others as ``{name}``.
    """
    values: dict[str, str] = {f: "{" + f + "}" for f in template_fields(template)}
    values.update(
        {k: fmt(v) if k in _NUMERIC and not isinstance(v, str) else str(v) for k, v in wildcards.items()}
    )
    return template.format(**values)


def reserved_names(templates: Iterable[str] | None = None) -> frozenset[str]:
    """Directory and file names directly under ``results/`` that belong to the pipeline itself
    (``plausible``, ``paperB``, ``logs``, ``REPRODUCTION.md``, ...): a campaign of that name
    would share them. Derived from the templates."""
    out = set()
    for t in TEMPLATES.values() if templates is None else templates:
        parts = t.split("/")
        if len(parts) > 1 and parts[0] == RESULTS and "{" not in parts[1]:
            out.add(parts[1])
    return frozenset(out)


def template_regex(template: str) -> re.Pattern[str]:
    """A regular expression matching the paths of ``template`` (each wildcard one path part
    or part of one), with a named group per wildcard."""
    out, seen = [], set()
    for literal, name, _, _ in string.Formatter().parse(template):
        out.append(re.escape(literal))
        if name:
            out.append(f"(?P={name})" if name in seen else f"(?P<{name}>[^/]+?)")
            seen.add(name)
    return re.compile("".join(out) + "$")
