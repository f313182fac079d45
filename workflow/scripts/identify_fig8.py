"""Rule identify_fig8: paper A Fig. 8, measured mu-v against the identified curve."""

from brakefiv.figures.identification import fig8
from brakefiv.identify.stage import StageConfig, load_mu_v
from brakefiv.io import read_json
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]):
    cfg = StageConfig.from_dict(snakemake.params.settings)
    temps = snakemake.params.temps
    data = {t: load_mu_v(p, cfg.velocity) for t, p in zip(temps, snakemake.input.conds, strict=True)}
    summaries = {t: read_json(p) for t, p in zip(temps, snakemake.input.summaries, strict=True)}
    fig8(data, summaries, snakemake.output[0])
