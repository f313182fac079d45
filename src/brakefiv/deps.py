"""The package modules a rule's script imports, transitively: the rule's code inputs.

Snakemake does not track Python imports, so every rule declares the modules of
``brakefiv`` its script runs as inputs: an edit of one reruns exactly the rules whose
code it is part of. The lists are derived here from the sources (``ast``, no import is
executed, so deriving them at parse time costs milliseconds):

* every ``import brakefiv.x`` / ``from brakefiv.x import y`` of the script, at any depth
  (imports inside functions too: a lazily imported module is still code the job may run);
* relative imports inside the package;
* the ``__init__.py`` of every package on the way (importing ``brakefiv.a.b`` runs
  ``brakefiv/__init__.py`` and ``brakefiv/a/__init__.py``);
* names a package's ``__init__.py`` loads lazily through a module-level dict literal
  ``{"Name": "submodule", ...}`` (the ``__getattr__`` pattern of ``brakefiv.rig`` and
  ``brakefiv.preprocess``);
* then the same for every module found, until nothing new is found.
"""

from __future__ import annotations

import ast
import functools
import os
from pathlib import Path

PACKAGE = "brakefiv"


def _module_file(root: Path, name: str) -> Path | None:
    """File of module ``name`` (dotted, starting with ``brakefiv``) under ``root`` (the src dir)."""
    parts = name.split(".")
    base = root.joinpath(*parts)
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


def _module_name(root: Path, path: Path) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


@functools.cache
def _parse(path: Path, mtime_ns: int) -> ast.Module:
    return ast.parse(path.read_text(), filename=str(path))


def _tree(path: Path) -> ast.Module:
    return _parse(path, path.stat().st_mtime_ns)


def _lazy_names(init: Path) -> dict[str, str]:
    """Name -> submodule of the module-level ``{"Name": "submodule"}`` dicts of a package ``__init__``."""
    out: dict[str, str] = {}
    for node in _tree(init).body:
        value = node.value if isinstance(node, ast.Assign | ast.AnnAssign) else None
        if isinstance(value, ast.Dict):
            for k, v in zip(value.keys, value.values, strict=True):
                if isinstance(k, ast.Constant) and isinstance(v, ast.Constant):
                    if isinstance(k.value, str) and isinstance(v.value, str):
                        out[k.value] = v.value
    return out


def _imported(root: Path, path: Path) -> frozenset[str]:
    """Dotted names of the package modules ``path`` imports (directly)."""
    return _imported_cached(root, path, path.stat().st_mtime_ns)


@functools.cache
def _imported_cached(root: Path, path: Path, mtime_ns: int) -> frozenset[str]:
    is_pkg = path.name == "__init__.py"
    inside = path.is_relative_to(root / PACKAGE)
    here = _module_name(root, path) if inside else ""
    found: set[str] = set()
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == PACKAGE}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if not inside:
                    continue
                parts = here.split(".")
                parts = parts if is_pkg else parts[:-1]
                parts = parts[: len(parts) - (node.level - 1)]
                mod = ".".join([*parts, node.module] if node.module else parts)
            else:
                mod = node.module or ""
            if mod.split(".")[0] != PACKAGE:
                continue
            found.add(mod)
            init = _module_file(root, mod)
            for a in node.names:
                sub = f"{mod}.{a.name}"
                if _module_file(root, sub) is not None:
                    found.add(sub)
                elif init is not None and init.name == "__init__.py":
                    lazy = _lazy_names(init).get(a.name)
                    if lazy and _module_file(root, f"{mod}.{lazy}") is not None:
                        found.add(f"{mod}.{lazy}")
    return frozenset(found)


def module_closure(script: str | os.PathLike[str], src: str | os.PathLike[str]) -> list[str]:
    """Every file of the package that running ``script`` can import, sorted.

    Parameters
    ----------
    script
        A rule's script (or any Python file).
    src
        The directory that holds the package (``<repo>/src``).

    Returns
    -------
    list of str
        Absolute paths of the modules (``.py`` files, ``__init__.py`` included).
    """
    root = Path(src).resolve()
    todo = [Path(script).resolve()]
    seen: set[Path] = set()
    files: set[Path] = set()
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        for name in _imported(root, path):
            parts = name.split(".")
            for i in range(1, len(parts) + 1):  # the packages on the way, then the module
                f = _module_file(root, ".".join(parts[:i]))
                if f is not None and f not in files:
                    files.add(f)
                    todo.append(f)
    return sorted(str(f) for f in files)
