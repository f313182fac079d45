"""Rule identify_convergence: best SSR against generation for all GA seeds (beside paper A Fig. 7)."""

from brakefiv.figures.identification import ga_convergence
from brakefiv.io import read_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    temps, n = snakemake.params.temps, int(snakemake.params.seeds)
    files = list(snakemake.input.seeds)  # one seeds.json (a list of n GA runs) per temperature
    histories = {t: [s["history"] for s in read_json(p)] for t, p in zip(temps, files, strict=True)}
    if any(len(h) != n for h in histories.values()):
        raise ValueError(f"expected {n} seeds per temperature in {files}")
    ga_convergence(histories, snakemake.output[0])
