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
  temperature_tolerance:
    description: >-
      files campaigns: measured ambient temperatures [degC] closer than this [K] to their
      neighbour form one condition, labelled by the group median rounded to the decade of the
      tolerance (1 K -> whole degrees: 19.96 / 20.02 / 20.04 give T20); a climate chamber holds
      its set point to about +-1 K
    type: number
    minimum: 0
    maximum: 20
    default: 1.0
  plausibility:
    description: >-
      tolerances of the physical plausibility checks of files campaigns (rig_index job,
      src/brakefiv/preprocess/plausibility.py; catalogue and reasons in docs/rig-data-format.md).
      A campaign lets a check through with campaigns.<name>.accept
    type: object
    additionalProperties: false
    default: {}
    properties:
      ambient_temperature:
        description: "plausible chamber temperatures [degC]: brake climate chambers run at about -60 to +80 degC"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min: {type: number, default: -60, description: "lowest plausible ambient temperature [degC]"}
          max: {type: number, default: 80, description: "highest plausible ambient temperature [degC]"}
      friction_radius:
        description: "plausible friction radii [m] of brake discs (road and rail: 0.02-1 m)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min: {type: number, exclusiveMinimum: 0, default: 0.02, description: "smallest friction radius [m]"}
          max: {type: number, exclusiveMinimum: 0, default: 1.0, description: "largest friction radius [m]"}
      wheel_radius:
        description: "plausible wheel radii [m] (scooter to locomotive wheels: 0.1-1.5 m)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min: {type: number, exclusiveMinimum: 0, default: 0.1, description: "smallest wheel radius [m]"}
          max: {type: number, exclusiveMinimum: 0, default: 1.5, description: "largest wheel radius [m]"}
          largest:
            type: number
            exclusiveMinimum: 0
            default: 0.65
            description: >-
              largest wheel radius in service [m] (locomotive wheels: 1.25 m diameter); above it, a
              wheel_radius whose half is a plausible radius is named as the diameter (radius_diameter)
      sample_rate:
        description: "plausible acquisition rates [Hz] of vibration data, and samples an RMS window must hold"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min: {type: number, exclusiveMinimum: 0, default: 500, description: "lowest rate [Hz]: pad modes of 0.1-5 kHz need at least this"}
          max: {type: number, exclusiveMinimum: 0, default: 1.0e+6, description: "highest rate [Hz] of acquisition systems"}
          min_window_samples:
            type: integer
            minimum: 1
            default: 32
            description: "an RMS window (preprocess.rms.window) must hold at least this many samples for a meaningful RMS"
      normal_force:
        description: "clamp force against nominal_normal_force"
        type: object
        additionalProperties: false
        default: {}
        properties:
          tolerance:
            type: number
            exclusiveMinimum: 0
            default: 0.25
            description: "relative: the median clamp force from the brake onset on lies within +-25 % of nominal (the rig controls it)"
      speed:
        description: "speed against nominal_speed"
        type: object
        additionalProperties: false
        default: {}
        properties:
          tolerance:
            type: number
            exclusiveMinimum: 0
            default: 0.1
            description: "relative: a stop starts, and a drag runs, within +-10 % of nominal_speed (the rig's drive controls it)"
          rest_fraction:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.1
            description: "a stop ends below this x nominal_speed (at rest; records stop at a small end speed)"
      mu:
        description: "friction coefficient T/(pads R F) over the analysed samples"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min: {type: number, default: 0.0, description: "mu must exceed this (friction opposes sliding)"}
          max: {type: number, default: 2.0, description: "mu must stay below this (dry brake pairs: 0.1-1)"}
          outlier_fraction:
            type: number
            minimum: 0
            maximum: 1
            default: 0.01
            description: "fraction of analysed samples allowed outside (min, max) (noise spikes)"
          typical_max:
            type: number
            exclusiveMinimum: 0
            default: 0.65
            description: >-
              highest kinetic friction of brake materials (SAE J866 class H, above 0.55): an odd pad
              count with a median mu above it, that an even count brings below it, is named (pads_count)
      saturation:
        description: "clipping of a vibration channel (flat tops at its extreme; channel_saturated)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min_fraction:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.001
            description: "fraction of the samples at one extreme (0.1 %: one sample in a thousand at the rail)"
          pileup:
            type: number
            exclusiveMinimum: 1
            default: 5.0
            description: >-
              the extreme holds this many times the samples of the next quantisation level inside
              (a pure tone holds at most ~2.4 x: its samples crowd towards its peaks; a clipped one far more)
          min_samples: {type: integer, minimum: 2, default: 10, description: "at least this many samples at the extreme"}
      dropout:
        description: "a vibration channel holding one value (channel_dropout)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min_samples:
            type: integer
            minimum: 2
            default: 32
            description: "a held stretch: this many consecutive equal samples (noise of one step holds 32 with p < 1e-12)"
          max_fraction:
            type: number
            minimum: 0
            maximum: 1
            default: 0.01
            description: "fraction of the analysed samples that held stretches may cover"
      resolution:
        description: "distinct values of a vibration channel (channel_stuck; a stuck converter bit is always named)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          min_levels: {type: integer, minimum: 2, default: 8, description: "fewer distinct values (3 bits) record the converter, not the vibration"}
      duplicate:
        description: "near-duplicate runs of one condition (near_duplicate)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          correlation:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.5
            description: >-
              normalised cross-correlation of the acc_tangential innovations above which the pair is
              examined (independent white noise of N samples: about sqrt(2 ln N / N) < 0.02)
      mixed_units:
        description: "a run whose accelerations are 1/g (or g) x those of the other runs of its condition (acc_units_mixed)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          microphone:
            type: number
            exclusiveMinimum: 1
            default: 2.0
            description: "the run's microphone floor must lie within this factor of the others' (the rig was not just quieter)"
      constant_rtol:
        type: number
        minimum: 0
        default: 1.0e-6
        description: "a channel is dead if its peak-to-peak is at most this x its largest |value| (float32 resolves ~6e-8)"
      unit_tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.15
        description: "relative: a value this close to a unit factor (1/3.6, 1/1000, 1000) x nominal is named as a unit error"
