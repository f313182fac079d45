# brakefiv small test config: the whole DAG in well under a minute (tests/conftest.py).
# at parse time; every key is documented in config/README.md.
# Each top-level section belongs to one pipeline stage.

# ----------------------------------------------------------------- campaigns
campaigns:
  # Paper A's test programme (Wang et al. 2026, sec. 2.2) on the virtual rig.
  test:
    source: synthetic
    seed: 20260611
    temperatures:
      - ambient: 20
      - ambient: -20
    stops: {runs: 3, speed: 70, normal_force: 500}
    drags: {runs: 2, speeds: [8, 30], duration: 1.0, normal_force: 500}

# ----------------------------------------------------------------- preprocess
preprocess: {}

# ----------------------------------------------------------------- identify
identify: {}

# ----------------------------------------------------------------- simulate
simulate: {}

# ----------------------------------------------------------------- paperB
paperB: {}

# ----------------------------------------------------------------- diagnose
diagnose: {}

# ----------------------------------------------------------------- report
report: {}
