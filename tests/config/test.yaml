# brakefiv small test config: the whole DAG in well under a minute (tests/conftest.py).
# at parse time; every key is documented in config/README.md.
# Each top-level section belongs to one pipeline stage.

# ----------------------------------------------------------------- campaigns
campaigns:
  # Paper A's test programme (Wang et al. 2026, sec. 2.2) on the virtual rig.
  # Small and fast: full 70 km/h stops, sampled at 5 kHz; other rig keys take the schema defaults.
  test:
    source: synthetic
    seed: 20260611
    sample_rate: 5000
    temperatures:
      - ambient: 20
        friction: {mu_s: 0.8965, mu_k: 0.4012, alpha: 1.0803, beta: 15.6}
      - ambient: -20
        friction: {mu_s: 0.8367, mu_k: 0.4223, alpha: 2.1402, beta: 22.3361}
    stops: {runs: 3, speed: 70, normal_force: 500}
    drags: {runs: 2, speeds: [8, 30], duration: 1.0, normal_force: 500}

# ----------------------------------------------------------------- preprocess
preprocess:
  # Wang et al. (2026) sec. 3.1-3.2; every key is explained in docs/preprocessing.md.
  onset_force_fraction: 0.5   # brake onset: normal_force >= 0.5 x nominal_normal_force
  transient: 0.2              # s after the onset excluded (short test drags)
  min_force_fraction: 0.2     # samples below 0.2 x nominal force excluded (mu undefined)
  min_sliding_speed: 0.01     # m/s; standstill excluded (mu undefined)
  time_window: 0.05           # s; time grid t of mu_t, speed_t, ... (window means)
  min_valid_fraction: 0.5     # mu_t of a window needs >= 50 % analysed samples
  temperature_tolerance: 1.0 # K; files campaigns: measured chamber temperatures within +-1 K = one condition
  plausibility:               # data acceptance of files campaigns (docs/rig-data-format.md, "Plausibility")
    ambient_temperature: {min: -60, max: 80}         # degC: climate chambers of brake rigs
    friction_radius: {min: 0.02, max: 1.0}           # m: road and rail brake discs
    wheel_radius: {min: 0.1, max: 1.5, largest: 0.65}  # m; largest wheel radius in service (diameter check)
    sample_rate: {min: 500, max: 1.0e+6, min_window_samples: 32}  # Hz; samples per RMS window
    normal_force: {tolerance: 0.25}                  # median clamp force within +-25 % of nominal
    speed: {tolerance: 0.1, rest_fraction: 0.1}      # stop/drag within +-10 % of nominal; rest < 0.1 x
    mu: {min: 0.0, max: 2.0, outlier_fraction: 0.01, typical_max: 0.65}  # 0 < mu < 2; brake materials <= 0.65
    saturation: {min_fraction: 0.001, pileup: 5.0, min_samples: 10}  # clipped vibration channel
    dropout: {min_samples: 32, max_fraction: 0.01}   # held values in a vibration channel
    resolution: {min_levels: 8}                      # distinct values of a vibration channel
    duplicate: {correlation: 0.5}                    # near-duplicate runs: noise correlation to examine
    mixed_units: {microphone: 2.0}                   # one run's accelerations in g: the microphone agrees
    constant_rtol: 1.0e-6     # dead channel: peak-to-peak <= 1e-6 x max |value|
    unit_tolerance: 0.15      # within 15 % of a unit factor (1/3.6, 1/1000) x nominal: a unit error
  rms:
    window: 0.1               # s; window mean removed before the RMS
    speed_bins: {min: 0, max: 75, width: 2.5}          # km/h
  mu_v:                       # sliding-speed bins [m/s]: 25 x 20 stops ~ 500 points
    min: 0.04                 # stop records end at 0.5 km/h = 0.039 m/s
    max: 6.0                  # 70 km/h = 5.49 m/s (R = 0.13 m, wheel radius 0.46 m)
    bins: 25
    spacing: geometric        # narrow bins at low speed where mu changes fast
    min_samples: 100
  psd: {segment: 0.1024, overlap: 0.5, window: hann}  # 2048 samples at 20 kHz
  stft: {segment: 0.0512, hop: 0.05, window: hann, max_frequency: 10000}
  figures: {stft_max_frequency: 10000, stft_db_range: 60, fig6_min_runs: 2}

# ----------------------------------------------------------------- identify
identify:
  # Wang et al. (2026) sec. 3.2; every key is explained in docs/identification.md.
  seed: 20260612
  model: stribeck             # law written to params.json (dynamics stage input)
  seeds: 3                    # seed spread: independent GA runs on the pooled data
  velocity: bin_mean          # abscissa of a mu-v bin: mean sliding speed of its samples
  ga:                         # paper A: N = 100, 5 elites, Pc = 0.8, Pm = 0.05, T = 2000
    population: 40
    generations: 150
    elites: 5
    crossover_rate: 0.8
    mutation_rate: 0.05
    stall_generations: 50     # convergence: best SSR improved < stall_rtol in the window
    stall_rtol: 1.0e-4
  bounds:                     # eq. (2): L and U; search box [L, L + U]
    stribeck: {lower: [0.3, 0.5, 0.1, 0.1], span: [0.2, 1.5, 9.9, 29.9]}
    stribeck_viscous: {lower: [0.3, 0.5, 0.1, 0.1, -0.05], span: [0.2, 1.5, 9.9, 29.9, 0.15]}
  box: paper                  # search box: paper = eq. (2) box above; data = from the data's scale
  quality:                    # fit gates (identify/quality.py), written to params.json 'quality'
    min_r2_pct: 90.0          # the law must explain 90 % of the variance of mu
    bound_rtol: 1.0e-3        # within 0.1 % of the box width of a bound = on the bound
    start_rtol: 1.0e-6        # comparison fit that moved less than this from its start
    max_bias_rmse: 1.0        # binned mean residual > 1 RMSE: the noise cannot explain it
    bias_bins: 20             # velocity bins of equal counts for that check
    bias_floor: 1.0e-3        # ... unless below 0.1 % of max |mu| (noise-free data)
  uncertainty: {bootstrap: 10, profile_steps: 10}
  identifiability: {min_points: 3, max_relative_width: 1.0, max_correlation: 0.99}
  compare: {folds: 3, z: 2.0, ga: {population: 30, generations: 60}}
  de: {maxiter: 100, popsize: 10, tol: 1.0e-10}
  consistency:
    friction_radius: 0.13     # m, paper A sec. 2.2
    wheel_radius: 0.46        # m, 920 mm wheel as the virtual rig (not given in paper A)
    top_speed: 70             # km/h, initial braking speed
    max_tolerance: 0.03       # |max eq. (1) - measured maximum| that counts as agreement
    rise_fraction: 0.1        # onset of the rise: 10 % of the Stribeck excess
    rise_factor: 1.5          # "near 30 km/h" = within 20-45 km/h
    beta_cell: "15.622.3361"  # Table 1 beta row as extracted; its splits are the readings

# ----------------------------------------------------------------- calibrate
# Calibrated vibration baseline (docs/calibration.md): the pad mode, its structural damping and a
# stochastic forcing identified from the training runs of each stop condition, with the friction
# law identified on those runs only; predictions with intervals, scored on the held-out runs and
# on the drags (results/<campaign>/calibrate/T<t>/validation.json).
calibrate:
  enabled: true
  heldout_every: 2            # runs 2, 4, ... of every condition (and clamp force) are held out of every fit
  seed: 20260614              # fits' folds, the predictive draws and the forcing realisations
  families:                   # forcing families compared by held-out likelihood (docs/calibration.md)
    - spatial
    - temporal
    - roughness+fluctuation
    - roughness+fluctuation+floor
    - broadband+fluctuation
  default_family: roughness+fluctuation  # only with fewer than two training runs (no held-out fold)
  cv_folds: 2                 # folds of the training runs (by run number) for the family choice
  band: {min_frequency: 50.0, max_fraction: 0.35}  # fit and forcing band: 50 Hz .. 0.35 x sampling rate (below a rig's anti-alias filter)
  mode_band: {low: 0.5, high: 2.0}  # integrated with the model: 0.5 x lowest .. 2 x highest mode; outside it the linear gain
  peak: {min_frequency: 100.0, max_frequency: 5000.0, prominence_db: 6.0}  # dominant-peak search [Hz]; a second tangential peak beside the normal imprint needs 6 dB (4x the Welch scatter)
  psd_bands_per_octave: 12    # the PSD's shape weighs every 1/12-octave band once
  speed_subdivisions: 12      # the response of an RMS bin is averaged over 12 speeds (the slope changes sign within 0-2.5 km/h)
  damping: {min: 1.0e-4, max: 0.5, search_min: 3.0e-3, search_max: 0.3, points: 7}  # bounds of zeta_s (a fit at one fails) and its profile grid
  draws: 60                 # predictive draws: friction bootstrap samples x the model's covariance
  predictive: {level: 0.9, branch_min_probability: 0.05, draws: 60}  # central 90 % intervals; a branch counts from P = 0.05; draws propagated per prediction
  stops: 3                    # calibrated stops per temperature (time domain, central parameters)
  drags: 3                    # calibrated drags per drag condition, drawn from both branches where both are plausible (0 = none)
  forcing_samples_per_period: 10  # forcing step = 1 / (10 x mode band top); the integrator step is capped at it
  rms_window: 0.1             # s; only if a condition file lacks preprocess_settings
  psd_segment: 0.1024         # s; likewise
  validation: {level_db: 3.0, frequency_tolerance: 0.05}  # |measured - predicted| band and drag levels [dB]; relative dominant-frequency tolerance

# ----------------------------------------------------------------- simulate
# Same model parameters as config/config.yaml; short runs and coarse grids.
simulate:
  train:
    rolling_radius: 0.46
    axle_load: 14000.0
    discs: 3
    disc_inertia: 7.5
    wheelset_inertia: 100.0
    pad_mass: 12.0
    pad_stiffness: 1.0e+7
    pad_damping: 440.0
    torsional_stiffness: 2.0e+6
    torsional_damping: 240.0
    friction_radius: 0.245
    clamp_force: 12000.0
    adhesion: {mu_m: 0.25, s_m: 0.02, k_mu: -0.1, branch: adhesion}
  rig:
    pad_mass: 0.5
    pad_stiffness: 1.78e+7
    pad_damping: 300.0
    disc_inertia: 0.3
    flywheel_inertia: 25.0
    shaft_stiffness: 5.0e+4
    shaft_damping: 5.0
  numerics: {rtol: 1.0e-6, atol: 1.0e-6, max_step: 1.0e-4, output_step: 1.0e-4, regularisation_velocity: 0.01}
  constant:
    high_speed: 30
    low_speed: 8
    duration: 0.6
    discard: 0.3
    perturbation: 1.0e-3
    stick_tolerance: 0.01
  stop: {end_speed: 1.0, max_duration: 120.0, output_step: 5.0e-4}
  sweep:
    start: -40
    stop: 20
    step: 20
    extrapolation: linear
    space: {mu_s: linear, mu_k: linear, alpha: log, beta: log}
  stability:
    speeds: {start: 2.0, stop: 60.0, num: 12}
    slopes: {start: -0.5, stop: 0.1, num: 13}
    dampings: {start: 0.0, stop: 3000.0, num: 11}
    map_speed: 8
  bifurcation:
    speeds: {start: 2.0, stop: 40.0, num: 6}
    duration: 0.6
    discard: 0.3
    large_perturbation: 1.0
  claims: {low_speed_threshold: 30, jump_ratio: 2.0, rmse_threshold: 10.0, zero_margin: 0.5, rms_floor: {pad: 0.01, angular: 0.01}}
  plausible:                  # small: 16 sets per reading, two readings, short runs
    seed: 20260614
    samples: 16
    beta_splits: [primary, split_15.62_2.3361]
    velocity_readings:
      sliding_ms: {variable: sliding, unit: m/s}
    branches: [adhesion]
    ranges:
      pad_mass: {low: 5.0, high: 20.0, scale: linear}
      pad_stiffness: {low: 3.0e+6, high: 5.0e+7, scale: log}
      pad_damping: {low: 100.0, high: 3000.0, scale: log}
      torsional_stiffness: {low: 1.0e+6, high: 2.0e+7, scale: log}
      torsional_damping: {low: 50.0, high: 2000.0, scale: log}
      disc_inertia: {low: 5.0, high: 10.0, scale: linear}
      wheelset_inertia: {low: 60.0, high: 150.0, scale: linear}
      axle_load: {low: 10000.0, high: 17000.0, scale: linear}
      rolling_radius: {low: 0.415, high: 0.46, scale: linear}
      friction_radius: {low: 0.20, high: 0.26, scale: linear}
      clamp_force: {low: 5000.0, high: 20000.0, scale: linear}
      mu_m: {low: 0.10, high: 0.35, scale: linear}
      s_m: {low: 0.005, high: 0.04, scale: log}
      k_mu: {low: -0.3, high: -0.01, scale: linear}
    run: {duration: 0.5, discard: 0.3, start: 1.0, skid_fraction: 0.5, window: 0.05, converge_windows: 2,
          converge_tolerance: 0.05, sustain_ratio: 0.9, grow: 2.0, decay: 0.5, max_step: 5.0e-4,
          stability_margin: 0.8}
    confidence: 0.95
    drivers: 3
    verdict: {supported: 0.9, not_supported: 0.01}

# ----------------------------------------------------------------- paperB
# Paper B, cheap: short signals, few modes, few random draws (full settings: config/config.yaml).
paperB:
  enabled: true
  disc:
    diameter: 0.237
    pi_hand: 3.142
    x_obs: 0.0
    sample_rate: 4096
    duration: 1.0
    plot_duration: 0.1
    peak_rel_height: 0.05
    fmax: 1000.0
  pad:
    sample_rate: 4096
    duration: 0.5
    n_flex_modes: 4
    x_obs: 0.0
    peak_rel_height: 1.0e-3
    fmax: 1000.0
    shear_stiffness: 0.0
    shear_damping: 0.0
    variants:
      printed:
        cross_section: table6
        foundation: per_length
        damping: per_length
      consistent:
        cross_section: rectangle
        width: 0.05
        thickness: 0.017
        foundation: per_area
        damping: total
  matching:
    band: [0.0, 1000.0]
    n_random: 200
    n_offsets: 8
    seed: 2016
  forensics:                   # Tables 4 and 7 traced to FFT grids (docs/greens-function.md sec. 1, 5)
    seed: 2016
    table4:
      sample_rate: 2100          # [Hz] 29 of 32 printed values are multiples of 2100/1024 Hz
      n_fft: 1024
      decimals: 2                # Table 4 prints two decimals
      on_grid_bins: 0.02         # a print within 0.02 bin of a centre is on the grid (0.04 Hz)
      scale: [0.95, 1.0, 0.0005]   # factor on f_n searched
      order: [18.0, 24.0, 0.01]    # multiple of f_rot searched (17 bins per 100 rpm = 21 f_rot)
      n_null: 2                 # chance baseline: whole search repeated on random prints
    table7:
      sample_rates: [1050, 2100] # [Hz] all 37 predictions are multiples of 1050/1024 Hz; R3's of 2100/1024
      n_fft: 1024
      decimals: 3                # Table 7 prints three decimals (R3 n1 four)
      on_grid_bins: 0.02
      spacing: [39.5, 41.5, 0.005]  # [Hz] comb spacing searched (R2, R3 steps ~40.35 Hz)
      offset: [-5.0, 5.0, 0.05]     # [Hz]
      fmax: 1000.0               # [Hz] analysed band (as paperB.matching.band)
      n_null: 2
  verification:
    n_modal: 500
    frequency_fractions: [0.5, 1.5]
    band_frequencies_hz: [500.0]

# ----------------------------------------------------------------- diagnose
diagnose:
  # Discrepancy analysis (docs/diagnosis.md): inputs are preprocessed files + baseline outputs only.
  min_sliding_speed: 0.05     # m/s; mu(t) windows below are not fitted (stick / standstill)
  min_force_fraction: 0.5     # windows below 0.5 x nominal normal force are not fitted
  kinetic_speed_factor: 2.0   # viscous signature: stop windows with v_r > 2/alpha (exp(-2) = 0.14)
  drift_skip: 0.2             # s; start of drag runs left out of the thermal drift test
  memory_rate_ratio: 1.3      # memory signature: stop deceleration rates must span >= 1.3x
  level_scatter_floor: 0.003  # memory/fade fits: run levels scatter >= 0.3 % (measured on drags)
  signature_z: 3.0            # a signature passes at z >= 3 (one-sided p ~ 1e-3)
  contradiction_z: 2.0         # a test with z <= -2 contradicts a cause (each test judged alone)
  min_response: 0.2            # a direct test must respond to its cause by >= 0.2 per unit (probe)
  detectability_probe: {c_v: 0.02, gamma: 0.005, kappa: 0.005, tau: 0.5}  # probe effects of the detection limits
  min_relative_reduction: 0.03  # a cause needs >= 3 % held-out error reduction ...
  confidence: 0.95            # ... and a 95 % paired-bootstrap interval above zero
  bootstrap: 2000             # resamples over held-out runs
  seed: 7                     # bootstrap seed
  rms_window: 0.1             # s; RMS window of the simulated pad acceleration (= preprocess rms.window)
  unexplained_db: 3.0         # dB; a larger vibration-level mismatch against the (calibrated) baseline is "unexplained"
  unexplained_frequency: 0.05 # a larger relative dominant-frequency mismatch is "unexplained" (issue 13: 3 dB, 5 %)
  use_simulation: true        # compare vibration RMS with the baseline simulation of a stop
  level_adjusted: true        # held-out mu(t) error with each run's friction level matched
  baseline_from_identify: true  # baseline = the identification stage's GA + least-squares params
  baseline_start: {mu_k: 0.4, mu_s: 0.8, alpha: 1.0, beta: 10.0}  # only without identification
  spectral:                   # vibration causes and artefacts (issue 7), docs/diagnosis.md
    background_bins: 15       # running-median width of the line-free spectral background [bins]
    line_db: 10.0             # a bin is a line when it is 10 dB above the background ...
    line_min_frequency: 15.0  # Hz; ... between these frequencies
    line_max_frequency: 2500.0
    harmonic_tolerance_bins: 0.6  # a line is a harmonic within 0.6 bin of k f0
    line_half_width: 12.0     # Hz; half width of the line removal (and of the LSD band)
    max_order: 12             # order analysis of the clamp-force ripple up to this order
    min_window_gain: 0.5      # orders attenuated more than this by the window means are skipped
    runout_z: 6.0             # robust z of an order line above the other orders
    runout_min_amplitude: 0.005  # smallest relative clamp-force ripple named
    dominant_min_frequency: 100.0  # Hz; band of the dominant vibration frequency
    dominant_max_frequency: 5000.0
    self_excited_db: 15.0     # dB above stable sliding (a stop's fastest speeds): self-excited windows (a limit cycle)
    runout_simulation: {discard: 0.3, min_duration: 0.5, periods: 2}  # runout pad-model runs [s]

# ----------------------------------------------------------------- report
report:
  scorecard_campaign: test
  criteria:                  # thresholds of the scorecard's verdicts (brakefiv.report.scorecard)
    split_speed: 30.0          # km/h; paper A: changes "once the speed decreased to approximately 30 km/h"
    rise_window: 1.5           # the rise counts as "near 30 km/h" within 20-45 km/h (as identify.consistency)
    rise_ratio: 1.2            # A Fig. 3: an "abrupt rise" = RMS below the split >= 1.2 x above (+20 %)
    cold_warm_ratio: 1.0       # A Figs 3, 5: "more pronounced", "increases" at the cold temperature: ratio > 1
    mu_rise_ratio: 1.1         # A Fig. 6: mu "increases sharply" below the split: mean mu >= 1.1 x above
    mu_max_tolerance: 0.05     # A Fig. 6: the paper prints the maxima to 2 decimals; rig scatter ~0.02
    stft_band_halfwidth: 100.0 # Hz; A Fig. 4: power within +-100 Hz of the dominant STFT line = "a single line"
    table1_sd_factor: 3.0      # A Table 1: agreement within 3 bootstrap s.d. of our estimate ...
    table1_rel_floor: 0.02     # ... or 2 % of the paper's value (its printed precision), the larger
    table4_mean_tolerance: 1.0 # B Table 4 / Fig. 5: mean error vs EMA within 1 % point of the paper's
    table7_abs_tolerance: 1.0  # B Table 7: average error within max(1 % point, 20 % of the paper's)
    table7_rel_tolerance: 0.2
    chance_fraction: 0.05      # a chance baseline "also reaches" a criterion when >= 5 % of random sets do
    procedure_min_fraction: 0.9  # B paper procedure: must explain 90 % of the printed values
    figure_match_fraction: 0.9   # B Fig. 3: 90 % of the paper's peaks within one of its FFT bins of ours
    comb_spacing_tolerance: 0.1  # B Fig. 9: our median peak spacing within 10 % of the paper's comb
    mass_ratio_tolerance: 0.25   # B Table 6: rho A L within 25 % of the stated pad mass
    chance_confidence: 0.95      # one-sided Clopper-Pearson bound of a chance baseline's hit share (<= chance_fraction)
    frequency_tolerance: 10.0    # %; A Fig. 11, drags: dominant frequency within 10 % (a mode of the rig, not a side band)
    psd_band_tolerance_db: 6.0   # dB; A Fig. 11: band level within a factor 4 in power of the measured
