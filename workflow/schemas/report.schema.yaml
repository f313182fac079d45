$schema: "https://json-schema.org/draft/2020-12/schema"
description: section 'report' of the config (scorecard and report)
type: object
additionalProperties: false
required: [scorecard_campaign, criteria]
properties:
  scorecard_campaign:
    type: string
    description: the campaign whose outputs the reproduction scorecard compares with paper A
  criteria:
    description: >
      thresholds of the scorecard's verdicts (results/REPRODUCTION.md); every row states its
      criterion, the measured value and the threshold taken from here
    type: object
    additionalProperties: false
    required: [split_speed, rise_window, rise_ratio, cold_warm_ratio, mu_rise_ratio, mu_max_tolerance,
               stft_band_halfwidth, table1_sd_factor, table1_rel_floor, table4_mean_tolerance,
               table7_abs_tolerance, table7_rel_tolerance, chance_fraction, procedure_min_fraction,
               figure_match_fraction, comb_spacing_tolerance, mass_ratio_tolerance, chance_confidence,
               frequency_tolerance, psd_band_tolerance_db]
    properties:
      split_speed:
        description: speed [km/h] below which paper A reports the rise of vibration and friction
        type: number
        exclusiveMinimum: 0
      rise_window:
        description: the rise speed must lie within [split / w, split x w] [1]
        type: number
        minimum: 1
      rise_ratio:
        description: paper A Fig. 3, RMS below the split / RMS above must exceed this [1]
        type: number
        exclusiveMinimum: 0
      cold_warm_ratio:
        description: paper A Figs 3, 5, cold / warm amplitude and scatter must exceed this [1]
        type: number
        exclusiveMinimum: 0
      mu_rise_ratio:
        description: paper A Fig. 6, mean mu below the split / above must exceed this [1]
        type: number
        exclusiveMinimum: 0
      mu_max_tolerance:
        description: paper A Fig. 6, largest |max mu - paper| that agrees [1]
        type: number
        minimum: 0
      stft_band_halfwidth:
        description: paper A Fig. 4, half-width [Hz] of the band around the dominant STFT line
        type: number
        exclusiveMinimum: 0
      table1_sd_factor:
        description: paper A Table 1, tolerance in standard deviations of our estimate [1]
        type: number
        minimum: 0
      table1_rel_floor:
        description: paper A Table 1, smallest tolerance as a fraction of the paper's value [1]
        type: number
        minimum: 0
      table4_mean_tolerance:
        description: paper B Table 4 and Fig. 5, largest |mean error ours - paper| [% points]
        type: number
        minimum: 0
      table7_abs_tolerance:
        description: paper B Table 7, tolerance max(abs, rel x paper) of the average error, abs [% points]
        type: number
        minimum: 0
      table7_rel_tolerance:
        description: paper B Table 7, rel part of that tolerance [1]
        type: number
        minimum: 0
      chance_fraction:
        description: a chance baseline reaches a criterion when at least this share of random sets does [1]
        type: number
        exclusiveMinimum: 0
        maximum: 1
      procedure_min_fraction:
        description: paper B paper-procedure rows, share of printed values a reconstruction must reproduce [1]
        type: number
        exclusiveMinimum: 0
        maximum: 1
      figure_match_fraction:
        description: paper B Fig. 3, share of the paper's peaks within one of its FFT bins of ours [1]
        type: number
        exclusiveMinimum: 0
        maximum: 1
      comb_spacing_tolerance:
        description: paper B Fig. 9, largest |our median peak spacing / paper comb spacing - 1| [1]
        type: number
        minimum: 0
      mass_ratio_tolerance:
        description: paper B Table 6 audit, largest |rho A L / stated mass - 1| [1]
        type: number
        minimum: 0
      chance_confidence:
        description: >-
          confidence of the one-sided Clopper-Pearson upper bound of a chance baseline's hit share; the
          bound, not the observed share, must be below chance_fraction (0 hits of 20 draws: bound 0.139)
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      frequency_tolerance:
        description: >-
          paper A Fig. 11 and the drags, largest |predicted - measured| / measured dominant frequency [%]
        type: number
        exclusiveMinimum: 0
      psd_band_tolerance_db:
        description: >-
          paper A Fig. 11, largest |predicted - measured| PSD band level [dB] (6 dB = a factor 4 in band power)
        type: number
        exclusiveMinimum: 0
