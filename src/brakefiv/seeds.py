"""Deterministic random streams from config seeds and wildcards.

Every random number of the pipeline comes from :func:`rng`, keyed by the config
seed and the job's identity (campaign, temperature, mode, speed, run, ...). Keys are
hashed with SHA-256, never with Python's salted ``hash``, so the same config gives
bit-identical outputs on every machine and in every job order.
"""

from __future__ import annotations

import hashlib

import numpy as np

__all__ = ["seed_sequence", "rng"]


def _key_int(key: object) -> int:
    digest = hashlib.sha256(repr(key).encode()).digest()
    return int.from_bytes(digest[:8], "little")


def seed_sequence(seed: int, *keys: object) -> np.random.SeedSequence:
    """A SeedSequence from an integer seed and any number of hashable keys."""
    return np.random.SeedSequence([int(seed), *(_key_int(k) for k in keys)])


def rng(seed: int, *keys: object) -> np.random.Generator:
    """Independent PCG64 generator for (seed, *keys).

    ``keys`` are normalised (floats that are integers become ints) so that
    ``rng(1, 20.0)`` and ``rng(1, 20)`` are the same stream.

    Parameters
    ----------
    seed : int
        The config's seed.
    *keys
        What the stream is for (stage, campaign, temperature, ...).

    Returns
    -------
    numpy.random.Generator
        A PCG64 generator independent of every other (seed, keys).
    """
    norm = [int(k) if isinstance(k, float) and k.is_integer() else k for k in keys]
    return np.random.default_rng(seed_sequence(seed, *norm))
