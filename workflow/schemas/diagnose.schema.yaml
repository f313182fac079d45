$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  section 'diagnose' of the config: the discrepancy analysis (docs/diagnosis.md). It reads only
  preprocessed files and the baseline model outputs.
type: object
additionalProperties: false
required: [min_sliding_speed, min_force_fraction, kinetic_speed_factor, drift_skip,
           memory_rate_ratio, level_scatter_floor,
           signature_z, contradiction_z, min_response, detectability_probe, min_relative_reduction, confidence, bootstrap, seed, rms_window, unexplained_db, unexplained_frequency, spectral,
           use_simulation, level_adjusted,
           baseline_from_identify, baseline_start]
properties:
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
  memory_rate_ratio:
    type: number
    exclusiveMinimum: 1
    description: >-
      friction-memory signature: the stops' deceleration rates must span at least this factor for
      the shift-with-deceleration test (else the weaker drag-run test is used)
  level_scatter_floor:
    type: number
    exclusiveMinimum: 0
    description: >-
      smallest run-to-run scatter of the friction level (relative std) assumed by the fits that
      involve friction memory or thermal fade (run levels as a random effect, with level_adjusted); the scatter
      is measured on the drag runs
  signature_z:
    type: number
    exclusiveMinimum: 0
    description: a signature test passes when its z statistic reaches this value
  contradiction_z:
    type: number
    exclusiveMinimum: 0
    description: >-
      a test of a cause whose z statistic is at or below minus this value contradicts the cause,
      which is then not named; every test is judged on its own (docs/diagnosis.md, naming rule)
  min_response:
    type: number
    exclusiveMinimum: 0
    description: >-
      a direct test is usable only when the probe of its cause moves its statistic by at least this
      much per unit of the cause's parameter on the campaign's own programme (else "does not respond")
  detectability_probe:
    type: object
    additionalProperties: {type: number, exclusiveMinimum: 0, description: probe magnitude of one cause parameter (its unit)}
    description: >-
      probe magnitudes of the friction causes' parameters used to measure each test's response on
      the campaign's own test programme (detection limit = signature_z x standard error /
      response), overriding each cause's own default (a cause object's ``probe``); c_v [s m-1],
      gamma [K-1], kappa [kJ-1], tau [s]
    properties:
      c_v: {type: number, exclusiveMinimum: 0, description: "s m-1; viscous friction coefficient of the probe"}
      gamma: {type: number, exclusiveMinimum: 0, description: "K-1; fade per kelvin of disc temperature rise"}
      kappa: {type: number, exclusiveMinimum: 0, description: "kJ-1; fade per dissipated energy (no channel)"}
      tau: {type: number, exclusiveMinimum: 0, description: "s; time constant of the friction lag"}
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
  baseline_from_identify:
    type: boolean
    description: >
      start the baseline from the identification stage's params.json (GA + least squares, any law
      of the registry); when false the baseline is a least-squares refit of baseline_law to the fit
      runs from baseline_start
  baseline_law:
    type: string
    default: stribeck
    description: >-
      law of the registry (brakefiv.laws.LAWS) of the baseline when baseline_from_identify is false
      (with an identification stage the baseline is the law of its params.json)
  baseline_start:
    type: object
    additionalProperties: {type: number, description: start value of one parameter of baseline_law (its unit)}
    description: >-
      start values of baseline_law's parameters when baseline_from_identify is false (for eq. 1:
      mu_k, mu_s [1], alpha, beta [s m-1]); when they do not name the law's parameters, the law's
      data-derived starts are used
  level_adjusted:
    type: boolean
    description: >
      held-out mu(t) error after matching each run's overall friction level (one factor per run),
      so that the run-to-run level scatter no model predicts does not mask the shape of mu(t)
  use_simulation:
    type: boolean
    description: compare vibration RMS with the simulate stage's stop.nc (when that stage provides it)
  unexplained_db:
    type: number
    minimum: 0
    description: dB; a baseline vibration level mismatch larger than this is reported as "unexplained"
  unexplained_frequency:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    description: >-
      relative; a dominant-frequency mismatch of the pad tangential acceleration (measured vs baseline
      stop simulation) larger than this is reported as "unexplained"
  spectral:
    type: object
    additionalProperties: false
    description: spectral features of the vibration causes and measurement artefacts
    required: [background_bins, line_db, line_min_frequency, line_max_frequency, harmonic_tolerance_bins,
               line_half_width, max_order, min_window_gain, runout_z, runout_min_amplitude,
               dominant_min_frequency, dominant_max_frequency, self_excited_db, runout_simulation]
    properties:
      background_bins: {type: integer, minimum: 3, description: running-median width of the spectral background (bins)}
      line_db: {type: number, exclusiveMinimum: 0, description: dB above the background for a line}
      line_min_frequency: {type: number, minimum: 0, description: Hz, lowest frequency searched for fixed lines}
      line_max_frequency: {type: number, exclusiveMinimum: 0, description: Hz, highest frequency searched for fixed lines}
      harmonic_tolerance_bins: {type: number, exclusiveMinimum: 0, description: tolerance of a harmonic k f0 (bins)}
      line_half_width: {type: number, exclusiveMinimum: 0, description: Hz, half width of line removal and LSD band}
      max_order: {type: integer, minimum: 2, description: highest order of the clamp-force order analysis}
      min_window_gain: {type: number, exclusiveMinimum: 0, maximum: 1, description: smallest window-mean sinc gain used}
      runout_z: {type: number, exclusiveMinimum: 0, description: robust z of an order line above the other orders}
      runout_min_amplitude: {type: number, minimum: 0, description: smallest relative clamp-force ripple named}
      dominant_min_frequency: {type: number, minimum: 0, description: Hz, band of the dominant frequency}
      dominant_max_frequency: {type: number, exclusiveMinimum: 0, description: Hz, band of the dominant frequency}
      self_excited_db:
        type: number
        exclusiveMinimum: 0
        description: >-
          dB; windows whose tangential vibration lies this far above that of stable sliding (a
          stop's fastest speeds; for a drag, the stops at its clamp force) are self-excited (a limit
          cycle) and left out of every friction fit and test
      runout_simulation:
        type: object
        additionalProperties: false
        description: >-
          re-simulation of paper A's pad model with a diagnosed disc runout, per drag speed
          (docs/brake-model.md section 8): each run lasts discard + max(min_duration, periods
          forcing periods)
        required: [discard, min_duration, periods]
        properties:
          discard: {type: number, minimum: 0, description: s, start of the run left out of the line fit}
          min_duration: {type: number, exclusiveMinimum: 0, description: s, shortest fitted span}
          periods: {type: number, exclusiveMinimum: 0, description: forcing periods fitted at least}
