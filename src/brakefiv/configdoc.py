"""Reference of every config key, generated from the JSON schemas.

``config/README.md`` holds a hand-written introduction and, between two marker
lines, the table this module renders from ``workflow/schemas/*.schema.yaml``: one
row per key with its type, allowed range, default and description. A test checks
that the table is current and that every key used in the shipped configs is in it.

Regenerate with ``python -m brakefiv.configdoc`` from the repository root.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "BEGIN",
    "END",
    "key_rows",
    "render_table",
    "update_readme",
    "documented_keys",
    "config_keys",
    "main",
]

BEGIN = "<!-- BEGIN GENERATED KEY TABLE (python -m brakefiv.configdoc) -->"
END = "<!-- END GENERATED KEY TABLE -->"


def _load(path: Path) -> dict[str, Any]:
    return yaml.safe_load(path.read_text())


def _resolve(schema: dict[str, Any], base: Path, root: dict[str, Any]) -> tuple[dict[str, Any], Path, dict]:
    """Follow ``$ref`` (local ``#/$defs/..`` or a sibling file) until a concrete schema."""
    while "$ref" in schema:
        ref = schema["$ref"]
        rest = {k: v for k, v in schema.items() if k != "$ref"}
        if ref.startswith("#/"):
            target: Any = root
            for part in ref[2:].split("/"):
                target = target[part]
        else:
            file, _, frag = ref.partition("#")
            base = base.parent / file
            root = _load(base)
            target = root
            for part in [p for p in frag.strip("/").split("/") if p]:
                target = target[part]
        schema = {**target, **rest}
    return schema, base, root


def _type(s: dict[str, Any]) -> str:
    if "const" in s:
        return f"`{s['const']}`"
    if "enum" in s:
        return " \\| ".join(f"`{v}`" for v in s["enum"])
    t = s.get("type", "")
    if isinstance(t, list):
        t = " or ".join(t)
    return str(t)


def _range(s: dict[str, Any]) -> str:
    parts = []
    for key, sym in (
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
        ("minItems", "items >="),
        ("maxItems", "items <="),
        ("minLength", "length >="),
    ):
        if key in s:
            parts.append(f"{sym} {s[key]}")
    return ", ".join(parts)


def _rows(
    s: dict[str, Any], key: str, base: Path, root: dict[str, Any], out: list[tuple[str, ...]], seen: set[str]
) -> None:
    s, base, root = _resolve(s, base, root)
    branches = [s]
    for k in ("then", "else"):
        if k in s:
            branches.append(_resolve(s[k], base, root)[0])
    for k in ("oneOf", "anyOf", "allOf"):
        for sub in s.get(k, []):
            branches.append(_resolve(sub, base, root)[0])
    props: dict[str, Any] = {}
    for b in branches:
        for name, sub in b.get("properties", {}).items():
            props.setdefault(name, sub)
    if key and key not in seen:
        seen.add(key)
        desc = " ".join(str(s.get("description", "")).split())
        default = s.get("default", "")
        out.append((key, _type(s), _range(s), "" if default == "" else f"`{default}`", desc))
    for name, sub in props.items():
        _rows(sub, f"{key}.{name}" if key else name, base, root, out, seen)
    for pattern, sub in s.get("patternProperties", {}).items():
        m = re.fullmatch(r"\^\(?([\w|]+)\)?\$", pattern)
        names = m.group(1).split("|") if m else ["<name>"]
        for name in names:
            _rows(sub, f"{key}.{name}" if key else name, base, root, out, seen)
    addl = s.get("additionalProperties")
    if isinstance(addl, dict) and addl:
        _rows(addl, f"{key}.<name>", base, root, out, seen)
    items = s.get("items")
    if isinstance(items, dict):
        _rows(items, f"{key}[]", base, root, out, seen)


def key_rows(schema_path: Path) -> list[tuple[str, ...]]:
    """(key, type, range, default, description) for every key the schema knows."""
    root = _load(schema_path)
    out: list[tuple[str, ...]] = []
    _rows(root, "", schema_path, root, out, set())
    return out


def render_table(schema_path: Path) -> str:
    """The Markdown key table."""
    lines = ["| key | type | range | default | description |", "|---|---|---|---|---|"]
    for row in key_rows(schema_path):
        cells = [c.replace("|", "\\|") if i != 1 else c for i, c in enumerate(row)]
        cells[0] = f"`{cells[0]}`"
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def update_readme(readme: Path, schema_path: Path) -> bool:
    """Rewrite the generated block of ``readme``; return True if it changed."""
    text = readme.read_text()
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    new = f"{head}{BEGIN}\n{render_table(schema_path)}\n{END}{tail}"
    if new != text:
        readme.write_text(new)
        return True
    return False


def documented_keys(schema_path: Path) -> set[str]:
    return {r[0] for r in key_rows(schema_path)}


def config_keys(cfg: Any, prefix: str = "", named: tuple[str, ...] = ("campaigns",)) -> set[str]:
    """Dotted keys used in a config mapping, with the schema's placeholders
    (``campaigns.<name>`` for named entries, ``[]`` for list items)."""
    keys: set[str] = set()
    if isinstance(cfg, dict):
        for k, v in cfg.items():
            key = f"{prefix}.{k}" if prefix else str(k)
            if prefix in named:
                key = f"{prefix}.<name>"
            keys.add(key)
            keys |= config_keys(v, key, named)
    elif isinstance(cfg, list):
        for v in cfg:
            if isinstance(v, dict | list):
                keys |= config_keys(v, f"{prefix}[]", named)
    return keys


def main(argv: list[str] | None = None) -> int:
    repo = Path(argv[0]) if argv else Path.cwd()
    schema = repo / "workflow" / "schemas" / "config.schema.yaml"
    changed = update_readme(repo / "config" / "README.md", schema)
    print("config/README.md updated" if changed else "config/README.md is current")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(sys.argv[1:]))
