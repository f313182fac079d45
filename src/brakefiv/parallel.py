"""Independent steps of one job in forked worker processes (``threads`` of a rule).

A job with several independent, deterministic steps (the GA seeds and per-run fits of one
temperature, the bootstrap resamples of a calibration, the calibrated stops of a
simulation) runs them with :func:`fork_map`. Each step draws only from its own keyed random
stream (:mod:`brakefiv.seeds`), so the results do not depend on the number of workers; the
tests of each user check that.

The workers are forked: they inherit the job's imports and data (the function may be a
closure over arrays already in memory), and only the items and the results cross process
boundaries. A named error of brakefiv raised in a worker is raised again in the job, with
its class and message (so the job fails with the same one-line error as without workers).
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

from brakefiv.errors import BrakefivError

__all__ = ["fork_map"]

T = TypeVar("T")
R = TypeVar("R")

_TASK: Callable[[Any], Any] | None = None
"""The function of the running :func:`fork_map` (inherited by its forked workers)."""


class _Raised:
    """A named error of a worker, carried back as its class and message."""

    def __init__(self, exc: BrakefivError):
        self.cls = type(exc)
        self.message = str(exc)
        self.attrs = dict(vars(exc))

    def reraise(self) -> None:
        exc = self.cls.__new__(self.cls)
        Exception.__init__(exc, self.message)
        vars(exc).update(self.attrs)
        raise exc


def _call(item: Any) -> Any:
    assert _TASK is not None
    try:
        return _TASK(item)
    except BrakefivError as exc:
        return _Raised(exc)


def fork_map(func: Callable[[T], R], items: Iterable[T], workers: int = 1) -> list[R]:
    """``[func(item) for item in items]``, in order, in ``workers`` forked processes.

    ``workers <= 1`` (or fewer than two items) runs in this process. Not reentrant: ``func``
    must not call :func:`fork_map` itself.

    Parameters
    ----------
    func : callable
        Function of one item (must not call :func:`fork_map`).
    items : iterable
        The items.
    workers : int
        Forked processes (<= 1: this process).

    Returns
    -------
    list
        ``func(item)`` for every item, in order.
    """
    global _TASK
    todo = list(items)
    if workers <= 1 or len(todo) < 2:
        return [func(x) for x in todo]
    if _TASK is not None:
        raise RuntimeError("fork_map is not reentrant")
    _TASK = func
    try:
        ctx = multiprocessing.get_context("fork")
        n = min(int(workers), len(todo))
        with ProcessPoolExecutor(max_workers=n, mp_context=ctx) as pool:
            out = list(pool.map(_call, todo, chunksize=max(1, len(todo) // (4 * n))))
    finally:
        _TASK = None
    for r in out:
        if isinstance(r, _Raised):
            r.reraise()
    return out
