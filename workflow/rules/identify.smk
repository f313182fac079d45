# identify stage rules (see common.smk for paths and input functions)
# Paper A sec. 3.2 (Wang et al. 2026): Stribeck identification by the paper's GA on the
# preprocessed stop mu-v curves, repeated over seeds and over runs, refined, compared;
# with identify.box: data the comparison is the law selection (identify/select.py) and
# params.json carries the selected law.
# Definitions and readings: docs/identification.md.

ID_SEEDS_JSON = paths.ID_SEEDS_JSON
ID_RUNS_JSON = paths.ID_RUNS_JSON
ID_DE = paths.ID_DE
ID_COMPARE = paths.ID_COMPARE
ID_SUMMARY = paths.ID_SUMMARY
ID_PARAMS = paths.ID_PARAMS

# code inputs: derived from each rule's script (declare_script_imports, common.smk)


# helpers as lambdas (rule files hold no function definitions; snakemake --lint)
# stop temperatures of a campaign, the stop condition file and the stop runs of one
ID_TEMPS = stop_temperatures
ID_STOP = lambda c, t: PRE_COND.format(
    campaign=c, temp=t, mode="stop", speed=stop_speed(c, t)
)
ID_STOP_RUNS = lambda c, t: condition_runs(c, t, "stop", stop_speed(c, t))
# params function of a files campaign's rule (its runs are known from its index only)
ID_STOP_RUNS_WC = lambda wc: ID_STOP_RUNS(wc.campaign, wc.temp)
ID_SEEDS = list(range(1, config["identify"]["seeds"] + 1))
# the part of the identify section a job uses: editing e.g. the seed count or the
# bootstrap size reruns only the jobs that depend on it
ID_CFG = lambda *keys: {
    k: config["identify"][k] for k in keys if k in config["identify"]
}
ID_FIT_KEYS = ("seed", "model", "velocity", "ga", "bounds", "box")


# One job per stop temperature (common.smk, stop_groups): every GA seed, every per-run
# fit, DE, the model comparison, the summary and params.json. Each step gets only its
# part of the identify section (as the former per-step jobs did).
for _name, _campaign, _constraints, _runs in stop_groups():

    rule:
        name:
            _name
        input:
            cond=lambda wc: ID_STOP(wc.campaign, wc.temp),
        output:
            seeds=ID_SEEDS_JSON,
            runs=ID_RUNS_JSON,
            de=ID_DE,
            compare=ID_COMPARE,
            summary=ID_SUMMARY,
            params=ID_PARAMS,
        log:
            "results/{campaign}/logs/identify/T{temp}.log",
        wildcard_constraints:
            **_constraints,
        priority: CRITICAL_PATH
        # the seed and run fits run in parallel processes (results independent of it)
        threads: 2
        resources:
            mem_mb=1000,
            runtime=30,
        params:
            # the seeds and runs identified (a new seed changes the summary: it reruns)
            seeds=ID_SEEDS,
            runs=_runs if _runs is not None else ID_STOP_RUNS_WC,
            settings={
                "fit": ID_CFG(*ID_FIT_KEYS),
                "de": ID_CFG("seed", "model", "velocity", "bounds", "box", "de"),
                "compare": ID_CFG(
                    "seed", "velocity", "bounds", "box", "compare", "select"
                ),
                "summary": ID_CFG(
                    *ID_FIT_KEYS, "uncertainty", "identifiability", "quality"
                ),
            },
        script:
            "../scripts/identify_temperature.py"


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
    output:
        csv=report(
            paths.ID_TABLE1,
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
    output:
        csv=report(
            "results/{campaign}/tables/paperA_consistency.csv",
            caption="../report/paperA_consistency.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
        md="results/{campaign}/tables/paperA_consistency.md",
        readings_csv=report(
            paths.ID_TABLE1_READINGS,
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
    output:
        report(
            paths.ID_FIG8,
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
            ID_SEEDS_JSON.format(campaign=wc.campaign, temp=t)
            for t in ID_TEMPS(wc.campaign)
        ],
    output:
        report(
            paths.ID_CONVERGENCE_FIG,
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
    lambda campaigns: [
        path
        for c in campaigns
        if ID_TEMPS(c)
        for path in [
            *(ID_PARAMS.format(campaign=c, temp=t) for t in ID_TEMPS(c)),
            *(ID_SUMMARY.format(campaign=c, temp=t) for t in ID_TEMPS(c)),
            paths.ID_TABLE1.format(campaign=c),
            *(
                paths.TABLE.format(campaign=c, name=name)
                for name in (
                    "paperA_table1.md",
                    "identify_methods.csv",
                    "paperA_consistency.csv",
                )
            ),
            paths.ID_TABLE1_READINGS.format(campaign=c),
            paths.ID_FIG8.format(campaign=c),
            paths.ID_CONVERGENCE_FIG.format(campaign=c),
        ]
    ]
)
