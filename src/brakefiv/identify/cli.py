"""``python -m brakefiv identify``: identify a friction law from a CSV file.

The identifier serves data that did not come from this pipeline. CSV columns:

* ``velocity`` -- sliding speed [m/s] (required);
* ``mu`` [1], or ``friction_force`` [N] with an optional ``normal_force`` [N]
  (then ``mu = friction_force / normal_force``); with ``friction_force`` alone the
  law is fitted to the force directly and the level parameters (``mu_k``,
  ``mu_s``, ``sigma``) are in N: their default bounds are scaled by
  ``max |friction_force|`` unless ``--bounds`` gives them;
* ``run`` -- optional label of the test run of each row (bootstrap and held-out
  comparison then work on whole runs).

The result (parameters with uncertainties, fit measures) is JSON on stdout or in
``--output``. Bad input raises :class:`brakefiv.errors.InputDataError` naming the
column or line and the problem.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from brakefiv.errors import ConfigError, InputDataError
from brakefiv.identify.api import IdentifySettings, identify
from brakefiv.identify.compare import heldout_compare
from brakefiv.identify.ga import GAConfig
from brakefiv.identify.models import MODELS, FrictionModel, get_model
from brakefiv.seeds import rng as make_rng

LEVEL_PARAMS = ("mu_k", "mu_s", "sigma")


def read_table(path: str | Path) -> dict[str, Any]:
    """Read and validate an identification CSV.

    Returns ``{"velocity", "y", "runs", "quantity", "columns"}`` with ``y`` = mu or
    friction force. Raises :class:`InputDataError` naming the file, column and line.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # a spreadsheet's byte-order mark is not a column name
    except OSError as exc:
        raise InputDataError(f"{path}: cannot read input file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise InputDataError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.object[exc.start : exc.start + 1]!r})"
        ) from None
    rows = list(csv.reader(text.splitlines()))
    if not rows:
        raise InputDataError(f"{path}: empty file, expected a header line with column 'velocity'")
    header = [h.strip() for h in rows[0]]
    data = rows[1:]
    if "velocity" not in header:
        raise InputDataError(f"{path}: missing column 'velocity' (found columns {header})")
    if "mu" in header:
        quantity = "mu"
    elif "friction_force" in header:
        quantity = "friction_force"
    else:
        raise InputDataError(f"{path}: missing column 'mu' or 'friction_force' (found columns {header})")
    wanted = ["velocity", quantity]
    if quantity == "friction_force" and "normal_force" in header:
        wanted.append("normal_force")
    cols: dict[str, list[float]] = {c: [] for c in wanted}
    runs: list[str] = []
    has_run = "run" in header
    for i, row in enumerate(data):
        line = i + 2
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise InputDataError(f"{path}: line {line} has {len(row)} fields, the header has {len(header)}")
        for c in wanted:
            raw = row[header.index(c)].strip()
            if raw == "":
                raise InputDataError(f"{path}: line {line}, column '{c}': missing value")
            try:
                x = float(raw)
            except ValueError:
                raise InputDataError(
                    f"{path}: line {line}, column '{c}': non-numeric value {raw!r}"
                ) from None
            if math.isnan(x):
                raise InputDataError(f"{path}: line {line}, column '{c}': NaN")
            if math.isinf(x):
                raise InputDataError(f"{path}: line {line}, column '{c}': infinite value")
            cols[c].append(x)
        if has_run:
            runs.append(row[header.index("run")].strip())
    v = np.array(cols["velocity"], dtype=float)
    y = np.array(cols[quantity], dtype=float)
    if "normal_force" in cols:
        fn = np.array(cols["normal_force"], dtype=float)
        bad = np.flatnonzero(fn <= 0)
        if bad.size:
            raise InputDataError(
                f"{path}: line {int(bad[0]) + 2}, column 'normal_force': not positive ({fn[bad[0]]})"
            )
        y = y / fn
        quantity = "mu"
    return {
        "velocity": v,
        "y": y,
        "runs": np.array(runs) if has_run else None,
        "quantity": quantity,
        "columns": header,
    }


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


def force_bounds(model: FrictionModel, scale: float) -> dict[str, tuple[float, float]]:
    """Default bounds of the level parameters when fitting force [N] directly."""
    lo, hi = model.bounds()
    out: dict[str, tuple[float, float]] = {}
    for p in LEVEL_PARAMS:
        if p not in model.params:
            continue
        i = model.index(p)
        if p == "mu_k":
            out[p] = (0.0, 1.5 * scale)
        elif p == "mu_s":
            out[p] = (0.0, 3.0 * scale)
        else:
            out[p] = (lo[i] * scale, hi[i] * scale)
    return out


def build_parser(prog: str = "brakefiv identify") -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=prog,
        description="Identify a Stribeck friction law (Wang et al. 2026, eq. 1) from a CSV file.",
    )
    p.add_argument("--input", required=True, help="CSV with velocity [m/s] and mu or friction_force [N]")
    p.add_argument("--model", default="stribeck", choices=sorted(MODELS), help="friction law")
    p.add_argument("--compare", action="store_true", help="compare all models on held-out runs")
    p.add_argument(
        "--bounds",
        action="append",
        metavar="NAME=LOW:HIGH",
        help="search bounds of a parameter (repeatable or comma separated)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--population", type=int, default=GAConfig.population, help="GA population N")
    p.add_argument("--generations", type=int, default=GAConfig.generations, help="GA generations T")
    p.add_argument("--bootstrap", type=int, default=100, help="bootstrap resamples (0 = off)")
    p.add_argument("--folds", type=int, default=5, help="folds of the held-out comparison")
    p.add_argument("--output", help="write JSON here instead of stdout")
    return p


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Execute an identification from parsed arguments; returns the JSON-ready result."""
    table = read_table(args.input)
    model = get_model(args.model)
    v, y, runs = table["velocity"], table["y"], table["runs"]
    models = sorted(MODELS.values(), key=lambda m: m.k) if args.compare else [model]
    k_max = max(m.k for m in models)
    if v.size < k_max:
        raise InputDataError(
            f"{args.input}: {v.size} data rows are fewer than the {k_max} parameters of "
            f"{max(models, key=lambda m: m.k).name}"
        )
    user = parse_bounds(args.bounds)
    scale = float(np.max(np.abs(y))) if table["quantity"] == "friction_force" else 1.0
    ga = GAConfig(
        population=args.population,
        generations=args.generations,
        elites=min(GAConfig.elites, args.population - 1),
    )
    settings = IdentifySettings(ga=ga, bootstrap=args.bootstrap)
    rng = make_rng(args.seed, "cli", "identify")

    def bounds_for(m: FrictionModel):
        over = force_bounds(m, scale) if table["quantity"] == "friction_force" else {}
        over.update({k: b for k, b in user.items() if k in m.params or m is model})
        return m.bounds(over)

    result = identify(model, v, y, runs, settings, rng, bounds_for(model))
    result["input"] = {
        "file": str(args.input),
        "quantity": table["quantity"],
        "level_units": "N" if table["quantity"] == "friction_force" else "1",
        "velocity": "sliding speed, m/s",
        "seed": args.seed,
        "ga": {"population": ga.population, "generations": ga.generations},
    }
    if args.compare:
        result["comparison"] = heldout_compare(
            models, v, y, runs if runs is not None else np.zeros(v.size), ga, rng, folds=args.folds
        )
    return result


def main(argv: list[str] | None = None, prog: str = "brakefiv identify") -> int:
    """Entry point of the ``identify`` subcommand; returns the exit status."""
    args = build_parser(prog).parse_args(argv)
    result = run(args)
    text = json.dumps(_clean(result), indent=2, sort_keys=True) + "\n"
    if args.output:
        from brakefiv.io import write_text

        write_text(args.output, text)
    else:
        sys.stdout.write(text)
    return 0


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
