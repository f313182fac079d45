# simulate stage rules (see common.smk for paths and input functions): paper A sec. 4
# brake dynamics (Wang et al. 2026, Figs 10-15), stability map, bifurcation diagram.


rule simulate_constant:
    input:
        params=SIM_FRICTION,
        code=pkg(*SIM_MODULES, "simulate/stability.py", "simulate/stage.py"),
    output:
        SIM_CONST,
    log:
        "results/{campaign}/logs/simulate_constant/T{temp}_v{speed}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=sim_cfg("train", "numerics", "constant"),
        temp="{temp}",
        speed="{speed}",
        campaign="{campaign}",
    script:
        "../scripts/simulate_constant.py"


# the calibrated drags of one temperature (every drag condition of that temperature), made
# by the stop's job (same calibration, one job per temperature); drags.nc is empty when the
# campaign has no drags at that temperature or the calibration is off
SIM_DRAG_CONDITIONS = lambda wc: [
    PRE_COND.format(campaign=wc.campaign, temp=wc.temp, mode="drag", speed=v)
    for v in drag_speeds(wc.campaign, wc.temp)
]


rule simulate_stop:
    input:
        # with the calibration, every prediction scored on the held-out runs (the published
        # model too, and the speed history the calibrated stops' forcing follows) uses the
        # friction law of the training runs only
        params=CAL_FRICTION if config["calibrate"]["enabled"] else SIM_FRICTION,
        pre=sim_stop_condition,
        calibration=sim_vibration,
        drags=lambda wc: (
            SIM_DRAG_CONDITIONS(wc)
            if sim_vibration(wc) and config["calibrate"]["drags"] > 0
            else []
        ),
    output:
        stop=SIM_STOP,
        drags=SIM_DRAGS,
    log:
        "results/{campaign}/logs/simulate_stop/T{temp}.log",
    priority: CRITICAL_PATH
    # the calibrated stops and drags run in parallel processes (results independent of it)
    threads: 2
    resources:
        mem_mb=3000,
        runtime=30,
    params:
        cfg=lambda wc: {
            **sim_cfg("rig", "numerics", "constant", "stop"),
            "calibrate": config["calibrate"],
            # the Fig. 11 criterion, recorded in stop.nc next to the scores
            "verdict": {
                k: config["simulate"]["claims"][k]
                for k in ("rmse_threshold", "zero_margin")
            },
        },
        temp="{temp}",
        campaign="{campaign}",
    script:
        "../scripts/simulate_stop.py"


rule simulate_campaign:
    input:
        params=sim_friction_all,
        code=pkg(
            *SIM_MODULES,
            "simulate/stability.py",
            "simulate/sweep.py",
            "simulate/stage.py",
        ),
    output:
        SIM_CAMPAIGN,
    log:
        "results/{campaign}/logs/simulate_campaign/{kind}.log",
    wildcard_constraints:
        kind="sweep|stability|bifurcation",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        cfg=sim_cfg(
            "train", "numerics", "constant", "sweep", "stability", "bifurcation"
        ),
        temps=lambda wc: sim_stop_temps(wc.campaign),
        kind="{kind}",
        campaign="{campaign}",
    script:
        "../scripts/simulate_analysis.py"


for _name, _fig in SIM_FIGURES.items():

    rule:
        name:
            f"simulate_{_name}"
        input:
            unpack(lambda wc, fig=_fig: sim_figure_inputs(wc, fig)),
            # a files campaign's job waits for its index (its params come from it)
            index=files_index_ready,
        output:
            report(
                f"results/{{campaign}}/figures/{_name}.png",
                caption=f"../report/{_name}.rst",
                category="Paper A dynamics",
            ),
        log:
            f"results/{{campaign}}/logs/simulate_figure/{_name}.log",
        threads: 1
        resources:
            mem_mb=1500,
            runtime=10,
        params:
            cfg=sim_cfg("train", "constant"),
            figure=_fig,
            temps=lambda wc: sim_stop_temps(wc.campaign),
        script:
            "../scripts/simulate_figure.py"


rule simulate_claims:
    input:
        params=sim_friction_all,
        high=sim_const_all(SIM_SPEEDS[0]),
        low=sim_const_all(SIM_SPEEDS[1]),
        stops=sim_stops_all,
        sweep="results/{campaign}/simulate/sweep.nc",
        bifurcation="results/{campaign}/simulate/bifurcation.nc",
        code=pkg("simulate/claims.py", "simulate/stage.py"),
    output:
        csv=report(
            "results/{campaign}/tables/paperA_claims.csv",
            caption="../report/paperA_claims.rst",
            category="Paper A dynamics",
        ),
        md="results/{campaign}/tables/paperA_claims.md",
    log:
        "results/{campaign}/logs/simulate_claims/claims.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=sim_cfg("constant", "claims"),
        temps=lambda wc: sim_stop_temps(wc.campaign),
        stop_temps=lambda wc: sim_stop_temps(wc.campaign),
    script:
        "../scripts/simulate_claims.py"


# ---- paper A sec. 4.2 over the plausible parameter space (docs/plausible-space.md)
rule simulate_plausible_reading:
    input:
        table1=resource("paperA_table1.csv"),
        code=pkg(*PLAUSIBLE_MODULES, "simulate/stability.py"),
    output:
        PLAUSIBLE_READING,
    log:
        "results/plausible/logs/reading/{reading}.log",
    wildcard_constraints:
        reading=r"[A-Za-z0-9_.]+-[A-Za-z0-9_]+-[A-Za-z0-9_]+",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        cfg=plausible_reading_cfg(),
        reading="{reading}",
    script:
        "../scripts/simulate_plausible_reading.py"


rule simulate_plausible_claims:
    input:
        readings=expand(PLAUSIBLE_READING, reading=plausible_readings()),
        code=pkg("simulate/plausible.py", "simulate/claims.py"),
    output:
        csv=report(
            PLAUSIBLE_CLAIMS,
            caption="../report/plausible_claims.rst",
            category="Paper A dynamics",
        ),
        md=PLAUSIBLE_CLAIMS_MD,
        best=PLAUSIBLE_BEST_JSON,
    log:
        "results/plausible/logs/claims.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        cfg=sim_cfg("train", "constant", "claims", "plausible"),
    script:
        "../scripts/simulate_plausible_claims.py"


rule simulate_plausible_best:
    input:
        table1=resource("paperA_table1.csv"),
        best=PLAUSIBLE_BEST_JSON,
        code=pkg(*PLAUSIBLE_MODULES),
    output:
        PLAUSIBLE_BEST,
    log:
        "results/plausible/logs/best.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=sim_cfg("train", "numerics", "constant", "claims", "plausible"),
    script:
        "../scripts/simulate_plausible_best.py"


rule simulate_plausible_figure:
    input:
        csv=PLAUSIBLE_CLAIMS,
        code=pkg("figures/plausible.py", "figures/style.py"),
    output:
        report(
            PLAUSIBLE_FIG,
            caption="../report/plausible_fractions.rst",
            category="Paper A dynamics",
        ),
    log:
        "results/plausible/logs/figure.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        cfg=sim_cfg("plausible"),
    script:
        "../scripts/simulate_plausible_figure.py"
