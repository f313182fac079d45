"""``MANIFEST.sha256``: the hash of every output of one results directory.

Two builds of the same config must give identical manifests (issue: determinism).
Logs and benchmark records are excluded: they describe a run, not its results. With
``outputs`` (the workflow's output patterns), a file that no rule of the current workflow
writes (left by an earlier layout of the results, or copied in by hand) is not a result: it is
listed apart (:func:`manifest_lines` returns it) instead of being hashed, so that an
incremental build and a clean build of the same config give the same manifest.
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Sequence
from pathlib import Path

from brakefiv.io import write_text

#: directories under a results/<campaign>/ tree that are not results
EXCLUDED_DIRS = ("logs", "benchmarks")


def sha256_file(path: str | os.PathLike[str], chunk: int = 1 << 20) -> str:
    """SHA-256 hex digest of a file, read in chunks (constant memory)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while block := f.read(chunk):
            h.update(block)
    return h.hexdigest()


def manifest_lines(
    root: str | os.PathLike[str],
    exclude: tuple[str, ...] = (),
    outputs: Sequence[re.Pattern[str]] | None = None,
) -> tuple[list[str], list[str]]:
    """``<sha256>  <relative path>`` for every result file under ``root``, sorted by path.

    Parameters
    ----------
    root
        A results directory, e.g. ``results/paper`` (relative to the working directory, as
        the workflow's output patterns are).
    exclude
        Relative paths (to ``root``) to skip, e.g. the manifest itself.
    outputs
        Patterns of the workflow's outputs (matched against ``root/<relative path>``; a
        directory output's pattern matches every file under it). ``None``: every file is a
        result.

    Returns
    -------
    (lines, unlisted)
        The manifest lines, and the relative paths of the files that match no output
        pattern (not hashed). Hidden files (temporary names of atomic writes) and
        ``EXCLUDED_DIRS`` are skipped.
    """
    root = Path(root)
    lines, unlisted = [], []
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root)
        if not p.is_file() or rel.parts[0] in EXCLUDED_DIRS or str(rel) in exclude:
            continue
        if any(part.startswith(".") for part in rel.parts):
            continue
        if outputs is not None:
            full = (root / rel).as_posix()
            if not any(_matches(pat, full) for pat in outputs):
                unlisted.append(rel.as_posix())
                continue
        lines.append(f"{sha256_file(p)}  {rel.as_posix()}")
    return lines, unlisted


def _matches(pattern: re.Pattern[str], path: str) -> bool:
    """``path`` is the output ``pattern`` or a file under it (a directory output)."""
    if pattern.match(path):
        return True
    parts = path.split("/")
    return any(pattern.match("/".join(parts[:i])) for i in range(len(parts) - 1, 0, -1))


def write_manifest(
    root: str | os.PathLike[str],
    output: str | os.PathLike[str],
    outputs: Sequence[str | re.Pattern[str]] | None = None,
) -> tuple[int, list[str]]:
    """Write the manifest of ``root`` to ``output`` (itself excluded).

    ``outputs``: the workflow's output patterns (regular expressions), see
    :func:`manifest_lines`. Returns the number of files hashed and the unlisted files.
    """
    out = Path(output)
    exclude = (
        (out.relative_to(root).as_posix(),) if out.resolve().is_relative_to(Path(root).resolve()) else ()
    )
    pats = None if outputs is None else [re.compile(p) if isinstance(p, str) else p for p in outputs]
    lines, unlisted = manifest_lines(root, exclude=exclude, outputs=pats)
    write_text(out, "\n".join(lines) + ("\n" if lines else ""))
    return len(lines), unlisted
