# report stage: manifests of every results directory, the reproduction scorecard and
# the Snakemake report.


rule manifest:
    input:
        results_dir_outputs,
        pkg("report/manifest.py"),
    output:
        "results/{campaign}/MANIFEST.sha256",
    log:
        "results/logs/manifest/{campaign}.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/report_manifest.py"
