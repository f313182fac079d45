$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'identify' of the config: Stribeck friction identification of paper A
  sec. 3.2 (Wang et al. 2026). Every key is explained in docs/identification.md.
type: object
additionalProperties: false
required: [seed, model, seeds, velocity, ga, bounds, uncertainty, identifiability, compare, de, consistency]
properties:
  seed:
    type: integer
    minimum: 0
    description: root seed of every random stream of the stage (keyed by campaign, temperature, seed/run)
  model:
    enum: [stribeck, stribeck_viscous]
    description: friction law of the contract output params.json
  seeds:
    type: integer
    minimum: 1
    description: number of GA runs with independent seeds on the pooled data (seed spread)
  velocity:
    enum: [bin_mean, bin_centre]
    description: abscissa of a mu-v bin; bin_mean = mean sliding speed of its samples (mu_v_sliding_speed)
  ga:
    type: object
    additionalProperties: false
    description: the paper's GA; defaults are paper A's values
    properties:
      population: {type: integer, minimum: 2, description: population size N}
      generations: {type: integer, minimum: 0, description: maximum number of generations T}
      elites: {type: integer, minimum: 0, description: best individuals kept unchanged}
      crossover_rate: {type: number, minimum: 0, maximum: 1, description: arithmetic crossover probability Pc}
      mutation_rate: {type: number, minimum: 0, maximum: 1, description: boundary mutation probability Pm per gene}
      stall_generations: {type: integer, minimum: 0, description: "convergence window in generations (0 = off)"}
      stall_rtol: {type: number, minimum: 0, description: relative best-SSR improvement over the window below which the GA stops}
  bounds:
    type: object
    additionalProperties: false
    description: per model, lower bounds L and spans U of eq. (2); the search box is [L, L + U]
    patternProperties:
      "^(stribeck|stribeck_viscous)$":
        type: object
        additionalProperties: false
        description: "search box of this model, in its parameter order: mu_k, mu_s, alpha, beta (+ c_v for stribeck_viscous)"
        required: [lower, span]
        properties:
          lower: {type: array, items: {type: number}, minItems: 4, maxItems: 5,
                  description: "lower bounds L: mu_k [1], mu_s [1], alpha [s/m], beta [s/m] (, c_v [s/m])"}
          span: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 4, maxItems: 5,
                 description: "spans U in the same order and units as lower; upper bounds = L + U"}
  box:
    enum: [paper, data]
    description: "search box of the stage's fits: paper = eq. (2) box of 'bounds'; data = from the data's scale (brakefiv.laws)"
  quality:
    type: object
    additionalProperties: false
    description: quality gates of the refined fit, written to params.json as quality {passed, reasons} (quality.py)
    properties:
      min_r2_pct: {type: number, maximum: 100, description: "smallest acceptable R2 [%]; below it the fit is marked failed"}
      bound_rtol: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "a parameter within this fraction of its box width from a bound is on it (fit failed)"}
      start_rtol: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "a comparison fit whose parameters all moved less than this fraction of the box width from the start failed"}
      max_bias_rmse: {type: number, exclusiveMinimum: 0, description: "largest velocity-binned mean residual in units of the RMSE; above it a term of the law is missing (fit failed)"}
      bias_bins: {type: integer, minimum: 2, description: "velocity bins of equal counts of that check"}
      bias_floor: {type: number, minimum: 0, description: "binned mean residuals below this fraction of max |mu| never fail (noise-free fits)"}
  uncertainty:
    type: object
    additionalProperties: false
    description: parameter uncertainty of the refined fit, profile likelihood and bootstrap over runs (uncertainty.py)
    properties:
      bootstrap: {type: integer, minimum: 0, description: bootstrap resamples of whole runs (0 = off)}
      profile_steps: {type: integer, minimum: 1, description: maximum profile-likelihood steps per side}
  identifiability:
    type: object
    additionalProperties: false
    description: thresholds that flag a parameter as not identifiable from the data (identifiability.py)
    properties:
      min_points: {type: integer, minimum: 1, description: points needed below 1/beta and within the decay}
      max_relative_width: {type: number, exclusiveMinimum: 0, description: largest relative 95 % interval width}
      max_correlation: {type: number, minimum: 0, maximum: 1, description: largest tolerated |correlation|}
  compare:
    type: object
    additionalProperties: false
    description: held-out comparison of the friction models on folds of whole runs (compare.py)
    properties:
      folds: {type: integer, minimum: 2, description: folds of runs for the held-out comparison}
      z: {type: number, minimum: 0, description: standard errors the held-out gain of a richer model must exceed}
      ga:
        type: object
        description: GA settings of the comparison fits (keys as in ga)
        additionalProperties: false
        properties:
          population: {type: integer, minimum: 2, description: population size N of the comparison GA}
          generations: {type: integer, minimum: 0, description: maximum number of generations T of the comparison GA}
          elites: {type: integer, minimum: 0, description: "as ga.elites (unset: 5)"}
          crossover_rate: {type: number, minimum: 0, maximum: 1, description: "as ga.crossover_rate (unset: 0.8)"}
          mutation_rate: {type: number, minimum: 0, maximum: 1, description: "as ga.mutation_rate (unset: 0.05)"}
          stall_generations: {type: integer, minimum: 0, description: "as ga.stall_generations (unset: 200)"}
          stall_rtol: {type: number, minimum: 0, description: "as ga.stall_rtol (unset: 1e-4)"}
  select:
    type: object
    additionalProperties: false
    description: "law selection of identify.box: data (identify/select.py, docs/identification.md); unset keys take the defaults"
    properties:
      folds: {type: integer, minimum: 2, description: "folds of whole stops of the held-out error (default 5)"}
      blocks: {type: integer, minimum: 2, description: "contiguous blocks when there is one run only (default 20)"}
      alpha_adequacy: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, description: "level of the lack-of-fit and runs tests (default 0.01)"}
      alpha_limit: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, description: "level of the likelihood-ratio tests of the nested limits (default 0.05)"}
      agree_deviance: {type: number, exclusiveMinimum: 0, description: "starts within this whitened deviance of the best agree (default 0.1)"}
      min_agree: {type: integer, minimum: 1, description: "starts that must agree for a converged fit (default 2)"}
      bound_rtol: {type: number, minimum: 0, exclusiveMaximum: 0.1, description: "a coordinate within this fraction of its box width of a bound is on it (default 1e-4)"}
      profile_steps: {type: integer, minimum: 1, description: "profile-likelihood steps per side (default 30)"}
      seed: {type: integer, minimum: 0, description: "seed of the extra starts (default 0)"}
      one_se: {enum: [fold, paired], description: "standard error of the one-standard-error rule: fold = of the best law's held-out error over the folds (default), paired = of each law's per-fold excess over the best"}
  de:
    type: object
    additionalProperties: false
    description: scipy.optimize.differential_evolution settings of the comparison
    properties:
      maxiter: {type: integer, minimum: 1, description: maximum number of DE generations}
      popsize: {type: integer, minimum: 1, description: "population size multiplier: popsize x number of parameters individuals"}
      tol: {type: number, minimum: 0, description: "relative convergence tolerance: stop when std(SSR) <= tol x |mean SSR| of the population"}
  consistency:
    type: object
    additionalProperties: false
    required: [friction_radius, wheel_radius, top_speed, max_tolerance, rise_fraction, rise_factor, beta_cell]
    description: consistency check of paper A's Table 1 against its text
    properties:
      friction_radius: {type: number, exclusiveMinimum: 0, description: "m, paper A sec. 2.2 (130 mm)"}
      wheel_radius: {type: number, exclusiveMinimum: 0, description: "m, not given in paper A"}
      top_speed: {type: number, exclusiveMinimum: 0, description: "km/h, initial braking speed"}
      max_tolerance: {type: number, minimum: 0, description: tolerated |max eq.(1) - measured maximum|}
      rise_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: fraction of the Stribeck excess that marks the rise}
      rise_factor: {type: number, minimum: 1, description: factor around 30 km/h within which the rise counts as near}
      beta_cell: {type: string, pattern: "^[0-9.]+$", description: "extracted text of Table 1's beta row (both columns run together); every split is a reading"}
