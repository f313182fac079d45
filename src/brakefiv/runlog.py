"""Logging for rule scripts: send the log of one job to its ``log:`` file.

Used by the thin adapters in ``workflow/scripts``::

    with job_log(snakemake.log[0]):
        main()

Exceptions are written with their traceback to the log and re-raised, so the
job fails with the named error and Snakemake removes its outputs.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
import warnings
from collections.abc import Iterator


@contextlib.contextmanager
def job_log(path: str | os.PathLike[str] | None) -> Iterator[logging.Logger]:
    """Route ``logging`` and warnings to ``path`` (and stderr) for one job."""
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if path:
        os.makedirs(os.path.dirname(os.fspath(path)) or ".", exist_ok=True)
        handlers.append(logging.FileHandler(path, mode="w"))
    logging.basicConfig(
        level=logging.INFO, format="%(levelname)s %(name)s: %(message)s", handlers=handlers, force=True
    )
    logging.captureWarnings(True)
    warnings.simplefilter("default")
    log = logging.getLogger("brakefiv")
    try:
        yield log
    except BaseException:
        log.exception("job failed")
        raise
    finally:
        for h in handlers:
            h.flush()
