$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'preprocess' of the config: how rig runs become the preprocessed NetCDF files
  (results/<campaign>/preprocessed/...). Every definition is explained in docs/preprocessing.md.
  Durations in s, speeds in km/h, sliding speeds in m/s, frequencies in Hz. Every key has a
  default (filled in at validation; the same values are written out in config/config.yaml).
type: object
additionalProperties: false
properties:
  onset_force_fraction:
    description: brake onset = first sample with normal_force >= this x nominal_normal_force
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.5
  transient:
    description: "duration [s] after the brake onset excluded from every analysed quantity (force build-up)"
    type: number
    minimum: 0
    maximum: 60
    default: 0.5
  min_force_fraction:
    description: samples with normal_force < this x nominal_normal_force are excluded (mu undefined)
    type: number
    minimum: 0
    maximum: 1
    default: 0.2
  min_sliding_speed:
    description: "samples with sliding speed v_r below this [m/s] are excluded (standstill, mu undefined)"
    type: number
    minimum: 0
    default: 0.01
  time_window:
    description: "window [s] of the time grid t on which mu_t, speed_t, ... are window means"
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.05
  min_valid_fraction:
    description: a time-grid window gives mu_t only if at least this fraction of its samples is analysed
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.5
  rms:
    description: windowed RMS of acc_tangential, acc_normal and sound_pressure against speed
    type: object
    additionalProperties: false
    default: {}
    properties:
      window:
        description: "RMS window [s]; the window mean is removed before the RMS"
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.1
      speed_bins:
        description: "speed bins [km/h] of the RMS curves (constant width from min to >= max)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min:
            description: "lower edge of the first speed bin [km/h]"
            type: number
            minimum: 0
            default: 0
          max:
            description: "the last speed bin ends at or above this speed [km/h]"
            type: number
            exclusiveMinimum: 0
            default: 75
          width:
            description: "width of every speed bin [km/h]"
            type: number
            exclusiveMinimum: 0
            default: 2.5
  mu_v:
    description: "bins of the mu-v curve over the sliding speed v_r [m/s]"
    type: object
    additionalProperties: false
    default: {}
    properties:
      min:
        description: "lower edge of the first bin [m/s]"
        type: number
        minimum: 0
        default: 0.04
      max:
        description: "upper edge of the last bin [m/s]; samples above are not binned"
        type: number
        exclusiveMinimum: 0
        default: 6.0
      bins:
        description: number of bins
        type: integer
        minimum: 1
        maximum: 1000
        default: 25
      spacing:
        description: linear (equal widths) or geometric (equal width ratios, fine at low speed)
        enum: [linear, geometric]
        default: geometric
      min_samples:
        description: a bin of one run with fewer analysed samples is NaN
        type: integer
        minimum: 1
        default: 100
  psd:
    description: Welch power spectral densities over the analysed part of each run
    type: object
    additionalProperties: false
    default: {}
    properties:
      segment:
        description: "segment length [s]"
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.1024
      overlap:
        description: segment overlap (fraction)
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.5
      window:
        description: taper
        enum: [hann, hamming, blackman, boxcar]
        default: hann
  stft:
    description: short-time Fourier transform of acc_tangential over the whole record
    type: object
    additionalProperties: false
    default: {}
    properties:
      segment:
        description: "segment length [s]"
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.0512
      hop:
        description: "time between segment starts [s]"
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.05
      window:
        description: taper
        enum: [hann, hamming, blackman, boxcar]
        default: hann
      max_frequency:
        description: "highest frequency kept [Hz]"
        type: number
        exclusiveMinimum: 0
        default: 10000
  figures:
    description: presentation settings of paper A Figs 3-6 (no effect on the data)
    type: object
    additionalProperties: false
    default: {}
    properties:
      stft_max_frequency:
        description: "upper frequency limit [Hz] of the Fig. 4 spectrograms"
        type: number
        exclusiveMinimum: 0
        default: 10000
      stft_db_range:
        description: "colour range [dB] below the maximum over the Fig. 4 panels (one shared colour scale)"
        type: number
        exclusiveMinimum: 0
        default: 60
      fig6_min_runs:
        description: Fig. 6 draws a sliding-speed bin only if at least this many runs have a value there
        type: integer
        minimum: 1
        default: 2
