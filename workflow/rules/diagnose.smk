# diagnose stage rules (see common.smk for paths and input functions): discrepancy analysis
# from preprocessed data and baseline outputs only (never truth files or the rig config).


rule diagnose:
    input:
        conditions=lambda w: condition_files(w.campaign),
        params=diagnose_params_files,
        simulation=diagnose_sim_files,
        # the calibrated drags of every compared temperature (empty files where there are none)
        drags=lambda w: [
            SIM_DRAGS.format(campaign=w.campaign, temp=fmt(t))
            for t in diagnose_sim_temperatures(w.campaign)
        ],
        # the diagnose package comes with the script's imports (declare_script_imports);
        # these are the brake model's modules the runout re-simulation runs
        code=pkg(
            *SIM_MODULES,
            "simulate/forcing.py",
            "simulate/stability.py",
            "simulate/calibrated.py",
        ),
    output:
        json=f"{DIAGNOSIS}/diagnosis.json",
        md=report(
            f"{DIAGNOSIS}/diagnosis.md",
            caption="../report/diagnosis_section.rst",
            category="Discrepancy analysis",
            subcategory="{campaign}",
        ),
        residuals=f"{DIAGNOSIS}/residuals.nc",
    log:
        "results/{campaign}/logs/diagnose/diagnose.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        # the held-out split is the calibration's (calibrate.heldout_every)
        cfg={
            **config["diagnose"],
            "heldout_every": config["calibrate"]["heldout_every"],
        },
        # the baseline model's rig parameters and numerics: the disc-runout extension
        # re-simulates paper A's pad model with the diagnosed clamp-force forcing
        model={k: config["simulate"][k] for k in ("rig", "numerics")},
        sim_temperatures=lambda w: diagnose_sim_temperatures(w.campaign),
        drag_temperatures=lambda w: diagnose_sim_temperatures(w.campaign),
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
