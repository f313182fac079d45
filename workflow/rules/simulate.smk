# simulate stage rules (see common.smk for paths and input functions): paper A sec. 4
# brake dynamics (Wang et al. 2026, Figs 10-15), stability map, bifurcation diagram.

SIM_FRICTION = "results/{campaign}/identify/T{temp}/params.json"
SIM_CONST = "results/{campaign}/simulate/T{temp}/v{speed}.nc"
SIM_STOP = "results/{campaign}/simulate/T{temp}/stop.nc"
SIM_CAMPAIGN = "results/{campaign}/simulate/{kind}.nc"
SIM_FIG = "results/{campaign}/figures/{name}.png"
SIM_SPEEDS = [
    fmt(config["simulate"]["constant"]["high_speed"]),
    fmt(config["simulate"]["constant"]["low_speed"]),
]
SIM_FIGURES = {
    "paperA_fig10": "fig10",
    "paperA_fig11": "fig11",
    "paperA_fig12": "fig12",
    "paperA_fig13": "fig13",
    "paperA_fig14": "fig14",
    "paperA_fig15": "fig15",
    "stability_map": "stability",
    "bifurcation": "bifurcation",
}
SIM_MODULES = (
    "simulate/adhesion.py",
    "simulate/model.py",
    "simulate/kernel.py",
    "simulate/runs.py",
)


def sim_cfg(*keys):
    """The parts of the simulate config a rule uses (params changes rerun only what they affect)."""
    return {k: config["simulate"][k] for k in keys}


def sim_stop_temps(campaign):
    """Temperatures of a campaign that have a stop condition (Fig 11 needs one)."""
    return [t for t in temperatures(campaign) if stop_speed(campaign, t) is not None]


def sim_stop_condition(wildcards):
    v = stop_speed(wildcards.campaign, wildcards.temp)
    if v is None:
        raise ValueError(
            f"campaign {wildcards.campaign!r} has no stop condition at T={wildcards.temp} degC"
        )
    return PRE_COND.format(
        campaign=wildcards.campaign, temp=wildcards.temp, mode="stop", speed=v
    )


def sim_friction_all(wildcards):
    return [
        SIM_FRICTION.format(campaign=wildcards.campaign, temp=t)
        for t in temperatures(wildcards.campaign)
    ]


def sim_const_all(speed):
    def fn(wildcards):
        return [
            SIM_CONST.format(campaign=wildcards.campaign, temp=t, speed=speed)
            for t in temperatures(wildcards.campaign)
        ]

    return fn


def sim_stops_all(wildcards):
    return [
        SIM_STOP.format(campaign=wildcards.campaign, temp=t)
        for t in sim_stop_temps(wildcards.campaign)
    ]


def sim_figure_inputs(wildcards, fig):
    """Named inputs of one figure rule (only what the figure draws)."""
    c = wildcards.campaign
    need = {
        "fig10": {},
        "fig11": {"stops": sim_stops_all(wildcards)},
        "fig12": {"high": sim_const_all(SIM_SPEEDS[0])(wildcards)},
        "fig13": {
            "high": sim_const_all(SIM_SPEEDS[0])(wildcards),
            "sweep": SIM_CAMPAIGN.format(campaign=c, kind="sweep"),
        },
        "fig14": {"low": sim_const_all(SIM_SPEEDS[1])(wildcards)},
        "fig15": {
            "low": sim_const_all(SIM_SPEEDS[1])(wildcards),
            "sweep": SIM_CAMPAIGN.format(campaign=c, kind="sweep"),
        },
        "stability": {"stability": SIM_CAMPAIGN.format(campaign=c, kind="stability")},
        "bifurcation": {
            "bifurcation": SIM_CAMPAIGN.format(campaign=c, kind="bifurcation")
        },
    }[fig]
    return {
        **need,
        "code": pkg("figures/dynamics.py", "figures/style.py", "simulate/adhesion.py"),
    }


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


rule simulate_stop:
    input:
        params=SIM_FRICTION,
        pre=sim_stop_condition,
        code=pkg(*SIM_MODULES, "simulate/stage.py"),
    output:
        SIM_STOP,
    log:
        "results/{campaign}/logs/simulate_stop/T{temp}.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        cfg=sim_cfg("rig", "numerics", "constant", "stop"),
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
        temps=lambda wc: temperatures(wc.campaign),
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
            temps=lambda wc: temperatures(wc.campaign),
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
        temps=lambda wc: temperatures(wc.campaign),
        stop_temps=lambda wc: sim_stop_temps(wc.campaign),
    script:
        "../scripts/simulate_claims.py"


@register_targets
def _simulate_targets():
    """Every campaign has identification inputs (one params.json per temperature)."""
    out = []
    for c in CAMPAIGNS:
        if not temperatures(c):
            continue
        names = [n for n in SIM_FIGURES if n != "paperA_fig11" or sim_stop_temps(c)]
        out += [SIM_FIG.format(campaign=c, name=n) for n in names]
        out.append(f"results/{c}/tables/paperA_claims.csv")
        out.append(f"results/{c}/tables/paperA_claims.md")
    return out
