$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  One campaign, the unit of input data: either a directory of brakefiv-rig/1 files
  (source: files) or the virtual rig (source: synthetic). Every key of the virtual rig is
  explained, with its justification, in docs/virtual-rig.md; defaults below are those of
  config/config.yaml (campaign `paper`).
type: object
required: [source]
properties:
  source: {enum: [files, synthetic], description: "where the runs come from"}
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  mu_level: {type: number, exclusiveMinimum: 0, maximum: 2}
  mu_viscous: {type: number, minimum: -1, maximum: 1}
  nonnegative: {type: number, minimum: 0}
  track:
    type: object
    additionalProperties: false
    properties:
      rms: {type: number, minimum: 0, description: "rms of the track (m for roughness, 1 for friction)"}
      min_wavelength: {type: number, exclusiveMinimum: 0, description: "shortest wavelength on the track [m]"}
      max_wavelength: {type: number, exclusiveMinimum: 0, description: "longest wavelength on the track [m]"}
      exponent: {type: number, minimum: -4, maximum: 2, description: "PSD ~ k^exponent (k wavenumber)"}
    required: [rms, min_wavelength, max_wavelength, exponent]
if:
  properties: {source: {const: files}}
then:
  additionalProperties: false
  required: [source, path]
  properties:
    source: {const: files}
    path: {type: string, minLength: 1, description: "directory read recursively for *.nc (brakefiv-rig/1)"}
    accept:
      type: object
      description: >-
        plausibility checks this campaign lets through, {check code: reason} (codes in
        docs/rig-data-format.md); each failure is kept as a warning in results/<campaign>/rig/index.json
      propertyNames:
        enum: [temperature_units, ambient_temperature, radius_units, radius_range, time_units,
               sample_rate, channel_dead, normal_force_units, normal_force_nominal, speed_units,
               test_mode, stop_speed, drag_speed, torque_sign, mu_range, radius_diameter, pads_count,
               channel_saturated, channel_dropout, channel_stuck, acc_units, sound_units,
               duplicate_content, near_duplicate, acc_units_mixed, torque_sign_mixed]
      additionalProperties: {type: string, minLength: 1, description: "why the data are right anyway"}
else:
  additionalProperties: false
  required: [source, seed, temperatures, stops, drags]
  properties:
    source: {const: synthetic}
    seed: {type: integer, minimum: 0, description: "campaign seed of brakefiv.seeds.rng"}
    sample_rate:
      type: number
      exclusiveMinimum: 0
      maximum: 200000
      default: 20000
      description: "data acquisition rate [Hz] (paper A: 20 kHz); rig.integration_rate must be a multiple"
    record_disc_temperature:
      type: boolean
      default: false
      description: "write the optional disc_temperature channel"
    effects:
      type: array
      default: []
      description: "switchable effects [{name: ..., <params>}] (docs/virtual-rig.md); empty = none"
      items:
        type: object
        description: "one effect: its name and its parameters"
        required: [name]
        properties:
          name:
            enum: [viscous_friction, thermal_fade, friction_memory, pad_stiffness_temperature,
                   disc_runout, sensor_hum]
            description: "effect from the catalogue of src/brakefiv/rig/effects.py (each name at most once)"
        additionalProperties:
          type: number
          description: "effect parameter, e.g. c_v [s/m]; names, units, defaults and ranges per effect in
            docs/virtual-rig.md (effects catalogue); unknown names or out-of-range values raise ConfigError"
    temperatures:
      type: array
      minItems: 1
      description: "test temperatures, one entry per ambient temperature with its ground-truth friction law"
      items:
        type: object
        description: "one test temperature"
        additionalProperties: false
        required: [ambient, friction]
        properties:
          ambient: {type: number, minimum: -60, maximum: 60, description: "ambient temperature [degC]"}
          friction:
            type: object
            description: >-
              ground-truth friction law with its values, a friction coefficient mu [1] of the sliding
              speed v [m/s]: {law: <name>, <parameter>: <value>, ...} with a law of the registry
              (src/brakefiv/laws.py, docs/virtual-rig.md "Friction laws"); each law takes exactly its
              own parameters. Without `law`: paper A's eq. (1) (stribeck), {mu_s, mu_k, alpha, beta}.
              Laws with a sign function (coulomb_viscous, coulomb_viscous_asym, armstrong) are
              integrated with sgn(v) -> tanh(v / rig.regularisation_velocity).
            additionalProperties: false
            properties:
              law:
                enum: [stribeck, stribeck_viscous, coulomb_viscous, coulomb_viscous_asym, armstrong]
                description: "registry name of the law (absent: stribeck)"
              mu_s: {$ref: "#/$defs/mu_level", description: "stribeck(_viscous): static friction coefficient [1]"}
              mu_k: {$ref: "#/$defs/mu_level", description: "stribeck(_viscous): kinetic friction coefficient [1]"}
              alpha: {type: number, minimum: 0, maximum: 100, description: "stribeck(_viscous): decay factor [s/m]"}
              beta: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "stribeck(_viscous): smoothing factor [s/m]"}
              c_v: {$ref: "#/$defs/mu_viscous", description: "stribeck_viscous: viscous coefficient [s/m]"}
              F_c: {$ref: "#/$defs/mu_level", description: "coulomb_viscous, armstrong: Coulomb level [1]"}
              F_v: {$ref: "#/$defs/mu_viscous", description: "coulomb_viscous, armstrong: viscous coefficient [s/m]"}
              F_c_pos: {$ref: "#/$defs/mu_level", description: "coulomb_viscous_asym: Coulomb level for v > 0 [1]"}
              F_v_pos: {$ref: "#/$defs/mu_viscous", description: "coulomb_viscous_asym: viscous coefficient for v > 0 [s/m]"}
              F_c_neg: {$ref: "#/$defs/mu_level", description: "coulomb_viscous_asym: Coulomb level magnitude for v < 0 [1]"}
              F_v_neg: {$ref: "#/$defs/mu_viscous", description: "coulomb_viscous_asym: viscous coefficient for v < 0 [s/m]"}
              F_s: {$ref: "#/$defs/mu_level", description: "armstrong: static (breakaway) level [1]"}
              v_s: {type: number, exclusiveMinimum: 0, maximum: 100, description: "armstrong: Stribeck velocity [m/s]"}
              delta: {type: number, exclusiveMinimum: 0, maximum: 10, description: "armstrong: Stribeck shape exponent [1]"}
            allOf:
              - if: {properties: {law: {const: stribeck}}}
                then:
                  required: [mu_s, mu_k, alpha, beta]
                  propertyNames: {enum: [law, mu_s, mu_k, alpha, beta]}
              - if: {required: [law], properties: {law: {const: stribeck_viscous}}}
                then:
                  required: [mu_s, mu_k, alpha, beta, c_v]
                  propertyNames: {enum: [law, mu_s, mu_k, alpha, beta, c_v]}
              - if: {required: [law], properties: {law: {const: coulomb_viscous}}}
                then:
                  required: [F_c, F_v]
                  propertyNames: {enum: [law, F_c, F_v]}
              - if: {required: [law], properties: {law: {const: coulomb_viscous_asym}}}
                then:
                  required: [F_c_pos, F_v_pos, F_c_neg, F_v_neg]
                  propertyNames: {enum: [law, F_c_pos, F_v_pos, F_c_neg, F_v_neg]}
              - if: {required: [law], properties: {law: {const: armstrong}}}
                then:
                  required: [F_c, F_s, v_s, delta, F_v]
                  propertyNames: {enum: [law, F_c, F_s, v_s, delta, F_v]}
    stops:
      type: object
      additionalProperties: false
      description: "stop (deceleration) runs: the flywheel is braked from speed until end_speed"
      required: [runs, speed, normal_force]
      properties:
        runs: {type: integer, minimum: 0, description: "stops per temperature"}
        speed: {type: number, exclusiveMinimum: 0, maximum: 400, description: "initial speed [km/h]"}
        normal_force:
          type: [number, array]
          exclusiveMinimum: 0
          minItems: 1
          items: {type: number, exclusiveMinimum: 0}
          description: >-
            clamp force per pad [N]; a list gives stops at several clamp forces, i.e. deceleration
            rates, that the runs cycle through (run r uses entry (r - 1) mod n)
        end_speed: {type: number, exclusiveMinimum: 0, default: 0.5, description: "record ends below [km/h]"}
        max_duration: {type: number, exclusiveMinimum: 0, default: 60, description: "longest stop [s]"}
    drags:
      type: object
      additionalProperties: false
      description: "drag runs: the drive holds the speed constant while the brake is applied"
      required: [runs, speeds, duration, normal_force]
      properties:
        runs: {type: integer, minimum: 0, description: "drag runs per speed and temperature"}
        speeds:
          type: array
          items: {type: number, exclusiveMinimum: 0, maximum: 400}
          description: "held speeds [km/h]"
        duration: {type: number, exclusiveMinimum: 0, maximum: 600, description: "length of a drag run [s]"}
        normal_force: {type: number, exclusiveMinimum: 0, description: "clamp force per pad [N]"}
    rig:
      type: object
      default: {}
      additionalProperties: false
      description: "mechanics of the virtual bench (docs/virtual-rig.md)"
      properties:
        friction_radius: {type: number, exclusiveMinimum: 0, default: 0.13, description: "[m] paper A"}
        wheel_radius: {type: number, exclusiveMinimum: 0, default: 0.46, description: "[m] speed = omega x this"}
        pads: {type: integer, const: 2, default: 2, description: "two opposed pads"}
        inertia: {type: number, exclusiveMinimum: 0, default: 25.0, description: "disc + flywheel [kg m2]"}
        integration_rate: {type: number, exclusiveMinimum: 0, default: 80000, description: "internal rate [Hz]"}
        regularisation_velocity:
          type: number
          exclusiveMinimum: 0
          maximum: 1
          default: 0.01
          description: >-
            [m/s] v_e of sgn(v_r) -> tanh(v_r / v_e) in friction laws with a sign function (Coulomb +
            viscous, Armstrong; eq. (1) has its own tanh(beta v) and ignores it); must exceed
            dt g N F_c / m_t for the internal step (checked, docs/virtual-rig.md "Friction laws")
        table_size: {type: integer, minimum: 1024, maximum: 4194304, default: 65536,
                     description: "points per revolution of the surface tables"}
        pad_tangential:
          type: object
          default: {}
          additionalProperties: false
          description: "pad tangential mode (pad + holder on its tangential stiffness k_t = m (2 pi f)^2)"
          properties:
            mass: {type: number, exclusiveMinimum: 0, default: 0.5, description: "[kg]"}
            frequency: {type: number, exclusiveMinimum: 0, default: 950, description: "[Hz]"}
            damping_ratio: {type: number, minimum: 0, maximum: 1, default: 0.05,
                            description: "modal damping ratio zeta_t [1]; c_t = 2 zeta_t sqrt(k_t m_t)"}
        pad_normal:
          type: object
          default: {}
          additionalProperties: false
          description: "pad normal mode (contact spring in series with the calliper stiffness)"
          properties:
            mass: {type: number, exclusiveMinimum: 0, default: 0.5, description: "[kg]"}
            frequency: {type: number, exclusiveMinimum: 0, default: 1450, description: "[Hz]"}
            damping_ratio: {type: number, minimum: 0, maximum: 1, default: 0.03,
                            description: "modal damping ratio zeta_n [1] on the total normal stiffness"}
            contact_share: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.85,
                            description: "contact stiffness / total normal stiffness"}
        disc_mode:
          type: object
          default: {}
          additionalProperties: false
          description: "one out-of-plane disc mode, forced by the pads' normal-force imbalance and friction forces"
          properties:
            mass: {type: number, exclusiveMinimum: 0, default: 3.0, description: "modal mass [kg]"}
            frequency: {type: number, exclusiveMinimum: 0, default: 1750, description: "[Hz]"}
            damping_ratio: {type: number, minimum: 0, maximum: 1, default: 0.005,
                            description: "modal damping ratio [1]"}
            friction_coupling: {type: number, minimum: 0, maximum: 1, default: 0.115,
                                description: "half disc thickness / friction radius"}
        roughness:
          $ref: "#/$defs/track"
          description: "surface height track s(theta) of each disc face over one revolution"
          default: {rms: 1.5e-7, min_wavelength: 1.0e-4, max_wavelength: 0.05, exponent: -2.0}
        friction_fluctuation:
          $ref: "#/$defs/track"
          description: "track e(theta) of the relative friction fluctuation of each face over one revolution"
          default: {rms: 0.01, min_wavelength: 5.0e-5, max_wavelength: 0.01, exponent: 0.0}
        thermal:
          type: object
          default: {}
          additionalProperties: false
          description: "lumped rubbing-track temperature, heated by the friction power, cooled to ambient"
          properties:
            heat_capacity: {type: number, exclusiveMinimum: 0, default: 1500.0, description: "[J/K]"}
            cooling: {type: number, minimum: 0, default: 15.0, description: "[W/K]"}
    sensors:
      type: object
      default: {}
      additionalProperties: false
      description: "sensor models: filters, then sampling at sample_rate, then Gaussian white noise"
      properties:
        antialias_cutoff: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.4,
                           description: "anti-alias cutoff / sample_rate"}
        antialias_order: {type: integer, minimum: 1, maximum: 16, default: 8,
                          description: "order of the Butterworth anti-alias filter (accelerometer, microphone)"}
        accelerometer:
          type: object
          default: {}
          additionalProperties: false
          description: "acc_tangential, acc_normal: pad 0 acceleration"
          properties:
            noise: {type: number, minimum: 0, default: 0.01, description: "rms [m s-2]"}
        microphone:
          type: object
          default: {}
          additionalProperties: false
          description: "sound_pressure: radiation x disc modal acceleration"
          properties:
            noise: {type: number, minimum: 0, default: 0.0005, description: "rms [Pa]"}
            radiation: {type: number, minimum: 0, default: 0.0019, description: "[Pa per m s-2]"}
        torque:
          type: object
          default: {}
          additionalProperties: false
          description: "torque sensor R (F_0 + F_1), 2nd-order low-pass"
          properties:
            noise: {type: number, minimum: 0, default: 0.5, description: "rms [N m]"}
            bandwidth: {type: number, exclusiveMinimum: 0, default: 200.0, description: "[Hz]"}
        normal_force:
          type: object
          default: {}
          additionalProperties: false
          description: "force sensor on the pad 0 contact force, 2nd-order low-pass"
          properties:
            noise: {type: number, minimum: 0, default: 1.0, description: "rms [N]"}
            bandwidth: {type: number, exclusiveMinimum: 0, default: 1000.0, description: "[Hz]"}
        speed:
          type: object
          default: {}
          additionalProperties: false
          description: "speed encoder: omega x wheel_radius"
          properties:
            noise: {type: number, minimum: 0, default: 0.01, description: "rms [km/h]"}
        disc_temperature:
          type: object
          default: {}
          additionalProperties: false
          description: "rubbing-track temperature channel (written only with record_disc_temperature)"
          properties:
            noise: {type: number, minimum: 0, default: 0.1, description: "rms [K]"}
    scatter:
      type: object
      default: {}
      additionalProperties: false
      description: "run-to-run variation, calibrated to the paper's fit measures"
      properties:
        friction_run: {type: number, minimum: 0, maximum: 0.5, default: 0.035,
                       description: "relative std of the per-run friction factor"}
        friction_drift: {type: number, minimum: 0, maximum: 0.5, default: 0.025,
                         description: "relative std of the slow friction drift in a run"}
        friction_drift_time: {type: number, exclusiveMinimum: 0, default: 1.0, description: "[s]"}
        normal_force_run: {type: number, minimum: 0, maximum: 0.5, default: 0.01,
                           description: "relative std of the per-run clamp force"}
        roughness_run: {type: number, minimum: 0, maximum: 2, default: 0.1,
                        description: "log-std of the per-run excitation level"}
