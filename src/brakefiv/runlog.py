"""Logging for rule scripts: send the log of one job to its ``log:`` file.

Used by the thin adapters in ``workflow/scripts``::

    with job_log(snakemake.log[0]):
        main()

A named error of brakefiv (:class:`brakefiv.errors.BrakefivError`: bad input, bad
config) is written as one line, ``error: brakefiv.errors.<ClassName>: <message>``, to the log and to
stderr, and the job exits with status 1: the user sees what is wrong with which file,
not a traceback. Any other exception is a bug: it is written with its traceback and
re-raised. Either way the job fails and Snakemake removes its outputs.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
import warnings
from collections.abc import Iterator

from brakefiv.errors import BrakefivError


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
    except BrakefivError as exc:
        log.error("error: %s.%s: %s", type(exc).__module__, type(exc).__qualname__, exc)
        raise SystemExit(1) from None
    except BaseException:
        log.exception("job failed")
        raise
    finally:
        for h in handlers:
            h.flush()
