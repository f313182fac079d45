# rig stage rules (see common.smk for paths and input functions)


# Fill the virtual-rig defaults of campaign.schema.yaml into every synthetic campaign
# (snakemake's validate does not set defaults through the $ref of config.schema.yaml).
for _name, _campaign in CAMPAIGNS.items():
    if _campaign["source"] == "synthetic":
        validate(_campaign, "../schemas/campaign.schema.yaml")


def rig_campaign_files(wildcards):
    """All *.nc files of a files campaign (validated by rig_index, also unreadable ones)."""
    from brakefiv.rig.format import list_rig_files

    return list_rig_files(CAMPAIGNS[wildcards.campaign]["path"])


rule rig_index:
    input:
        rig_campaign_files,
        pkg("rig/format.py"),
    output:
        RIG_INDEX,
    log:
        "results/{campaign}/logs/rig_index/index.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        campaign="{campaign}",
        path=lambda wc: CAMPAIGNS[wc.campaign]["path"],
    script:
        "../scripts/rig_index.py"


@register_targets
def _rig_targets():
    """Every files campaign builds its validated index, so that an empty, missing or
    inconsistent campaign directory fails the build with a named error."""
    return [RIG_INDEX.format(campaign=c) for c in CAMPAIGNS if is_files(c)]


RIG_PKG = pkg(
    "rig/__init__.py",
    "rig/format.py",
    "rig/virtual.py",
    "rig/effects.py",
    "rig/kernel.py",
    "seeds.py",
)


def rig_run_settings(wildcards):
    """Only this run's campaign and temperature settings (editing one temperature, or
    the drags, reruns only the runs that depend on it)."""
    from brakefiv.rig.virtual import run_settings

    return run_settings(
        CAMPAIGNS[wildcards.campaign],
        float(wildcards.temp),
        wildcards.mode,
        float(wildcards.speed),
        int(wildcards.run),
    )


rule rig_run:
    input:
        RIG_PKG,
    output:
        rig=RIG,
        truth=TRUTH,
    log:
        "results/{campaign}/logs/rig_run/T{temp}/{mode}_v{speed}/run{run}.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        settings=rig_run_settings,
        campaign="{campaign}",
        mode="{mode}",
        speed=lambda wc: float(wc.speed),
        run=lambda wc: int(wc.run),
    script:
        "../scripts/rig_run.py"
