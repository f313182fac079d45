"""Figures of the pipeline: one module per stage, all drawn with matplotlib (Agg).

Modules: ``experiment`` (paper A Figs 3-6), ``identification`` (Figs 7-8), ``dynamics``
(Figs 10-15, stability maps), ``plausible`` (claims across the plausible space), ``diagnosis``
(the discrepancy analysis), ``paperb`` (paper B), ``style`` (shared style). Each figure rule's
script calls one function of one of these; submodules are imported by name.
"""

__all__ = ["diagnosis", "dynamics", "experiment", "identification", "paperb", "plausible", "style"]
