"""Friction identification (Wang et al. 2026, sec. 3.2, eqs. 1-5, Table 1, Figs 7-8) and beyond.

The laws themselves live in the registry :mod:`brakefiv.laws` (one definition each).

Modules:

``models``           the registry's laws as fit models (search boxes: paper A's eq. 2 or the data's scale)
``ga``               the paper's genetic algorithm, vectorised, plus a per-individual reference loop
``refine``           least-squares polishing with Gauss-Newton covariance
``uncertainty``      profile likelihood and bootstrap over test runs
``identifiability``  flags for what the data cannot identify
``quality``          gates of paper A's path: on a bound, R2, convergence, velocity-dependent residuals
``compare``          the stage's held-out comparison of eq. (1) and eq. (1) + viscous on stops (box: paper)
``candidates``       the registry's laws and the nested forms their limits give (laws.Limit), boxes
``noise``            the record's AR(1) noise without a law; lack-of-fit and runs tests
``select``           law selection for measured data: limits, gates, one-standard-error rule, intervals
``de``               scipy ``differential_evolution`` on the same objective and bounds
``stats``            paper A's fit measures e and R2, AIC/BIC, summary statistics
``api``              GA + refinement + uncertainty in one call
``stage``            the workflow jobs (no Snakemake import)
``tables``           Table 1 reproduction, ground-truth lookup, consistency of the paper
``csvdata``          CSV reading for the CLI (separators, header case, units row, named defects)
``plot``             ``--plot``: data, fit and residuals against velocity
``cli``              ``python -m brakefiv identify``

Submodules are not imported here (the workflow's many GA jobs start faster without scipy);
import them by name, e.g. ``from brakefiv.identify.api import identify``.

Readings of the paper and measured numbers: ``docs/identification.md``.
"""

__all__ = [
    "api",
    "candidates",
    "cli",
    "compare",
    "csvdata",
    "de",
    "ga",
    "identifiability",
    "models",
    "noise",
    "plot",
    "quality",
    "refine",
    "select",
    "settings",
    "stage",
    "stats",
    "tables",
    "uncertainty",
]
