# cluster.smk: what only matters when jobs are submitted to a cluster (docs/cluster.md).
# Include it LAST from the Snakefile, after every stage file.
import os


# Light aggregate, figure and report jobs run on the submitting host instead of
# waiting in the SLURM queue (a rule can also say `localrule: True` itself).
localrules:
    all,


# BRAKEFIV_BENCHMARK=1 gives every rule without its own `benchmark:` one under
# benchmarks/<rule>/<wildcards>.tsv (wall time s, max_rss MB, cpu_time s, ...),
# to measure what `threads:` and `resources:` each rule really needs
# (docs/performance-cluster.md). Off by default: outputs and the DAG are unchanged.
if os.environ.get("BRAKEFIV_BENCHMARK", "") not in ("", "0"):
    for _rule in workflow.rules:
        if _rule.norun or _rule.benchmark is not None or not _rule.output:
            continue
        _name = "_".join(f"{{{w}}}" for w in sorted(_rule.wildcard_names)) or "job"
        _rule.benchmark_modifier = workflow.modifier.path_modifier
        _rule.benchmark = f"benchmarks/{_rule.name}/{_name}.tsv"
