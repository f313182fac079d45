"""Paper B (Hassan et al. 2016): the disc as a travelling sinusoidal wave and the pad as a
free-free Euler-Bernoulli beam on a Pasternak foundation, solved with a dynamic Green's function.

Modules:

``disc``       the travelling wave (eqs. 1-5) and its spectrum (Tables 3-4, Figs 2-5)
``pad``        the free-free beam's modes and the Green's function response (eqs. 6-20)
``greens``     the dynamic Green's function itself and its verification
``matching``   predicted against measured lines, with a random-comb null baseline (Table 7)
``forensics``  reconstruction of the authors' procedure behind Tables 4 and 7
``audit``      consistency audit of the printed tables
``tables``     the transcribed tables (``resources/``)
``stage``      the workflow jobs (no Snakemake import)

Readings, verification and the audit: ``docs/greens-function.md``.
"""

__all__ = ["audit", "disc", "forensics", "greens", "matching", "pad", "stage", "tables"]
