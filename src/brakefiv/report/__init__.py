"""Report stage: manifests of outputs and the reproduction scorecard.

Modules: ``manifest`` (SHA-256 digests of a campaign's outputs) and ``scorecard`` (every paper
item with its criterion, measured value and verdict: ``results/REPRODUCTION.md``).
"""

__all__ = ["manifest", "scorecard"]
