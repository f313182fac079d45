# rig stage rules (see common.smk for paths and input functions)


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
