# Hidden-effect test matrix of the diagnosis (tests/test_diagnose_hidden.py, docs/diagnosis.md).
# Every case becomes one small synthetic campaign of ONE generated config, built with ONE
# snakemake call up to the diagnose outputs. Magnitudes are drawn uniformly from the ranges
# below (the diagnosis' documented detectable range, inside the rig catalogue's own range)
# with a master seed (env BRAKEFIV_DIAGNOSE_SEED, default below); campaign seeds likewise.
master_seed: 20261213
master_seeds: [20261213, 11, 12]   # benchmarks/diagnose_matrix.py: the multi-seed matrix of docs/diagnosis.md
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
# The snakemake build of tests/test_diagnose_hidden.py runs ci_cases (11 temperature blocks);
# benchmarks/diagnose_matrix.py runs every case in-process over master_seeds (docs/diagnosis.md).
ci_cases: [none, none2, viscous, thermalnc, memory, stiffness, viscoushum, thermalrunout, runouthum]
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

# Second generator (tests/second_rig.py, no physics shared with the virtual rig): the same
# question on other rigs' data, built in-process (generator -> brakefiv-rig/1 files ->
# preprocess -> diagnose) by tests/test_diagnose_second_rig.py. Master seeds: the test runs
# the first BRAKEFIV_SECOND_RIG_SEEDS of them (default 1 in CI; docs/diagnosis.md: all three).
second_rig:
  master_seeds: [20261215, 31, 32]
  rigs:
    # 10 kHz, two temperatures (15 and -30 degC), two pads, disc temperature recorded
    a:
      sample_rate: 10000
      dt_int: 0.001
      friction_radius: 0.16
      wheel_radius: 0.5
      pads: 2
      inertia: 30.0
      actuator_tau: 0.08
      preload: 5.0
      lead: 0.3
      modes: [[730.0, 0.03], [2650.0, 0.025]]
      heat_capacity: 2500.0
      cooling: 8.0
      scatter: 0.03
      wander: 0.004
      record_disc_temperature: true
      temperatures:
        - {ambient: 15.0, mu_0: 0.72, mu_d: 0.36, v_s: 0.9, v_e: 0.01}
        - {ambient: -30.0, mu_0: 0.66, mu_d: 0.41, v_s: 1.4, v_e: 0.02}
      programme:
        stops: {runs: 8, speed: 60, normal_force: [900, 2600]}
        drags: {runs: 3, speeds: [12, 45], duration: 15.0, normal_force: 900}
    # 4 kHz, one temperature, one pad, other radii, speeds and forces, no disc-temperature channel
    b:
      sample_rate: 4000
      dt_int: 0.001
      friction_radius: 0.2
      wheel_radius: 0.42
      pads: 1
      inertia: 22.0
      actuator_tau: 0.05
      preload: 8.0
      lead: 0.25
      modes: [[610.0, 0.04], [1480.0, 0.03]]
      heat_capacity: 1800.0
      cooling: 5.0
      scatter: 0.025
      wander: 0.005
      record_disc_temperature: false
      temperatures:
        - {ambient: 15.0, mu_0: 0.58, mu_d: 0.33, v_s: 0.6, v_e: 0.015}
      programme:
        stops: {runs: 8, speed: 44, normal_force: [1200, 3400]}
        drags: {runs: 3, speeds: [18, 40], duration: 12.0, normal_force: 1200}
    # rig a as the issue-29 campaigns: drags at 12 and 40 km/h (the 12 km/h ones on the falling
    # branch of the rig's law) and, in the drags, the pad's tangential mode as a degree of freedom
    # of its own: at 15 degC N |d mu / d v| at 12 km/h exceeds its damping and those drags
    # stick-slip (their mean mu 7 % above the steady curve); at -30 degC they do not
    c:
      sample_rate: 10000
      dt_int: 0.001
      friction_radius: 0.16
      wheel_radius: 0.5
      pads: 2
      inertia: 30.0
      actuator_tau: 0.08
      preload: 5.0
      lead: 0.3
      modes: [[730.0, 0.03], [2650.0, 0.025]]
      heat_capacity: 2500.0
      cooling: 8.0
      scatter: 0.03
      wander: 0.004
      record_disc_temperature: true
      stick_slip: {mass: 0.5, modes: [drag]}
      temperatures:
        - {ambient: 15.0, mu_0: 0.72, mu_d: 0.36, v_s: 0.9, v_e: 0.01}
        - {ambient: -30.0, mu_0: 0.66, mu_d: 0.41, v_s: 1.4, v_e: 0.02}
      programme:
        stops: {runs: 8, speed: 60, normal_force: [900, 2600]}
        drags: {runs: 3, speeds: [12, 40], duration: 15.0, normal_force: 900}
    # rig c with the stops stick-slipping too, wherever N |d mu / d v| exceeds the pad's damping
    # (below ~16 km/h at 900 N, ~28 km/h at 2600 N, 15 degC): a friction effect outside the
    # vocabulary that depends on the clamp force (benchmark only)
    d:
      sample_rate: 10000
      dt_int: 0.001
      friction_radius: 0.16
      wheel_radius: 0.5
      pads: 2
      inertia: 30.0
      actuator_tau: 0.08
      preload: 5.0
      lead: 0.3
      modes: [[730.0, 0.03], [2650.0, 0.025]]
      heat_capacity: 2500.0
      cooling: 8.0
      scatter: 0.03
      wander: 0.004
      record_disc_temperature: true
      stick_slip: {mass: 0.5}
      temperatures:
        - {ambient: 15.0, mu_0: 0.72, mu_d: 0.36, v_s: 0.9, v_e: 0.01}
        - {ambient: -30.0, mu_0: 0.66, mu_d: 0.41, v_s: 1.4, v_e: 0.02}
      programme:
        stops: {runs: 8, speed: 60, normal_force: [900, 2600]}
        drags: {runs: 3, speeds: [12, 40], duration: 15.0, normal_force: 900}
  ranges:
    viscous_friction: {c_v: [0.02, 0.04]}
    thermal_fade: {gamma: [0.004, 0.008]}
    friction_memory: {tau: [0.3, 0.8]}
    pad_stiffness_temperature: {coefficient: [0.006, 0.012]}
    disc_runout: {order: [2, 5], amplitude: [0.05, 0.12]}
  # the cases tests/test_diagnose_second_rig.py builds (one seed); benchmarks/diagnose_matrix.py
  # builds every case below over the three master seeds (docs/diagnosis.md)
  ci_cases: [none_a, viscous_b, memory_a, memory1_b, none_c, viscous_c, fadestrong_c, fadestrongnc_c, viscousstiff_c]
  # [name, rig, [hidden effects], overrides of the rig(, fixed effect parameters)]
  cases:
    - [none_a, a, [], {}]
    - [none_b, b, [], {}]
    - [viscous_a, a, [viscous_friction], {}]
    - [viscous_b, b, [viscous_friction], {}]
    - [fade_a, a, [thermal_fade], {}]
    - [fadenc_a, a, [thermal_fade], {record_disc_temperature: false}]
    - [fade_b, b, [thermal_fade], {}]
    - [memory_a, a, [friction_memory], {}]
    - [memory_b, b, [friction_memory], {}]
    # one clamp force: one deceleration rate, the memory's direct test cannot run
    - [memory1_b, b, [friction_memory], {programme: {stops: {runs: 6, speed: 44, normal_force: 2200}}}]
    # the campaigns of issue 29 (rig c: drags on the falling branch, stick-slip at 15 degC); only
    # benchmarks/diagnose_matrix.py builds them all, the test builds a few (docs/diagnosis.md)
    - [none_c, c, [], {}]
    - [viscous_c, c, [viscous_friction], {}, {viscous_friction: {c_v: 0.025}}]
    - [viscousstiff_c, c, [viscous_friction, pad_stiffness_temperature], {}, {viscous_friction: {c_v: 0.02}, pad_stiffness_temperature: {coefficient: 0.008}}]
    - [fadestrong_c, c, [thermal_fade], {}, {thermal_fade: {gamma: 0.006}}]
    - [fadestrongnc_c, c, [thermal_fade], {record_disc_temperature: false}, {thermal_fade: {gamma: 0.006}}]
    - [fadeweak_c, c, [thermal_fade], {}, {thermal_fade: {gamma: 0.0015}}]
    - [memory_c, c, [friction_memory], {stick_slip: null}]
    - [stiffness_c, c, [pad_stiffness_temperature], {}]
    - [runout_c, c, [disc_runout], {}]
    - [none_d, d, [], {}]
    - [viscous_d, d, [viscous_friction], {}, {viscous_friction: {c_v: 0.025}}]
    - [fadestrong_d, d, [thermal_fade], {}, {thermal_fade: {gamma: 0.006}}]
    - [stiffness_d, d, [pad_stiffness_temperature], {}]
