# brakefiv Table 1 variant: paper A's run-together beta cell "15.622.3361" read as 15.62 | 2.3361
# (the reading before the evidence of results/<campaign>/tables/paperA_table1_readings.csv adopted
# 15.6 | 22.3361; docs/identification.md). Merged ON TOP of config/config.yaml (pass both files),
# it adds the campaign `paper_beta_variant` beside `paper`: same rig and programme, only the beta of
# both temperatures differs, so the scorecard and the diagnosis can show what this reading implies:
#
#   .venv/bin/snakemake -j2 --configfile config/config.yaml config/variant_beta.yaml \
#       -- results/paper_beta_variant/...
#
# Other keys of the campaign take the schema defaults (= campaign paper's rig).

campaigns:
  paper_beta_variant:
    source: synthetic
    seed: 20260611              # campaign paper's seed: the same random draws, only the law differs
    sample_rate: 20000
    record_disc_temperature: false
    effects: []
    temperatures:               # Table 1, beta read as 15.62 | 2.3361 (named variant split_15.62_2.3361)
      - ambient: 20
        friction: {mu_s: 0.8965, mu_k: 0.4012, alpha: 1.0803, beta: 15.62}
      - ambient: -20
        friction: {mu_s: 0.8367, mu_k: 0.4223, alpha: 2.1402, beta: 2.3361}
    stops: {runs: 20, speed: 70, normal_force: 500, end_speed: 0.5, max_duration: 60}
    drags: {runs: 3, speeds: [8, 30, 50], duration: 3.0, normal_force: 500}
