$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'preprocess' of the config: how rig runs become the preprocessed NetCDF files
  (results/<campaign>/preprocessed/...). Every definition is explained in docs/preprocessing.md.
  Durations in s, speeds in km/h, sliding speeds in m/s, frequencies in Hz.
type: object
additionalProperties: false
required: [onset_force_fraction, transient, min_force_fraction, min_sliding_speed, time_window,
           min_valid_fraction, rms, mu_v, psd, stft, figures]
properties:
  onset_force_fraction:
    description: brake onset = first sample with normal_force >= this x nominal_normal_force
    type: number
    exclusiveMinimum: 0
    maximum: 1
  transient:
    description: duration [s] after the brake onset excluded from every analysed quantity (force build-up)
    type: number
    minimum: 0
    maximum: 60
  min_force_fraction:
    description: samples with normal_force < this x nominal_normal_force are excluded (mu undefined)
    type: number
    minimum: 0
    maximum: 1
  min_sliding_speed:
    description: samples with sliding speed v_r below this [m/s] are excluded (standstill, mu undefined)
    type: number
    minimum: 0
  time_window:
    description: window [s] of the time grid t on which mu_t, speed_t, ... are window means
    type: number
    exclusiveMinimum: 0
    maximum: 10
  min_valid_fraction:
    description: a time-grid window gives mu_t only if at least this fraction of its samples is analysed
    type: number
    exclusiveMinimum: 0
    maximum: 1
  rms:
    type: object
    additionalProperties: false
    required: [window, speed_bins]
    properties:
      window:
        description: RMS window [s]; the window mean is removed before the RMS
        type: number
        exclusiveMinimum: 0
        maximum: 10
      speed_bins:
        description: speed bins [km/h] of the RMS curves (constant width from min to >= max)
        type: object
        additionalProperties: false
        required: [min, max, width]
        properties:
          min: {type: number, minimum: 0}
          max: {type: number, exclusiveMinimum: 0}
          width: {type: number, exclusiveMinimum: 0}
  mu_v:
    description: bins of the mu-v curve over the sliding speed v_r [m/s]
    type: object
    additionalProperties: false
    required: [min, max, bins, spacing, min_samples]
    properties:
      min: {type: number, minimum: 0, description: "lower edge of the first bin [m/s]"}
      max: {type: number, exclusiveMinimum: 0, description: "upper edge of the last bin [m/s]"}
      bins: {type: integer, minimum: 1, maximum: 1000, description: "number of bins"}
      spacing:
        description: linear (equal widths) or geometric (equal width ratios, fine at low speed)
        enum: [linear, geometric]
      min_samples:
        description: a bin of one run with fewer analysed samples is NaN
        type: integer
        minimum: 1
  psd:
    description: Welch power spectral densities over the analysed part of each run
    type: object
    additionalProperties: false
    required: [segment, overlap, window]
    properties:
      segment: {type: number, exclusiveMinimum: 0, maximum: 100, description: "segment length [s]"}
      overlap: {type: number, minimum: 0, exclusiveMaximum: 1, description: "segment overlap (fraction)"}
      window: {type: string, enum: [hann, hamming, blackman, boxcar], description: "taper"}
  stft:
    description: short-time Fourier transform of acc_tangential over the whole record
    type: object
    additionalProperties: false
    required: [segment, hop, window, max_frequency]
    properties:
      segment: {type: number, exclusiveMinimum: 0, maximum: 10, description: "segment length [s]"}
      hop: {type: number, exclusiveMinimum: 0, maximum: 10, description: "time between segments [s]"}
      window: {type: string, enum: [hann, hamming, blackman, boxcar], description: "taper"}
      max_frequency: {type: number, exclusiveMinimum: 0, description: "highest frequency kept [Hz]"}
  figures:
    description: presentation settings of paper A Figs 3-6 (no effect on the data)
    type: object
    additionalProperties: false
    required: [stft_max_frequency, stft_db_range, fig6_min_runs]
    properties:
      stft_max_frequency:
        description: upper frequency limit [Hz] of the Fig. 4 spectrograms
        type: number
        exclusiveMinimum: 0
      stft_db_range:
        description: colour range [dB] below the maximum of each Fig. 4 panel
        type: number
        exclusiveMinimum: 0
      fig6_min_runs:
        description: Fig. 6 draws a sliding-speed bin only if at least this many runs have a value there
        type: integer
        minimum: 1
