"""Discrepancy analysis: what the baseline simulation gets wrong, which catalogued cause
explains it, the extended model and its gain on held-out runs.

Inputs are only what a real rig records (preprocessed ``PRE_COND`` files, see
``docs/diagnosis.md``) and the baseline model's outputs; never truth files or the
virtual rig's configuration. Modules:

* :mod:`.series`     -- per-run time series and fit / held-out split from preprocessed files;
* :mod:`.friction`   -- the time-domain friction model (Stribeck, Wang et al. 2026 eq. 1) and
  its extensions, fitted by least squares;
* :mod:`.residuals`  -- step 1, baseline residuals against run-to-run scatter;
* :mod:`.candidates` -- one small object per cause of the fixed vocabulary;
* :mod:`.heldout`    -- held-out error, paired uncertainty and relative reduction;
* :mod:`.spectral`   -- dominant frequencies, order tracking, fixed lines, spectral distance;
* :mod:`.document`   -- the ``brakefiv-diagnosis/1`` JSON document and its Markdown section.
"""

from __future__ import annotations

#: the fixed, stable vocabulary of causes (shared with the rig's effect catalogue)
VOCABULARY = (
    "viscous_friction",
    "thermal_fade",
    "friction_memory",
    "pad_stiffness_temperature",
    "disc_runout",
    "sensor_hum",
)

FORMAT = "brakefiv-diagnosis/1"
