"""Readable config errors: turn a JSON-schema validation failure into one line that
names the config key and the problem (e.g. ``campaigns.paper.stops.runs: -1 is less
than the minimum of 0``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import jsonschema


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
