$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  section 'diagnose' of the config: the discrepancy analysis (docs/diagnosis.md). It reads only
  preprocessed files and the baseline model outputs.
type: object
additionalProperties: false
required: [heldout_every, min_sliding_speed, min_force_fraction, kinetic_speed_factor, drift_skip,
           signature_z, min_relative_reduction, confidence, bootstrap, seed, rms_window, unexplained_db]
properties:
  heldout_every:
    type: integer
    minimum: 2
    description: run r of every condition is held out (used in no fit) when r % heldout_every == 0
  min_sliding_speed:
    type: number
    minimum: 0
    description: m/s; windows of mu(t) below this sliding speed are not used
  min_force_fraction:
    type: number
    minimum: 0
    maximum: 1
    description: windows with normal force below this fraction of the nominal force are not used
  kinetic_speed_factor:
    type: number
    exclusiveMinimum: 0
    description: viscous signature uses stop windows with v_r > factor / alpha (above the Stribeck drop)
  drift_skip:
    type: number
    minimum: 0
    description: s; start of a drag run left out of the drift (thermal fade) signature
  signature_z:
    type: number
    exclusiveMinimum: 0
    description: a signature test passes when its z statistic reaches this value
  min_relative_reduction:
    type: number
    minimum: 0
    maximum: 1
    description: smallest held-out relative error reduction that can name a cause
  confidence:
    type: number
    exclusiveMinimum: 0.5
    exclusiveMaximum: 1
    description: two-sided level of the paired bootstrap interval of the relative reduction
  bootstrap:
    type: integer
    minimum: 100
    description: number of bootstrap resamples over held-out runs
  seed:
    type: integer
    minimum: 0
    description: seed of the bootstrap resampling (brakefiv.seeds.rng)
  rms_window:
    type: number
    exclusiveMinimum: 0
    description: s; window of the RMS of the simulated pad acceleration (as in preprocessing)
  unexplained_db:
    type: number
    minimum: 0
    description: dB; a baseline vibration level mismatch larger than this is reported as "unexplained"
