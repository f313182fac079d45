"""Figures of the pipeline: one module per stage, all drawn with matplotlib (Agg)."""
