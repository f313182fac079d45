# cluster.smk: what only matters when jobs are submitted to a cluster (docs/cluster.md).
# Include it LAST from the Snakefile, after every stage file.
import os


# Light aggregate, figure and report jobs run on the submitting host instead of
# waiting in the SLURM queue (a rule can also say `localrule: True` itself; manifest
# and scorecard do). Each of these takes a few seconds and < 300 MB
# (docs/performance-cluster.md); a queue slot and a second Snakemake start-up on a
# node would cost more than the job. A name that no rule has only gives a warning.
localrules:
    all,
    fig_experiment_3,
    fig_experiment_4,
    fig_experiment_5,
    fig_experiment_6,
    identify_table1,
    identify_consistency,
    identify_fig8,
    identify_convergence,
    simulate_paperA_fig10,
    simulate_paperA_fig11,
    simulate_paperA_fig12,
    simulate_paperA_fig13,
    simulate_paperA_fig14,
    simulate_paperA_fig15,
    simulate_stability_map,
    simulate_bifurcation,
    simulate_claims,
    paperb_audit,
    paperb_disc_tables,
    paperb_disc_figures,
    paperb_pad_figures,
    diagnose_figures,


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
