"""``python -m brakefiv identify``: identify a friction law from a CSV file.

The identifier serves data that did not come from this pipeline. CSV columns
(names in any case; separator ``,`` ``;`` or tab; see :mod:`brakefiv.identify.csvdata`):

* ``velocity`` -- sliding speed [m/s] (required; another unit in a units row or with
  ``--velocity-unit``);
* ``mu`` [1], or ``friction_force`` [N] with an optional ``normal_force`` [N]
  (then ``mu = friction_force / normal_force``); with ``friction_force`` alone the
  law is fitted to the force and its level parameters are in N, its viscous
  coefficient in N s/m;
* ``run`` -- optional label of the test run of each row (bootstrap and held-out
  comparison then work on whole runs, else on contiguous blocks of samples).

Every fit takes its search box and starts from the data's scale
(:meth:`brakefiv.laws.FrictionLaw.default_bounds`) unless ``--bounds`` gives them.
Large files: the bootstrap, the profile likelihood and the comparison work on an
evenly spread subsample of at most ``--max-points`` rows (the GA on at most
``--ga-points`` of them, paper A's GA is the costly part); the final
least-squares fit, its standard errors and the fit measures use every row.

Exit status: 0 fit passed its quality gates; 2 bad input or bad argument (a named
error on stderr, nothing written); 3 the fit failed its gates
(:mod:`brakefiv.identify.quality`; the JSON is written and says why) unless
``--allow-poor-fit``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.identify.csvdata import read_table
from brakefiv.identify.ga import GAConfig, run_ga
from brakefiv.identify.identifiability import assess
from brakefiv.identify.models import MODELS, FrictionModel, get_model
from brakefiv.identify.quality import QualitySettings, binned_bias, gate_fit
from brakefiv.identify.refine import refine
from brakefiv.identify.select import block_select, fit_multistart
from brakefiv.identify.stats import fit_measures
from brakefiv.identify.uncertainty import bootstrap_runs, profile_likelihood
from brakefiv.laws import data_scale
from brakefiv.seeds import rng as make_rng
from brakefiv.units import KMH_PER_MS

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_OK",
    "EXIT_POOR_FIT",
    "build_parser",
    "main",
    "parse_bounds",
    "read_table",
    "run",
]

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_POOR_FIT = 3

VELOCITY_UNITS = {"m/s": 1.0, "mm/s": 1e-3, "km/h": 1.0 / KMH_PER_MS}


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
            out[name.strip()] = (a, b)
    return out


def build_parser(prog: str = "brakefiv identify") -> argparse.ArgumentParser:
    """The argument parser of the ``identify`` command."""
    p = argparse.ArgumentParser(
        prog=prog,
        description="Identify a friction law (registry brakefiv.laws) from a CSV file.",
    )
    p.add_argument("--input", required=True, help="CSV with velocity [m/s] and mu or friction_force [N]")
    p.add_argument("--model", default="stribeck", choices=sorted(MODELS), help="friction law")
    p.add_argument("--compare", action="store_true", help="select among all laws on held-out blocks/runs")
    p.add_argument(
        "--bounds",
        action="append",
        metavar="NAME=LOW:HIGH",
        help="search bounds of a parameter (repeatable or comma separated)",
    )
    p.add_argument("--sep", help="field separator (default: detected among , ; and tab)")
    p.add_argument(
        "--velocity-unit",
        choices=sorted(VELOCITY_UNITS),
        help="unit of the velocity column when the file does not state it (default m/s)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed >= 0 (default 0)")
    p.add_argument("--population", type=int, default=GAConfig.population, help="GA population N")
    p.add_argument("--generations", type=int, default=GAConfig.generations, help="GA generations T")
    p.add_argument("--bootstrap", type=int, default=100, help="bootstrap resamples (0 = off)")
    p.add_argument("--folds", type=int, default=5, help="folds of the held-out comparison")
    p.add_argument("--blocks", type=int, default=20, help="contiguous blocks when there is no run column")
    p.add_argument("--z", type=float, default=2.0, help="standard errors a larger law must win by")
    p.add_argument(
        "--max-points", type=int, default=5000, help="subsample for GA, bootstrap, profile, comparison"
    )
    p.add_argument("--ga-points", type=int, default=1000, help="subsample of the GA (<= --max-points)")
    p.add_argument("--min-r2", type=float, default=QualitySettings.min_r2_pct, help="R2 gate [%%]")
    p.add_argument(
        "--max-bias",
        type=float,
        default=QualitySettings.max_bias_rmse,
        help="largest velocity-binned mean residual / RMSE of a passed fit",
    )
    p.add_argument(
        "--max-speed",
        type=float,
        default=40.0,
        help="plausible largest sliding speed [m/s]; beyond it the fit fails (km/h data?)",
    )
    p.add_argument("--allow-poor-fit", action="store_true", help="exit 0 even when the fit fails its gates")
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
        ("--z", math.isfinite(args.z) and args.z >= 0, "must be a finite number >= 0"),
        ("--max-points", args.max_points >= 50, "must be >= 50"),
        ("--ga-points", args.ga_points >= 20, "must be >= 20"),
        ("--min-r2", math.isfinite(args.min_r2) and args.min_r2 <= 100, "must be a number <= 100"),
        ("--max-bias", math.isfinite(args.max_bias) and args.max_bias > 0, "must be > 0"),
        ("--max-speed", math.isfinite(args.max_speed) and args.max_speed > 0, "must be > 0"),
    ]
    for name, ok, what in checks:
        if not ok:
            value = getattr(args, name[2:].replace("-", "_"))
            raise ConfigError(f"{name} {what}, got {value}")
    if args.sep is not None and args.sep not in (",", ";", "\t", "\\t", "|", " "):
        raise ConfigError(f"--sep must be one of ',', ';', tab ('\\t'), '|' or ' ', got {args.sep!r}")


def _subsample(n: int, m: int) -> np.ndarray:
    """Evenly strided indices (file order kept) of at most ``m`` of ``n`` rows."""
    if n <= m:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, m).round().astype(np.int64))


def _fit_model(
    model: FrictionModel,
    v: np.ndarray,
    y: np.ndarray,
    runs: np.ndarray | None,
    sub: np.ndarray,
    bounds: tuple[np.ndarray, np.ndarray],
    args: argparse.Namespace,
    rng: np.random.Generator,
    quality: QualitySettings,
    extra_reasons: list[str],
    progress: _Progress,
) -> dict[str, Any]:
    """GA (paper A) + multi-start least squares on the subsample, final fit on all rows, gates."""
    vs, ys = v[sub], y[sub]
    gsub = _subsample(vs.size, min(args.ga_points, vs.size))
    ga = GAConfig(
        population=args.population,
        generations=args.generations,
        elites=min(GAConfig.elites, args.population - 1),
    )
    progress(f"{model.name}: GA on {gsub.size} points (N={ga.population}, T<={ga.generations})")
    g = run_ga(model, vs[gsub], ys[gsub], ga, rng, bounds)
    starts = [g.params, *model.law.starts(vs, ys)]
    progress(f"{model.name}: least squares from {len(starts)} starts")
    th_sub, _, _, _ = fit_multistart(model, vs, ys, bounds, starts)
    progress(f"{model.name}: final least squares on all {v.size} points")
    ref = refine(model, v, y, th_sub, bounds)
    fm = fit_measures(y, model(ref.params, v), model.k)
    out: dict[str, Any] = {
        "model": model.name,
        "params_order": list(model.params),
        "bounds": {p: [float(a), float(b)] for p, a, b in zip(model.params, *bounds, strict=True)},
        "n_points": int(v.size),
        "ga": g.to_dict(model) | {"n_points": int(gsub.size)},
        "ga_fit": fit_measures(ys, model(g.params, vs), model.k),
        "refined": ref.to_dict(model),
        "refined_fit": fm,
    }
    progress(f"{model.name}: profile likelihood on {vs.size} points")
    se_sub = ref.se * math.sqrt(v.size / vs.size)
    profile = profile_likelihood(model, vs, ys, ref.params, bounds, se_sub, max_steps=25)
    out["profile"] = profile
    out["profile"]["n_points"] = int(vs.size)  # type: ignore[assignment]
    if args.bootstrap > 0:
        progress(f"{model.name}: bootstrap, {args.bootstrap} resamples of {vs.size} points")
        r_sub = runs[sub] if runs is not None else np.zeros(vs.size)
        out["bootstrap"] = bootstrap_runs(model, vs, ys, r_sub, ref.params, bounds, args.bootstrap, rng)
    prof = {k: v_ for k, v_ in profile.items() if k in model.params}
    out["identifiability"] = assess(model, v, ref.params, prof, ref.corr)
    bias = binned_bias(v, y - model(ref.params, v), quality.bias_bins, quality.bias_floor * np.abs(y).max())
    out["quality"] = gate_fit(
        model.params, ref.params, bounds, fm["r2_pct"], ref.success, quality, extra=extra_reasons, bias=bias
    )
    return out


def _plausibility(table: dict[str, Any], v: np.ndarray, y: np.ndarray, args: argparse.Namespace) -> list[str]:
    reasons = []
    vmax = float(np.max(np.abs(v)))
    if vmax > args.max_speed:
        reasons.append(
            f"largest |velocity| {vmax:.4g} m/s exceeds the plausible sliding speed {args.max_speed:g} m/s "
            "(--max-speed); if the velocities are in km/h, say so with --velocity-unit km/h or a units row"
        )
    if table["quantity"] == "mu":
        mmax = float(np.max(np.abs(y)))
        if mmax >= 2.0:
            reasons.append(
                f"largest |mu| {mmax:.4g} is not a friction coefficient (expected < 2); "
                "name a force column 'friction_force'"
            )
    return reasons


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Execute an identification from parsed arguments; returns the JSON-ready result.

    The result holds the fit of ``--model`` at the top level (parameters, standard
    errors, profile and bootstrap intervals, identifiability, ``quality``), with
    ``--compare`` the block/run held-out ``comparison`` and the full fit of the
    ``preferred`` law, and ``verdict`` = ``{"passed", "reasons"}`` over all gates.
    """
    _check_args(args)
    t_read = time.perf_counter()
    table = read_table(args.input, args.sep)
    v, y, runs = table["velocity"], table["y"], table["runs"]
    if args.velocity_unit:
        if table["units"]["velocity"] != "default":
            raise ConfigError(
                f"--velocity-unit {args.velocity_unit}: {args.input} already states the velocity unit "
                f"{table['units']['velocity']!r}"
            )
        v = v * VELOCITY_UNITS[args.velocity_unit]
    model = get_model(args.model)
    models = sorted(MODELS.values(), key=lambda m: (m.k, m.name)) if args.compare else [model]
    k_max = max(m.k for m in models)
    if v.size < k_max:
        raise InputDataError(
            f"{args.input}: {v.size} data rows are fewer than the {k_max} parameters of "
            f"{max(models, key=lambda m: m.k).name}"
        )
    col = "mu" if table["quantity"] == "mu" else "friction_force"
    try:
        data_scale(v, y)
    except ValueError as exc:
        which = "velocity" if "velocities" in str(exc) else col
        raise InputDataError(f"{args.input}: column '{which}': {exc}") from None
    progress = _Progress(not args.quiet and v.size > args.max_points)
    progress(f"read {v.size} rows in {time.perf_counter() - t_read:.1f} s")
    user = parse_bounds(args.bounds)
    quality = QualitySettings(min_r2_pct=args.min_r2, max_bias_rmse=args.max_bias)
    extra = _plausibility(table, v, y, args)
    rng = make_rng(args.seed, "cli", "identify")
    sub = _subsample(v.size, args.max_points)

    def bounds_for(m: FrictionModel) -> tuple[np.ndarray, np.ndarray]:
        over = {k: b for k, b in user.items() if k in m.params or m is model}
        return m.data_bounds(v, y, over)

    unknown = sorted(set(user) - {p for m in models for p in m.params})
    if unknown:
        model.data_bounds(v, y, {unknown[0]: user[unknown[0]]})  # raises the named ConfigError
    quantity = "force" if table["quantity"] == "friction_force" else "mu"
    result = _fit_model(model, v, y, runs, sub, bounds_for(model), args, rng, quality, extra, progress)
    result["units"] = model.units_for(quantity)
    result["input"] = {
        "file": str(args.input),
        "quantity": table["quantity"],
        "level_units": "N" if quantity == "force" else "1",
        "velocity": "sliding speed, m/s",
        "units_in_file": table["units"],
        "separator": table["sep"],
        "seed": args.seed,
        "n_rows": int(v.size),
        "subsample": int(sub.size),
        "ga": {"population": args.population, "generations": args.generations},
    }
    reasons = [f"{model.name}: {r}" for r in result["quality"]["reasons"]]
    preferred = result
    if args.compare:
        progress(f"comparison of {len(models)} laws on {sub.size} points")
        bounds = {m.name: bounds_for(m) for m in models}
        r_sub = runs[sub] if runs is not None else None
        cmp_ = block_select(
            models, v[sub], y[sub], r_sub, bounds, quality, folds=args.folds, blocks=args.blocks, z=args.z
        )
        result["comparison"] = cmp_
        gates = {k: f["quality"] for k, f in cmp_["full_fit"].items()}
        if all(not g["passed"] for g in gates.values()):
            reasons.append("comparison: every law's fit failed its gates (on a bound, unmoved or poor R2)")
        pname = cmp_["preferred"]
        if pname != model.name:
            pm = get_model(pname)
            preferred = _fit_model(pm, v, y, runs, sub, bounds[pname], args, rng, quality, extra, progress)
            preferred["units"] = pm.units_for(quantity)
            reasons += [f"{pname} (preferred): {r}" for r in preferred["quality"]["reasons"]]
    result["preferred"] = {
        "model": preferred["model"],
        "selected_by": "block/run held-out comparison" if args.compare else "--model",
        "params": preferred["refined"]["params"],
        "se": preferred["refined"]["se"],
        "units": preferred["units"],
        "profile_95": {
            p: [preferred["profile"][p]["low"], preferred["profile"][p]["high"]]
            for p in preferred["params_order"]
        },
        "bootstrap_95": (
            {p: [b["q025"], b["q975"]] for p, b in preferred["bootstrap"]["params"].items()}
            if "bootstrap" in preferred
            else None
        ),
        "identifiable": {p: f["identifiable"] for p, f in preferred["identifiability"].items()},
        "fit": {k: preferred["refined_fit"][k] for k in ("r2_pct", "rmse", "aic", "bic", "n")},
        "quality": preferred["quality"],
    }
    if preferred is not result:
        result["preferred"]["full"] = {
            k: preferred[k] for k in ("refined", "refined_fit", "profile", "bootstrap")
        }
    reasons = list(dict.fromkeys(reasons))
    result["verdict"] = {"passed": not reasons, "reasons": reasons}
    if args.plot:
        from brakefiv.identify.plot import plot_fit

        fits = [(get_model(preferred["model"]), np.array(list(preferred["refined"]["params"].values())))]
        if preferred is not result:
            fits.append((model, np.array(list(result["refined"]["params"].values()))))
        verdict = "passed" if not reasons else "FAILED: " + "; ".join(reasons)
        plot_fit(args.plot, v, y, fits, table["quantity"], title=f"{Path(args.input).name}: {verdict}")
    progress("done")
    return result


def main(argv: list[str] | None = None, prog: str = "brakefiv identify") -> int:
    """Entry point of the ``identify`` subcommand; returns the exit status (0, 2 or 3)."""
    args = build_parser(prog).parse_args(argv)
    result = run(args)
    text = json.dumps(_clean(result), indent=2, sort_keys=True) + "\n"
    if args.output:
        from brakefiv.io import write_text

        write_text(args.output, text)
    else:
        sys.stdout.write(text)
    if not result["verdict"]["passed"]:
        sys.stderr.write(
            "warning: the fit failed its quality gates: " + "; ".join(result["verdict"]["reasons"]) + "\n"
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
