$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'paperB' of the config: reproduction of Hassan et al. (2016), campaign
  independent, results under results/paperB/. See docs/greens-function.md.
type: object
additionalProperties: false
properties:
  enabled:
    description: build the paper B targets in rule all
    type: boolean
    default: true
  disc:
    description: disc travelling-wave model (eqs 1-5, Tables 1-4, Figs 2-5)
    type: object
    additionalProperties: false
    required: [diameter, pi_hand, x_obs, sample_rate, duration, plot_duration, peak_rel_height, fmax]
    properties:
      diameter:
        description: disc diameter [m] (paper B text before Table 3)
        type: number
        exclusiveMinimum: 0
      pi_hand:
        description: rounded pi with which the printed Table 3 wavenumbers are reproduced (truncated)
        type: number
        minimum: 3.0
        maximum: 3.2
      x_obs:
        description: position x [m] at which w_d(x, t) is observed for Figs 2-4
        type: number
        minimum: 0
      sample_rate:
        description: sampling rate of the disc signal [Hz]
        type: number
        exclusiveMinimum: 0
      duration:
        description: signal duration [s] (frequency resolution 1/duration)
        type: number
        exclusiveMinimum: 0
      plot_duration:
        description: time span shown in Fig. 2 [s]
        type: number
        exclusiveMinimum: 0
      peak_rel_height:
        description: spectral peaks must exceed this fraction of the largest peak [1]
        type: number
        exclusiveMinimum: 0
        maximum: 1
      fmax:
        description: upper end of the analysed band [Hz]
        type: number
        exclusiveMinimum: 0
  pad:
    description: pad model (eqs 6-20, Tables 5-6, Figs 7 and 9)
    type: object
    additionalProperties: false
    required: [sample_rate, duration, n_flex_modes, x_obs, peak_rel_height, fmax, shear_stiffness,
               shear_damping, variants]
    properties:
      sample_rate:
        description: time step 1/sample_rate of the closed-loop simulation [Hz]
        type: number
        exclusiveMinimum: 0
      duration:
        description: simulated time [s]
        type: number
        exclusiveMinimum: 0
      n_flex_modes:
        description: flexural free-free modes kept in the time simulation (plus 2 rigid-body modes)
        type: integer
        minimum: 1
        maximum: 200
      x_obs:
        description: pad position x [m] whose motion is analysed (Fig. 9)
        type: number
        minimum: 0
      peak_rel_height:
        description: FFT peaks must exceed this fraction of the largest peak in the band [1]
        type: number
        exclusiveMinimum: 0
        maximum: 1
      fmax:
        description: upper end of the analysed band [Hz]
        type: number
        exclusiveMinimum: 0
      shear_stiffness:
        description: Pasternak shear stiffness K_G [N] (eq. 8; not given in Table 6)
        type: number
        minimum: 0
      shear_damping:
        description: shear damping c_ds [N s] (eq. 10; not given in Table 6)
        type: number
        minimum: 0
      variants:
        description: pad parameter sets run side by side (name -> how Table 6 is read)
        type: object
        minProperties: 1
        propertyNames:
          pattern: "^[A-Za-z][A-Za-z0-9_]*$"
        additionalProperties:
          type: object
          additionalProperties: false
          description: one pad parameter set (variant name -> its reading of Table 6)
          properties:
            description:
              type: string
              description: free-text note on the variant's reading of Table 6 (documentation only, not used by the code)
            cross_section:
              description: table6 = printed A and I; rectangle = A = b h, I = b h^3/12
              enum: [table6, rectangle]
            width:
              description: pad width b [m] (rectangle cross-section and per_area foundation)
              type: number
              exclusiveMinimum: 0
            thickness:
              description: pad thickness h [m] (rectangle cross-section)
              type: number
              exclusiveMinimum: 0
            foundation:
              description: per_length = k_p used as printed [N m-2]; per_area = k_p [N m-3] times width
              enum: [per_length, per_area]
            damping:
              description: per_length = c_d used as printed; total = c_d of the whole pad spread over L
              enum: [per_length, total]
  matching:
    description: nearest-peak matching to Table 7 and the null baselines
    type: object
    additionalProperties: false
    required: [band, n_random, n_offsets, seed]
    properties:
      band:
        description: frequency band [Hz] of predicted lines and of the baselines
        type: array
        items: {type: number, minimum: 0}
        minItems: 2
        maxItems: 2
      n_random:
        description: draws of the random-line baseline
        type: integer
        minimum: 10
      n_offsets:
        description: comb offsets averaged in the comb baseline
        type: integer
        minimum: 1
      seed:
        description: seed of the random-line baseline (brakefiv.seeds.rng)
        type: integer
        minimum: 0
  verification:
    description: Green's-function verification table
    type: object
    additionalProperties: false
    required: [n_modal, frequency_fractions, band_frequencies_hz]
    properties:
      n_modal:
        description: flexural modes in the modal-sum reference
        type: integer
        minimum: 10
      frequency_fractions:
        description: check frequencies as fractions of the first flexural frequency (avoid 1, 2.76, ...)
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
      band_frequencies_hz:
        description: further check frequencies [Hz] inside the measured band (small qL for the printed set)
        type: array
        items: {type: number, exclusiveMinimum: 0}
  forensics:
    description: >
      "paper procedure" variants of Tables 4 and 7: the printed frequencies traced to FFT bin
      grids and two-parameter line models, each with a chance baseline (docs/greens-function.md)
    type: object
    additionalProperties: false
    required: [seed, table4, table7]
    properties:
      seed:
        description: seed of the chance baseline (random printed values)
        type: integer
        minimum: 0
      table4:
        description: disc lines fold(scale f_n -/+ order f_rot) on the grid sample_rate / n_fft
        type: object
        additionalProperties: false
        required: [sample_rate, n_fft, decimals, on_grid_bins, scale, order, n_null]
        properties:
          sample_rate:
            description: sampling rate [Hz] of the reconstructed FFT (its Nyquist frequency folds lines)
            type: number
            exclusiveMinimum: 0
          n_fft: &n_fft
            description: FFT length; the bin grid is sample_rate / n_fft [Hz]
            type: integer
            minimum: 2
          decimals: &decimals
            description: decimals of the printed values (a print is a bin centre truncated or rounded to them)
            type: integer
            minimum: 0
          on_grid_bins: &on_grid
            description: largest distance [bins] of a print from a bin centre that counts as on the grid
            type: number
            minimum: 0
            maximum: 0.5
          scale:
            description: search grid [start, stop, step] of the factor on f_n [1]
            type: array
            items: {type: number}
            minItems: 3
            maxItems: 3
          order:
            description: search grid [start, stop, step] of the multiple of f_rot [1]
            type: array
            items: {type: number}
            minItems: 3
            maxItems: 3
          n_null: &n_null
            description: >-
              random draws of the chance baseline (each repeats the whole parameter search; the scorecard
              certifies the baseline by a one-sided 95 % Clopper-Pearson bound, which needs >= 59 draws for a
              5 % limit even with no hit)
            type: integer
            minimum: 1
      table7:
        description: pad predictions as one comb offset + j spacing per speed on a grid sample_rate / n_fft
        type: object
        additionalProperties: false
        required: [sample_rates, n_fft, decimals, on_grid_bins, spacing, offset, fmax, n_null]
        properties:
          sample_rates:
            description: candidate sampling rates [Hz]; each speed takes the grid on which its comb fits best
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 1
          n_fft: *n_fft
          decimals: *decimals
          on_grid_bins: *on_grid
          spacing:
            description: search grid [start, stop, step] of the comb spacing [Hz]
            type: array
            items: {type: number}
            minItems: 3
            maxItems: 3
          offset:
            description: search grid [start, stop, step] of the comb offset [Hz]
            type: array
            items: {type: number}
            minItems: 3
            maxItems: 3
          fmax:
            description: highest comb line [Hz]
            type: number
            exclusiveMinimum: 0
          n_null: *n_null
