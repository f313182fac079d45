# calibrate stage rules (see common.smk for paths and input functions): the calibrated
# vibration baseline of the rig model (docs/calibration.md). Every fit sees the training runs
# of the stop condition only (calibrate.heldout_every); rule calibrate_validation scores the
# calibrated model's predictions on the held-out runs and on the drags.


rule calibrate_friction:
    input:
        pre=sim_stop_condition,
    output:
        CAL_FRICTION,
    log:
        "results/{campaign}/logs/calibrate_friction/T{temp}.log",
    priority: CRITICAL_PATH
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        identify={
            k: config["identify"][k]
            for k in (
                "model",
                "velocity",
                "ga",
                "bounds",
                "box",
                "uncertainty",
                "identifiability",
                "select",
            )
            if k in config["identify"]
        },
        cfg=config["calibrate"],
        campaign="{campaign}",
    script:
        "../scripts/calibrate_friction.py"


rule calibrate_vibration:
    input:
        pre=sim_stop_condition,
        friction=CAL_FRICTION,
    output:
        SIM_VIB,
    log:
        "results/{campaign}/logs/calibrate_vibration/T{temp}.log",
    priority: CRITICAL_PATH
    # the families' fits and folds run in parallel processes (results independent of it)
    threads: 2
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=lambda wc: {
            **config["calibrate"],
            "pad_mass": config["simulate"]["rig"]["pad_mass"],
        },
        campaign="{campaign}",
    script:
        "../scripts/calibrate_vibration.py"


rule calibrate_validation:
    input:
        calibration=SIM_VIB,
        friction=CAL_FRICTION,
        pre=sim_stop_condition,
        stop=SIM_STOP,
        drags=SIM_DRAGS,
    output:
        CAL_VALIDATION,
    log:
        "results/{campaign}/logs/calibrate_validation/T{temp}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        cfg=lambda wc: {
            **config["calibrate"],
            "rmse_threshold": config["simulate"]["claims"]["rmse_threshold"],
        },
        campaign="{campaign}",
        source=lambda wc: "files" if is_files(wc.campaign) else "synthetic",
    script:
        "../scripts/calibrate_validation.py"
