"""Preprocessing of rig runs into xarray/NetCDF (Wang et al. 2026, sec. 3.1-3.2).

* :mod:`~brakefiv.preprocess.signals`: windowing, binning, spectra, mu and v_r;
* :mod:`~brakefiv.preprocess.settings`: the ``preprocess`` config section;
* :mod:`~brakefiv.preprocess.run`: one rig run -> ``PRE_RUN``;
* :mod:`~brakefiv.preprocess.condition`: all runs of a condition -> ``PRE_COND``.
"""
