"""brakefiv.parallel.fork_map: order, closures, named errors, independence of the worker count."""

from __future__ import annotations

import os

import numpy as np
import pytest

from brakefiv.errors import InputDataError, RigFormatError
from brakefiv.parallel import fork_map
from brakefiv.seeds import rng


def test_results_in_order_and_independent_of_the_worker_count():
    data = np.arange(1000.0)  # a closure over data already in memory, as the jobs use it

    def draw(k: int) -> tuple[int, float, int]:
        return k, float(rng(7, "fork-map-test", k).normal() + data[k]), os.getpid()

    serial = fork_map(draw, range(9), 1)
    forked = fork_map(draw, range(9), 3)
    assert [r[:2] for r in forked] == [r[:2] for r in serial]
    assert {r[2] for r in serial} == {os.getpid()}
    assert os.getpid() not in {r[2] for r in forked}  # really in the workers


def test_named_error_of_a_worker_keeps_its_class_and_message():
    def bad(k: int) -> int:
        if k == 3:
            raise RigFormatError("/data/run3.nc", "variable 'torque' contains NaN")
        return k

    with pytest.raises(RigFormatError, match=r"/data/run3.nc.*'torque' contains NaN") as err:
        fork_map(bad, range(6), 2)
    assert err.value.path == "/data/run3.nc"
    with pytest.raises(InputDataError, match="x.nc: missing"):
        fork_map(lambda k: (_ for _ in ()).throw(InputDataError("x.nc: missing 'rms'")), range(4), 2)


def test_not_reentrant_and_small_inputs_stay_in_process():
    assert fork_map(lambda k: os.getpid(), [1], 4) == [os.getpid()]
    with pytest.raises(RuntimeError, match="not reentrant"):
        fork_map(lambda k: fork_map(abs, [1, 2], 2), [1, 2], 2)
