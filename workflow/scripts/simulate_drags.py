"""Rule simulate_drags: calibrated drags of one temperature against the measured drags."""

import brakefiv.runlog
from brakefiv.io import write_netcdf
from brakefiv.simulate.stage import simulate_drags

with brakefiv.runlog.job_log(snakemake.log[0]) as log:  # noqa: F821
    i, p = snakemake.input, snakemake.params  # noqa: F821
    ds = simulate_drags(i.params, list(i.drags), p.cfg, float(p.temp), p.campaign, i.calibration)
    for v, d, fm, fs in zip(
        ds["drag_speed"].values,
        ds["level_difference_db"].values,
        ds["dominant_frequency_exp"].values,
        ds["dominant_frequency_sim"].values,
        strict=True,
    ):
        log.info(
            "T=%s degC, drag %g km/h: level measured - calibrated %.2f dB, f_dom %.1f / %.1f Hz",
            p.temp,
            v,
            d,
            fm,
            fs,
        )
    write_netcdf(ds, snakemake.output[0], compress=4)  # noqa: F821
