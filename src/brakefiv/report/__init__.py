"""Report stage: manifests of outputs and the reproduction scorecard."""
