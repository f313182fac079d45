# preprocess stage rules (see common.smk for paths and input functions)
# Rig runs -> per-run NetCDF (PRE_RUN) -> per-condition NetCDF (PRE_COND) -> paper A Figs 3-6.
# Definitions: docs/preprocessing.md.

FIG_EXPERIMENT = paths.FIG_EXPERIMENT
# paper A Figs 3-6 and the figure settings each one gets (only its own: a figure
# setting reruns only its figure; PRE_SETTINGS in common.smk holds the data settings)
FIG_EXPERIMENT_SETTINGS = {
    3: (),
    4: ("stft_max_frequency", "stft_db_range"),
    5: (),
    6: ("fig6_min_runs",),
}
# input function (a lambda: rule files hold no function definitions): the stop
# condition (PRE_COND) of every temperature of a campaign that has stop runs
STOP_CONDITIONS = lambda wc: [
    PRE_COND.format(
        campaign=wc.campaign, temp=t, mode="stop", speed=stop_speed(wc.campaign, t)
    )
    for t in temperatures(wc.campaign)
    if stop_speed(wc.campaign, t) is not None
]


# One job per condition (common.smk, condition_groups): the rig files and truth files
# of a synthetic campaign's runs, every run's PRE_RUN and the condition's PRE_COND.
for _name, _campaign, _constraints, _runs in condition_groups():

    rule:
        name:
            _name
        output:
            rig=[RIG.replace("{run}", r) for r in _runs],
            truth=[TRUTH.replace("{run}", r) for r in _runs],
            runs=[PRE_RUN.replace("{run}", r) for r in _runs],
            cond=PRE_COND,
        log:
            CONDITION_LOG,
        wildcard_constraints:
            **_constraints,
        # a temperature's stops start its identification, calibration and simulation
        priority: CRITICAL_PATH if _constraints["mode"] == "stop" else 0
        threads: 1
        resources:
            mem_mb=1000,
            runtime=10,
        params:
            generate=True,
            runs=_runs,
            # only this condition's campaign and temperature settings (see run_settings)
            run_settings=condition_run_settings(_runs),
            settings=PRE_SETTINGS,
            campaign="{campaign}",
            mode="{mode}",
            speed=lambda wc: float(wc.speed),
            temperature=lambda wc: float(wc.temp),
        script:
            "../scripts/condition.py"


# One job per condition of a files campaign (common.smk, files_condition_groups): its
# runs come from the campaign's index (rig_index checkpoint), in run order; their
# PRE_RUN files are the content of the condition's runs directory (PRE_RUN_DIR).
for _name, _constraints in files_condition_groups():

    rule:
        name:
            _name
        input:
            rig=files_condition_inputs,
        output:
            runs=directory(PRE_RUN_DIR),
            cond=PRE_COND,
        log:
            CONDITION_LOG,
        wildcard_constraints:
            **_constraints,
        priority: CRITICAL_PATH if _constraints["mode"] == "stop" else 0
        threads: 1
        resources:
            mem_mb=1000,
            runtime=10,
        params:
            runs=files_runs,
            # the runs' content digests (index): new content reruns the condition whatever
            # the files' modification times
            digests=files_run_digests,
            pre_runs=files_run_outputs,
            settings=PRE_SETTINGS,
            campaign="{campaign}",
            mode="{mode}",
            speed=lambda wc: float(wc.speed),
            # the condition's nominal temperature (the index groups measured ones)
            temperature=lambda wc: float(wc.temp),
        script:
            "../scripts/condition_files.py"


for _n, _keys in FIG_EXPERIMENT_SETTINGS.items():

    rule:
        name:
            f"fig_experiment_{_n}"
        input:
            conditions=STOP_CONDITIONS,
        output:
            report(
                paths.pattern(FIG_EXPERIMENT, n=_n),
                caption=f"../report/paperA_fig{_n}.rst",
                category="Paper A",
                subcategory="Experiment (Figs 3-6)",
            ),
        log:
            f"results/{{campaign}}/logs/fig_experiment/paperA_fig{_n}.log",
        threads: 1
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            figure=_n,
            settings={k: config["preprocess"]["figures"][k] for k in _keys},
        script:
            "../scripts/fig_experiment.py"


# every condition of every campaign, and Figs 3-6 of each campaign with stop runs
register_targets(
    lambda campaigns: [
        path
        for c in campaigns
        for path in condition_files(c)
        + (
            [FIG_EXPERIMENT.format(campaign=c, n=n) for n in FIG_EXPERIMENT_SETTINGS]
            if any(stop_speed(c, t) is not None for t in temperatures(c))
            else []
        )
    ]
)
