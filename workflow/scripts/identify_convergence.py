"""Rule identify_convergence: best SSR against generation for all GA seeds (beside paper A Fig. 7)."""

from brakefiv.figures.identification import ga_convergence
from brakefiv.io import read_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    temps, n = snakemake.params.temps, int(snakemake.params.seeds)
    files = list(snakemake.input.seeds)
    histories = {
        t: [read_json(p)["history"] for p in files[i * n : (i + 1) * n]] for i, t in enumerate(temps)
    }
    ga_convergence(histories, snakemake.output[0])
