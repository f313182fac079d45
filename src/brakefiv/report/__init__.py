"""Report stage: manifests of outputs and the reproduction scorecard.

Modules: ``manifest`` (SHA-256 digests of a campaign's outputs), ``scorecard`` (every paper item
as an evidence record with its criterion, measured value, kind of evidence and status:
``results/REPRODUCTION.md``) and ``validation`` (the Fig. 11 rows of the calibration's
``validation.json``).
"""

__all__ = ["manifest", "scorecard", "validation"]
