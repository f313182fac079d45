"""Paper A brake dynamics (Wang et al. 2026, sec. 4): the 3-DOF pad/disc/wheelset model
with Stribeck disc-pad friction and piecewise wheel-rail adhesion, its compiled
integrator, linear stability, temperature sweeps and the paper-claim table.

Modules:

``model``       the model's parameters (train and rig configurations), eqs. 6-18, the pure reference rhs
``kernel``      the compiled integrator (numba), tied to ``model.rhs_reference`` by a test
``adhesion``    wheel-rail adhesion (eqs. 13-18) and the steady slip
``runs``        constant-speed and stop runs, response measures, CF-annotated datasets
``stability``   linearisation, growth rates, slope x damping maps
``forcing``     clamp-force ripple from paper B's travelling wave (Hassan et al. 2016)
``calibrated``  the vibration baseline calibrated on measured data (issue of Fig. 11)
``sweep``       friction parameters across temperature
``claims``      paper A's claims as records, and the engine that judges them
``plausible``   section 4.2 over the plausible parameter space
``stage``       the workflow jobs (no Snakemake import)

Submodules are not imported here; import them by name, e.g.
``from brakefiv.simulate.model import rig_model``. Readings: ``docs/brake-model.md``.
"""

__all__ = [
    "adhesion",
    "calibrated",
    "claims",
    "forcing",
    "kernel",
    "model",
    "plausible",
    "runs",
    "stability",
    "stage",
    "sweep",
]
