"""Calibration stage: a vibration baseline of the rig model identified from a stop's training runs.

Paper A's rig configuration (Wang et al. 2026, sec. 4.1) takes its pad mode from config and has
no excitation, so it predicts silence. This stage identifies, from the training runs of the
stop condition only, what the model needs to predict the measured vibration with an interval,
and scores the prediction on data the fit never saw (docs/calibration.md):

* :mod:`~brakefiv.calibrate.friction`: the friction law identified on the training runs;
* :mod:`~brakefiv.calibrate.data`, :mod:`~brakefiv.calibrate.modes`: what a fit sees;
* :mod:`~brakefiv.calibrate.spectra`, :mod:`~brakefiv.calibrate.model`: the pad mode's linear
  response with the friction feedback, as a Welch PSD;
* :mod:`~brakefiv.calibrate.forcing`: the families of stochastic forcing;
* :mod:`~brakefiv.calibrate.fit`, :mod:`~brakefiv.calibrate.condition`: the fit, the choice of
  family by held-out likelihood, the predictive draws and the calibration document;
* :mod:`~brakefiv.calibrate.predict`: the predictive distribution and the stability boundary;
* :mod:`~brakefiv.calibrate.scores`, :mod:`~brakefiv.calibrate.validate`: the scores, the
  nulls and the validation document ``brakefiv-validation/1``;
* :mod:`~brakefiv.calibrate.stage`: one function per rule.

It imports nothing from the stages above it (simulate, diagnose, figures, report): the
time-domain runs of the calibrated model are the simulate stage's
(:mod:`brakefiv.simulate.calibrated`).
"""

__all__ = [
    "condition",
    "data",
    "fit",
    "forcing",
    "friction",
    "model",
    "modes",
    "predict",
    "scores",
    "spectra",
    "stage",
    "validate",
]
