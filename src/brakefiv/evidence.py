"""The project's one engine for claims and checks: the evidence record, its evaluator and the
status vocabulary (docs/evidence.md).

Every verdict of the project is a :class:`Record` evaluated by :func:`evaluate`: a scorecard row
(:mod:`brakefiv.report.scorecard`), a claim of paper A on one parameter set or element-wise
over the plausible parameter space (:mod:`brakefiv.simulate.claims`,
:mod:`brakefiv.simulate.plausible`), a statement of paper A that decides a reading of Table 1
(:mod:`brakefiv.identify.tables`) and a criterion of the calibration's ``validation.json``.
A record states

* its **criterion**: one or more :class:`Check` (``value op threshold``, the value measured,
  the threshold and the pipeline output the value comes from);
* the **nulls** it must beat (:class:`Null`: a competing predictor scored by the same
  measure as the headline check, of which the *strongest* is the one to beat;
  :class:`Chance`: a chance baseline with ``hits`` of ``draws`` random draws as good as the
  record, certified by a Clopper-Pearson upper bound; :class:`Baseline`: any other null test
  written as a check that holds when the null is beaten);
* its **evidence kind** (:data:`KINDS`): what its data are (the paper's published inputs,
  measured rig files, the virtual rig, the paper's own model over the plausible space, a fit
  to the paper's printed outputs, the paper's numbers against each other, an input, a
  schematic).

The **status** (:data:`STATUSES`) follows from the kind and the outcome alone
(:meth:`Kind.status`): no caller chooses it. A record of the virtual rig can therefore never be
"reproduced", and a fit to printed values is at best a "description of printed values".

Checks work element-wise on arrays as well (:func:`holds_all`): the claims of paper A are
evaluated with the same checks on one parameter set (floats) and on every set of the
plausible space at once (arrays). This module imports only numpy and scipy: every stage
imports it, it imports no stage.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "ANALOGUE",
    "CANNOT",
    "DESCRIPTION",
    "DIFFERS",
    "INCONSISTENT",
    "INPUT",
    "KINDS",
    "MISSING",
    "NOT_SUPPORTED",
    "OPS",
    "RECOVERED",
    "REPLICATED",
    "REPRODUCED",
    "STATUSES",
    "Baseline",
    "Chance",
    "Check",
    "Kind",
    "Null",
    "Record",
    "Verdict",
    "clopper_pearson_upper",
    "evaluate",
    "fmt",
    "holds_all",
    "wilson",
]

# ----------------------------------------------------------------- statuses
REPRODUCED = "reproduced"
REPLICATED = "replicated on measured data"
RECOVERED = "recovered on the virtual rig"
DESCRIPTION = "description of printed values"
NOT_SUPPORTED = "not supported by the paper's own model"
INCONSISTENT = "paper internally inconsistent"
DIFFERS = "differs"
CANNOT = "cannot be reproduced"
INPUT = "input"
ANALOGUE = "analogue"
MISSING = "missing"

#: every status and its definition (docs/evidence.md repeats them; a test ties the two)
STATUSES: dict[str, str] = {
    REPRODUCED: "recomputed from the paper's published inputs, every check of the criterion holds and every "
    "null is beaten",
    REPLICATED: "the paper's statement tested on measured rig files of our own (a files campaign): every "
    "check holds and every null is beaten on data the paper never saw; a replication, not a reproduction "
    "of the paper's numbers",
    RECOVERED: "the virtual rig's own truth recovered, or our model fitted to the virtual rig's runs, and "
    "every check holds: self-consistency of the pipeline, never a reproduction of the paper",
    DESCRIPTION: "a fit to the paper's printed outputs that beats chance; the row lists its free parameters "
    "(continuous and discrete) against the values it matches: it describes the printed values, it does not "
    "recover the paper's procedure",
    NOT_SUPPORTED: "the paper's claim, evaluated on the paper's own model with its own inputs over the "
    "plausible space of the parameters it does not give, (almost) never holds, or where the model vibrates "
    "at both temperatures it orders them the other way",
    INCONSISTENT: "the paper's printed numbers contradict each other or its text",
    DIFFERS: "the criterion fails, or a null does as well; the row says which",
    CANNOT: "the published information does not allow it (a schematic, a photograph); the row names what "
    "stands in for it",
    INPUT: "a published input that we transcribed (resources/), or our reading of one",
    ANALOGUE: "drawn from the paper's inputs, but the paper states nothing a number of ours could be tested "
    "against",
    MISSING: "the row's pipeline output could not be read (a build error, never a result)",
}


# ----------------------------------------------------------------- kinds of evidence
@dataclass(frozen=True)
class Kind:
    """A kind of evidence (what a record's data are) and the statuses it can give.

    ``shown``: status when every check holds and every null is beaten; ``not_shown``: status
    otherwise; ``refuted``: status when the record's refuting checks hold (its opposite is
    shown), ``not_shown`` if empty.
    """

    name: str
    meaning: str
    shown: str
    not_shown: str
    refuted: str = ""

    def status(self, shown: bool, refuted: bool = False) -> str:
        if shown:
            return self.shown
        if refuted and self.refuted:
            return self.refuted
        return self.not_shown


KINDS: dict[str, Kind] = {
    k.name: k
    for k in (
        Kind("published", "recomputed from the paper's published inputs", REPRODUCED, DIFFERS),
        Kind(
            "measured",
            "the paper's statement tested on measured rig files (a files campaign)",
            REPLICATED,
            DIFFERS,
        ),
        Kind(
            "virtual_rig",
            "computed from the virtual rig's runs, whose truth is the paper's own Table 1: recovering it, or "
            "fitting our model to its runs, is self-consistency",
            RECOVERED,
            DIFFERS,
        ),
        Kind(
            "own_model",
            "the paper's claim on its own model and Table 1 over the plausible space of the parameters it "
            "does not give",
            REPRODUCED,
            DIFFERS,
            NOT_SUPPORTED,
        ),
        Kind("printed", "a fit to the paper's printed outputs", DESCRIPTION, DIFFERS),
        Kind(
            "consistency",
            "the paper's printed numbers checked against each other and its text",
            REPRODUCED,
            INCONSISTENT,
        ),
        Kind("input", "a published input, or our reading of one", INPUT, INPUT),
        Kind("schematic", "a schematic or photograph", CANNOT, CANNOT),
        Kind("untestable", "drawn from the paper's inputs with nothing to test against", ANALOGUE, ANALOGUE),
    )
}
#: kinds whose status does not depend on checks (a record of them may have none)
FIXED_KINDS = ("input", "schematic", "untestable")


# ----------------------------------------------------------------- formatting
def fmt(x: Any, digits: int = 4) -> str:
    """A number as the scorecard prints it ("" for None / NaN)."""
    if x is None:
        return ""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(v):
        return "" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return f"{v:.{digits}g}"


# ----------------------------------------------------------------- checks
def _eq(a: Any, b: Any) -> Any:
    return np.asarray(a) == np.asarray(b)


OPS: dict[str, Callable[[Any, Any], Any]] = {
    "<=": operator.le,
    "<": operator.lt,
    ">=": operator.ge,
    ">": operator.gt,
    "==": _eq,
}


@dataclass(frozen=True)
class Check:
    """One test of a criterion: ``value op threshold``; ``value`` is computed from ``source``.

    ``op`` is one of ``<=, <, >=, >, ==`` (``threshold`` a number, or an array of the shape of
    ``value``: a measured value such as the warm temperature's) or ``in`` (``threshold`` a
    closed interval ``(lo, hi)``). ``reference`` names a threshold that is itself a measured
    value ("warm"). A value that could not be measured (NaN) fails. ``value`` may be an array:
    :attr:`holds` is then element-wise.
    """

    test: str
    value: Any
    op: str
    threshold: Any
    source: str = ""
    unit: str = ""
    reference: str = ""

    def __post_init__(self) -> None:
        if self.op != "in" and self.op not in OPS:
            raise ValueError(f"check {self.test!r}: unknown operator {self.op!r}")
        if self.op == "in" and len(tuple(self.threshold)) != 2:
            raise ValueError(f"check {self.test!r}: 'in' needs an interval (lo, hi)")

    @property
    def holds(self) -> Any:
        v = np.asarray(self.value, dtype=float)
        finite = ~np.isnan(v)
        with np.errstate(invalid="ignore"):
            if self.op == "in":
                lo, hi = (np.asarray(x, dtype=float) for x in self.threshold)
                ok = (lo <= v) & (v <= hi)
            else:
                ok = OPS[self.op](v, np.asarray(self.threshold, dtype=float))
        out = np.asarray(ok, dtype=bool) & finite
        return bool(out) if out.ndim == 0 else out

    def rule(self) -> str:
        """The criterion without the measured value: ``value <= 10``, ``value > warm``."""
        if self.op == "in":
            lo, hi = self.threshold
            return f"value in [{fmt(lo)}, {fmt(hi)}]"
        return f"value {self.op} {self.reference or fmt(self.threshold)}"

    def text(self) -> str:
        """``test = value op threshold: holds|fails`` (scalar checks)."""
        verdict = "holds" if bool(np.all(self.holds)) else "fails"
        value = fmt(self.value) if np.ndim(self.value) == 0 else "(array)"
        value = value or "not measurable"
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        if self.op == "in":
            lo, hi = self.threshold
            return f"{self.test} = {value}{unit} in [{fmt(lo)}, {fmt(hi)}]: {verdict}"
        thr = self.reference or fmt(self.threshold)
        if self.reference and np.ndim(self.threshold) == 0:
            thr = f"{self.reference} ({fmt(self.threshold)})"
        return f"{self.test} = {value}{unit} {self.op} {thr}: {verdict}"


def holds_all(checks: Iterable[Check]) -> Any:
    """Element-wise conjunction of the checks (bool for scalar checks, array otherwise)."""
    out: Any = True
    for c in checks:
        out = np.logical_and(out, c.holds)
    return bool(out) if np.ndim(out) == 0 else np.asarray(out, dtype=bool)


# ----------------------------------------------------------------- nulls
@dataclass(frozen=True)
class Null:
    """A competing predictor or baseline, scored by the same measure as a record's headline
    check (its first). The record must beat the *strongest* of its nulls: the one whose value
    is best by the headline's direction (smallest for ``<=``/``<``, largest for ``>=``/``>``);
    "beat" means strictly better. For an ``in`` headline every null must fail the interval."""

    name: str
    value: float
    source: str = ""


@dataclass(frozen=True)
class Chance:
    """A chance baseline: ``hits`` of ``draws`` random draws, searched with the same freedom as
    the record, do at least as well. Beaten when the one-sided Clopper-Pearson upper bound of
    the hit share at ``confidence`` is at most ``limit`` (so 0 of 20 draws cannot certify a
    limit of 5 %: its upper bound is 0.139)."""

    test: str
    hits: int
    draws: int
    limit: float
    confidence: float = 0.95
    source: str = ""

    @property
    def upper(self) -> float:
        return clopper_pearson_upper(self.hits, self.draws, self.confidence)

    @property
    def beaten(self) -> bool:
        return bool(self.draws > 0 and self.upper <= self.limit)

    def text(self) -> str:
        share = self.hits / self.draws if self.draws else float("nan")
        verdict = "holds" if self.beaten else "fails"
        return (
            f"chance baseline: {self.test}: {self.hits} of {self.draws} draws (share {share:.3f}); "
            f"{100 * self.confidence:g} % Clopper-Pearson upper bound {fmt(self.upper, 3)} <= "
            f"{fmt(self.limit)}: {verdict}"
        )


@dataclass(frozen=True)
class Baseline:
    """Any other null test, written as a check that holds when the null is beaten (e.g. the
    share difference within one condition, the count another reading reaches)."""

    check: Check

    @property
    def beaten(self) -> bool:
        return bool(np.all(self.check.holds))

    def text(self) -> str:
        return f"null: {self.check.text()}"


def _better(op: str, a: float, b: float) -> bool:
    """``a`` strictly better than ``b`` for a check of direction ``op``."""
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.isfinite(a) and not math.isfinite(b)
    return a < b if op in ("<=", "<") else a > b


def strongest(headline: Check, nulls: Sequence[Null]) -> Null | None:
    """The null to beat: best value by the headline's direction (None without nulls)."""
    finite = [n for n in nulls if math.isfinite(float(n.value))]
    if not finite:
        return None
    if headline.op in ("<=", "<"):
        return min(finite, key=lambda n: float(n.value))
    if headline.op in (">=", ">"):
        return max(finite, key=lambda n: float(n.value))
    return finite[0]


def _nulls_text(headline: Check, nulls: Sequence[Null]) -> tuple[bool, str]:
    if headline.op in ("in", "=="):
        fail = [n for n in nulls if not bool(Check(n.name, n.value, headline.op, headline.threshold).holds)]
        ok = len(fail) == len(nulls)
        names = ", ".join(f"{n.name} {fmt(n.value)}" for n in nulls)
        return ok, f"nulls ({names}) all fail the criterion: {'holds' if ok else 'fails'}"
    best = strongest(headline, nulls)
    others = ", ".join(f"{n.name} {fmt(n.value)}" for n in nulls)
    if best is None:
        return False, f"nulls ({others}) not measurable: fails"
    ok = _better(headline.op, float(headline.value), float(best.value))
    sign = "<" if headline.op in ("<=", "<") else ">"
    of = f" (of {others})" if len(nulls) > 1 else ""
    return ok, (
        f"strongest null: {best.name} = {fmt(best.value)}{of}; value {fmt(headline.value)} "
        f"{sign} {fmt(best.value)}: {'holds' if ok else 'fails'}"
    )


# ----------------------------------------------------------------- records and their verdict
@dataclass(frozen=True)
class Record:
    """One claim or check with everything its verdict needs.

    ``id``: the record's name; ``kind``: a key of :data:`KINDS`; ``checks``: the criterion (all
    must hold; the first is the *headline*, the one ``nulls`` are scored against); ``nulls``,
    ``chance``, ``baselines``: what it must beat; ``refutes``: alternative checks, any of which,
    when it holds on a record that is not shown, shows its opposite (the kind's ``refuted``
    status);
    ``statement``: the paper's words; ``none``: why a record of a fixed kind has no check.
    """

    id: str
    kind: str
    checks: tuple[Check, ...] = ()
    nulls: tuple[Null, ...] = ()
    chance: tuple[Chance, ...] = ()
    baselines: tuple[Baseline, ...] = ()
    refutes: tuple[Check, ...] = ()
    statement: str = ""
    none: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(
                f"record {self.id!r}: unknown evidence kind {self.kind!r} (one of {sorted(KINDS)})"
            )


@dataclass(frozen=True)
class Verdict:
    """What :func:`evaluate` says of a record: its status, whether its checks hold and its nulls
    are beaten, the criterion text (every check and null, each ending ``: holds`` or ``: fails``)
    and the sources the values come from."""

    status: str
    holds: bool
    beats_nulls: bool
    refuted: bool
    criterion: str
    source: str
    kind: str = field(default="")


def evaluate(record: Record) -> Verdict:
    """The verdict of one record; the status follows from its kind and outcome only.

    Raises ``ValueError`` when a record of a judged kind has no check (a verdict needs one).
    """
    kind = KINDS[record.kind]
    if record.kind in FIXED_KINDS and not record.checks:
        return Verdict(kind.shown, True, True, False, f"none: {record.none or kind.meaning}", "", record.kind)
    if not record.checks:
        raise ValueError(f"record {record.id!r}: a verdict needs at least one check")
    ok = all(bool(np.all(c.holds)) for c in record.checks)
    parts = [c.text() for c in record.checks]
    beat = True
    if record.nulls:
        b, text = _nulls_text(record.checks[0], record.nulls)
        beat &= b
        parts.append(text)
    for ch in record.chance:
        beat &= ch.beaten
        parts.append(ch.text())
    for bl in record.baselines:
        beat &= bl.beaten
        parts.append(bl.text())
    refuted = any(bool(np.all(c.holds)) for c in record.refutes)
    if record.refutes and not (ok and beat):
        parts.append("refuted if any: " + "; ".join(c.text() for c in record.refutes))
    named = [c.source for c in record.checks] + [n.source for n in record.nulls]
    named += [c.source for c in record.chance] + [b.check.source for b in record.baselines]
    named += [c.source for c in record.refutes]
    srcs = sorted({p.strip() for x in named for p in x.split(",") if p.strip()})
    status = kind.status(ok and beat, refuted)
    return Verdict(status, ok, beat, refuted, "; ".join(parts), "; ".join(srcs), record.kind)


# ----------------------------------------------------------------- intervals
def clopper_pearson_upper(k: int, n: int, confidence: float = 0.95) -> float:
    """One-sided Clopper-Pearson upper bound of a binomial share ``k / n`` (scipy); 1 if n = 0."""
    from scipy import stats

    if n <= 0:
        return 1.0
    ci = stats.binomtest(int(k), int(n), alternative="less").proportion_ci(
        confidence_level=confidence, method="exact"
    )
    return float(ci.high)


def wilson(k: int, n: int, confidence: float) -> tuple[float, float]:
    """Two-sided Wilson score interval of ``k / n`` (scipy); NaN if n = 0."""
    from scipy import stats

    if n == 0:
        return float("nan"), float("nan")
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)
