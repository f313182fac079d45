# diagnose stage rules (see common.smk for paths and input functions): discrepancy analysis
# from preprocessed data and baseline outputs only (never truth files or the rig config).

DIAGNOSIS = "results/{campaign}/diagnosis"
DIAGNOSIS_FIGURES = ("residuals_mu_v", "residuals_vibration", "gains")


def diagnose_params_files(wildcards):
    if not config["diagnose"]["baseline_from_identify"]:
        return []
    return [
        f"results/{wildcards.campaign}/identify/T{t}/params.json"
        for t in temperatures(wildcards.campaign)
    ]


def diagnose_sim_temperatures(campaign):
    """Temperatures whose baseline stop simulation (simulate stage, SIM_STOP) is compared."""
    if not config["diagnose"]["use_simulation"]:
        return []
    return [
        float(t) for t in temperatures(campaign) if stop_speed(campaign, t) is not None
    ]


def diagnose_sim_files(wildcards):
    return [
        f"results/{wildcards.campaign}/simulate/T{fmt(t)}/stop.nc"
        for t in diagnose_sim_temperatures(wildcards.campaign)
    ]


rule diagnose:
    input:
        conditions=lambda w: condition_files(w.campaign),
        params=diagnose_params_files,
        simulation=diagnose_sim_files,
        code=pkg(
            "diagnose/__init__.py",
            "diagnose/series.py",
            "diagnose/friction.py",
            "diagnose/candidates.py",
            "diagnose/analysis.py",
            "diagnose/heldout.py",
            "diagnose/residuals.py",
            "diagnose/report.py",
            "diagnose/spectral.py",
        ),
    output:
        json=f"{DIAGNOSIS}/diagnosis.json",
        md=f"{DIAGNOSIS}/diagnosis.md",
        residuals=f"{DIAGNOSIS}/residuals.nc",
    log:
        "results/{campaign}/logs/diagnose/diagnose.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        cfg=config["diagnose"],
        sim_temperatures=lambda w: diagnose_sim_temperatures(w.campaign),
    script:
        "../scripts/diagnose_campaign.py"


rule diagnose_figures:
    input:
        json=f"{DIAGNOSIS}/diagnosis.json",
        residuals=f"{DIAGNOSIS}/residuals.nc",
        code=pkg("figures/diagnosis.py"),
    output:
        **{
            name: report(
                f"{DIAGNOSIS}/{name}.png",
                caption=f"../report/diagnosis_{name}.rst",
                category="Discrepancy analysis",
            )
            for name in DIAGNOSIS_FIGURES
        },
    log:
        "results/{campaign}/logs/diagnose_figures/diagnose_figures.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/diagnose_figures.py"


@register_targets
def _diagnose_targets():
    out = []
    for c in CAMPAIGNS:
        out += [
            f"results/{c}/diagnosis/diagnosis.json",
            f"results/{c}/diagnosis/diagnosis.md",
        ]
        out += [f"results/{c}/diagnosis/{n}.png" for n in DIAGNOSIS_FIGURES]
    return out
