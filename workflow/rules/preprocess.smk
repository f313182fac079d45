# preprocess stage rules (see common.smk for paths and input functions)
# Rig runs -> per-run NetCDF (PRE_RUN) -> per-condition NetCDF (PRE_COND) -> paper A Figs 3-6.
# Definitions: docs/preprocessing.md.

PRE_PKG = pkg(
    "preprocess/__init__.py",
    "preprocess/signals.py",
    "preprocess/settings.py",
    "preprocess/run.py",
    "rig/format.py",
    "units.py",
)
PRE_COND_PKG = pkg("preprocess/__init__.py", "preprocess/condition.py")
FIG_PKG = pkg("figures/experiment.py", "figures/style.py", "units.py")
FIG_EXPERIMENT = "results/{campaign}/figures/paperA_fig{n}.png"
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


rule preprocess_run:
    input:
        rig=rig_file,
        index=rig_index,
        pkg=PRE_PKG,
    output:
        PRE_RUN,
    log:
        "results/{campaign}/logs/preprocess_run/T{temp}/{mode}_v{speed}/run{run}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        settings=PRE_SETTINGS,
        campaign="{campaign}",
        # the condition's nominal temperature (files campaigns group measured ones)
        temperature=lambda wc: float(wc.temp),
    script:
        "../scripts/preprocess_run.py"


rule preprocess_condition:
    input:
        runs=run_preprocessed,
        pkg=PRE_COND_PKG,
    output:
        PRE_COND,
    log:
        "results/{campaign}/logs/preprocess_condition/T{temp}/{mode}_v{speed}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        campaign="{campaign}",
    script:
        "../scripts/preprocess_condition.py"


for _n, _keys in FIG_EXPERIMENT_SETTINGS.items():

    rule:
        name:
            f"fig_experiment_{_n}"
        input:
            conditions=STOP_CONDITIONS,
            pkg=FIG_PKG,
        output:
            report(
                f"results/{{campaign}}/figures/paperA_fig{_n}.png",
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
    lambda: [
        path
        for c in CAMPAIGNS
        for path in condition_files(c)
        + (
            [FIG_EXPERIMENT.format(campaign=c, n=n) for n in FIG_EXPERIMENT_SETTINGS]
            if any(stop_speed(c, t) is not None for t in temperatures(c))
            else []
        )
    ]
)
