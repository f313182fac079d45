"""Measures of the package's structure, from its sources (``ast``; nothing is imported).

Four readings of ``src/brakefiv``, printed as Markdown (``docs/architecture.md`` quotes them):

``lengths``
    Functions and methods longer than ``--limit`` lines (default 80; ``def`` line to last
    line, decorators excluded), outside the compiled kernels. A compiled kernel is a
    function decorated with numba's ``njit``/``jit``/``vectorize``/``guvectorize``/``cfunc``,
    a function passed to one of them (``kernel = njit(_step)``), or a function defined
    inside one of those.
``docs``
    Numpydoc coverage of the public functions that cross a stage: the module-level public
    functions that a workflow script imports (``workflow/scripts/*.py``) or that a module of
    another stage imports. A function passes when its docstring has a ``Parameters`` section
    (if it takes any argument besides ``self``/``cls``) and a ``Returns`` or ``Yields``
    section (if it returns a value: a ``return <value>``/``yield`` in its body, or a
    return annotation other than ``None``).
``all``
    Modules with and without a module-level ``__all__``.
``code``
    A digest of every module's code without its docstrings (``ast.dump`` of the tree with the
    docstrings removed): two trees whose digests agree differ in docstrings and comments only,
    so a documentation-only commit cannot change an output.
``graph``
    The import graph between stages: edges ``A -> B`` (how many import statements of a
    module of ``A`` name a module of ``B``), and edges against the pipeline order
    (a lower stage importing a higher one).

Run from the repository root::

    .venv/bin/python benchmarks/code_structure.py            # all four readings
    .venv/bin/python benchmarks/code_structure.py lengths --limit 80
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "STAGE_ORDER",
    "Module",
    "code_digests",
    "cross_stage_functions",
    "import_edges",
    "long_functions",
    "main",
    "modules",
    "numpydoc_missing",
]

REPO = Path(__file__).resolve().parents[1]
SRC = REPO / "src"
SCRIPTS = REPO / "workflow" / "scripts"
PACKAGE = "brakefiv"
COMPILERS = {"njit", "jit", "vectorize", "guvectorize", "cfunc", "generated_jit", "stencil"}

#: Pipeline order of the stages (lower first); a stage may import only stages before it.
#: Shared modules (``laws``, ``paths``, ``config`` ...) are below every stage. ``paperb``
#: (Paper B's disc and pad models) is a branch of its own that needs only the shared
#: modules; Paper A's brake model reuses its travelling-wave disc, so it sits below
#: ``simulate``. ``figures`` and ``report`` are last.
STAGE_ORDER = (
    "shared",
    "paperb",
    "rig",
    "preprocess",
    "identify",
    "calibrate",
    "simulate",
    "diagnose",
    "figures",
    "report",
    "cli",
)


@dataclass(frozen=True)
class Module:
    """One module of the package: dotted name, file, parsed tree and stage."""

    name: str
    path: Path
    tree: ast.Module

    @property
    def stage(self) -> str:
        return stage_of(self.name)


def stage_of(name: str) -> str:
    """Stage of a dotted module name: its sub-package, ``shared`` for top-level modules,
    ``cli`` for the command line (``brakefiv.__main__``)."""
    parts = name.split(".")
    if len(parts) >= 2 and (SRC / PACKAGE / parts[1]).is_dir():
        return parts[1]
    if parts[-1] == "__main__":
        return "cli"
    return "shared"


def modules(src: Path = SRC) -> list[Module]:
    """Every module of the package under ``src``, parsed."""
    out = []
    for path in sorted((src / PACKAGE).rglob("*.py")):
        rel = path.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out.append(Module(".".join(parts), path, ast.parse(path.read_text(), str(path))))
    return out


def _decorator_name(node: ast.expr) -> str:
    if isinstance(node, ast.Call):
        node = node.func
    if isinstance(node, ast.Attribute):
        return node.attr
    if isinstance(node, ast.Name):
        return node.id
    return ""


def _compiled_names(tree: ast.Module) -> set[str]:
    """Names of functions handed to a numba compiler anywhere in the module."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _decorator_name(node.func) in COMPILERS:
            for arg in node.args:
                if isinstance(arg, ast.Name):
                    names.add(arg.id)
        # njit(sig)(func)
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Call)
            and _decorator_name(node.func.func) in COMPILERS
        ):
            for arg in node.args:
                if isinstance(arg, ast.Name):
                    names.add(arg.id)
    return names


def _functions(tree: ast.AST, prefix: str = "", compiled: bool = False, names=frozenset()):
    """(qualified name, node, compiled) of every function and method, nested ones too."""
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            is_compiled = (
                compiled
                or node.name in names
                or any(_decorator_name(d) in COMPILERS for d in node.decorator_list)
            )
            qual = f"{prefix}{node.name}"
            yield qual, node, is_compiled
            yield from _functions(node, f"{qual}.", is_compiled, names)
        elif isinstance(node, ast.ClassDef):
            yield from _functions(node, f"{prefix}{node.name}.", compiled, names)
        else:
            yield from _functions(node, prefix, compiled, names)


def long_functions(mods: list[Module], limit: int = 80) -> list[tuple[int, str, int, int]]:
    """(lines, "module:function", first line, docstring lines) of the non-compiled functions
    over ``limit`` lines, longest first."""
    out = []
    for mod in mods:
        names = _compiled_names(mod.tree)
        for qual, node, compiled in _functions(mod.tree, names=names):
            length = node.end_lineno - node.lineno + 1
            if not compiled and length > limit:
                parts = mod.path.parts
                rel = Path(*parts[len(parts) - 1 - parts[::-1].index(PACKAGE) + 1 :])
                out.append((length, f"{rel}:{qual}", node.lineno, _docstring_lines(node)))
    return sorted(out, reverse=True)


def _docstring_lines(node: ast.AST) -> int:
    """Lines of a function's docstring (0 without one)."""
    body = getattr(node, "body", [])
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant):
        if isinstance(body[0].value.value, str):
            return body[0].end_lineno - body[0].lineno + 1
    return 0


def _resolve(mod: Module, node: ast.ImportFrom) -> str:
    """Absolute module of a ``from ... import`` statement."""
    if not node.level:
        return node.module or ""
    base = mod.name.split(".")
    if mod.path.name != "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(mod: Module):
    """(imported module, imported name or None) of every import of the package in ``mod``."""
    for node in ast.walk(mod.tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith(PACKAGE):
                    yield alias.name, None
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(mod, node)
            if target.split(".")[0] != PACKAGE:
                continue
            for alias in node.names:
                yield target, alias.name


def _definitions(mods: list[Module]) -> dict[str, dict[str, ast.AST]]:
    """Module -> its module-level functions by name."""
    out = {}
    for mod in mods:
        out[mod.name] = {
            n.name: n for n in mod.tree.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
        }
    return out


def _reexports(mods: list[Module]) -> dict[tuple[str, str], str]:
    """(module, name) -> module that defines the name, for names a module imports from a
    sibling (``from .stage import run`` in an ``__init__``) or names in a lazy table."""
    out = {}
    for mod in mods:
        for node in mod.tree.body:
            if isinstance(node, ast.ImportFrom):
                target = _resolve(mod, node)
                for alias in node.names:
                    out[(mod.name, alias.asname or alias.name)] = (target, alias.name)
            if isinstance(node, (ast.Assign, ast.AnnAssign)) and isinstance(node.value, ast.Dict):
                for k, v in zip(node.value.keys, node.value.values, strict=True):
                    if isinstance(k, ast.Constant) and isinstance(v, ast.Constant):
                        if isinstance(k.value, str) and isinstance(v.value, str):
                            out[(mod.name, k.value)] = (f"{mod.name}.{v.value}", k.value)
    return out


def _where_defined(name: str, module: str, defs, reexports, depth: int = 0) -> str | None:
    if name in defs.get(module, {}):
        return module
    if depth < 5 and (module, name) in reexports:
        target, real = reexports[(module, name)]
        return _where_defined(real, target, defs, reexports, depth + 1)
    return None


def _script_modules() -> list[Module]:
    out = []
    for path in sorted(SCRIPTS.glob("*.py")):
        out.append(Module(f"script.{path.stem}", path, ast.parse(path.read_text(), str(path))))
    return out


def _attribute_uses(mod: Module, aliases: dict[str, str]):
    """(module, attribute) of ``alias.attr`` uses where ``alias`` names a package module."""
    for node in ast.walk(mod.tree):
        if isinstance(node, ast.Attribute):
            chain = []
            cur = node
            while isinstance(cur, ast.Attribute):
                chain.append(cur.attr)
                cur = cur.value
            if isinstance(cur, ast.Name):
                chain.append(cur.id)
                chain.reverse()
                for i in range(len(chain) - 1, 0, -1):
                    head = ".".join(chain[:i])
                    if head in aliases:
                        yield aliases[head] + "".join("." + c for c in chain[i:-1]), chain[-1]
                        break


def cross_stage_functions(mods: list[Module]) -> dict[str, set[str]]:
    """``"module:function"`` of every public module-level function that a workflow script or
    a module of another stage uses, with the users."""
    defs = _definitions(mods)
    reexports = _reexports(mods)
    known = {m.name for m in mods}
    users: dict[str, set[str]] = defaultdict(set)
    for mod in mods + _script_modules():
        aliases = {}
        for node in ast.walk(mod.tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.startswith(PACKAGE):
                        aliases[alias.asname or alias.name] = alias.name
            elif isinstance(node, ast.ImportFrom):
                target = _resolve(mod, node) if mod.name.startswith(PACKAGE) else node.module
                if not target or target.split(".")[0] != PACKAGE:
                    continue
                for alias in node.names:
                    full = f"{target}.{alias.name}"
                    if full in known:
                        aliases[alias.asname or alias.name] = full
        pairs = list(_imports(mod)) if mod.name.startswith(PACKAGE) else []
        if not mod.name.startswith(PACKAGE):
            for node in ast.walk(mod.tree):
                if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(PACKAGE):
                    pairs += [(node.module, a.name) for a in node.names]
        pairs += list(_attribute_uses(mod, aliases))
        for target, name in pairs:
            if name is None or name.startswith("_"):
                continue
            where = _where_defined(name, target, defs, reexports)
            if where is None:
                continue
            user_stage = "workflow" if mod.name.startswith("script.") else mod.stage
            if user_stage == "workflow" or stage_of(where) != user_stage:
                users[f"{where}:{name}"].add(mod.name)
    return users


def _returns_value(node: ast.FunctionDef) -> bool:
    ann = node.returns
    if ann is not None:
        text = ast.unparse(ann)
        return text not in {"None", "NoReturn", "Never"}
    for sub in ast.walk(node):
        if isinstance(sub, (ast.Yield, ast.YieldFrom)):
            return True
        if isinstance(sub, ast.Return) and sub.value is not None:
            return True
    return False


def _takes_arguments(node: ast.FunctionDef) -> bool:
    args = node.args
    names = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
    names = [n for n in names if n not in {"self", "cls"}]
    return bool(names or args.vararg or args.kwarg)


def numpydoc_missing(node: ast.FunctionDef) -> list[str]:
    """Numpydoc sections the function's docstring lacks (``Parameters``, ``Returns``)."""
    doc = ast.get_docstring(node) or ""
    lines = [line.strip() for line in doc.splitlines()]

    def has(*titles: str) -> bool:
        for i, line in enumerate(lines[:-1]):
            if line in titles and set(lines[i + 1]) == {"-"}:
                return True
        return False

    missing = []
    if _takes_arguments(node) and not has("Parameters"):
        missing.append("Parameters")
    if _returns_value(node) and not has("Returns", "Yields"):
        missing.append("Returns")
    return missing


def _report_lengths(mods: list[Module], limit: int) -> None:
    rows = long_functions(mods, limit)
    code = [r for r in rows if r[0] - r[3] > limit]
    print(f"## Functions over {limit} lines outside compiled kernels: {len(rows)}\n")
    print(f"Over {limit} lines without their docstring: {len(code)}.\n")
    print("| lines | of which docstring | function | line |\n|---:|---:|---|---:|")
    for length, name, line, doc in rows:
        print(f"| {length} | {doc} | `{name}` | {line} |")
    print()


def _report_docs(mods: list[Module]) -> None:
    users = cross_stage_functions(mods)
    by_name = {m.name: m for m in mods}
    rows = []
    for key in sorted(users):
        module, name = key.split(":")
        node = next(n for n in by_name[module].tree.body if getattr(n, "name", None) == name)
        rows.append((key, numpydoc_missing(node), sorted(users[key])))
    ok = sum(not missing for _, missing, _ in rows)
    print(f"## Numpydoc on stage-crossing public functions: {ok} of {len(rows)}\n")
    print("| function | missing | used by |\n|---|---|---|")
    for key, missing, who in rows:
        if missing:
            shown = ", ".join(who[:3]) + (" ..." if len(who) > 3 else "")
            print(f"| `{key}` | {', '.join(missing)} | {shown} |")
    print()


def _report_all(mods: list[Module]) -> None:
    without = []
    for mod in mods:
        has = any(
            isinstance(n, (ast.Assign, ast.AnnAssign, ast.AugAssign))
            and any(
                isinstance(t, ast.Name) and t.id == "__all__"
                for t in (n.targets if isinstance(n, ast.Assign) else [n.target])
            )
            for n in mod.tree.body
        )
        if not has:
            without.append(mod.name)
    print(f"## Modules with `__all__`: {len(mods) - len(without)} of {len(mods)}\n")
    for name in without:
        print(f"- `{name}`")
    print()


def import_edges(mods: list[Module]) -> Counter:
    """(importing stage, imported stage) -> number of import statements between them."""
    known = {m.name for m in mods}
    edges: Counter = Counter()
    for mod in mods:
        seen = set()
        for target, name in _imports(mod):
            full = f"{target}.{name}" if name and f"{target}.{name}" in known else target
            if full not in known:
                continue
            seen.add((mod.name, full))
        for _, full in seen:
            a, b = mod.stage, stage_of(full)
            if a != b:
                edges[(a, b)] += 1
    return edges


def _report_graph(mods: list[Module]) -> None:
    edges = import_edges(mods)
    order = {s: i for i, s in enumerate(STAGE_ORDER)}
    upward = [(a, b) for a, b in edges if order[a] < order[b]]
    print(f"## Import graph between stages: {len(edges)} edges, {len(upward)} against the order\n")
    print("| stage | imports (module pairs) |\n|---|---|")
    for stage in STAGE_ORDER:
        out = sorted((b, n) for (a, b), n in edges.items() if a == stage)
        if out:
            print(f"| {stage} | " + ", ".join(f"{b} ({n})" for b, n in out) + " |")
    for a, b in upward:
        print(f"\nagainst the order: {a} -> {b} ({edges[(a, b)]})")
    print()


def code_digests(mods: list[Module]) -> dict[str, str]:
    """Module -> sha256 of its syntax tree without docstrings."""
    import hashlib

    out = {}
    for mod in mods:
        tree = ast.parse(mod.path.read_text())
        for node in ast.walk(tree):
            body = getattr(node, "body", None)
            if (
                isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))
                and body
                and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            ):
                node.body = body[1:] or [ast.Pass()]
        out[mod.name] = hashlib.sha256(ast.dump(tree).encode()).hexdigest()
    return out


def _report_code(mods: list[Module]) -> None:
    digests = code_digests(mods)
    total = __import__("hashlib").sha256("".join(f"{k} {v}\n" for k, v in sorted(digests.items())).encode())
    print(f"## Code without docstrings: {total.hexdigest()}\n")
    for name, digest in sorted(digests.items()):
        print(f"{digest}  {name}")
    print()


def main(argv: list[str] | None = None) -> int:
    """Print the readings named on the command line (all four by default)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", nargs="*", help="lengths, docs, all, graph, code (default: the first four)")
    parser.add_argument("--limit", type=int, default=80)
    args = parser.parse_args(argv)
    mods = modules()
    print(f"{len(mods)} modules, {sum(len(m.path.read_text().splitlines()) for m in mods)} lines\n")
    for what in args.what or ["lengths", "docs", "all", "graph"]:
        if what == "lengths":
            _report_lengths(mods, args.limit)
        elif what == "docs":
            _report_docs(mods)
        elif what == "all":
            _report_all(mods)
        elif what == "code":
            _report_code(mods)
        else:
            _report_graph(mods)
    return 0


if __name__ == "__main__":
    sys.exit(main())
