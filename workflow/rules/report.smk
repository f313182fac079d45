# report stage: manifests of every results directory, the reproduction scorecard and
# the Snakemake report.


rule manifest:
    input:
        results_dir_outputs,
    output:
        paths.MANIFEST,
    log:
        "results/logs/manifest/{campaign}.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        # a file no rule writes (an earlier layout's leftover) is not a result
        outputs=lambda wc: output_patterns(),
    script:
        "../scripts/report_manifest.py"


rule scorecard:
    input:
        outputs=scorecard_inputs,
        paperb=(
            list(PB_DISC_FILES.values()) + list(PB_PAD_FILES.values())
            if PB_CFG.get("enabled", False)
            else []
        ),
        resources=[
            resource("paperA_table1.csv"),
            resource("paperA_reported.csv"),
            resource("paperB_table4.csv"),
        ],
    output:
        md=report(
            paths.REPRODUCTION_MD,
            caption="../report/scorecard.rst",
            category="Scorecard",
        ),
        csv=paths.REPRODUCTION_CSV,
    log:
        "results/logs/scorecard.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        campaign=config["report"]["scorecard_campaign"],
        campaign_source=config["campaigns"][config["report"]["scorecard_campaign"]][
            "source"
        ],
        resources=lambda w, input: str(Path(input.resources[0]).parent),
        stop_files=lambda w: scorecard_stop_files(),
        criteria=criteria_from_config(config),
    script:
        "../scripts/report_scorecard.py"
