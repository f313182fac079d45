# identify stage rules (see common.smk for paths and input functions)
# Paper A sec. 3.2 (Wang et al. 2026): Stribeck identification by the paper's GA on the
# preprocessed stop mu-v curves, repeated over seeds and over runs, refined, compared.
# Definitions and readings: docs/identification.md.

ID_DIR = "results/{campaign}/identify/T{temp}"
ID_SEED = ID_DIR + "/seed{seed}.json"
ID_RUN = ID_DIR + "/run{run}.json"
ID_DE = ID_DIR + "/de.json"
ID_COMPARE = ID_DIR + "/compare.json"
ID_SUMMARY = ID_DIR + "/summary.json"
ID_PARAMS = ID_DIR + "/params.json"
ID_TABLES = "results/{campaign}/tables"
ID_FIGURES = "results/{campaign}/figures"

ID_CORE = pkg(
    "identify/__init__.py",
    "identify/models.py",
    "identify/ga.py",
    "identify/stats.py",
    "identify/stage.py",
)
ID_FIT = pkg(
    "identify/refine.py",
    "identify/api.py",
    "identify/uncertainty.py",
    "identify/identifiability.py",
)
ID_TABLE_PKG = pkg("identify/tables.py", "identify/models.py")
ID_FIG_PKG = pkg("figures/identification.py", "figures/style.py", "identify/stage.py")


def identify_stop_path(campaign, temp):
    """The preprocessed stop condition (PRE_COND) of one temperature."""
    speed = stop_speed(campaign, temp)
    if speed is None:
        raise ValueError(f"campaign {campaign!r} has no stop runs at T={temp} degC")
    return PRE_COND.format(campaign=campaign, temp=temp, mode="stop", speed=speed)


def identify_stop_file(wildcards):
    """Input function: the preprocessed stop condition of the job's temperature."""
    return identify_stop_path(wildcards.campaign, wildcards.temp)


def identify_stop_files(wildcards):
    """Input function: the preprocessed stop condition of every stop temperature."""
    return [
        identify_stop_path(wildcards.campaign, t)
        for t in identify_temperatures(wildcards.campaign)
    ]


def identify_stop_runs(campaign, temp):
    speed = stop_speed(campaign, temp)
    return [] if speed is None else condition_runs(campaign, temp, "stop", speed)


def identify_temperatures(campaign):
    return [t for t in temperatures(campaign) if stop_speed(campaign, t) is not None]


def identify_seed_files(wildcards):
    n = config["identify"]["seeds"]
    return [
        ID_SEED.format(campaign=wildcards.campaign, temp=wildcards.temp, seed=s)
        for s in range(1, n + 1)
    ]


def identify_run_files(wildcards):
    return [
        ID_RUN.format(campaign=wildcards.campaign, temp=wildcards.temp, run=r)
        for r in identify_stop_runs(wildcards.campaign, wildcards.temp)
    ]


def identify_per_temp(path):
    """Input function factory: one file per stop temperature of the campaign."""

    def fn(wildcards):
        return [
            path.format(campaign=wildcards.campaign, temp=t)
            for t in identify_temperatures(wildcards.campaign)
        ]

    return fn


def identify_seed_histories(wildcards):
    out = []
    for t in identify_temperatures(wildcards.campaign):
        for s in range(1, config["identify"]["seeds"] + 1):
            out.append(ID_SEED.format(campaign=wildcards.campaign, temp=t, seed=s))
    return out


def identify_truth_files(wildcards):
    """Truth files of the stops (synthetic campaigns only). Read by the table rule only."""
    if is_files(wildcards.campaign):
        return []
    out = []
    for t in identify_temperatures(wildcards.campaign):
        speed = stop_speed(wildcards.campaign, t)
        for r in identify_stop_runs(wildcards.campaign, t):
            out.append(
                TRUTH.format(
                    campaign=wildcards.campaign, temp=t, mode="stop", speed=speed, run=r
                )
            )
    return out


rule identify_seed:
    input:
        cond=identify_stop_file,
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
        settings=config["identify"],
    script:
        "../scripts/identify_seed.py"


rule identify_run:
    input:
        cond=identify_stop_file,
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
        settings=config["identify"],
    script:
        "../scripts/identify_run.py"


rule identify_de:
    input:
        cond=identify_stop_file,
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
        settings=config["identify"],
    script:
        "../scripts/identify_de.py"


rule identify_compare:
    input:
        cond=identify_stop_file,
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
        settings=config["identify"],
    script:
        "../scripts/identify_compare.py"


rule identify_summary:
    input:
        cond=identify_stop_file,
        seeds=identify_seed_files,
        runs=identify_run_files,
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
        settings=config["identify"],
    script:
        "../scripts/identify_summary.py"


rule identify_table1:
    input:
        summaries=identify_per_temp(ID_SUMMARY),
        paper=resource("paperA_table1.csv"),
        truth=identify_truth_files,
        pkg=ID_TABLE_PKG,
    output:
        csv=report(
            ID_TABLES + "/paperA_table1.csv",
            caption="../report/paperA_table1.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
        md=ID_TABLES + "/paperA_table1.md",
        methods=ID_TABLES + "/identify_methods.csv",
        methods_md=ID_TABLES + "/identify_methods.md",
    log:
        "results/{campaign}/logs/identify_table1/table1.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        temps=lambda wc: identify_temperatures(wc.campaign),
    script:
        "../scripts/identify_table1.py"


rule identify_consistency:
    input:
        paper=resource("paperA_table1.csv"),
        pkg=ID_TABLE_PKG,
    output:
        csv=report(
            ID_TABLES + "/paperA_consistency.csv",
            caption="../report/paperA_consistency.rst",
            category="Paper A",
            subcategory="Identification (Table 1, Figs 7-8)",
        ),
        md=ID_TABLES + "/paperA_consistency.md",
    log:
        "results/{campaign}/logs/identify_consistency/consistency.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        settings=config["identify"]["consistency"],
    script:
        "../scripts/identify_consistency.py"


rule identify_fig8:
    input:
        conds=identify_stop_files,
        summaries=identify_per_temp(ID_SUMMARY),
        pkg=ID_FIG_PKG,
    output:
        report(
            ID_FIGURES + "/paperA_fig8.png",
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
        temps=lambda wc: identify_temperatures(wc.campaign),
        settings=config["identify"],
    script:
        "../scripts/identify_fig8.py"


rule identify_convergence:
    input:
        seeds=identify_seed_histories,
        pkg=ID_FIG_PKG,
    output:
        report(
            ID_FIGURES + "/ga_convergence.png",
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
        temps=lambda wc: identify_temperatures(wc.campaign),
        seeds=config["identify"]["seeds"],
    script:
        "../scripts/identify_convergence.py"


@register_targets
def _identify_targets():
    """params.json + summary per stop temperature; Table 1, consistency, Figs 8 and GA convergence."""
    out = []
    for c in CAMPAIGNS:
        temps = identify_temperatures(c)
        if not temps:
            continue
        for t in temps:
            out.append(ID_PARAMS.format(campaign=c, temp=t))
            out.append(ID_SUMMARY.format(campaign=c, temp=t))
        tables = ID_TABLES.format(campaign=c)
        figures = ID_FIGURES.format(campaign=c)
        out += [
            f"{tables}/paperA_table1.csv",
            f"{tables}/paperA_table1.md",
            f"{tables}/identify_methods.csv",
            f"{tables}/paperA_consistency.csv",
            f"{figures}/paperA_fig8.png",
            f"{figures}/ga_convergence.png",
        ]
    return out
