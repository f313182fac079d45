"""Campaigns of a config: their conditions and runs, the rules that build them, the
default targets, and the config checks that the JSON schema cannot express.

The workflow (``workflow/rules/common.smk``) builds one :class:`Campaigns` from the
validated config at parse time and asks it everything it needs to know about the data:
which conditions a campaign has (for a synthetic campaign from its config, for a files
campaign from the index its ``rig_index`` checkpoint wrote), which runs each condition
holds, and how the condition and identification jobs are grouped into rules. This module
knows nothing of Snakemake: the index of a files campaign comes through a callable, so that
the same code is unit-tested here (``tests/test_campaigns.py``) with hand-written indexes.

Wildcard values are strings made by :func:`brakefiv.paths.fmt` (``20``, ``-20``, ``12.5``).
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from brakefiv import paths
from brakefiv.errors import ConfigError
from brakefiv.paths import fmt

__all__ = [
    "MODES",
    "WILDCARDS",
    "Campaigns",
    "Condition",
    "ConditionRule",
    "StopRule",
    "Targets",
    "check_campaigns",
    "condition_settings",
    "rule_part",
    "stale_outputs",
    "unique_name",
]

MODES = ("stop", "drag")
"""Test modes, in the order their rules are defined."""

WILDCARDS: dict[str, str] = {
    "campaign": r"[A-Za-z][A-Za-z0-9_\-]*",
    "temp": r"-?\d+(\.\d+)?",
    "speed": r"\d+(\.\d+)?",
    "mode": r"stop|drag",
    "run": r"\d+",
    "seed": r"\d+",
}
"""The workflow's global wildcard constraints."""

IndexLoader = Callable[[str], Mapping[str, Any]]
"""``campaign -> index`` (the ``rig_index`` checkpoint's ``index.json`` of a files campaign)."""


class Condition(NamedTuple):
    """One condition of a campaign: wildcard strings and the run ids (``"1"``, ``"2"``, ...)."""

    temp: str
    mode: str
    speed: str
    runs: list[str]


@dataclass(frozen=True)
class ConditionRule:
    """A rule of condition jobs: its name, campaign, wildcard constraints (regexes) and the
    run ids its outputs list (``None`` for a files campaign: from the index at job time)."""

    name: str
    campaign: str
    constraints: dict[str, str]
    runs: list[str] | None

    def __iter__(self):  # (name, campaign, constraints, runs), as the former tuples
        return iter((self.name, self.campaign, self.constraints, self.runs))


StopRule = ConditionRule
"""A rule of identification jobs (one job per stop temperature), same fields."""


def rule_part(s: object) -> str:
    """A string as part of a rule name: ``-`` -> ``m``, ``.`` -> ``p``, other non-word -> ``_``."""
    return re.sub(r"\W", "_", str(s).replace("-", "m").replace(".", "p"))


def unique_name(name: str, names: set[str]) -> str:
    """``name``, with ``_`` appended until it is not in ``names``; added to ``names``."""
    while name in names:
        name = f"{name}_"
    names.add(name)
    return name


def condition_settings(preprocess: Mapping[str, Any]) -> dict[str, Any]:
    """The data settings of the condition jobs: the ``preprocess`` section without the figure
    settings, the plausibility tolerances and the condition grouping (changing those must not
    rerun the preprocessing)."""
    return {
        k: v for k, v in preprocess.items() if k not in ("figures", "plausibility", "temperature_tolerance")
    }


class Campaigns:
    """The campaigns of a validated config.

    Parameters
    ----------
    campaigns
        ``config["campaigns"]``.
    index
        ``campaign -> index`` of a files campaign (the workflow passes a function that
        waits for the campaign's ``rig_index`` checkpoint). Only the methods that need a
        files campaign's conditions call it.
    """

    def __init__(self, campaigns: Mapping[str, Mapping[str, Any]], index: IndexLoader | None = None) -> None:
        self.config = campaigns
        self._index = index
        self.names = list(campaigns)
        self.files = [c for c in self.names if self.is_files(c)]
        self.synthetic = [c for c in self.names if not self.is_files(c)]
        names: set[str] = set()
        self._files_rules = {
            unique_name(f"condition_{rule_part(f'{c}_{mode}')}", names): (c, mode)
            for c in self.files
            for mode in MODES
        }

    # ------------------------------------------------------------ conditions
    def is_files(self, campaign: str) -> bool:
        """True for a campaign of measured files (``source: files``)."""
        return self.config[campaign]["source"] == "files"

    def index(self, campaign: str) -> Mapping[str, Any]:
        """The index of a files campaign (through the loader)."""
        if self._index is None:
            raise RuntimeError(f"campaign {campaign!r}: no index loader for files campaigns")
        return self._index(campaign)

    def files_conditions(self, campaign: str) -> list[tuple[str, str, str, list[str]]]:
        """``[(temp, mode, speed, [rig file paths in run order])]`` of a files campaign's index."""
        return [
            (
                fmt(c["ambient_temperature"]),
                c["test_mode"],
                fmt(c["nominal_speed"]),
                [r["path"] for r in c["runs"]],
            )
            for c in self.index(campaign)["conditions"]
        ]

    def files_run_digests(self, campaign: str, temp: str, mode: str, speed: str) -> list[str]:
        """The content digests (``file_sha256``) of one files condition's runs, in run order."""
        for c in self.index(campaign)["conditions"]:
            key = (fmt(c["ambient_temperature"]), c["test_mode"], fmt(c["nominal_speed"]))
            if key == (temp, mode, speed):
                return [str(r.get("file_sha256", "")) for r in c["runs"]]
        return []

    def conditions(self, campaign: str) -> list[Condition]:
        """Every condition of a campaign, in config (synthetic) or index (files) order."""
        c = self.config[campaign]
        if self.is_files(campaign):
            return [
                Condition(t, mode, v, [str(i) for i in range(1, len(files) + 1)])
                for t, mode, v, files in self.files_conditions(campaign)
            ]
        out = []
        for tcfg in c["temperatures"]:
            t = fmt(tcfg["ambient"])
            stops, drags = c["stops"], c["drags"]
            if stops["runs"] > 0:
                out.append(
                    Condition(t, "stop", fmt(stops["speed"]), [str(r) for r in range(1, stops["runs"] + 1)])
                )
            for v in drags["speeds"]:
                if drags["runs"] > 0:
                    out.append(Condition(t, "drag", fmt(v), [str(r) for r in range(1, drags["runs"] + 1)]))
        return out

    def temperatures(self, campaign: str) -> list[str]:
        """Ambient temperatures of a campaign (wildcard strings), in config/index order."""
        seen: list[str] = []
        for cond in self.conditions(campaign):
            if cond.temp not in seen:
                seen.append(cond.temp)
        return seen

    def condition_runs(self, campaign: str, temp: str, mode: str, speed: str) -> list[str]:
        """Run ids of one condition (``[]`` if the campaign has no such condition)."""
        for cond in self.conditions(campaign):
            if (cond.temp, cond.mode, cond.speed) == (temp, mode, speed):
                return cond.runs
        return []

    def stop_speed(self, campaign: str, temp: str) -> str | None:
        """Nominal speed (wildcard string) of the stops at a temperature, or None."""
        for cond in self.conditions(campaign):
            if cond.temp == temp and cond.mode == "stop":
                return cond.speed
        return None

    def stop_temperatures(self, campaign: str) -> list[str]:
        """Temperatures that have a stop condition: what is identified, simulated and compared."""
        return [t for t in self.temperatures(campaign) if self.stop_speed(campaign, t) is not None]

    def drag_speeds(self, campaign: str, temp: str) -> list[str]:
        """Nominal speeds of the drag conditions at a temperature."""
        return [cond.speed for cond in self.conditions(campaign) if cond.temp == temp and cond.mode == "drag"]

    def files_condition_paths(self, campaign: str, temp: str, mode: str, speed: str) -> list[str]:
        """The rig files of one condition of a files campaign, in run order (from its index)."""
        for t, m, v, files in self.files_conditions(campaign):
            if (t, m, v) == (temp, mode, speed):
                return files
        return []

    # ------------------------------------------------------------ rules
    def condition_groups(self) -> list[ConditionRule]:
        """Rules of the condition jobs of the synthetic campaigns.

        A rule's outputs are fixed lists, so conditions are grouped into rules whose
        conditions have the same runs: one rule per campaign and mode when all its
        conditions have the same runs, else one rule per condition. Each rule's wildcard
        constraints select exactly its conditions. (Files campaigns:
        :meth:`files_condition_groups`; their names are taken first.)
        """
        groups, names = [], set(self._files_rules)
        for c in self.synthetic:
            conds = self.conditions(c)
            for mode in MODES:
                cm = [x for x in conds if x.mode == mode]
                runsets = {tuple(x.runs) for x in cm}
                if len(runsets) == 1:
                    parts = [(f"{c}_{mode}", {"mode": mode}, list(runsets.pop()))]
                else:
                    parts = [
                        (
                            f"{c}_T{x.temp}_{mode}_v{x.speed}",
                            {"temp": re.escape(x.temp), "mode": mode, "speed": re.escape(x.speed)},
                            list(x.runs),
                        )
                        for x in cm
                    ]
                for label, constraints, runs in parts:
                    name = unique_name(f"condition_{rule_part(label)}", names)
                    groups.append(ConditionRule(name, c, {"campaign": re.escape(c), **constraints}, runs))
        return groups

    def files_condition_groups(self) -> list[tuple[str, dict[str, str]]]:
        """Rules of the condition jobs of the files campaigns: ``[(rule name, wildcard
        constraints)]``, one per campaign and mode (the runs come from the index at job time)."""
        return [
            (name, {"campaign": re.escape(c), "mode": mode}) for name, (c, mode) in self._files_rules.items()
        ]

    def stop_groups(self) -> list[StopRule]:
        """Rules of the identification jobs (one job per stop temperature).

        Synthetic campaigns: one rule per campaign when the stops of all its temperatures
        have the same runs, else one rule per temperature. A files campaign has one rule,
        with stop runs ``None`` (from the campaign's index at job time).
        """
        groups, names = [], set()
        for c in self.names:
            if self.is_files(c):
                name = unique_name(f"identify_temperature_{rule_part(c)}", names)
                groups.append(StopRule(name, c, {"campaign": re.escape(c)}, None))
                continue
            temps = self.stop_temperatures(c)
            if not temps:
                continue
            runs = {t: self.condition_runs(c, t, "stop", self.stop_speed(c, t)) for t in temps}
            if len({tuple(r) for r in runs.values()}) == 1:
                parts = [(c, {}, runs[temps[0]])]
            else:
                parts = [(f"{c}_T{t}", {"temp": re.escape(t)}, runs[t]) for t in temps]
            for label, constraints, rr in parts:
                name = unique_name(f"identify_temperature_{rule_part(label)}", names)
                groups.append(StopRule(name, c, {"campaign": re.escape(c), **constraints}, rr))
        return groups

    # ------------------------------------------------------------ outputs
    def condition_run_outputs(self, campaigns: Iterable[str] | None = None) -> list[str]:
        """Every per-run output of the condition jobs: rig, truth and PRE_RUN files of the
        synthetic campaigns (default: all of them), a files campaign's PRE_RUN_DIR."""
        out = []
        for c in self.synthetic if campaigns is None else campaigns:
            for t, m, v, runs in self.conditions(c):
                if self.is_files(c):
                    out.append(paths.PRE_RUN_DIR.format(campaign=c, temp=t, mode=m, speed=v))
                    continue
                for r in runs:
                    wc = dict(campaign=c, temp=t, mode=m, speed=v, run=r)
                    out += [paths.PRE_RUN.format(**wc), paths.RIG.format(**wc), paths.TRUTH.format(**wc)]
        return out

    def condition_files(self, campaign: str, mode: str | None = None) -> list[str]:
        """Every PRE_COND file of a campaign (optionally of one mode)."""
        return [
            paths.PRE_COND.format(campaign=campaign, temp=t, mode=m, speed=v)
            for t, m, v, _ in self.conditions(campaign)
            if mode is None or m == mode
        ]


# ---------------------------------------------------------------- targets
class Targets:
    """The registry of the default target's paths: one function per stage.

    ``fn()`` gives paths independent of the campaigns; ``fn(campaigns)`` (one argument) the
    paths of those campaigns. Registration order is kept.
    """

    def __init__(self) -> None:
        self._fns: list[tuple[bool, Callable[..., list[str]]]] = []

    def register(self, fn: Callable[..., list[str]]) -> Callable[..., list[str]]:
        """Register a target function (usable as a decorator)."""
        self._fns.append((fn.__code__.co_argcount == 1, fn))
        return fn

    def of(self, campaigns: list[str], independent: bool = True) -> list[str]:
        """The registered targets of ``campaigns`` (and, with ``independent``, the
        campaign-independent ones), in registration order."""
        out: list[str] = []
        for per_campaign, fn in self._fns:
            if per_campaign:
                out.extend(fn(campaigns))
            elif independent:
                out.extend(fn())
        return out


# ---------------------------------------------------------------- config checks
def _resolved(path: str | os.PathLike[str], base: Path) -> Path:
    p = Path(os.path.expanduser(os.fspath(path)))
    if not p.is_absolute():
        p = base / p
    return Path(os.path.realpath(p))


def check_campaigns(config: Mapping[str, Any], workdir: str | os.PathLike[str]) -> None:
    """Config checks beyond the schema; each failure is a :class:`ConfigError` naming the key.

    * a campaign name must not be a name the pipeline uses under ``results/`` itself
      (:func:`brakefiv.paths.reserved_names`: ``plausible``, ``paperB``, ``logs``, ...),
      compared without case (a case-insensitive file system would share the directory),
      and two campaigns must not differ in case only;
    * a files campaign's ``path`` must neither lie inside the results directory
      (``<workdir>/results``) nor contain it: inputs are never outputs;
    * a files campaign's ``path`` must not contain ``{`` or ``}`` (Snakemake reads them as
      wildcards in every input path);
    * ``report.scorecard_campaign`` must be a campaign.

    Parameters
    ----------
    config
        The schema-validated config.
    workdir
        The working directory of the build (relative campaign paths are relative to it).
    """
    campaigns = config["campaigns"]
    reserved = {n.lower(): n for n in paths.reserved_names()}
    seen: dict[str, str] = {}
    for name in campaigns:
        low = name.lower()
        if low in reserved:
            raise ConfigError(
                f"invalid config: key 'campaigns.{name}': the name is taken by the pipeline's own "
                f"results directory results/{reserved[low]}/ (reserved names: "
                f"{', '.join(sorted(reserved.values()))}); rename the campaign"
            )
        if low in seen:
            raise ConfigError(
                f"invalid config: key 'campaigns.{name}': campaigns {seen[low]!r} and {name!r} differ only "
                "in case; on a case-insensitive file system they would share one results directory"
            )
        seen[low] = name
    base = Path(os.path.realpath(workdir))
    results = base / paths.RESULTS
    for name, c in campaigns.items():
        if c.get("source") != "files":
            continue
        raw = str(c["path"])
        key = f"campaigns.{name}.path"
        if "{" in raw or "}" in raw:
            raise ConfigError(
                f"invalid config: key '{key}': {raw!r} contains '{{' or '}}', which Snakemake reads as a "
                "wildcard in every input path; rename the directory"
            )
        p = _resolved(raw, base)
        if p == results or p.is_relative_to(results):
            raise ConfigError(
                f"invalid config: key '{key}': {raw!r} is inside the results directory {results}: the "
                "pipeline writes there and would read its own outputs as rig runs (inputs are never "
                "outputs); keep measured data outside results/"
            )
        if results.is_relative_to(p):
            raise ConfigError(
                f"invalid config: key '{key}': {raw!r} contains the results directory {results}: the "
                "campaign would read the pipeline's own outputs as rig runs (inputs are never outputs); "
                "point it at the directory of the measurements only"
            )
    sc = config.get("report", {}).get("scorecard_campaign")
    if sc is not None and sc not in campaigns:
        raise ConfigError(
            f"invalid config: key 'report.scorecard_campaign': campaign {sc!r} is not in 'campaigns' "
            f"({', '.join(campaigns)})"
        )


# ---------------------------------------------------------------- stale outputs
_PER_CONDITION = (paths.PRE_COND, paths.PRE_RUN_DIR, paths.CONDITION_LOG)
"""The outputs of one condition of a files campaign."""


def stale_outputs(results: str | os.PathLike[str], campaign: str, index: Mapping[str, Any]) -> list[Path]:
    """Outputs of a files campaign that belong to no condition of its (new) index.

    A run that disappears from a campaign directory takes its condition with it when it was
    the condition's only run; that condition's PRE_COND file, its runs directory and its log
    would stay beside the new index, listed by nothing and read by whoever globs the
    directory. This finds them (the ``rig_index`` job removes them after writing the index).
    Only paths of the condition templates (:data:`brakefiv.paths.PRE_COND`,
    ``PRE_RUN_DIR``, ``CONDITION_LOG``) whose temperature, mode and speed are not a
    condition of ``index`` are returned; a temperature without stops any more leaves its
    per-temperature outputs to the rules that need them (they are not targets any more).

    Parameters
    ----------
    results
        The results directory.
    campaign
        The campaign.
    index
        Its new index (``conditions`` with ``ambient_temperature``, ``test_mode``,
        ``nominal_speed``).

    Returns
    -------
    list of pathlib.Path
        The stale outputs (files and directories) under ``results``, per output template
        in path order.
    """
    keep = {
        (fmt(c["ambient_temperature"]), c["test_mode"], fmt(c["nominal_speed"])) for c in index["conditions"]
    }
    root = Path(results)
    out = []
    for template in _PER_CONDITION:
        rel = template.replace("{campaign}", campaign)
        regex = paths.template_regex(rel.removeprefix(paths.RESULTS + "/"))
        parts = rel.split("/")
        top = root.joinpath(*parts[1:3])  # results/<campaign>/<stage>
        if not top.is_dir():
            continue
        for p in sorted(top.rglob("*")):
            m = regex.match(p.relative_to(root).as_posix())
            if m and (m["temp"], m["mode"], m["speed"]) not in keep:
                out.append(p)
    return out
