"""``python -m brakefiv identify``: identify a friction law from a CSV file.

The identifier serves data that did not come from this pipeline. CSV columns
(names in any case; separator ``,`` ``;`` or tab; see :mod:`brakefiv.identify.csvdata`):

* ``velocity`` -- sliding speed (linear) or angular speed (rotary); its unit in a units row,
  in the header (``velocity [rad/s]``) or given with ``--units``;
* ``mu`` [1], or ``friction_force`` [N] with an optional ``normal_force`` [N] (then
  ``mu = friction_force / normal_force``), or ``friction_torque`` [N m];
* ``run`` -- optional label of the test run of each row (held-out units, bootstrap and noise
  segments; else contiguous blocks of samples).

``--compare`` selects a law among the registry's laws and their nested forms
(:mod:`brakefiv.identify.select`); without it the ``--model`` law (default eq. (1)) is fitted,
with paper A's GA as one of its starts, and judged by the same gates (its limits, bounds,
convergence by agreement of several starts, lack-of-fit and runs tests against the noise).
Large files: the selection works on an evenly spread subsample of at most ``--max-points``
rows; the selected law is then refitted on every row.

Safety: ``--output`` and ``--plot`` may not be the input or a directory (checked before any
work); the JSON is written before the optional figure, and a figure that cannot be written is a
named error (the JSON stays). A velocity column whose unit nobody states and whose values reach
the range of km/h is an error until ``--units`` (or a units row) says what it is; friction
opposite to the velocity and values beyond any physical magnitude are named errors; a file in
which every row appears several times is read once (said so; ``--keep-duplicates`` keeps them).

Exit status: 0 a law passed; 2 bad input, bad argument or an output that cannot be written (a
named error on stderr); 3 no law passed its gates (the JSON is written and says why) unless
``--allow-poor-fit``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError, InputDataError, OutputError
from brakefiv.identify.csvdata import UNITS, read_table, unit_key
from brakefiv.identify.ga import GAConfig, run_ga
from brakefiv.identify.models import MODELS, get_model
from brakefiv.identify.select import Selection, SelectSettings, bootstrap, refit_all, rows_phi, select_law
from brakefiv.identify.stats import fit_measures
from brakefiv.laws import LAWS, Y_UNITS, param_unit
from brakefiv.seeds import rng as make_rng

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_OK",
    "EXIT_POOR_FIT",
    "KMH_TYPICAL",
    "build_parser",
    "main",
    "parse_bounds",
    "parse_units",
    "read_table",
    "repeated_rows",
    "run",
]

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_POOR_FIT = 3

KMH_TYPICAL = 5.0
"""A velocity column that states no unit and reaches this value is in the range of km/h (a
brake stop) as much as of m/s: the unit must be stated (``--units``)."""

_V_UNITS = sorted(k for k, (kind, _) in UNITS.items() if kind == "velocity")


def parse_bounds(items: list[str] | None) -> dict[str, tuple[float, float]]:
    """``["mu_k=0.2:0.6", "beta=1:50,alpha=0.1:5"]`` -> ``{"mu_k": (0.2, 0.6), ...}``."""
    out: dict[str, tuple[float, float]] = {}
    for item in items or []:
        for part in item.split(","):
            part = part.strip()
            if not part:
                continue
            try:
                name, rng_txt = part.split("=")
                a, b = (float(q) for q in rng_txt.split(":"))
            except ValueError:
                raise ConfigError(
                    f"--bounds: cannot parse {part!r}; expected NAME=LOW:HIGH, e.g. beta=0.1:50"
                ) from None
            if not (math.isfinite(a) and math.isfinite(b) and b > a):
                raise ConfigError(
                    f"--bounds: parameter {name.strip()!r} needs finite LOW < HIGH, got {a}, {b}"
                )
            out[name.strip()] = (a, b)
    return out


def parse_units(text: str | None, velocity_unit: str | None = None) -> dict[str, str]:
    """``--units "rad/s,N m"`` -> ``{"velocity": "rad/s", "y": "N m"}`` (the friction unit optional)."""
    out: dict[str, str] = {}
    if text:
        parts = [p.strip() for p in text.split(",")]
        if len(parts) > 2 or not parts[0]:
            raise ConfigError(f"--units: expected VELOCITY[,FRICTION], e.g. 'rad/s,N m', got {text!r}")
        out["velocity"] = parts[0]
        if len(parts) == 2 and parts[1]:
            out["y"] = parts[1]
    if velocity_unit:
        if "velocity" in out and unit_key(out["velocity"]) != unit_key(velocity_unit):
            raise ConfigError(f"--velocity-unit {velocity_unit} contradicts --units {text!r}")
        out["velocity"] = velocity_unit
    for key, unit in out.items():
        k = unit_key(unit)
        kind = UNITS.get(k, ("", 0.0))[0]
        if key == "velocity" and kind != "velocity":
            raise ConfigError(f"--units: {unit!r} is not a velocity unit; choose one of {_V_UNITS}")
        if key == "y" and (kind in ("velocity", "") and k != ""):
            raise ConfigError(f"--units: {unit!r} is not a unit of friction (N, kN, N m, mN m, kN m or 1)")
    return out


def build_parser(prog: str = "brakefiv identify") -> argparse.ArgumentParser:
    """The argument parser of the ``identify`` command."""
    p = argparse.ArgumentParser(
        prog=prog,
        description="Identify a friction law (registry brakefiv.laws) from a CSV file.",
    )
    p.add_argument(
        "--input", required=True, help="CSV with velocity and mu, friction_force or friction_torque"
    )
    p.add_argument(
        "--model",
        choices=sorted(MODELS),
        help="law to fit (default stribeck); with --compare also fitted on its own and reported",
    )
    p.add_argument("--compare", action="store_true", help="select among all laws and their nested forms")
    p.add_argument(
        "--bounds",
        action="append",
        metavar="NAME=LOW:HIGH",
        help="search bounds of a parameter (repeatable or comma separated); a fit on one has failed",
    )
    p.add_argument("--sep", help="field separator (default: detected among , ; and tab)")
    p.add_argument(
        "--units",
        metavar="VELOCITY[,FRICTION]",
        help="units of the velocity and friction columns when the file does not state them, e.g. "
        "'m/s', 'km/h,kN', 'rad/s,N m', 'deg/s' (velocity: " + ", ".join(_V_UNITS) + ")",
    )
    p.add_argument("--velocity-unit", choices=_V_UNITS, help="the velocity part of --units")
    p.add_argument("--seed", type=int, default=0, help="random seed >= 0 (default 0)")
    p.add_argument("--population", type=int, default=GAConfig.population, help="GA population N (--model)")
    p.add_argument(
        "--generations", type=int, default=GAConfig.generations, help="GA generations T (0: no GA)"
    )
    p.add_argument("--bootstrap", type=int, default=0, help="bootstrap resamples of runs or blocks (0 = off)")
    p.add_argument("--folds", type=int, default=SelectSettings.folds, help="folds of the held-out error")
    p.add_argument("--blocks", type=int, default=SelectSettings.blocks, help="contiguous blocks without runs")
    p.add_argument(
        "--alpha",
        type=float,
        default=SelectSettings.alpha_adequacy,
        help="level of the lack-of-fit and runs tests (default 0.01)",
    )
    p.add_argument(
        "--alpha-limit",
        type=float,
        default=SelectSettings.alpha_limit,
        help="level of the likelihood-ratio tests of the nested limits (default 0.05)",
    )
    p.add_argument("--max-points", type=int, default=5000, help="subsample of the selection")
    p.add_argument("--ga-points", type=int, default=1000, help="subsample of the GA (<= --max-points)")
    p.add_argument(
        "--max-speed",
        type=float,
        default=40.0,
        help="plausible largest linear speed [m/s] or angular speed [rad/s] (x 10); beyond it the fit fails",
    )
    p.add_argument(
        "--keep-duplicates", action="store_true", help="keep rows that repeat (default: read once)"
    )
    p.add_argument("--allow-poor-fit", action="store_true", help="exit 0 even when no law passes its gates")
    p.add_argument("--plot", help="write data, fit and residuals against velocity to this PNG")
    p.add_argument("--output", help="write JSON here instead of stdout")
    p.add_argument("--quiet", action="store_true", help="no progress messages on stderr")
    return p


class _Progress:
    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled
        self.t0 = time.perf_counter()

    def __call__(self, msg: str) -> None:
        if self.enabled:
            sys.stderr.write(f"[identify {time.perf_counter() - self.t0:6.1f} s] {msg}\n")
            sys.stderr.flush()


def _check_args(args: argparse.Namespace) -> None:
    checks = [
        ("--seed", args.seed >= 0, "must be >= 0"),
        ("--population", args.population >= 2, "must be >= 2"),
        ("--generations", args.generations >= 0, "must be >= 0"),
        ("--bootstrap", args.bootstrap >= 0, "must be >= 0"),
        ("--folds", args.folds >= 2, "must be >= 2"),
        ("--blocks", args.blocks >= 2, "must be >= 2"),
        ("--alpha", math.isfinite(args.alpha) and 0 < args.alpha < 0.5, "must be in (0, 0.5)"),
        (
            "--alpha-limit",
            math.isfinite(args.alpha_limit) and 0 < args.alpha_limit < 0.5,
            "must be in (0, 0.5)",
        ),
        ("--max-points", args.max_points >= 50, "must be >= 50"),
        ("--ga-points", args.ga_points >= 20, "must be >= 20"),
        ("--max-speed", math.isfinite(args.max_speed) and args.max_speed > 0, "must be > 0"),
    ]
    for name, ok, what in checks:
        if not ok:
            value = getattr(args, name[2:].replace("-", "_"))
            raise ConfigError(f"{name} {what}, got {value}")
    if args.sep is not None and args.sep not in (",", ";", "\t", "\\t", "|", " "):
        raise ConfigError(f"--sep must be one of ',', ';', tab ('\\t'), '|' or ' ', got {args.sep!r}")


def _same_file(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return a.resolve() == b.resolve()


def _check_paths(args: argparse.Namespace) -> None:
    """Refuse an output that is the input, a directory or not writable, before any work."""
    inp = Path(args.input)
    outs = [(opt, Path(p)) for opt, p in (("--output", args.output), ("--plot", args.plot)) if p]
    for opt, q in outs:
        if q.is_dir():
            raise ConfigError(f"{opt} {q}: is a directory; give the name of a file to write")
        if _same_file(q, inp):
            raise ConfigError(f"{opt} {q}: is the input file {args.input}; it would be overwritten")
        anc = q.resolve().parent
        while not anc.exists() and anc != anc.parent:
            anc = anc.parent
        if not anc.is_dir():
            raise ConfigError(f"{opt} {q}: {anc} is not a directory")
        if not os.access(anc, os.W_OK | os.X_OK):
            raise ConfigError(f"{opt} {q}: directory {anc} is not writable")
        if q.exists() and not os.access(q, os.W_OK):
            raise ConfigError(f"{opt} {q}: the file exists and is not writable")
    if len(outs) == 2 and _same_file(outs[0][1], outs[1][1]):
        raise ConfigError(f"--output and --plot are the same file {outs[0][1]}")


def _subsample(n: int, m: int) -> np.ndarray:
    """Evenly strided indices (file order kept) of at most ``m`` of ``n`` rows."""
    if n <= m:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, m).round().astype(np.int64))


def repeated_rows(v: np.ndarray, y: np.ndarray, runs: np.ndarray | None) -> dict[str, Any]:
    """Exact repeats of whole rows: ``{"rows", "distinct", "repeated", "every_row_times", "first"}``.

    ``every_row_times`` = m when every row appears exactly m >= 2 times (a file pasted m times,
    or every sample written m times: no new information); ``first`` are the indices of the
    first occurrences in file order.
    """
    cols = [v, y] + ([np.unique(runs, return_inverse=True)[1].astype(float)] if runs is not None else [])
    key = np.column_stack(cols)
    _, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    every = int(counts.min()) if counts.size and counts.min() == counts.max() and counts.min() >= 2 else None
    return {
        "rows": int(v.size),
        "distinct": int(first.size),
        "repeated": int(v.size - first.size),
        "every_row_times": every,
        "first": np.sort(first),
    }


def _plausibility(table: dict[str, Any], v: np.ndarray, y: np.ndarray, args: argparse.Namespace) -> list[str]:
    """Named errors (raised) for an unstated km/h-like velocity and reversed friction; failing
    reasons (returned) for implausible speeds and a mu column that holds no friction coefficient."""
    vmax = float(np.max(np.abs(v)))
    col = table["quantity"]
    if not table["stated"] and vmax >= KMH_TYPICAL:
        raise InputDataError(
            f"{args.input}: column 'velocity' states no unit and reaches {vmax:.4g}: that is the range "
            "of km/h (a brake stop) as much as of m/s; say which with --units km/h or --units m/s (or "
            "rad/s, deg/s, rpm), or with a units row below the header"
        )
    moving = (v != 0) & (y != 0)
    if moving.any():
        dirn = y[moving] * np.sign(v[moving])
        opposite = float(np.mean(dirn < 0))
        if np.mean(dirn) < 0 and opposite >= 0.75:
            raise InputDataError(
                f"{args.input}: column '{col}': the friction opposes the velocity's sign in "
                f"{100 * opposite:.0f} % of the rows; the laws give friction in the direction of sliding "
                f"({col} > 0 for velocity > 0). If the column holds the force on the moving body (opposite "
                "sign convention), multiply it by -1"
            )
    reasons = []
    limit = args.max_speed * (10.0 if table["velocity_kind"] == "rotary" else 1.0)
    unit = "rad/s" if table["velocity_kind"] == "rotary" else "m/s"
    if vmax > limit:
        reasons.append(
            f"largest |velocity| {vmax:.4g} {unit} exceeds the plausible speed {limit:g} {unit} "
            "(--max-speed); check the velocity unit (--units)"
        )
    if col == "mu" and float(np.max(np.abs(y))) >= 2.0:
        reasons.append(
            f"largest |mu| {float(np.max(np.abs(y))):.4g} is not a friction coefficient (expected < 2); "
            "name a force column 'friction_force'"
        )
    return reasons


def _quantity(table: dict[str, Any]) -> str:
    return {"mu": "mu", "friction_force": "force", "friction_torque": "torque"}[table["quantity"]]


def _ga_start(
    name: str,
    v: np.ndarray,
    y: np.ndarray,
    args: argparse.Namespace,
    user: dict,
    rng: np.random.Generator,
    progress: _Progress,
) -> tuple[list[np.ndarray], dict[str, Any] | None]:
    """Paper A's GA on (a subsample of) the data as one more start of the law ``name``."""
    if args.generations == 0:
        return [], None
    model = get_model(name)
    gsub = _subsample(v.size, min(args.ga_points, v.size))
    box = model.data_bounds(v, y, {k: b for k, b in user.items() if k in model.params})
    ga = GAConfig(
        population=args.population,
        generations=args.generations,
        elites=min(GAConfig.elites, args.population - 1),
    )
    progress(f"{name}: GA on {gsub.size} points (N={ga.population}, T<={ga.generations})")
    g = run_ga(model, v[gsub], y[gsub], ga, rng, box)
    return [g.params], g.to_dict(model) | {"n_points": int(gsub.size), "history": None}


def _law_block(sel: Selection, fit, intervals: dict, v: np.ndarray, y: np.ndarray) -> dict[str, Any]:
    cand = fit.cand
    yhat = cand(fit.z, v)
    fm = fit_measures(y, yhat, cand.k)
    fr = sel.friction() if sel.best is fit else None
    return {
        "model": cand.law.name,
        "form": cand.name,
        "held": cand.held,
        "params": fit.params(),
        "units": sel.units(cand),
        "intervals_95": intervals,
        "terms": cand.terms(),
        "fit": {k: fm[k] for k in ("r2_pct", "rmse", "e_sum_pct", "n")}
        | {"aic_whitened": fit.aic, "bic_whitened": fit.bic},
        "friction": fr.to_document() if fr is not None else None,
    }


def _read_input(
    args: argparse.Namespace, units: dict[str, str], user: dict[str, tuple[float, float]]
) -> tuple[dict[str, Any], list[str]]:
    """The input table (:func:`read_table`) and the laws to fit, after the checks that need the
    data: ``--bounds`` names parameters of those laws, enough rows for the largest law, some
    non-zero friction and velocity (each a named ConfigError or InputDataError)."""
    table = read_table(args.input, args.sep, units=units or None)
    v, y = table["velocity"], table["y"]
    laws = list(LAWS) if args.compare else [args.model or "stribeck"]
    unknown = sorted(set(user) - {p for n in laws for p in LAWS[n].names})
    if unknown:
        raise ConfigError(
            f"--bounds: unknown parameter {unknown[0]!r} for {', '.join(laws)} "
            f"(parameters {sorted({p for n in laws for p in LAWS[n].names})})"
        )
    k_max = max(LAWS[n].k for n in laws)
    if v.size < k_max:
        raise InputDataError(
            f"{args.input}: {v.size} data rows are fewer than the {k_max} parameters of "
            f"{max(laws, key=lambda n: LAWS[n].k)}"
        )
    col = table["quantity"]
    if not np.any(y != 0):
        raise InputDataError(
            f"{args.input}: column '{col}': the friction data are all zero: no scale to fit a law to"
        )
    if not np.any(v != 0):
        raise InputDataError(
            f"{args.input}: column 'velocity': the velocities are all zero: no sliding to fit a law to"
        )
    return table, laws


def _drop_duplicates(
    v: np.ndarray, y: np.ndarray, runs: np.ndarray | None, keep_duplicates: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, dict[str, Any], list[str]]:
    """Rows without the copies of a file whose every row repeats (unless ``keep_duplicates``),
    the duplicate counts and the warnings (also written to stderr)."""
    warnings: list[str] = []
    dup = repeated_rows(v, y, runs)
    if dup["every_row_times"] and not keep_duplicates:
        keep = dup["first"]
        warnings.append(
            f"every row appears {dup['every_row_times']} times: the file holds {dup['distinct']} distinct "
            f"measurements, each is used once (--keep-duplicates keeps the copies)"
        )
        v, y = v[keep], y[keep]
        runs = runs[keep] if runs is not None else None
    elif dup["repeated"]:
        warnings.append(
            f"{dup['repeated']} of {dup['rows']} rows repeat an earlier row exactly (kept: quantised "
            "data repeat by chance; copies would narrow the intervals)"
        )
    for w in warnings:
        sys.stderr.write(f"warning: {w}\n")
    return v, y, runs, dup, warnings


def _input_block(
    args: argparse.Namespace,
    table: dict[str, Any],
    quantity: str,
    velocity: str,
    v: np.ndarray,
    dup: dict[str, Any],
    sub: np.ndarray,
) -> dict[str, Any]:
    """The result's ``input`` block: file, quantity, units, separator, seed and row counts."""
    col = table["quantity"]
    return {
        "file": str(args.input),
        "quantity": col,
        "velocity": velocity,
        "units": {
            "velocity": param_unit("speed", quantity, velocity),
            "friction": Y_UNITS[quantity],
        },
        "units_in_file": table["units"],
        "units_stated": bool(table["stated"]),
        "separator": table["sep"],
        "seed": args.seed,
        "n_rows": int(table["velocity"].size),
        "n_used": int(v.size),
        "repeated_rows": {k: x for k, x in dup.items() if k != "first"},
        "subsample": int(sub.size),
    }


def _requested_block(doc: dict[str, Any], requested: str) -> tuple[dict[str, Any], list[str]]:
    """The result's ``requested`` block (the ``--model`` law's fit, failures and reductions)
    and its findings."""
    findings: list[str] = []
    req = doc["candidates"][requested]
    requested_doc = {
        "model": requested,
        "params": req["params"],
        "units": req["units"],
        "failures": req["failures"],
        "findings": req["findings"],
        "reductions": req["reductions"],
        "adequacy": req["adequacy"],
        "superseded_by": req.get("superseded_by"),
    }
    findings += [f"{requested}: {x}" for x in req["findings"]]
    for t in req["reductions"]:
        if t["accepted"]:
            findings.append(
                f"{requested}: {t['limit']} ({t['meaning']}; LR {t['lr']:.3g}, p = {t['p']:.2g}): "
                f"reduces to {t['reduced']}"
            )
    return requested_doc, findings


def _settings(args: argparse.Namespace, user: dict[str, tuple[float, float]]) -> SelectSettings:
    """The law selection's settings from the command line (folds, blocks, test levels, seed,
    ``--bounds``)."""
    return SelectSettings(
        folds=args.folds,
        blocks=args.blocks,
        alpha_adequacy=args.alpha,
        alpha_limit=args.alpha_limit,
        seed=args.seed,
        bounds=tuple((k, a, b) for k, (a, b) in user.items()),
    )


def _verdict_line(
    sel: Any, fit: Any, ivs: Any, result: dict[str, Any], doc: dict[str, Any], n_rows: int, n_sub: int
) -> str:
    """The verdict's one line: the selection's, or the final fit's on all rows when the
    selection ran on a subsample."""
    if fit is None or fit is sel.best:
        return doc["verdict"]
    return sel.verdict(
        fit,
        ivs,
        result["preferred"]["fit"]["r2_pct"],
        doc["noise"]["phi_rows"],
        f" (all {n_rows} rows; selection on {n_sub})",
    )


def _preferred_block(
    args: argparse.Namespace,
    sel: Any,
    fit: Any,
    ivs: Any,
    v: np.ndarray,
    y: np.ndarray,
    sample: tuple[np.ndarray, np.ndarray, np.ndarray | None],
    requested: str | None,
    rng: np.random.Generator,
    progress: Any,
) -> tuple[dict[str, Any], list[str]]:
    """The result's ``preferred`` block (the law that passed, with how it was selected and the
    optional bootstrap on the selection's ``sample``) and the selected fit's findings."""
    vs, ys, rs = sample
    preferred = _law_block(sel, fit, ivs, v, y) | {
        "selected_by": "held-out one-standard-error rule over the registry's laws and nested forms"
        if args.compare
        else f"--model {requested} (or the nested form it reduces to)",
    }
    if args.bootstrap > 0:
        progress(f"{fit.cand.name}: bootstrap, {args.bootstrap} resamples")
        preferred["bootstrap_95"] = bootstrap(sel, vs, ys, rs, args.bootstrap, rng)
    sel_fit = sel.fits[sel.selected]  # type: ignore[index]
    return preferred, [f"{sel.selected}: {x}" for x in sel_fit.gates["findings"]]


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Execute an identification from parsed arguments; returns the JSON-ready result.

    ``preferred`` is the law that passed (selected by ``--compare``, else the ``--model`` law
    or the simpler form it reduces to), with its parameters, 95 % intervals, units, terms and
    fit measures; ``selection`` has every candidate with its gates; ``verdict`` =
    ``{"passed", "line", "reasons", "findings", "warnings"}``.
    """
    _check_args(args)
    _check_paths(args)
    units = parse_units(args.units, args.velocity_unit)
    user = parse_bounds(args.bounds)
    if args.model and args.model not in LAWS:  # pragma: no cover - argparse choices
        raise ConfigError(f"--model: unknown law {args.model!r}")
    t_read = time.perf_counter()
    table, laws = _read_input(args, units, user)
    v, y, runs = table["velocity"], table["y"], table["runs"]
    reasons = _plausibility(table, v, y, args)
    v, y, runs, dup, warnings = _drop_duplicates(v, y, runs, args.keep_duplicates)
    quantity, velocity = _quantity(table), table["velocity_kind"]
    progress = _Progress(not args.quiet and v.size > args.max_points)
    progress(f"read {v.size} rows in {time.perf_counter() - t_read:.1f} s")
    settings = _settings(args, user)
    rng = make_rng(args.seed, "cli", "identify")
    sub = _subsample(v.size, args.max_points)
    vs, ys, rs = v[sub], y[sub], (runs[sub] if runs is not None else None)
    extra, ga_doc = {}, None
    requested = args.model or (None if args.compare else "stribeck")
    if requested:
        starts, ga_doc = _ga_start(requested, vs, ys, args, user, rng, progress)
        extra = {requested: starts}
    progress(f"selection over {'all laws' if args.compare else requested} on {vs.size} points")
    sel = select_law(vs, ys, rs, settings, laws, quantity, velocity, extra_starts=extra)
    doc = sel.to_dict()
    findings: list[str] = []
    fit = sel.best
    ivs = sel.intervals
    if fit is not None and sub.size < v.size:
        progress(f"{fit.cand.name}: final fit on all {v.size} rows")
        phi_rows = rows_phi(v, y, runs, window=max(args.max_points // 3, 200))
        progress(f"AR(1) coefficient of consecutive rows {phi_rows:.3f} (3 contiguous windows)")
        fit, ivs = refit_all(sel, v, y, runs, phi_rows)
        doc["noise"]["phi_rows"] = phi_rows
    result: dict[str, Any] = {
        "input": _input_block(args, table, quantity, velocity, v, dup, sub),
        "selection": doc,
    }
    if ga_doc is not None:
        result["ga"] = ga_doc
    if requested:
        result["requested"], req_findings = _requested_block(doc, requested)
        findings += req_findings
    if fit is not None:
        result["preferred"], fit_findings = _preferred_block(
            args, sel, fit, ivs, v, y, (vs, ys, rs), requested, rng, progress
        )
        findings += fit_findings
    else:
        reasons.append(doc["verdict"])
    if requested and not args.compare:
        req = doc["candidates"][requested]
        if req.get("superseded_by") is None:  # the requested law's own failures fail the verdict
            reasons += [f"{requested}: {x}" for x in req["failures"] + req["adequacy"]["reasons"]]
    reasons = list(dict.fromkeys(reasons))
    line = _verdict_line(sel, fit, ivs, result, doc, v.size, sub.size)
    result["verdict"] = {
        "passed": not reasons,
        "line": line,
        "reasons": reasons,
        "findings": list(dict.fromkeys(findings)),
        "warnings": warnings,
    }
    result["_plot"] = (v, y, sel, fit, requested)
    progress("done")
    return result


def _write_plot(args: argparse.Namespace, result: dict[str, Any], where: str) -> None:
    from brakefiv.identify.plot import plot_fit

    v, y, sel, fit, requested = result["_plot"]
    curves = []
    if fit is not None:
        curves.append((fit.cand.name, lambda vv, f=fit: f.cand(f.z, vv)))
    if requested and requested in sel.fits and (fit is None or requested != fit.cand.name):
        r = sel.fits[requested]
        curves.append((requested, lambda vv, f=r: f.cand(f.z, vv)))
    if not curves:
        best = min(sel.fits.values(), key=lambda f: f.ssr_w)
        curves.append((best.cand.name + " (failed)", lambda vv, f=best: f.cand(f.z, vv)))
    units = result["input"]["units"]
    title = (
        f"{Path(args.input).name}: "
        + ("passed: " if result["verdict"]["passed"] else "FAILED: ")
        + result["verdict"]["line"]
    )
    try:
        plot_fit(args.plot, v, y, curves, result["input"]["quantity"], units, title=title)
    except (OSError, ValueError, RuntimeError) as exc:
        raise OutputError(
            f"--plot {args.plot}: cannot write the figure ({exc}); the JSON result is in {where}"
        ) from None


def main(argv: list[str] | None = None, prog: str = "brakefiv identify") -> int:
    """Entry point of the ``identify`` subcommand; returns the exit status (0, 2 or 3)."""
    args = build_parser(prog).parse_args(argv)
    result = run(args)
    plot_data = result.pop("_plot")
    text = json.dumps(_clean(result), indent=2, sort_keys=True) + "\n"
    if args.output:
        from brakefiv.io import write_text

        try:
            write_text(args.output, text)
        except OSError as exc:
            raise OutputError(
                f"--output {args.output}: cannot write the result ({exc.strerror or exc})"
            ) from None
        where = args.output
    else:
        sys.stdout.write(text)
        sys.stdout.flush()
        where = "stdout"
    sys.stderr.write(f"verdict: {result['verdict']['line']}\n")
    if args.plot:
        result["_plot"] = plot_data
        _write_plot(args, result, where)
    if not result["verdict"]["passed"]:
        sys.stderr.write(
            "warning: no law passed its gates: " + "; ".join(result["verdict"]["reasons"]) + "\n"
        )
        if not args.allow_poor_fit:
            sys.stderr.write(f"exit status {EXIT_POOR_FIT} (poor fit); --allow-poor-fit accepts it\n")
            return EXIT_POOR_FIT
    return EXIT_OK


def _clean(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, np.ndarray):
        return _clean(x.tolist())
    if isinstance(x, np.floating | float):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x
