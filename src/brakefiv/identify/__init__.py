"""Stribeck friction identification (Wang et al. 2026, sec. 3.2, eqs. 1-5, Table 1, Figs 7-8).

Modules:

``models``           friction-law family (``stribeck`` = eq. 1, ``stribeck_viscous``), one interface
``ga``               the paper's genetic algorithm, vectorised, plus a per-individual reference loop
``refine``           least-squares polishing with Gauss-Newton covariance
``uncertainty``      profile likelihood and bootstrap over test runs
``identifiability``  flags for what the data cannot identify
``compare``          held-out model comparison and information criteria
``de``               scipy ``differential_evolution`` on the same objective and bounds
``stats``            paper A's fit measures e and R2, AIC/BIC, summary statistics
``api``              GA + refinement + uncertainty in one call
``stage``            the workflow jobs (no Snakemake import)
``tables``           Table 1 reproduction, ground-truth lookup, consistency of the paper
``cli``              ``python -m brakefiv identify``

Readings of the paper and measured numbers: ``docs/identification.md``.
"""
