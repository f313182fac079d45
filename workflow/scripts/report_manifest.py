"""Rule manifest: hash every output of results/<campaign>/ into MANIFEST.sha256."""

from pathlib import Path

from brakefiv.report.manifest import write_manifest
from brakefiv.runlog import job_log

with job_log(snakemake.log[0]) as log:
    out = Path(snakemake.output[0])
    n, unlisted = write_manifest(out.parent, out, snakemake.params.outputs)
    log.info("hashed %d files under %s", n, out.parent)
    for rel in unlisted:
        log.warning("not a result of this workflow (no rule writes it), not hashed: %s/%s", out.parent, rel)
