$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  section 'simulate' of the config: paper A brake dynamics (Wang et al. 2026, sec. 4).
  See docs/brake-model.md for the model and the reasons for each parameter.
type: object
additionalProperties: false
required: [train, rig, numerics, constant, stop, sweep, stability, bifurcation, claims, plausible]
$defs:
  pos: {type: number, exclusiveMinimum: 0}
  range:
    type: object
    additionalProperties: false
    required: [low, high, scale]
    properties:
      low: {type: number, description: "lower end of the range"}
      high: {type: number, description: "upper end of the range"}
      scale: {enum: [linear, log], description: "uniform in the value or in its logarithm"}
  nonneg: {type: number, minimum: 0}
  grid:
    type: object
    additionalProperties: false
    required: [start, stop, num]
    properties:
      start: {type: number, description: "first grid value (unit of the grid)"}
      stop: {type: number, description: "last grid value, included (unit of the grid)"}
      num: {type: integer, minimum: 2, maximum: 2000, description: "number of equally spaced grid values"}
properties:
  train:
    description: train configuration (three axle-mounted discs, wheel-rail adhesion)
    type: object
    additionalProperties: false
    required: [rolling_radius, axle_load, discs, disc_inertia, wheelset_inertia, pad_mass, pad_stiffness,
               pad_damping, torsional_stiffness, torsional_damping, friction_radius, clamp_force, adhesion]
    properties:
      rolling_radius: {$ref: "#/$defs/pos", maximum: 1.0, description: "wheel rolling radius R0 [m]"}
      axle_load: {$ref: "#/$defs/pos", maximum: 40000, description: "axle load as mass [kg]; W = axle_load * g"}
      discs: {type: integer, minimum: 1, maximum: 4, description: "axle-mounted discs (2 pad faces each)"}
      disc_inertia: {$ref: "#/$defs/pos", description: "moment of inertia of one disc Jd [kg m2]"}
      wheelset_inertia: {$ref: "#/$defs/pos", description: "wheelset moment of inertia Jw [kg m2]"}
      pad_mass: {$ref: "#/$defs/pos", description: "pad-calliper equivalent mass m [kg]"}
      pad_stiffness: {$ref: "#/$defs/pos", description: "pad tangential stiffness k1 [N/m]"}
      pad_damping: {$ref: "#/$defs/nonneg", description: "pad tangential damping c1 [N s/m]"}
      torsional_stiffness: {$ref: "#/$defs/pos", description: "disc-wheelset torsional stiffness k2 [N m/rad]"}
      torsional_damping: {$ref: "#/$defs/nonneg", description: "disc-wheelset torsional damping c2 [N m s/rad]"}
      friction_radius: {$ref: "#/$defs/pos", maximum: 1.0, description: "friction radius r [m]"}
      clamp_force: {$ref: "#/$defs/pos", description: "clamp force per pad face Fb [N]"}
      adhesion:
        type: object
        additionalProperties: false
        description: "wheel-rail adhesion law mu_a(s) of the slip ratio s, paper A eq. (13)"
        required: [mu_m, s_m, k_mu, branch]
        properties:
          mu_m: {type: number, exclusiveMinimum: 0, maximum: 1, description: "peak adhesion coefficient"}
          s_m: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "critical slip ratio"}
          k_mu: {type: number, maximum: 0, minimum: -1, description: "slope of the sliding regime (<= 0)"}
          branch: {enum: [adhesion, sliding], description: "root of T_g(s0) = braking torque used as mean slip"}
  rig:
    description: rig configuration (no wheel-rail contact); geometry and force come from the rig files
    type: object
    additionalProperties: false
    required: [pad_mass, pad_stiffness, pad_damping, disc_inertia, flywheel_inertia, shaft_stiffness, shaft_damping]
    properties:
      pad_mass: {$ref: "#/$defs/pos", description: "[kg]"}
      pad_stiffness: {$ref: "#/$defs/pos", description: "[N/m]"}
      pad_damping: {$ref: "#/$defs/nonneg", description: "[N s/m]"}
      disc_inertia: {$ref: "#/$defs/pos", description: "[kg m2]"}
      flywheel_inertia: {$ref: "#/$defs/pos", description: "[kg m2] inertia behind the shaft"}
      shaft_stiffness: {$ref: "#/$defs/pos", description: "[N m/rad]"}
      shaft_damping: {$ref: "#/$defs/nonneg", description: "[N m s/rad]"}
  numerics:
    description: Dormand-Prince 5(4) integrator settings
    type: object
    additionalProperties: false
    required: [rtol, atol, max_step, output_step]
    properties:
      rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "relative tolerance [1]"}
      atol: {type: number, exclusiveMinimum: 0, maximum: 0.01,
             description: "absolute tolerance [m/s, rad/s]; x 1e-3 s for the displacement z and twist q [m, rad]"}
      max_step: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "[s]"}
      output_step: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "[s]"}
      regularisation_velocity:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.01
        description: >-
          [m/s] v_e of sgn(v_r) -> tanh(v_r / v_e) in an identified friction law with a sign function
          (coulomb_viscous, coulomb_viscous_asym, armstrong); eq. (1) has its own tanh(beta v) and
          ignores it (docs/brake-model.md "Laws with a sign function")
  constant:
    description: "constant-speed runs of the train configuration (Figs 12-15); perturbation also starts the stop and bifurcation runs"
    type: object
    additionalProperties: false
    required: [high_speed, low_speed, duration, discard, perturbation, stick_tolerance]
    properties:
      high_speed: {type: number, exclusiveMinimum: 0, maximum: 400, description: "[km/h] Figs 12-13"}
      low_speed: {type: number, exclusiveMinimum: 0, maximum: 400, description: "[km/h] Figs 14-15"}
      duration: {type: number, exclusiveMinimum: 0, maximum: 60, description: "[s]"}
      discard: {type: number, minimum: 0, description: "[s] transient before the analysis window"}
      perturbation: {type: number, minimum: 0, maximum: 1, description: "[m/s] initial pad velocity offset"}
      stick_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: "fraction of v_r0"}
  stop:
    description: "deceleration (stop) run of the rig configuration from the stop condition's nominal speed (Fig. 11)"
    type: object
    additionalProperties: false
    required: [end_speed, max_duration, output_step]
    properties:
      end_speed: {type: number, exclusiveMinimum: 0, description: "[km/h]"}
      max_duration: {type: number, exclusiveMinimum: 0, maximum: 600, description: "[s]"}
      output_step: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "[s]"}
  sweep:
    description: "ambient-temperature sweep: identified friction parameters interpolated between the identified temperatures"
    type: object
    additionalProperties: false
    required: [start, stop, step, extrapolation, space]
    properties:
      start: {type: number, minimum: -80, maximum: 80, description: "[degC]"}
      stop: {type: number, minimum: -80, maximum: 80, description: "[degC]"}
      step: {type: number, exclusiveMinimum: 0, description: "[degC]"}
      extrapolation: {enum: [linear, constant],
                      description: "beyond the identified temperatures (flagged): continue the end segment (linear) or hold the end value (constant)"}
      space:
        description: >-
          interpolation space per parameter of the identified law: linear (the value) or log (its
          logarithm, keeps it positive). Keys are the parameter names of the registry laws
          (src/brakefiv/laws.py); a parameter not named takes the default of its kind (levels,
          viscous coefficients and shape exponents linear, inverse speeds and speeds log); names of
          another law's parameters are ignored
        type: object
        additionalProperties: false
        properties:
          mu_s: {enum: [linear, log], description: "eq. (1): static level"}
          mu_k: {enum: [linear, log], description: "eq. (1): kinetic level"}
          alpha: {enum: [linear, log], description: "eq. (1): decay rate [s/m]"}
          beta: {enum: [linear, log], description: "eq. (1): tanh steepness [s/m]"}
          c_v: {enum: [linear, log], description: "eq. (1) + viscous: viscous coefficient [s/m]"}
          F_c: {enum: [linear, log], description: "Coulomb level"}
          F_v: {enum: [linear, log], description: "viscous coefficient [s/m]"}
          F_c_pos: {enum: [linear, log], description: "Coulomb level for v > 0"}
          F_v_pos: {enum: [linear, log], description: "viscous coefficient for v > 0 [s/m]"}
          F_c_neg: {enum: [linear, log], description: "Coulomb level magnitude for v < 0"}
          F_v_neg: {enum: [linear, log], description: "viscous coefficient for v < 0 [s/m]"}
          F_s: {enum: [linear, log], description: "Armstrong: static level"}
          v_s: {enum: [linear, log], description: "Armstrong: Stribeck velocity [m/s]"}
          delta: {enum: [linear, log], description: "Armstrong: shape exponent"}
  stability:
    description: "linear stability maps of steady sliding (train configuration): speed x temperature, friction slope x pad damping"
    type: object
    additionalProperties: false
    required: [speeds, slopes, dampings, map_speed]
    properties:
      speeds: {$ref: "#/$defs/grid", description: "train speed grid of the speed x temperature map [km/h]"}
      slopes: {$ref: "#/$defs/grid", description: "friction slope d mu/d v_r grid of the slope x damping map [s/m]"}
      dampings: {$ref: "#/$defs/grid", description: "pad damping c1 grid of the slope x damping map [N s/m]"}
      map_speed: {type: number, exclusiveMinimum: 0, description: "train speed of the slope x damping map (adhesion damping at the warmest identified temperature) [km/h]"}
  bifurcation:
    description: "nonlinear constant-speed runs of the train configuration over speed, from a small and a large start, per identified temperature"
    type: object
    additionalProperties: false
    required: [speeds, duration, discard, large_perturbation]
    properties:
      speeds: {$ref: "#/$defs/grid", description: "train speed grid [km/h]"}
      duration: {type: number, exclusiveMinimum: 0, maximum: 60, description: "length of each run [s]"}
      discard: {type: number, minimum: 0, description: "transient dropped before the pad-velocity measures [s]"}
      large_perturbation: {type: number, minimum: 0, maximum: 2, description: "second start, x v_r0 [1]"}
  claims:
    description: "thresholds of the paper A claims table (tables/paperA_claims.csv)"
    type: object
    additionalProperties: false
    required: [low_speed_threshold, jump_ratio, rmse_threshold, zero_margin, rms_floor]
    properties:
      low_speed_threshold: {type: number, exclusiveMinimum: 0, description: "[km/h]"}
      jump_ratio: {type: number, exclusiveMinimum: 1,
                   description: "\"sudden increase\": low-speed RMS / high-speed RMS must exceed this [1]"}
      rmse_threshold: {type: number, exclusiveMinimum: 0, description: "[%]"}
      rms_floor:
        description: "below these RMS values a run has no sustained vibration (claims and figures say so, never a trend)"
        type: object
        additionalProperties: false
        required: [pad, angular]
        properties:
          pad: {type: number, exclusiveMinimum: 0, description: "pad tangential acceleration floor [m s-2]"}
          angular: {type: number, exclusiveMinimum: 0, description: "disc and wheelset torsional acceleration floor [rad s-2]"}
      zero_margin: {type: number, exclusiveMinimum: 0, maximum: 1,
                    description: "Fig. 11: the model's RMSE must be below this fraction of the zero predictor's [1]"}
  plausible:
    description: "paper A sec. 4.2 over the plausible parameter space of the train configuration (docs/plausible-space.md)"
    type: object
    additionalProperties: false
    required: [seed, samples, beta_splits, velocity_readings, branches, ranges, run, confidence, drivers, verdict]
    properties:
      seed: {type: integer, minimum: 0, description: "seed of the scrambled Sobol sequence"}
      samples: {type: integer, minimum: 2, maximum: 1048576, description: "parameter sets per reading"}
      beta_splits:
        description: "Table 1 beta readings (the reading column of resources/paperA_table1.csv)"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[A-Za-z0-9_.]+$", description: "a reading name of resources/paperA_table1.csv (primary = the adopted split)"}
      velocity_readings:
        description: "velocity the friction law of Table 1 is a function of, by name"
        type: object
        minProperties: 1
        additionalProperties:
          description: "one velocity reading: which velocity and in which unit"
          type: object
          additionalProperties: false
          required: [variable, unit]
          properties:
            variable: {enum: [sliding, vehicle], description: "disc-pad sliding speed v_r or vehicle speed V = v_r R0 / r"}
            unit: {enum: [m/s, km/h], description: "unit of that velocity"}
      branches:
        description: "adhesion branch of the mean slip s0"
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [adhesion, sliding]}
      ranges:
        description: "plausible range of each sampled parameter (units of simulate.train)"
        type: object
        additionalProperties: false
        required: [pad_mass, pad_stiffness, pad_damping, torsional_stiffness, torsional_damping, disc_inertia,
                   wheelset_inertia, axle_load, rolling_radius, friction_radius, clamp_force, mu_m, s_m, k_mu]
        properties:
          pad_mass: {$ref: "#/$defs/range", description: "m [kg]"}
          pad_stiffness: {$ref: "#/$defs/range", description: "k1 [N/m]"}
          pad_damping: {$ref: "#/$defs/range", description: "c1 [N s/m]"}
          torsional_stiffness: {$ref: "#/$defs/range", description: "k2 [N m/rad]"}
          torsional_damping: {$ref: "#/$defs/range", description: "c2 [N m s/rad]"}
          disc_inertia: {$ref: "#/$defs/range", description: "J_d per disc [kg m2]"}
          wheelset_inertia: {$ref: "#/$defs/range", description: "J_w [kg m2]"}
          axle_load: {$ref: "#/$defs/range", description: "W/g [kg]"}
          rolling_radius: {$ref: "#/$defs/range", description: "R0 [m]"}
          friction_radius: {$ref: "#/$defs/range", description: "r [m]"}
          clamp_force: {$ref: "#/$defs/range", description: "F_b per face [N]"}
          mu_m: {$ref: "#/$defs/range", description: "peak adhesion [1]"}
          s_m: {$ref: "#/$defs/range", description: "critical slip [1]"}
          k_mu: {$ref: "#/$defs/range", description: "sliding-regime slope [1]"}
      run:
        description: "nonlinear runs of every set from a perturbed and a stuck start (batched, early stop)"
        type: object
        additionalProperties: false
        required: [duration, discard, start, skid_fraction, window, converge_windows, converge_tolerance, sustain_ratio, grow, decay, max_step, stability_margin]
        properties:
          duration: {type: number, exclusiveMinimum: 0, maximum: 60, description: "longest run [s]"}
          discard: {type: number, minimum: 0, description: "a run that reaches duration is judged over t >= discard [s]"}
          start: {type: number, minimum: 0, maximum: 2, description: "pad velocity offset of the stuck start, x v_r0 [1]"}
          skid_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, description: "a run whose mean wheelset speed falls below this share of the steady speed (or rises above 2 - it) is a wheel skid or spin (excluded) [1]"}
          window: {type: number, exclusiveMinimum: 0, description: "envelope window of the early stop [s]"}
          converge_windows: {type: integer, minimum: 1, description: "a converged envelope spans 2 x this many windows [1]"}
          converge_tolerance: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "their pad RMS within max / min <= 1 + this [1]"}
          sustain_ratio: {type: number, exclusiveMinimum: 0, maximum: 1, description: "sustained: late-half RMS >= this x early-half RMS [1]"}
          grow: {type: number, minimum: 1, description: "a small start converges only after growing by this factor over its first window [1]"}
          decay: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "a small start of a linearly stable set has decayed at this share of its first window [1]"}
          max_step: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "largest integrator step [s]"}
          stability_margin: {type: number, exclusiveMinimum: 0, maximum: 3, description: "largest step x largest |eigenvalue| of the linearisation [1] (DOPRI5 is stable to ~3.3 on the imaginary axis)"}
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "level of the Wilson interval of each fraction"}
      drivers: {type: integer, minimum: 0, maximum: 14, description: "parameters listed per claim (largest |Spearman rho|)"}
      verdict:
        description: "verdict thresholds on the pooled fraction's interval"
        type: object
        additionalProperties: false
        required: [supported, not_supported]
        properties:
          supported: {type: number, minimum: 0, maximum: 1, description: "'supported' when the lower bound is at least this"}
          not_supported: {type: number, minimum: 0, maximum: 1, description: "'not supported by the paper's own model' when the upper bound is at most this"}
