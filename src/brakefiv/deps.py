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

import functools
import os
import re
from pathlib import Path

__all__ = ["PACKAGE", "module_closure"]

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


_STRING = re.compile(r"(\"\"\"|\'\'\')(?:.|\n)*?\1")
_IMPORT = re.compile(
    r"^[ \t]*(?:from[ \t]+(\.*[\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n#;]*)|import[ \t]+([^\n#;]+))",
    re.M,
)
_LAZY = re.compile(r"[\"'](\w+)[\"']\s*:\s*[\"'](\w+)[\"']")


@functools.cache
def _statements(path: Path, mtime_ns: int) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """(module, names) of every import statement of a file: ``("x.y", ())`` for
    ``import x.y``, ``(".x", ("a", "b"))`` for ``from .x import a, b``.

    A regular expression over the source without its triple-quoted strings (docstrings):
    about a hundred times faster than :func:`ast.parse`, which keeps the workflow's parse
    cheap; ``tests/test_deps.py`` checks the result against :mod:`modulefinder`.
    """
    text = _STRING.sub("", path.read_text())
    out = []
    for mod, names, plain in _IMPORT.findall(text):
        if plain:
            for part in plain.split(","):
                name = part.split(" as ")[0].strip()
                if name:
                    out.append((name, ()))
        else:
            items = names.strip("()").replace("\\", " ").replace("\n", " ").split(",")
            out.append((mod, tuple(n.split(" as ")[0].strip() for n in items if n.strip())))
    return tuple(out)


def _lazy_names(init: Path) -> dict[str, str]:
    """Name -> submodule of ``{"Name": "submodule"}`` dict entries of a package ``__init__``
    (the lazy ``__getattr__`` API of ``brakefiv.rig`` and ``brakefiv.preprocess``)."""
    return dict(_LAZY.findall(_STRING.sub("", init.read_text())))


def _imported(root: Path, path: Path) -> frozenset[str]:
    """Dotted names of the package modules ``path`` imports (directly)."""
    return _imported_cached(root, path, path.stat().st_mtime_ns)


@functools.cache
def _imported_cached(root: Path, path: Path, mtime_ns: int) -> frozenset[str]:
    is_pkg = path.name == "__init__.py"
    inside = path.is_relative_to(root / PACKAGE)
    here = _module_name(root, path) if inside else ""
    found: set[str] = set()
    for mod, names in _statements(path, mtime_ns):
        if not names:  # import x.y
            if mod.split(".")[0] == PACKAGE:
                found.add(mod)
            continue
        level = len(mod) - len(mod.lstrip("."))
        if level:
            if not inside:
                continue
            parts = here.split(".")
            parts = parts if is_pkg else parts[:-1]
            parts = parts[: len(parts) - (level - 1)]
            rest = mod[level:]
            mod = ".".join([*parts, rest] if rest else parts)
        if mod.split(".")[0] != PACKAGE:
            continue
        found.add(mod)
        init = _module_file(root, mod)
        for name in names:
            sub = f"{mod}.{name}"
            if _module_file(root, sub) is not None:
                found.add(sub)
            elif init is not None and init.name == "__init__.py":
                lazy = _lazy_names(init).get(name)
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
