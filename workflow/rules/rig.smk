# rig stage rules (see common.smk for paths and input functions)
from brakefiv.rig.format import entry_fingerprints, usable_rig_files
from brakefiv.rig.settings import run_settings

# Fill the virtual-rig defaults of campaign.schema.yaml into every synthetic campaign
# (snakemake's validate does not set defaults through the $ref of config.schema.yaml).
for _name, _campaign in CAMPAIGNS.items():
    if _campaign["source"] == "synthetic":
        validate(_campaign, "../schemas/campaign.schema.yaml")


# A checkpoint: a files campaign's conditions and runs are read from the index it writes
# (common.smk, files_index), so that parsing the workflow only lists the directory.
checkpoint rig_index:
    input:
        # only the entries that can be read: the job names the others (a dangling link
        # or a loop among the inputs would stop the DAG of every campaign)
        lambda wc: usable_rig_files(CAMPAIGNS[wc.campaign]["path"]),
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
        # every entry of the directory by name, size and modification and change times (a
        # stat, no file opened): a file replaced by an older copy, or a new entry that is
        # not read, reruns the index, which identifies each run by its content digest
        entries=lambda wc: entry_fingerprints(CAMPAIGNS[wc.campaign]["path"]),
        settings=PRE_SETTINGS,
        plausibility=config["preprocess"].get("plausibility", {}),
        accept=lambda wc: CAMPAIGNS[wc.campaign].get("accept", {}),
        temperature_tolerance=temperature_tolerance(),
    script:
        "../scripts/rig_index.py"


# Every files campaign builds its validated index, so that an empty, missing or
# inconsistent campaign directory fails the build with a named error.
register_targets(
    lambda campaigns: [RIG_INDEX.format(campaign=c) for c in campaigns if is_files(c)]
)


# Truth side: the pad mode's linear stability under the campaign's own friction laws
# (docs/virtual-rig.md, "Self-excitation"); only tests and docs read it.
rule rig_stability:
    output:
        "results/{campaign}/truth/pad_stability.csv",
    log:
        "results/{campaign}/logs/rig_stability/stability.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        campaign=lambda wc: {
            k: CAMPAIGNS[wc.campaign][k]
            for k in ("rig", "stops", "scatter", "temperatures")
        },
    script:
        "../scripts/rig_stability.py"


register_targets(
    lambda campaigns: [
        f"results/{c}/truth/pad_stability.csv"
        for c in campaigns
        if CAMPAIGNS[c]["source"] == "synthetic"
    ]
)
