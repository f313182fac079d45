# brakefiv default full-size build. Validated against workflow/schemas/config.schema.yaml
# at parse time; every key is documented in config/README.md.
# Each top-level section belongs to one pipeline stage.

# ----------------------------------------------------------------- campaigns
campaigns:
  # Paper A's test programme (Wang et al. 2026, sec. 2.2) on the virtual rig.
  # Every key and its justification: docs/virtual-rig.md (schema: workflow/schemas/campaign.schema.yaml).
  paper:
    source: synthetic
    seed: 20260611
    sample_rate: 20000          # Hz, paper A sec. 2.1
    record_disc_temperature: false
    effects: []                 # no hidden effect: the paper's reproduction
    temperatures:               # ground truth = paper A Table 1 (eq. 1, v = sliding speed in m/s)
      - ambient: 20
        friction: {mu_s: 0.8965, mu_k: 0.4012, alpha: 1.0803, beta: 15.6}
      - ambient: -20
        friction: {mu_s: 0.8367, mu_k: 0.4223, alpha: 2.1402, beta: 22.3361}
    stops: {runs: 20, speed: 70, normal_force: 500, end_speed: 0.5, max_duration: 60}
    drags: {runs: 3, speeds: [8, 30, 50], duration: 3.0, normal_force: 500}
    rig:
      friction_radius: 0.13     # m, paper A sec. 2.2
      wheel_radius: 0.46        # m, 920 mm high-speed train wheel (rig speed = omega x this)
      pads: 2
      inertia: 25.0             # kg m2: 70 -> 0 km/h at 500 N in ~18-20 s
      integration_rate: 80000   # Hz, internal step 12.5 us (4 steps per sample at 20 kHz)
      table_size: 65536         # points per revolution (12.5 um along the friction track)
      pad_tangential: {mass: 0.5, frequency: 950, damping_ratio: 0.05}
      pad_normal: {mass: 0.5, frequency: 1450, damping_ratio: 0.03, contact_share: 0.85}
      disc_mode: {mass: 3.0, frequency: 1750, damping_ratio: 0.005, friction_coupling: 0.115}
      roughness: {rms: 1.5e-7, min_wavelength: 1.0e-4, max_wavelength: 0.05, exponent: -2.0}
      friction_fluctuation: {rms: 0.01, min_wavelength: 5.0e-5, max_wavelength: 0.01, exponent: 0.0}
      thermal: {heat_capacity: 1500.0, cooling: 15.0}
    sensors:
      antialias_cutoff: 0.4     # x sample_rate
      antialias_order: 8
      accelerometer: {noise: 0.01}
      microphone: {noise: 0.0005, radiation: 0.0019}
      torque: {noise: 0.5, bandwidth: 200.0}
      normal_force: {noise: 1.0, bandwidth: 1000.0}
      speed: {noise: 0.01}
      disc_temperature: {noise: 0.1}
    scatter:                    # calibrated: Stribeck fit e ~ 3-4 %, R2 ~ 94 % (docs/virtual-rig.md)
      friction_run: 0.035
      friction_drift: 0.025
      friction_drift_time: 1.0
      normal_force_run: 0.01
      roughness_run: 0.1

  # demo_discrepancy: the paper's rig with two hidden effects, one friction-law effect and one
  # vibration effect, so that the report shows the whole discrepancy chain (docs/diagnosis.md):
  # baseline error, named causes, extensions and held-out gains. Small: 5 kHz, 6 stops and 2 x 2
  # drag runs (10 and 40 km/h) per temperature; other rig keys take the schema defaults (= campaign paper).
  demo_discrepancy:
    source: synthetic
    seed: 20261214
    sample_rate: 5000
    record_disc_temperature: false
    effects:
      - {name: viscous_friction, c_v: 0.03}
      - {name: pad_stiffness_temperature, coefficient: 0.01}
    temperatures:
      - ambient: 20
        friction: {mu_s: 0.8965, mu_k: 0.4012, alpha: 1.0803, beta: 15.6}
      - ambient: -20
        friction: {mu_s: 0.8367, mu_k: 0.4223, alpha: 2.1402, beta: 22.3361}
    stops: {runs: 6, speed: 70, normal_force: 500}
    # drags above the Stribeck region (v_r 3.1 and 5.5 m/s): the viscous cause's direct test
    # (drag levels against the stops' Stribeck curve) needs two such speeds; a 10 km/h drag sits
    # on the falling branch, where the stops' shape error outweighs c_v (docs/diagnosis.md)
    drags: {runs: 2, speeds: [40, 70], duration: 3.0, normal_force: 500}

# ----------------------------------------------------------------- preprocess
preprocess:
  # Wang et al. (2026) sec. 3.1-3.2; every key is explained in docs/preprocessing.md.
  onset_force_fraction: 0.5   # brake onset: normal_force >= 0.5 x nominal_normal_force
  transient: 0.5              # s after the onset excluded (clamp-force build-up)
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
  seeds: 20                   # seed spread: independent GA runs on the pooled data
  velocity: bin_mean          # abscissa of a mu-v bin: mean sliding speed of its samples
  ga:                         # paper A: N = 100, 5 elites, Pc = 0.8, Pm = 0.05, T = 2000
    population: 100
    generations: 2000
    elites: 5
    crossover_rate: 0.8
    mutation_rate: 0.05
    stall_generations: 200    # convergence: best SSR improved < stall_rtol in the window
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
  uncertainty: {bootstrap: 100, profile_steps: 25}
  identifiability: {min_points: 3, max_relative_width: 1.0, max_correlation: 0.99}
  compare: {folds: 5, z: 2.0, ga: {population: 50, generations: 300}}
  de: {maxiter: 1000, popsize: 25, tol: 1.0e-10}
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
  cv_folds: 5                 # folds of the training runs (by run number) for the family choice
  band: {min_frequency: 50.0, max_fraction: 0.35}  # fit and forcing band: 50 Hz .. 0.35 x sampling rate (below a rig's anti-alias filter)
  mode_band: {low: 0.5, high: 2.0}  # integrated with the model: 0.5 x lowest .. 2 x highest mode; outside it the linear gain
  peak: {min_frequency: 100.0, max_frequency: 5000.0, prominence_db: 6.0}  # dominant-peak search [Hz]; a second tangential peak beside the normal imprint needs 6 dB (4x the Welch scatter)
  psd_bands_per_octave: 12    # the PSD's shape weighs every 1/12-octave band once
  speed_subdivisions: 12      # the response of an RMS bin is averaged over 12 speeds (the slope changes sign within 0-2.5 km/h)
  damping: {min: 1.0e-4, max: 0.5, search_min: 3.0e-3, search_max: 0.3, points: 7}  # bounds of zeta_s (a fit at one fails) and its profile grid
  draws: 200                 # predictive draws: friction bootstrap samples x the model's covariance
  predictive: {level: 0.9, branch_min_probability: 0.05, draws: 100}  # central 90 % intervals; a branch counts from P = 0.05; draws propagated per prediction
  stops: 10                    # calibrated stops per temperature (time domain, central parameters)
  drags: 6                    # calibrated drags per drag condition, drawn from both branches where both are plausible (0 = none)
  forcing_samples_per_period: 10  # forcing step = 1 / (10 x mode band top); the integrator step is capped at it
  rms_window: 0.1             # s; only if a condition file lacks preprocess_settings
  psd_segment: 0.1024         # s; likewise
  validation: {level_db: 3.0, frequency_tolerance: 0.05}  # |measured - predicted| band and drag levels [dB]; relative dominant-frequency tolerance

# ----------------------------------------------------------------- simulate
# Paper A sec. 4 brake dynamics (docs/brake-model.md). Train parameters: a high-speed
# trailer axle with three axle-mounted discs; reference [36] of paper A is not available,
# so each value is a plausible choice with its reason.
simulate:
  train:
    rolling_radius: 0.46        # R0 [m]: new 920 mm high-speed wheel
    axle_load: 14000.0          # W/g [kg]: ~14 t per axle of a trailer car (W = 137 kN)
    discs: 3                    # three axle-mounted discs (paper A: equivalent disc 3 Jd)
    disc_inertia: 7.5           # Jd [kg m2] per disc: 640 mm forged-steel disc, 5-10 kg m2
    wheelset_inertia: 100.0     # Jw [kg m2]: two wheels + axle of a high-speed wheelset
    pad_mass: 12.0              # m [kg]: pad pair + calliper share, 7-17 kg
    pad_stiffness: 1.0e+7        # k1 [N/m]: calliper tangential stiffness, pad mode ~145 Hz
    pad_damping: 440.0          # c1 [N s/m]: 2 % of critical (2*0.02*sqrt(k1 m))
    torsional_stiffness: 2.0e+6  # k2 [N m/rad]: disc hub on axle seat, torsion mode ~50 Hz
    torsional_damping: 240.0    # c2 [N m s/rad]: 2 % of critical on the reduced inertia
    friction_radius: 0.245      # r [m]: mean pad radius on a 640 mm disc
    clamp_force: 12000.0        # Fb [N] per pad face: service brake, 10-25 kN
    adhesion:
      mu_m: 0.25                # peak adhesion: dry rail 0.2-0.3
      s_m: 0.02                 # critical slip: peak at 1-3 % creep
      k_mu: -0.1                # falling slope of the sliding regime (mu_a(1) = 0.15)
      branch: adhesion          # mean slip on the stable (s0 <= s_m) root of T_g(s0) = braking torque
  # Rig configuration (Fig. 11): r, wheel_radius, pads and Fb come from the rig files'
  # attributes; these are the rig's remaining mechanical parameters.
  rig:
    pad_mass: 0.5               # [kg]: pad specimen + holder (rig hardware, docs/virtual-rig.md)
    pad_stiffness: 1.78e+7       # [N/m]: holder tangential mode at ~950 Hz (docs/virtual-rig.md)
    pad_damping: 300.0          # [N s/m]: 5 % of critical
    disc_inertia: 0.3           # [kg m2]: 320 x 30 mm steel disc (0.24) plus hub
    flywheel_inertia: 25.0      # [kg m2]: rig inertia, a 70 -> 0 km/h stop at 500 N in ~20 s
    shaft_stiffness: 5.0e+4      # [N m/rad]: disc-flywheel shaft and coupling, mode ~65 Hz
    shaft_damping: 5.0          # [N m s/rad]: ~2 % of critical
  numerics:
    rtol: 1.0e-6                # Dormand-Prince 5(4) relative tolerance
    atol: 1.0e-6                # absolute tolerance [m/s, rad/s]; x 1e-3 s for z and q
    max_step: 1.0e-4            # largest step [s]
    output_step: 1.0e-4         # output sampling [s] (10 kHz)
    regularisation_velocity: 0.01  # [m/s] sgn(v) -> tanh(v / 0.01) in laws with a sign (eq. (1): unused)
  constant:
    high_speed: 30              # [km/h] Figs 12-13
    low_speed: 8                # [km/h] Figs 14-15
    duration: 2.0               # [s] per run
    discard: 1.0                # [s] transient dropped before RMS / amplitudes
    perturbation: 1.0e-3        # [m/s] initial pad velocity offset from steady sliding
    stick_tolerance: 0.01       # stick when |v_r| < 1 % of the mean sliding speed
  stop:
    end_speed: 1.0              # [km/h] the stop simulation ends here
    max_duration: 120.0         # [s] safety limit
    output_step: 2.0e-4         # [s] output sampling of the 70 -> 0 stop (5 kHz)
  sweep:
    start: -40                  # [degC] the rig's range (paper A sec. 2.1)
    stop: 20
    step: 5
    extrapolation: linear       # beyond the identified temperatures (flagged): linear | constant
    space: {mu_s: linear, mu_k: linear, alpha: log, beta: log}
  stability:
    speeds: {start: 2.0, stop: 60.0, num: 59}      # [km/h]
    slopes: {start: -0.5, stop: 0.1, num: 61}      # friction slope d mu/d v_r [s/m]
    dampings: {start: 0.0, stop: 3000.0, num: 61}  # pad damping c1 [N s/m]
    map_speed: 8                # [km/h] operating point of the slope x damping map
  bifurcation:
    speeds: {start: 2.0, stop: 40.0, num: 39}      # [km/h]
    duration: 2.0               # [s]
    discard: 1.0                # [s]
    large_perturbation: 1.0     # second start: pad velocity offset = 1 x v_r0 (pad moving with the disc)
  claims:
    low_speed_threshold: 30     # [km/h] paper A: vibration rises below ~30 km/h
    jump_ratio: 2.0             # "sudden increase": low-speed RMS > 2 x high-speed RMS
    rmse_threshold: 10.0        # [%] "favourable credibility" (paper A: 6-8 %)
    # Below these RMS values a run has no sustained vibration (the decayed start transient is
    # 1e-8 ... 1e-15): 0.01 m s-2 = 1 mg, below an accelerometer's noise floor and 1000x below the
    # rig's measured 14-39 m s-2; 0.01 rad s-2 is 2.5 mm s-2 at the friction radius. Claims and
    # figures say "no sustained vibration" there (docs/plausible-space.md).
    rms_floor: {pad: 0.01, angular: 0.01}
    zero_margin: 0.5            # Fig. 11: model RMSE < 0.5 x the zero predictor's (a silent model scores 1)
  # Paper A sec. 4.2 over the plausible parameter space (docs/plausible-space.md): every range
  # has its source or reason there; paper A's own values (its ref. [36]) are not available.
  plausible:
    seed: 20260614              # Sobol scrambling seed
    samples: 2048               # parameter sets per reading (2^11 keeps the Sobol balance)
    beta_splits: [primary, split_15.62_2.3361]   # Table 1 beta cell '15.622.3361': adopted 15.6 / 22.3361, variant 15.62 / 2.3361
    velocity_readings:          # the velocity Table 1's law is a function of
      sliding_ms: {variable: sliding, unit: m/s}   # disc-pad sliding speed in m/s (the pipeline's contract)
      vehicle_kmh: {variable: vehicle, unit: km/h} # vehicle (train) speed in km/h, the abscissa of Figs 6 and 8
      vehicle_ms: {variable: vehicle, unit: m/s}   # vehicle speed in m/s
    branches: [adhesion, sliding]  # root of the mean slip s0 (eq. 17: s0 <= s_m, eq. 18: s0 > s_m)
    ranges:                     # [low, high], scale: linear or log (uniform in the logarithm)
      pad_mass: {low: 5.0, high: 20.0, scale: linear}            # m [kg]
      pad_stiffness: {low: 3.0e+6, high: 5.0e+7, scale: log}     # k1 [N/m]
      pad_damping: {low: 100.0, high: 3000.0, scale: log}        # c1 [N s/m]
      torsional_stiffness: {low: 1.0e+6, high: 2.0e+7, scale: log}  # k2 [N m/rad]
      torsional_damping: {low: 50.0, high: 2000.0, scale: log}   # c2 [N m s/rad]
      disc_inertia: {low: 5.0, high: 10.0, scale: linear}        # J_d [kg m2] per disc
      wheelset_inertia: {low: 60.0, high: 150.0, scale: linear}  # J_w [kg m2]
      axle_load: {low: 10000.0, high: 17000.0, scale: linear}    # W/g [kg]
      rolling_radius: {low: 0.415, high: 0.46, scale: linear}    # R0 [m]: worn 830 mm to new 920 mm wheel
      friction_radius: {low: 0.20, high: 0.26, scale: linear}    # r [m]
      clamp_force: {low: 5000.0, high: 20000.0, scale: linear}   # F_b [N] per face
      mu_m: {low: 0.10, high: 0.35, scale: linear}               # peak adhesion
      s_m: {low: 0.005, high: 0.04, scale: log}                  # critical slip
      k_mu: {low: -0.3, high: -0.01, scale: linear}              # sliding-regime slope
    run:                        # every set from two starts, batched, early stop (docs/plausible-space.md sec. 3)
      duration: 1.5             # [s] longest run; most stop far earlier (converged, decayed, skid)
      discard: 0.5              # [s] a run that reaches `duration` is judged over t >= 0.5 s (two halves)
      start: 1.0                # stuck start: pad velocity offset x v_r0 (pad moving with the disc)
      skid_fraction: 0.5        # mean wheelset speed < 0.5 (or > 1.5) x steady: a skid (or spin), excluded
      window: 0.05              # [s] envelope window: >= 1.5 periods of the slowest mode (torsion >= 35 Hz)
      converge_windows: 2       # converged: the last 2 x 2 windows within the tolerance below (0.2 s)
      converge_tolerance: 0.05  # ... max / min of their pad RMS <= 1.05 (an envelope decaying slower than 0.3/s)
      sustain_ratio: 0.9        # sustained: late-half RMS >= 0.9 x early-half RMS (the bifurcation stage's rule)
      grow: 2.0                 # a small start converges only after growing 2x over its first window
      decay: 0.5                # a small start of a linearly stable set has decayed at half its first window
      max_step: 5.0e-4          # [s] largest step (no output grid to resolve: the error control sets the step) ...
      stability_margin: 0.8     # ... and h |lambda|_max <= 0.8, far inside DOPRI5's stability region (~3.3)
    confidence: 0.95            # Wilson interval of each fraction
    drivers: 3                  # parameters listed per claim (largest |Spearman rho|)
    verdict:                    # on the pooled fraction's interval
      supported: 0.9            # lower bound >= 0.9: holds in (almost) all of the plausible space
      not_supported: 0.01       # upper bound <= 0.01: holds (almost) nowhere

# ----------------------------------------------------------------- paperB
# Paper B (Hassan et al. 2016), campaign independent: results/paperB/ (docs/greens-function.md).
paperB:
  enabled: true
  disc:
    diameter: 0.237            # [m] disc diameter (paper B, text before Table 3)
    pi_hand: 3.142             # pi as rounded by the authors: reproduces the printed Table 3 (truncated)
    x_obs: 0.0                 # [m] point of the pad contact where w_d(x, t) is observed (leading edge)
    sample_rate: 8192          # [Hz] Nyquist 4096 Hz, far above the 880+20 Hz top line
    duration: 4.0              # [s] resolution 0.25 Hz, well below the 13.3 Hz sideband offset
    plot_duration: 0.25        # [s] shown in Fig. 2: > 3 periods of the slowest rotation (R1, 75 ms)
    peak_rel_height: 0.05      # smallest sideband A_4/2 is 0.2 x the largest; Hann sidelobes < 0.03
    fmax: 1000.0               # [Hz] paper B Figs 3-4 band
  pad:
    sample_rate: 8192          # [Hz] exact modal propagation; sinusoid error ~(w dt)^2/12 < 1e-3 at 300 Hz
    duration: 2.0              # [s] resolution 0.5 Hz
    n_flex_modes: 8            # flexural modes besides heave and pitch (converged: tests)
    x_obs: 0.0                 # [m] leading edge of the pad (sees heave, pitch and bending)
    peak_rel_height: 1.0e-3    # FFT peaks down to -60 dB of the largest in the band
    fmax: 1000.0               # [Hz] Table 7 lines lie in 40-900 Hz
    shear_stiffness: 0.0       # K_G [N]: not given in Table 6
    shear_damping: 0.0         # c_ds [N s]: not given in Table 6
    variants:
      printed:
        description: Table 6 as printed, k_p and c_d used per unit length
        cross_section: table6
        foundation: per_length
        damping: per_length
      consistent:
        description: 50 mm x 17 mm pad section (friction layer + backplate); k_p per area x width; c_d spread over L
        cross_section: rectangle
        width: 0.05
        thickness: 0.017
        foundation: per_area
        damping: total
  matching:
    band: [0.0, 1000.0]        # [Hz] predicted lines and baselines
    n_random: 10000            # random-line draws per speed and density
    n_offsets: 64              # comb offsets averaged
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
      n_null: 200                # chance baseline: whole search repeated on random prints (per speed)
    table7:
      sample_rates: [1050, 2100] # [Hz] all 37 predictions are multiples of 1050/1024 Hz; R3's of 2100/1024
      n_fft: 1024
      decimals: 3                # Table 7 prints three decimals (R3 n1 four)
      on_grid_bins: 0.02
      spacing: [39.5, 41.5, 0.005]  # [Hz] comb spacing searched (R2, R3 steps ~40.35 Hz)
      offset: [-5.0, 5.0, 0.05]     # [Hz]
      fmax: 1000.0               # [Hz] analysed band (as paperB.matching.band)
      n_null: 200                # drawn per speed; a Clopper-Pearson bound at 5 % needs >= 59 draws
  verification:
    n_modal: 10000             # modal-sum truncation error ~ N^-3: < 1e-9 relative
    frequency_fractions: [0.05, 0.5, 1.5, 2.0, 4.1]   # x first flexural frequency (avoid the roots)
    band_frequencies_hz: [40.0, 500.0, 900.0]         # [Hz] the measured band of Table 7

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
  scorecard_campaign: paper  # campaign compared with paper A in results/REPRODUCTION.md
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
