# brakefiv sweep: a config that multiplies the work of the default build, for a cluster
# (docs/cluster.md). It is merged ON TOP of config/config.yaml (pass both files, in this
# order): every section not given here keeps its default, and two campaigns are added
# beside `paper`:
#
#   .venv/bin/snakemake --profile profiles/slurm --latency-wait 60 \
#       --configfile config/config.yaml config/sweep.yaml -n
#
# Per campaign: 5 ambient temperatures x (20 stops + 3 drag speeds x 3 drags) = 145 virtual-rig
# runs, each with its own random stream brakefiv.seeds.rng(seed, campaign, T, mode, speed, run),
# and per temperature 20 GA runs with independent seeds (identify.seeds, the seed spread) plus
# the run-removal repetitions; `sweep_fade` hides two friction-law effects (docs/virtual-rig.md)
# for the diagnosis to find.
#
# Ground truth between -20 and 20 degC: the Stribeck parameters (paper A eq. 1) are linear
# interpolations, in temperature, of the two sets of Wang et al. (2026) Table 1 that
# config/config.yaml uses at -20 and 20 degC. This is an assumption of the sweep, not a result.

campaigns:
  sweep:
    source: synthetic
    seed: 20261213
    effects: []
    temperatures:
      - ambient: -20
        friction: {mu_s: 0.8367, mu_k: 0.4223, alpha: 2.1402, beta: 22.3361}
      - ambient: -10
        friction: {mu_s: 0.8517, mu_k: 0.4170, alpha: 1.8752, beta: 20.6521}
      - ambient: 0
        friction: {mu_s: 0.8666, mu_k: 0.4118, alpha: 1.6103, beta: 18.9680}
      - ambient: 10
        friction: {mu_s: 0.8816, mu_k: 0.4065, alpha: 1.3453, beta: 17.2840}
      - ambient: 20
        friction: {mu_s: 0.8965, mu_k: 0.4012, alpha: 1.0803, beta: 15.6}
    stops: {runs: 20, speed: 70, normal_force: 500}
    drags: {runs: 3, speeds: [8, 30, 50], duration: 3.0, normal_force: 500}
  sweep_fade:
    source: synthetic
    seed: 20261214
    effects: [{name: thermal_fade, gamma: 0.006}, {name: friction_memory, tau: 0.3}]
    record_disc_temperature: false
    temperatures:
      - ambient: -20
        friction: {mu_s: 0.8367, mu_k: 0.4223, alpha: 2.1402, beta: 22.3361}
      - ambient: -10
        friction: {mu_s: 0.8517, mu_k: 0.4170, alpha: 1.8752, beta: 20.6521}
      - ambient: 0
        friction: {mu_s: 0.8666, mu_k: 0.4118, alpha: 1.6103, beta: 18.9680}
      - ambient: 10
        friction: {mu_s: 0.8816, mu_k: 0.4065, alpha: 1.3453, beta: 17.2840}
      - ambient: 20
        friction: {mu_s: 0.8965, mu_k: 0.4012, alpha: 1.0803, beta: 15.6}
    stops: {runs: 20, speed: 70, normal_force: 500}
    drags: {runs: 3, speeds: [8, 30, 50], duration: 3.0, normal_force: 500}

identify:
  seeds: 20                   # GA runs with independent seeds per campaign and temperature
