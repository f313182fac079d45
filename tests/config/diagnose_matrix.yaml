# Hidden-effect test matrix of the diagnosis (tests/test_diagnose_hidden.py, docs/diagnosis.md).
# Every case becomes one small synthetic campaign of ONE generated config, built with ONE
# snakemake call up to the diagnose outputs. Magnitudes are drawn uniformly from the ranges
# below (the diagnosis' documented detectable range, inside the rig catalogue's own range)
# with a master seed (env BRAKEFIV_DIAGNOSE_SEED, default below); campaign seeds likewise.
master_seed: 20261213
programme:                    # small test programme of every campaign
  sample_rate: 5000
  # stops at two clamp forces, i.e. two deceleration rates (x ~2.8): a lag of friction shifts
  # the mu-v curve by tau x deceleration, which only a second rate separates from the Stribeck
  # shape; 20 s drags at two speeds: fade drifts mu by some 5-10 % at constant speed
  stops: {runs: 12, speed: 70, normal_force: [500, 1500]}
  drags: {runs: 3, speeds: [10, 40], duration: 20.0, normal_force: 500}
ranges:
  viscous_friction: {c_v: [0.02, 0.035]}
  thermal_fade: {gamma: [0.006, 0.01]}
  friction_memory: {tau: [0.5, 1.0]}
  pad_stiffness_temperature: {coefficient: [0.006, 0.015]}
  disc_runout: {order: [2, 5], amplitude: [0.05, 0.15]}
  sensor_hum: {frequency: [45.0, 120.0], amplitude: [0.5, 2.0]}
record_disc_temperature: [thermal, thermalrunout]   # these cases record the channel; thermalnc does not
# Cases: [name, [hidden effects], number of ambient temperatures (first n of tests/config/test.yaml)].
# One temperature is enough for every cause but pad_stiffness_temperature (a between-temperature
# cause), so the first null case and the stiffness case get two; this keeps the build to 15
# temperature blocks of 18 runs (12 stops, 2 x 3 drags); three null seeds.
cases:
  - [none, [], 2]
  - [none2, [], 1]
  - [none3, [], 1]
  - [viscous, [viscous_friction], 1]
  - [thermal, [thermal_fade], 1]
  - [thermalnc, [thermal_fade], 1]
  - [memory, [friction_memory], 1]
  - [stiffness, [pad_stiffness_temperature], 2]
  - [runout, [disc_runout], 1]
  - [hum, [sensor_hum], 1]
  - [viscoushum, [viscous_friction, sensor_hum], 1]
  - [thermalrunout, [thermal_fade, disc_runout], 1]
  - [runouthum, [disc_runout, sensor_hum], 1]
