$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  section 'calibrate' of the config: the calibrated vibration baseline (docs/calibration.md). The
  pad mode, its structural damping and a stochastic forcing are identified from the training runs
  of each stop condition (rule calibrate_vibration), with the friction law identified on those
  runs only (rule calibrate_friction); the calibrated model is simulated in the stops and drags
  of rule simulate_stop, and scored out of sample in rule calibrate_validation.
type: object
additionalProperties: false
required: [enabled, heldout_every, seed, families, default_family, cv_folds, band, mode_band, peak,
           psd_bands_per_octave, speed_subdivisions, damping, draws, predictive, stops, drags,
           forcing_samples_per_period, rms_window, psd_segment, validation]
properties:
  enabled:
    type: boolean
    description: "false: Fig. 11 shows the model as published only (no calibration rules)"
  heldout_every:
    type: integer
    minimum: 2
    description: >-
      within every condition and nominal clamp force, every heldout_every-th run (by run number) is
      held out of every fit (calibration and diagnosis): runs 2, 4, ... of a condition with one force
  seed:
    type: integer
    minimum: 0
    description: seed of the friction identification on the training runs, the folds, the predictive draws and the forcing realisations
  families:
    type: array
    minItems: 1
    items:
      type: string
      pattern: "^(spatial|temporal|roughness\\+fluctuation|broadband|broadband\\+fluctuation)(\\+floor)?$"
    description: >-
      forcing families compared by held-out likelihood over folds of the training runs (speed law x
      spectral shape, docs/calibration.md "Forcing families"); '+floor' adds white measurement noise
  default_family:
    type: string
    description: family used when fewer than two training runs leave no held-out fold (one of families)
  cv_folds:
    type: integer
    minimum: 2
    maximum: 50
    description: folds of the training runs (by run number) for the choice of family
  band:
    type: object
    additionalProperties: false
    required: [min_frequency, max_fraction]
    description: fit and forcing band
    properties:
      min_frequency: {type: number, exclusiveMinimum: 0, description: "[Hz] lowest frequency"}
      max_fraction: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "highest frequency, x sampling rate (below a rig's anti-alias filter) [1]"}
  mode_band:
    type: object
    additionalProperties: false
    required: [low, high]
    description: "the band integrated with the time-domain model and of the single-SDOF start fit, x the mode frequency (lowest mode for low, highest for high); outside it the forcing passes the mode's linear gain"
    properties:
      low: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "[1]"}
      high: {type: number, exclusiveMinimum: 1, maximum: 10, description: "[1]"}
  peak:
    type: object
    additionalProperties: false
    required: [min_frequency, max_frequency, prominence_db]
    description: search of the dominant and tangential peaks
    properties:
      min_frequency: {type: number, minimum: 0, description: "[Hz]"}
      max_frequency: {type: number, exclusiveMinimum: 0, description: "[Hz]"}
      prominence_db: {type: number, exclusiveMinimum: 0, description: "[dB] a tangential PSD peak beside the normal mode's imprint needs this prominence to be taken for the tangential mode"}
  psd_bands_per_octave:
    type: number
    exclusiveMinimum: 0
    maximum: 96
    description: "the PSD's shape is weighted so that every band of this fraction of an octave counts once [1]"
  speed_subdivisions:
    type: integer
    minimum: 1
    maximum: 200
    description: speeds per RMS speed bin over which the friction slope and the mode's response are averaged
  damping:
    type: object
    additionalProperties: false
    required: [min, max, search_min, search_max, points]
    description: "bounds of the structural damping ratio zeta_s (a fit at one is a failed calibration) and its profile grid [1]"
    properties:
      min: {type: number, exclusiveMinimum: 0, maximum: 1, description: "lower bound [1]"}
      max: {type: number, exclusiveMinimum: 0, maximum: 1, description: "upper bound [1]"}
      search_min: {type: number, exclusiveMinimum: 0, maximum: 1, description: "first point of the log profile grid [1]"}
      search_max: {type: number, exclusiveMinimum: 0, maximum: 1, description: "last point of the log profile grid [1]"}
      points: {type: integer, minimum: 3, maximum: 200, description: "points of the profile grid"}
  draws:
    type: integer
    minimum: 2
    maximum: 5000
    description: predictive draws stored in vibration.json (friction bootstrap samples and the model's covariance)
  predictive:
    type: object
    additionalProperties: false
    required: [level, branch_min_probability, draws]
    description: predictive intervals and the stability boundary
    properties:
      level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "probability of the central predictive intervals [1]"}
      branch_min_probability: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "a quiet or self-excited branch of at least this probability is plausible: reported, and explains a measurement inside its interval [1]"}
      draws: {type: integer, minimum: 2, maximum: 5000, description: "draws propagated through each prediction (the first of the stored draws)"}
  stops:
    type: integer
    minimum: 1
    maximum: 100
    description: calibrated stops simulated per temperature (central parameters, own forcing realisations)
  drags:
    type: integer
    minimum: 0
    maximum: 100
    description: calibrated drags simulated per drag condition, drawn from both branches where both are plausible (0 = none)
  forcing_samples_per_period:
    type: number
    minimum: 4
    maximum: 100
    description: forcing samples per period of the mode band's top frequency [1]
  rms_window: {type: number, exclusiveMinimum: 0, description: "[s] RMS window if the condition file lacks preprocess_settings"}
  psd_segment: {type: number, exclusiveMinimum: 0, description: "[s] Welch segment if the condition file lacks preprocess_settings"}
  validation:
    type: object
    additionalProperties: false
    required: [level_db, frequency_tolerance]
    description: criteria of validation.json
    properties:
      level_db: {type: number, exclusiveMinimum: 0, description: "[dB] largest |measured - predicted| of a PSD band level or a drag level"}
      frequency_tolerance: {type: number, exclusiveMinimum: 0, maximum: 1, description: "largest relative dominant-frequency difference [1]"}
      psd_bands: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, description: "[Hz] band edges of the PSD band criteria (default: octaves over the analysed band)"}
      psd_min_frequency: {type: number, exclusiveMinimum: 0, description: "[Hz] lowest frequency of the default octave bands (default: the fit band's)"}
