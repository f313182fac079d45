"""Discrepancy analysis: what the baseline simulation gets wrong, which catalogued cause
explains it, the extended model and its gain on held-out runs.

Inputs are only what a real rig records (preprocessed ``PRE_COND`` files, see
``docs/diagnosis.md``) and the baseline model's outputs; never truth files or the
virtual rig's configuration. Modules:

* :mod:`.series`     -- per-run time series and fit / held-out split from preprocessed files;
* :mod:`.friction`   -- the time-domain friction model: any baseline law of the registry
  (:mod:`brakefiv.laws`) and the causes' terms, fitted by least squares;
* :mod:`.residuals`  -- step 1, baseline residuals against run-to-run scatter;
* :mod:`.candidates` -- what every cause shares: base classes, tests and their verdict;
* :mod:`.viscous`, :mod:`.fade`, :mod:`.memory` -- the friction causes, one self-contained
  object each (term, tests, rivals, probe, separating tests);
* :mod:`.runs`       -- which runs a test can use (the Stribeck region, self-excited windows);
* :mod:`.shape`      -- the rival outside the vocabulary: the baseline law's shape;
* :mod:`.analysis`   -- fits, tests, detection limits of the friction causes;
* :mod:`.naming`     -- naming by the direct test or by elimination, with a confidence;
* :mod:`.registry`   -- the registry of all causes (friction, vibration, artefact);
* :mod:`.heldout`    -- held-out error, paired uncertainty and relative reduction;
* :mod:`.spectral`   -- dominant frequencies, order tracking, fixed lines, spectral distance;
* :mod:`.calibration` -- the vibration against the calibrated baseline;
* :mod:`.document`   -- the ``brakefiv-diagnosis/1`` JSON document and its Markdown section.
"""

from __future__ import annotations

FORMAT = "brakefiv-diagnosis/1"

from brakefiv.diagnose.registry import REGISTRY  # noqa: E402

#: the fixed, stable vocabulary of causes (shared with the rig's effect catalogue), derived
#: from the cause registry
VOCABULARY: tuple[str, ...] = tuple(REGISTRY)

from brakefiv.diagnose.document import diagnose_campaign  # noqa: E402

__all__ = ["FORMAT", "REGISTRY", "VOCABULARY", "diagnose_campaign"]
