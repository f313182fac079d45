# identify stage rules (see common.smk for paths and input functions)
# Paper A sec. 3.2 (Wang et al. 2026): Stribeck identification by the paper's GA on the
# preprocessed stop mu-v curves, repeated over seeds and over runs, refined, compared.
# Definitions and readings: docs/identification.md.

ID_SEED = "results/{campaign}/identify/T{temp}/seed{seed}.json"
ID_RUN = "results/{campaign}/identify/T{temp}/run{run}.json"
ID_DE = "results/{campaign}/identify/T{temp}/de.json"
ID_COMPARE = "results/{campaign}/identify/T{temp}/compare.json"
ID_SUMMARY = "results/{campaign}/identify/T{temp}/summary.json"
ID_PARAMS = "results/{campaign}/identify/T{temp}/params.json"

ID_CORE = pkg(
    "identify/__init__.py",
    "identify/models.py",
    "identify/ga.py",
    "identify/stats.py",
    "identify/settings.py",
    "identify/stage.py",
    "identify/quality.py",
    "laws.py",
)
ID_FIT = pkg(
    "identify/refine.py",
    "identify/api.py",
    "identify/uncertainty.py",
    "identify/identifiability.py",
)
ID_TABLE_PKG = pkg("identify/tables.py", "identify/models.py", "laws.py", "units.py")
ID_FIG_PKG = pkg("figures/identification.py", "figures/style.py", "identify/stage.py")


# helpers as lambdas (rule files hold no function definitions; snakemake --lint)
# stop temperatures of a campaign, the stop condition file and the stop runs of one
ID_TEMPS = stop_temperatures
ID_STOP = lambda c, t: PRE_COND.format(
    campaign=c, temp=t, mode="stop", speed=stop_speed(c, t)
)
ID_STOP_RUNS = lambda c, t: condition_runs(c, t, "stop", stop_speed(c, t))
ID_SEEDS = list(range(1, config["identify"]["seeds"] + 1))
# the part of the identify section a job uses: editing e.g. the seed count or the
# bootstrap size reruns only the jobs that depend on it
ID_CFG = lambda *keys: {
    k: config["identify"][k] for k in keys if k in config["identify"]
}
ID_FIT_KEYS = ("seed", "model", "velocity", "ga", "bounds", "box")


rule identify_seed:
    input:
        cond=lambda wc: ID_STOP(wc.campaign, wc.temp),
        pkg=ID_CORE,
    output:
        ID_SEED,
    log:
        "results/{campaign}/logs/identify_seed/T{temp}/seed{seed}.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=10,
    params:
        settings=ID_CFG(*ID_FIT_KEYS),
    script:
        "../scripts/identify_seed.py"


rule identify_run:
    input:
        cond=lambda wc: ID_STOP(wc.campaign, wc.temp),
        pkg=ID_CORE + ID_FIT,
    output:
        ID_RUN,
    log:
        "results/{campaign}/logs/identify_run/T{temp}/run{run}.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=10,
    params:
        settings=ID_CFG(*ID_FIT_KEYS),
    script:
        "../scripts/identify_run.py"


rule identify_de:
    input:
        cond=lambda wc: ID_STOP(wc.campaign, wc.temp),
        pkg=ID_CORE + pkg("identify/de.py"),
    output:
        ID_DE,
    log:
        "results/{campaign}/logs/identify_de/T{temp}.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=10,
    params:
        settings=ID_CFG("seed", "model", "velocity", "bounds", "box", "de"),
    script:
        "../scripts/identify_de.py"


rule identify_compare:
    input:
        cond=lambda wc: ID_STOP(wc.campaign, wc.temp),
        pkg=ID_CORE + ID_FIT + pkg("identify/compare.py"),
    output:
        ID_COMPARE,
    log:
        "results/{campaign}/logs/identify_compare/T{temp}.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=20,
    params:
        settings=ID_CFG("seed", "velocity", "bounds", "box", "compare"),
    script:
        "../scripts/identify_compare.py"


rule identify_summary:
    input:
        cond=lambda wc: ID_STOP(wc.campaign, wc.temp),
        seeds=lambda wc: [
            ID_SEED.format(campaign=wc.campaign, temp=wc.temp, seed=s)
            for s in ID_SEEDS
        ],
        runs=lambda wc: [
            ID_RUN.format(campaign=wc.campaign, temp=wc.temp, run=r)
            for r in ID_STOP_RUNS(wc.campaign, wc.temp)
        ],
        de=ID_DE,
        compare=ID_COMPARE,
        pkg=ID_CORE + ID_FIT,
    output:
        summary=ID_SUMMARY,
        params=ID_PARAMS,
    log:
        "results/{campaign}/logs/identify_summary/T{temp}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        settings=ID_CFG(*ID_FIT_KEYS, "uncertainty", "identifiability", "quality"),
    script:
        "../scripts/identify_summary.py"


rule identify_table1:
    input:
        summaries=lambda wc: [
            ID_SUMMARY.format(campaign=wc.campaign, temp=t)
            for t in ID_TEMPS(wc.campaign)
        ],
        paper=resource("paperA_table1.csv"),
        # truth files of the stops (synthetic campaigns only); read by this rule only
        truth=lambda wc: (
            []
            if is_files(wc.campaign)
            else [
                TRUTH.format(
                    campaign=wc.campaign,
                    temp=t,
                    mode="stop",
                    speed=stop_speed(wc.campaign, t),
                    run=r,
                )
                for t in ID_TEMPS(wc.campaign)
                for r in ID_STOP_RUNS(wc.campaign, t)
            ]
        ),
        pkg=ID_TABLE_PKG,
    output:
        csv=report(
            "results/{campaign}/tables/paperA_table1.csv",
            caption="../report/paperA_table1.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
        md="results/{campaign}/tables/paperA_table1.md",
        methods="results/{campaign}/tables/identify_methods.csv",
        methods_md="results/{campaign}/tables/identify_methods.md",
    log:
        "results/{campaign}/logs/identify_table1/table1.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        temps=lambda wc: ID_TEMPS(wc.campaign),
    script:
        "../scripts/identify_table1.py"


rule identify_consistency:
    input:
        paper=resource("paperA_table1.csv"),
        pkg=ID_TABLE_PKG,
    output:
        csv=report(
            "results/{campaign}/tables/paperA_consistency.csv",
            caption="../report/paperA_consistency.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
        md="results/{campaign}/tables/paperA_consistency.md",
        readings_csv=report(
            "results/{campaign}/tables/paperA_table1_readings.csv",
            caption="../report/paperA_table1_readings.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
        readings_md="results/{campaign}/tables/paperA_table1_readings.md",
    log:
        "results/{campaign}/logs/identify_consistency/consistency.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        settings=config["identify"]["consistency"],
        # GA interval of beta, eq. (2): [L, L + U]
        beta_box=[
            config["identify"]["bounds"]["stribeck"]["lower"][3],
            config["identify"]["bounds"]["stribeck"]["lower"][3]
            + config["identify"]["bounds"]["stribeck"]["span"][3],
        ],
    script:
        "../scripts/identify_consistency.py"


rule identify_fig8:
    input:
        conds=lambda wc: [ID_STOP(wc.campaign, t) for t in ID_TEMPS(wc.campaign)],
        summaries=lambda wc: [
            ID_SUMMARY.format(campaign=wc.campaign, temp=t)
            for t in ID_TEMPS(wc.campaign)
        ],
        pkg=ID_FIG_PKG,
    output:
        report(
            "results/{campaign}/figures/paperA_fig8.png",
            caption="../report/paperA_fig8.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
    log:
        "results/{campaign}/logs/identify_fig8/paperA_fig8.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        temps=lambda wc: ID_TEMPS(wc.campaign),
        settings=ID_CFG("velocity"),
    script:
        "../scripts/identify_fig8.py"


rule identify_convergence:
    input:
        seeds=lambda wc: [
            ID_SEED.format(campaign=wc.campaign, temp=t, seed=s)
            for t in ID_TEMPS(wc.campaign)
            for s in ID_SEEDS
        ],
        pkg=ID_FIG_PKG,
    output:
        report(
            "results/{campaign}/figures/ga_convergence.png",
            caption="../report/ga_convergence.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
    log:
        "results/{campaign}/logs/identify_convergence/ga_convergence.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        temps=lambda wc: ID_TEMPS(wc.campaign),
        seeds=config["identify"]["seeds"],
    script:
        "../scripts/identify_convergence.py"


# params.json + summary per stop temperature; Table 1, methods, consistency, Fig. 8 and
# the GA convergence figure of every campaign with stop runs
register_targets(
    lambda: [
        path
        for c in CAMPAIGNS
        if ID_TEMPS(c)
        for path in [
            *(ID_PARAMS.format(campaign=c, temp=t) for t in ID_TEMPS(c)),
            *(ID_SUMMARY.format(campaign=c, temp=t) for t in ID_TEMPS(c)),
            *(
                f"results/{c}/tables/{name}"
                for name in (
                    "paperA_table1.csv",
                    "paperA_table1.md",
                    "identify_methods.csv",
                    "paperA_consistency.csv",
                    "paperA_table1_readings.csv",
                )
            ),
            f"results/{c}/figures/paperA_fig8.png",
            f"results/{c}/figures/ga_convergence.png",
        ]
    ]
)
