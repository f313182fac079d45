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
# the data settings only: a figure setting must not rerun the preprocessing (and each
# figure rule gets only its own figure settings)
PRE_SETTINGS = {k: v for k, v in config["preprocess"].items() if k != "figures"}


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


rule fig_experiment_3:
    input:
        conditions=STOP_CONDITIONS,
        pkg=FIG_PKG,
    output:
        report(
            "results/{campaign}/figures/paperA_fig3.png",
            caption="../report/paperA_fig3.rst",
            category="Paper A",
            subcategory="Experiment (Figs 3-6)",
        ),
    log:
        "results/{campaign}/logs/fig_experiment/paperA_fig3.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=3,
        settings={},
    script:
        "../scripts/fig_experiment.py"


rule fig_experiment_4:
    input:
        conditions=STOP_CONDITIONS,
        pkg=FIG_PKG,
    output:
        report(
            "results/{campaign}/figures/paperA_fig4.png",
            caption="../report/paperA_fig4.rst",
            category="Paper A",
            subcategory="Experiment (Figs 3-6)",
        ),
    log:
        "results/{campaign}/logs/fig_experiment/paperA_fig4.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=4,
        settings={
            k: config["preprocess"]["figures"][k]
            for k in ("stft_max_frequency", "stft_db_range")
        },
    script:
        "../scripts/fig_experiment.py"


rule fig_experiment_5:
    input:
        conditions=STOP_CONDITIONS,
        pkg=FIG_PKG,
    output:
        report(
            "results/{campaign}/figures/paperA_fig5.png",
            caption="../report/paperA_fig5.rst",
            category="Paper A",
            subcategory="Experiment (Figs 3-6)",
        ),
    log:
        "results/{campaign}/logs/fig_experiment/paperA_fig5.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=5,
        settings={},
    script:
        "../scripts/fig_experiment.py"


rule fig_experiment_6:
    input:
        conditions=STOP_CONDITIONS,
        pkg=FIG_PKG,
    output:
        report(
            "results/{campaign}/figures/paperA_fig6.png",
            caption="../report/paperA_fig6.rst",
            category="Paper A",
            subcategory="Experiment (Figs 3-6)",
        ),
    log:
        "results/{campaign}/logs/fig_experiment/paperA_fig6.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=6,
        settings={"fig6_min_runs": config["preprocess"]["figures"]["fig6_min_runs"]},
    script:
        "../scripts/fig_experiment.py"


# every condition of every campaign, and Figs 3-6 of each campaign with stop runs
register_targets(
    lambda: [
        path
        for c in CAMPAIGNS
        for path in condition_files(c)
        + (
            [FIG_EXPERIMENT.format(campaign=c, n=n) for n in (3, 4, 5, 6)]
            if any(stop_speed(c, t) is not None for t in temperatures(c))
            else []
        )
    ]
)
