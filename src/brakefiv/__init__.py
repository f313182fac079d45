"""brakefiv — reproducible pipeline for friction-induced vibration (FIV) of brakes.

The package mirrors the pipeline stages:

``rig``         rig data format ``brakefiv-rig/1`` and the virtual rig (paper A, Wang et al. 2026, sec. 2)
``preprocess``  rig runs -> xarray/NetCDF (mu(t), RMS against speed, STFT, mu-v curves)
``identify``    Stribeck friction identification (paper A sec. 3.2)
``simulate``    3-DOF brake model with wheel-rail adhesion (paper A sec. 4)
``paperb``      travelling-wave disc and Green's-function pad (Hassan et al. 2016)
``diagnose``    discrepancy analysis: residuals, causes, extensions, held-out gain
``figures``     plotting (matplotlib, Agg backend)
``report``      scorecard and manifests

No module imports Snakemake: rule scripts in ``workflow/scripts`` are thin adapters.
"""

__all__ = [
    "__version__",
    "calibrate",
    "campaigns",
    "config",
    "configdoc",
    "deps",
    "diagnose",
    "errors",
    "evidence",
    "figures",
    "identify",
    "io",
    "laws",
    "paperb",
    "parallel",
    "paths",
    "preprocess",
    "report",
    "rig",
    "runlog",
    "seeds",
    "simulate",
    "split",
    "units",
]

__version__ = "0.1.0"
