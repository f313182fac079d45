# report stage: manifests of every results directory, the reproduction scorecard and
# the Snakemake report.


def results_dir_outputs(wildcards):
    """Every registered final output under results/<campaign>/ (manifest excluded)."""
    prefix = f"results/{wildcards.campaign}/"
    return [
        t
        for t in all_targets()
        if t.startswith(prefix) and not t.endswith("MANIFEST.sha256")
    ]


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


@register_targets
def _manifest_targets():
    dirs = list(CAMPAIGNS)
    if config.get("paperB", {}).get("enabled", False):
        dirs.append("paperB")
    return [f"results/{d}/MANIFEST.sha256" for d in dirs]
