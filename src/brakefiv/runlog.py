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
import resource
import sys
import time
import warnings
from collections.abc import Iterator

from brakefiv.errors import BrakefivError

__all__ = ["job_log", "RESOURCE_PREFIX", "resource_line"]


@contextlib.contextmanager
def job_log(path: str | os.PathLike[str] | None) -> Iterator[logging.Logger]:
    """Route ``logging`` and warnings to ``path`` (and stderr) for one job.

    Parameters
    ----------
    path : str or os.PathLike or None
        The job's log file (None: stderr only).

    Returns
    -------
    Iterator[logging.Logger]
        The package logger, for the ``with`` block.
    """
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
    t0 = time.perf_counter()
    cpu0 = time.process_time()  # the interpreter, Snakemake's wrapper and the script's imports
    try:
        yield log
    except BrakefivError as exc:
        log.error("error: %s.%s: %s", type(exc).__module__, type(exc).__qualname__, exc)
        raise SystemExit(1) from None
    except BaseException:
        log.exception("job failed")
        raise
    finally:
        log.info("%s", resource_line(time.perf_counter() - t0, cpu0))
        for h in handlers:
            h.flush()


RESOURCE_PREFIX = "job resources:"
"""Start of the last line of every job log (:func:`resource_line`); ``benchmarks/run_all.py`` reads it."""


def resource_line(wall: float, cpu_before: float) -> str:
    """One line with the job's exact CPU and memory: the process since its start (interpreter,
    imports and all) plus its waited-for children (forked workers), and the peak resident set.

    ``wall`` is the time spent inside :func:`job_log`, ``cpu_before`` the process's CPU when it
    entered (its start-up: interpreter, Snakemake's script wrapper, the script's module-level
    imports). Snakemake's ``benchmark:`` records sample the CPU once a second and miss the last
    part of short jobs; this line does not.
    """
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_own = own.ru_utime + own.ru_stime
    cpu_kids = kids.ru_utime + kids.ru_stime
    rss_mb = max(own.ru_maxrss, kids.ru_maxrss) / 1024.0  # kB on Linux
    return (
        f"{RESOURCE_PREFIX} cpu_s={cpu_own + cpu_kids:.3f} cpu_self_s={cpu_own:.3f} "
        f"cpu_children_s={cpu_kids:.3f} cpu_before_job_s={cpu_before:.3f} wall_in_job_s={wall:.3f} "
        f"max_rss_mb={rss_mb:.0f}"
    )
