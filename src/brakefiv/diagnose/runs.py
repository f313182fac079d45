"""Which of a campaign's runs a test can use: the Stribeck region and self-excited drags.

Two properties of the data decide whether a run can carry a steady-state test (the level of
a drag run against the curve the stops imply, docs/diagnosis.md):

* **the Stribeck region** of the baseline law: where its falling branch still falls, the
  shape fitted to the stops errs by more than the effects the tests look for (a wrong law
  family, as on the second generator, leaves its own residual there). Generic for any law of
  the registry: with D the whole drop of the law's curve S over the speeds of the stops (from
  its peak to its lowest value beyond it) and R(v) the drop still left beyond v
  (S(v) - min of S over [v, v_max]), v lies outside the region when R(v) <= exp(-k) D,
  k = ``kinetic_speed_factor``. For eq. (1) (S - mu_k ~ (mu_s - mu_k) exp(-alpha v)) this is
  v >= v_peak + k / alpha (v_peak ~ 0.1 m/s, where tanh(beta v) has risen), the former rule
  v > k / alpha; a law without a falling branch has no region.
* **self-excitation**: a friction-excited limit cycle (stick-slip, squeal) moves the mean
  friction of the windows it covers away from the steady curve (by 7 % in the second
  generator's stick-slipping drags) and is no steady sliding, which the friction model
  describes. Its amplitude is set by the friction nonlinearity, not by the forcing, so it
  stands far above the forced vibration of stable sliding: :func:`mark_self_excited` marks the
  windows whose tangential vibration lies ``self_excited_db`` above that of stable sliding (a
  stop's own fastest speeds; for a drag, the stops at its clamp force) and leaves them out of
  every fit and test. On the second generator with the pad's tangential mode as a degree of
  freedom, stick-slip lies 20-30 dB above stable sliding; the virtual rig's low-speed
  de-damping raises its vibration by 5-8 dB (docs/virtual-rig.md), far below the 15 dB default.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from brakefiv.diagnose.friction import ExtendedLaw
from brakefiv.diagnose.series import Condition

__all__ = ["mark_self_excited", "stribeck_region_end", "steady_drag_runs"]


def stribeck_region_end(
    model: ExtendedLaw, params: Mapping[str, float], v_lo: float, v_hi: float, factor: float
) -> float:
    """Sliding speed [m s-1] above which the baseline law's falling branch has decayed.

    ``v_lo``..``v_hi``: the sliding speeds the stops cover; ``factor`` = k of the module
    docstring (the drop left beyond the returned speed is at most exp(-k) of the whole drop).
    ``v_lo`` when the curve does not fall.
    """
    if not (np.isfinite(v_lo) and np.isfinite(v_hi)) or v_hi <= v_lo:
        return float(v_lo)
    v = np.geomspace(max(v_lo, 1e-4), v_hi, 400)
    s = model.steady_curve(params, v)
    ip = int(np.argmax(s))
    tail_min = np.minimum.accumulate(s[::-1])[::-1]  # min of S over [v, v_hi]
    drop = float(s[ip] - tail_min[ip])
    if not np.isfinite(drop) or drop <= 1e-9 * max(abs(float(s[ip])), 1e-12):
        return float(v_lo)
    left = s - tail_min
    ok = np.flatnonzero((np.arange(v.size) >= ip) & (left <= np.exp(-factor) * drop))
    return float(v[ok[0]]) if ok.size else float(v_hi)


def _rms_db(c: Condition) -> np.ndarray | None:
    """20 log10 of the tangential RMS per (run, speed bin), NaN where empty; None without it."""
    if "rms_acc_tangential" not in c.ds or "speed_bin" not in c.ds.coords:
        return None
    x = np.asarray(c.ds["rms_acc_tangential"].transpose("run", "speed_bin").values, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(x > 0, 20 * np.log10(x), np.nan)


def _stable_level(db: np.ndarray) -> np.ndarray:
    """Per run: the median level [dB] of its fastest quarter of speed bins (at least one)."""
    out = np.full(db.shape[0], np.nan)
    for i, row in enumerate(db):
        j = np.flatnonzero(np.isfinite(row))
        if j.size:
            out[i] = float(np.median(row[j[-max(1, j.size // 4) :]]))
    return out


def _neighbours(mask: np.ndarray) -> np.ndarray:
    """Bins (run, bin) next to a marked one."""
    side = np.zeros_like(mask)
    side[:, 1:] |= mask[:, :-1]
    side[:, :-1] |= mask[:, 1:]
    return side


def _hysteresis(excess: np.ndarray, limit: float) -> np.ndarray:
    """Speed bins (run, bin) in a limit cycle: ``limit`` dB above stable sliding, the contiguous
    bins still a fifth of that above (the cycle grows and decays across bin edges), and one
    guard bin on either side (a bin without a complete RMS window, or the tail of the decay)."""
    loud = excess >= limit
    near = excess >= limit / 5.0
    for _ in range(excess.shape[1]):
        grown = loud | (near & _neighbours(loud))
        if (grown == loud).all():
            break
        loud = grown
    return loud | _neighbours(loud)


def _window_bins(c: Condition) -> np.ndarray:
    """Index of the speed bin of every window (run, t); -1 outside the bins."""
    centres = np.asarray(c.ds["speed_bin"].values, float)
    half = 0.5 * (np.median(np.diff(centres)) if centres.size > 1 else 1.0)
    edges = np.append(centres - half, centres[-1] + half)
    spd = np.asarray(c.ds["speed_t"].transpose("run", "t").values, float) if "speed_t" in c.ds else None
    if spd is None:
        return np.full(c.mask.shape, -1)
    idx = np.digitize(np.nan_to_num(spd, nan=-1.0), edges) - 1
    return np.where((idx >= 0) & (idx < centres.size), idx, -1)


def mark_self_excited(by_t: Mapping[float, Sequence[Condition]], sc: Mapping) -> None:
    """Mark the windows in a friction-excited limit cycle, and leave them out of every fit and test.

    A limit cycle's amplitude is set by the friction nonlinearity, not by the forcing: it
    stands far above the forced vibration of stable sliding. The reference of stable sliding
    is a stop's own level in its fastest quarter of speed bins (where no falling branch
    de-damps the pad); a stop's speed bin whose tangential RMS lies ``self_excited_db`` or
    more above it is self-excited, and so is a drag run whose level lies that far above the
    stable level of the stops at its clamp force (all stops when none has it). Such windows
    are not steady sliding, which the friction model describes: they leave ``mask``. Sets
    ``self_excited`` (per run: any window marked) and ``excitation`` (the evidence) on every
    condition; ``sc`` is the ``diagnose.spectral`` settings. A limit cycle that already covers a
    stop's fastest speeds (so that its reference is itself self-excited) is not recognised.
    """
    limit = float(sc["self_excited_db"])
    for cs in by_t.values():
        stops = [c for c in cs if c.mode == "stop" and _rms_db(c) is not None]
        ref_force: dict[float, list[float]] = {}
        for c in stops:
            db = _rms_db(c)
            ref = _stable_level(db)
            for f, r in zip(c.nominal_force, ref, strict=True):
                if np.isfinite(r):
                    ref_force.setdefault(float(f), []).append(float(r))
            loud = _hysteresis(np.nan_to_num(db - ref[:, None], nan=-np.inf), limit)
            bins = _window_bins(c)
            windows = np.take_along_axis(
                np.c_[loud, np.zeros((loud.shape[0], 1), bool)],
                np.where(bins < 0, loud.shape[1], bins),
                axis=1,
            )
            _mark(
                c,
                windows,
                {
                    "speed_bins_km_h": [
                        [float(c.ds["speed_bin"].values[j]) for j in np.flatnonzero(r)] for r in loud
                    ]
                },
                limit,
            )
        all_refs = [r for v in ref_force.values() for r in v]
        for c in cs:
            if c.mode == "stop" and c.self_excited is not None:
                continue
            db = _rms_db(c) if c.mode == "drag" else None
            if db is None or not all_refs:
                c.self_excited = np.zeros(c.runs.size, bool)
                c.excitation = {"checked": False}
                continue
            level = np.array([np.nanmax(r) if np.isfinite(r).any() else np.nan for r in db])
            refs = np.array([np.median(ref_force.get(float(f), all_refs)) for f in c.nominal_force])
            excess = level - refs
            loud = np.nan_to_num(excess, nan=-np.inf) >= limit
            _mark(
                c,
                np.repeat(loud[:, None], c.mask.shape[1], axis=1),
                {"level_above_stops_db": [float(x) for x in excess]},
                limit,
            )


def _mark(c: Condition, windows: np.ndarray, evidence: dict, limit: float) -> None:
    """Set the marks of one condition and take its self-excited windows out of ``mask``."""
    windows = windows & c.mask
    c.self_excited = windows.any(axis=1)
    c.mask = c.mask & ~windows
    c.excitation = {
        "checked": True,
        "windows_left_out": int(windows.sum()),
        "criterion": (
            f"tangential vibration {limit:g} dB or more above stable sliding (a stop's fastest "
            "speeds; for a drag, the stops at its clamp force)"
        ),
        **evidence,
    }


def steady_drag_runs(
    cs: Sequence[Condition], model: ExtendedLaw, params: Mapping[str, float], cfg: Mapping
) -> tuple[dict[str, np.ndarray], dict]:
    """The drag runs of one temperature a steady-level test can use, and why the others cannot.

    A run is used when its mean sliding speed lies outside the Stribeck region of the baseline
    law ``params`` (:func:`stribeck_region_end` over the speeds of the temperature's stops) and
    it is not self-excited (:func:`mark_self_excited`). Returns ``{condition name: bool per
    run}`` and a record: ``stribeck_region_end_m_s``, ``used`` and ``excluded`` (condition ->
    runs, with the reason).
    """
    stops = [c for c in cs if c.mode == "stop"]
    vs = np.concatenate([c.v[c.mask] for c in stops]) if stops else np.zeros(0)
    v_end = (
        stribeck_region_end(model, params, float(vs.min()), float(vs.max()), cfg["kinetic_speed_factor"])
        if vs.size
        else float("nan")
    )
    use: dict[str, np.ndarray] = {}
    rec: dict = {"stribeck_region_end_m_s": v_end, "used": {}, "excluded": {}}
    for c in cs:
        if c.mode != "drag":
            continue
        sliding = np.isfinite(c.v) & (np.nan_to_num(c.v) > 0)
        vmean = np.array(
            [np.mean(c.v[i, sliding[i]]) if sliding[i].any() else np.nan for i in range(c.runs.size)]
        )
        with np.errstate(invalid="ignore"):
            branch = vmean < v_end if np.isfinite(v_end) else np.zeros(c.runs.size, bool)
        excited = c.self_excited if c.self_excited is not None else np.zeros(c.runs.size, bool)
        ok = ~branch & ~excited & np.isfinite(vmean) & c.mask.any(axis=1)
        use[c.name] = ok
        if ok.any():
            rec["used"][c.name] = [int(r) for r in c.runs[ok]]
        why = []
        if branch.any():
            why.append(
                f"runs {[int(r) for r in c.runs[branch]]}: sliding speed {np.nanmean(vmean):.3g} m/s on the "
                f"falling branch of the baseline law (ends at {v_end:.3g} m/s)"
            )
        if (excited & ~branch).any():
            why.append(
                f"runs {[int(r) for r in c.runs[excited & ~branch]]}: self-excited "
                "(a limit cycle above stable sliding)"
            )
        if why:
            rec["excluded"][c.name] = "; ".join(why)
    return use, rec
