"""The config of a build: readable validation errors, config files checked for keys given
twice, and one config everywhere.

* :func:`explain_validation_error` turns a JSON-schema validation failure into one line that
  names the config key and the problem (e.g. ``campaigns.paper.stops.runs: -1 is less than
  the minimum of 0``);
* :func:`check_config_files` refuses a key given twice in one mapping of a config file;
* :func:`config_digest`, :func:`record_planned_config` and :func:`check_job_config` make every
  job of a build, also one that a cluster executor runs in its own Snakemake process, use the
  config its build was planned with (docs/cluster.md).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from brakefiv.errors import ConfigError

__all__ = [
    "key_path",
    "explain_validation_error",
    "find_validation_error",
    "criteria_from_config",
    "check_config_files",
    "PLANNED_CONFIGS",
    "KEEP_PLANNED",
    "config_digest",
    "record_planned_config",
    "check_job_config",
]


def _leaf(err: jsonschema.ValidationError) -> jsonschema.ValidationError:
    """The most specific error below ``oneOf``/``anyOf`` branches."""
    if err.context:
        # Group the sub-errors by oneOf/anyOf branch; a branch whose discriminator
        # (a ``const`` keyword, e.g. ``source: synthetic``) failed is the wrong branch.
        branches: dict[Any, list[jsonschema.ValidationError]] = {}
        for sub in err.context:
            branches.setdefault(sub.schema_path[0] if sub.schema_path else None, []).append(sub)
        right = [subs for subs in branches.values() if not any(s.validator == "const" for s in subs)]
        if not right:
            consts = [s for s in err.context if s.validator == "const"]
            if consts and len({tuple(s.absolute_path) for s in consts}) == 1:
                allowed = ", ".join(sorted(repr(s.validator_value) for s in consts))
                first = consts[0]
                return jsonschema.ValidationError(
                    f"{first.instance!r} is not one of {allowed}",
                    validator="enum",
                    path=first.absolute_path,
                )
        pool = [s for subs in right for s in subs] or list(err.context)
        return _leaf(max(pool, key=lambda e: len(e.absolute_path)))
    return err


def key_path(err: jsonschema.ValidationError) -> str:
    """Dotted config key of a validation error, e.g. ``campaigns.paper.seed``."""
    parts = [str(p) for p in err.absolute_path]
    return ".".join(parts) if parts else "<top level>"


def explain_validation_error(err: jsonschema.ValidationError) -> str:
    """One-line message naming the key and the problem of a validation error."""
    leaf = _leaf(err)
    msg = leaf.message
    if leaf.validator == "additionalProperties":
        msg = f"unknown key(s): {msg}"
    return f"invalid config: key '{key_path(leaf)}': {msg}"


def find_validation_error(exc: BaseException) -> jsonschema.ValidationError | None:
    """The ValidationError carried by an exception (directly, in args, or as cause)."""
    seen: set[int] = set()
    todo: list[Any] = [exc]
    while todo:
        e = todo.pop()
        if e is None or id(e) in seen:
            continue
        seen.add(id(e))
        if isinstance(e, jsonschema.ValidationError):
            return e
        if isinstance(e, BaseException):
            todo.extend([*e.args, e.__cause__, e.__context__])
    return None


def criteria_from_config(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The scorecard's verdict thresholds from the whole config.

    ``report.criteria``, plus ``plausible_supported``, ``plausible_not_supported`` and
    ``plausible_confidence``, the plausible-space verdict thresholds and Wilson confidence
    ``simulate.plausible.verdict`` / ``.confidence`` (one home for those numbers: the plausible
    stage judges with them, the scorecard states them).
    """
    crit = dict(cfg["report"]["criteria"])
    plausible = cfg.get("simulate", {}).get("plausible")
    if plausible:
        crit["plausible_supported"] = plausible["verdict"]["supported"]
        crit["plausible_not_supported"] = plausible["verdict"]["not_supported"]
        crit["plausible_confidence"] = plausible["confidence"]
    return crit


# ---------------------------------------------------------------- the config files
class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that refuses a mapping key given twice (YAML itself keeps the last)."""


def _construct_unique_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode, deep: bool = False) -> Any:
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            line = seen.get(key)
        except TypeError:  # an unhashable key: the normal constructor names it
            break
        if line is not None:
            raise ConfigError(
                f"invalid config: key {key!r} is given twice in one mapping of "
                f"{getattr(loader, 'brakefiv_path', '<config>')} (lines {line} and "
                f"{key_node.start_mark.line + 1}; YAML would keep the second silently)"
            )
        seen[key] = key_node.start_mark.line + 1
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping)


def check_config_files(files: Sequence[str | os.PathLike[str]]) -> None:
    """Refuse a config file in which a mapping key is given twice.

    Snakemake loads a config with YAML (or JSON), which keeps the last of two equal keys of
    one mapping: a campaign defined twice would silently lose its first definition. Each file
    is read again here with a loader that names the key, the file and both lines.

    Raises
    ------
    ConfigError
        On the first duplicate key (a JSON file: the key and the file).
    """
    for f in files:
        path = Path(f)
        try:
            text = path.read_text()
        except OSError:
            continue  # Snakemake itself names a config file it cannot read
        if path.suffix.lower() == ".json":

            def pairs(items: list[tuple[str, Any]], _path: Path = path) -> dict[str, Any]:
                out: dict[str, Any] = {}
                for k, v in items:
                    if k in out:
                        raise ConfigError(
                            f"invalid config: key {k!r} is given twice in one object of {_path} "
                            "(JSON would keep the second silently)"
                        )
                    out[k] = v
                return out

            try:
                json.loads(text, object_pairs_hook=pairs)
            except json.JSONDecodeError:
                continue  # Snakemake names the syntax error
            continue
        loader = _UniqueKeyLoader(text)
        loader.brakefiv_path = str(path)  # type: ignore[attr-defined]
        try:
            while loader.check_data():
                loader.get_data()
        except yaml.YAMLError:
            continue  # Snakemake names the syntax error
        finally:
            loader.dispose()


# ---------------------------------------------------------------- one config everywhere
PLANNED_CONFIGS = Path(".snakemake") / "brakefiv" / "config"
"""Where a planner records the configs it started jobs with (below the working directory)."""

KEEP_PLANNED = 50
"""Planned configs kept (the oldest are removed)."""


def config_digest(cfg: Mapping[str, Any]) -> str:
    """SHA-256 of a config as canonical JSON (sorted keys): equal for equal configs,
    whatever the order of keys or the files they came from."""
    text = json.dumps(cfg, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(text.encode()).hexdigest()


def record_planned_config(cfg: Mapping[str, Any], digest: str, workdir: str | os.PathLike[str]) -> Path:
    """Record, below ``workdir``, the config a planner starts its jobs with (its digest and
    content); :func:`check_job_config` compares each job's config with it. Keeps the
    :data:`KEEP_PLANNED` newest."""
    from brakefiv.io import write_text

    root = Path(workdir) / PLANNED_CONFIGS
    path = root / f"{digest}.json"
    write_text(path, json.dumps(cfg, sort_keys=True, indent=1, default=repr) + "\n")
    records = sorted(root.glob("*.json"), key=lambda p: p.stat().st_mtime_ns, reverse=True)
    for old in records[KEEP_PLANNED:]:
        with contextlib.suppress(OSError):
            old.unlink()
    return path


def _differences(a: Any, b: Any, prefix: str = "") -> list[str]:
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            key = f"{prefix}.{k}" if prefix else str(k)
            if k not in a:
                out.append(f"{key} (only in the planned)")
            elif k not in b:
                out.append(f"{key} (only in this job's)")
            else:
                out += _differences(a[k], b[k], key)
        return out
    return [] if a == b else [prefix or "<top level>"]


def check_job_config(cfg: Mapping[str, Any], digest: str, workdir: str | os.PathLike[str]) -> None:
    """Stop a job whose config is not one its build was planned with.

    A job that an executor runs in its own Snakemake process (a cluster job) parses the
    workflow again, with the config files of the command line that the executor passes on.
    Its config must equal the planner's (recorded by :func:`record_planned_config`): else it
    would compute with other settings than the build it belongs to, and exit 0.

    Raises
    ------
    ConfigError
        Naming the digests, the newest planned config's file and the keys that differ.
    """
    root = Path(workdir) / PLANNED_CONFIGS
    if (root / f"{digest}.json").exists():
        return
    records = (
        sorted(root.glob("*.json"), key=lambda p: p.stat().st_mtime_ns, reverse=True) if root.is_dir() else []
    )
    if not records:
        print(
            f"brakefiv: warning: no planned config recorded under {root} (a planner run with --no-hooks?): "
            "cannot check that this job sees its build's config",
            file=sys.stderr,
        )
        return
    newest = records[0]
    try:
        planned = json.loads(newest.read_text())
    except (OSError, ValueError):
        planned = {}
    diff = _differences(json.loads(json.dumps(cfg, default=repr)), planned)
    shown = ", ".join(diff[:8]) + (f" and {len(diff) - 8} more" if len(diff) > 8 else "")
    raise ConfigError(
        f"this job's config (sha256 {digest[:12]}) is not the config its build was planned with (newest "
        f"planned: {newest}); they differ in {shown or 'their values'}. A job reads the --configfile files "
        "and --config values of the command line again: pass every config file with --configfile and do not "
        "edit them while the build runs (docs/cluster.md)"
    )
