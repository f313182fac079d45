"""Rig stage: the ``brakefiv-rig/1`` data format and the virtual rig.

* :mod:`brakefiv.rig.format` -- reading, validating and writing rig files, grouping a
  directory of files into test conditions (the contract every later stage relies on).
* :mod:`brakefiv.rig.virtual` -- the virtual rig, a physical simulator of the bench of
  Wang et al. (2026), sec. 2.1-2.2, that writes exactly the rig format.
* :mod:`brakefiv.rig.effects` -- the catalogue of switchable physical effects and
  measurement artefacts that the virtual rig can inject.
* :mod:`brakefiv.rig.kernel` -- the time-stepping kernel (compiled and reference versions).
"""
