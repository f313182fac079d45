"""One condition in one job: generate (or read) and preprocess all of its runs.

The job unit of the workflow is the condition (campaign x temperature x test mode x
speed, docs/performance.md): the rule ``condition_*`` calls :func:`condition_job` once,
which for every run of the condition

1. generates the run on the virtual rig and writes its rig file and its separate truth
   file (synthetic campaigns only; a files campaign's rig files are the user's);
2. reads, validates and preprocesses the rig file into its ``PRE_RUN`` file;

and then aggregates the ``PRE_RUN`` files into the condition's ``PRE_COND`` file. The
steps and the files they write are those of the former per-run jobs, in the same order,
so the outputs are bit-identical to theirs; only the interpreter start-up is paid once
per condition instead of three times per run.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from brakefiv.preprocess.settings import Settings

__all__ = ["RunFiles", "generate_run", "condition_job"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunFiles:
    """The files of one run of a condition.

    Attributes
    ----------
    run
        Run number (>= 1).
    rig
        The run's rig file: read (files campaigns) or written (synthetic ones).
    pre
        The ``PRE_RUN`` file written.
    truth
        The truth JSON written (synthetic campaigns), or None.
    settings
        The run's virtual-rig settings (:func:`brakefiv.rig.settings.run_settings`),
        or None for a files campaign.
    """

    run: int
    rig: str
    pre: str
    truth: str | None = None
    settings: Mapping[str, Any] | None = None


def generate_run(rf: RunFiles, mode: str, speed: float, campaign: str) -> None:
    """Generate one virtual-rig run and write its rig file and truth file."""
    from brakefiv.io import write_json
    from brakefiv.rig.format import write_rig
    from brakefiv.rig.virtual import simulate_run

    if rf.settings is None or rf.truth is None:
        raise ValueError(f"run {rf.run}: a synthetic run needs settings and a truth file")
    ds, truth = simulate_run(rf.settings, mode, speed, rf.run, campaign)
    log.info("%s run %d: %d samples, %.2f s", mode, rf.run, truth["samples"], truth["duration"])
    write_rig(ds, rf.rig)
    write_json(rf.truth, truth)


def condition_job(
    runs: Sequence[RunFiles],
    cond_path: str | os.PathLike[str],
    settings: Mapping[str, Any],
    campaign: str,
    mode: str,
    speed: float,
    temperature: float,
    generate: bool,
) -> int:
    """Build one condition: its runs' rig/truth files (``generate``), ``PRE_RUN`` files and ``PRE_COND``.

    Parameters
    ----------
    runs
        The runs of the condition, in run order.
    cond_path
        The ``PRE_COND`` file written.
    settings
        The data settings of the ``preprocess`` config section.
    campaign, mode, speed, temperature
        The condition: campaign name, ``"stop"``/``"drag"``, nominal speed [km/h] and
        nominal ambient temperature [degC] (files campaigns group measured ones).
    generate
        True: generate the runs on the virtual rig first (synthetic campaigns).

    Returns
    -------
    int
        Number of runs aggregated.

    Raises
    ------
    BrakefivError
        The named errors of the rig, of :func:`~brakefiv.preprocess.run.preprocess_run_file`
        and of :func:`~brakefiv.preprocess.condition.aggregate_condition_files` (each
        names its file). Snakemake removes every output of the failed job.
    """
    from brakefiv.preprocess.condition import aggregate_condition_files
    from brakefiv.preprocess.run import preprocess_run_file

    s = Settings.from_config(settings)
    if generate:
        for rf in runs:
            generate_run(rf, mode, speed, campaign)
    for rf in runs:
        out = preprocess_run_file(rf.rig, rf.pre, s, campaign, temperature)
        log.info(
            "%s: run %s, brake onset %.3f s, analysed %.3f-%.3f s",
            rf.rig,
            out.attrs["run"],
            float(out.brake_onset_time),
            float(out.analysis_start_time),
            float(out.analysis_end_time),
        )
    agg = aggregate_condition_files([rf.pre for rf in runs], cond_path, campaign)
    log.info("%d runs aggregated into %s", agg.sizes["run"], cond_path)
    return int(agg.sizes["run"])
