"""``MANIFEST.sha256``: the hash of every output of one results directory.

Two builds of the same config must give identical manifests (issue: determinism).
Logs and benchmark records are excluded: they describe a run, not its results.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from brakefiv.io import write_text

__all__ = ["EXCLUDED_DIRS", "sha256_file", "manifest_lines", "write_manifest"]

#: directories under a results/<campaign>/ tree that are not results
EXCLUDED_DIRS = ("logs", "benchmarks")


def sha256_file(path: str | os.PathLike[str], chunk: int = 1 << 20) -> str:
    """SHA-256 hex digest of a file, read in chunks (constant memory)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while block := f.read(chunk):
            h.update(block)
    return h.hexdigest()


def manifest_lines(root: str | os.PathLike[str], exclude: tuple[str, ...] = ()) -> list[str]:
    """``<sha256>  <relative path>`` for every result file under ``root``, sorted by path.

    Hidden files (temporary names of atomic writes), ``EXCLUDED_DIRS`` and any
    relative path in ``exclude`` are skipped.
    """
    root = Path(root)
    lines = []
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root)
        if not p.is_file() or rel.parts[0] in EXCLUDED_DIRS or str(rel) in exclude:
            continue
        if any(part.startswith(".") for part in rel.parts):
            continue
        lines.append(f"{sha256_file(p)}  {rel.as_posix()}")
    return lines


def write_manifest(root: str | os.PathLike[str], output: str | os.PathLike[str]) -> int:
    """Write the manifest of ``root`` to ``output`` (which is itself excluded); return the file count.

    Parameters
    ----------
    root : str or os.PathLike
        Results directory.
    output : str or os.PathLike
        ``MANIFEST.sha256`` to write.

    Returns
    -------
    int
        Number of files listed.
    """
    out = Path(output)
    exclude = (
        (out.relative_to(root).as_posix(),) if out.resolve().is_relative_to(Path(root).resolve()) else ()
    )
    lines = manifest_lines(root, exclude=exclude)
    write_text(out, "\n".join(lines) + ("\n" if lines else ""))
    return len(lines)
