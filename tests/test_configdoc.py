"""config/README.md documents every config key (generated from the schemas)."""

from __future__ import annotations

import re

import pytest
import yaml
from conftest import REPO

from brakefiv import configdoc

SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"
README = REPO / "config" / "README.md"


def _patterns() -> list[re.Pattern[str]]:
    pats = []
    for key in configdoc.documented_keys(SCHEMA):
        rx = re.escape(key).replace(re.escape("<name>"), r"[^.\[\]]+")
        pats.append(re.compile(rx + r"\Z"))
    return pats


def test_generated_table_is_current() -> None:
    text = README.read_text()
    block = text.split(configdoc.BEGIN, 1)[1].split(configdoc.END, 1)[0].strip()
    assert block == configdoc.render_table(SCHEMA), "run: python -m brakefiv.configdoc"


@pytest.mark.parametrize("cfg", ["config/config.yaml", "tests/config/test.yaml"])
def test_every_key_of_the_shipped_configs_is_documented(cfg: str) -> None:
    keys = configdoc.config_keys(yaml.safe_load((REPO / cfg).read_text()))
    pats = _patterns()
    undocumented = sorted(k for k in keys if not any(p.match(k) for p in pats))
    assert not undocumented, undocumented


def test_documented_keys_have_descriptions() -> None:
    used = configdoc.config_keys(yaml.safe_load((REPO / "config" / "config.yaml").read_text()))
    rows = {r[0]: r for r in configdoc.key_rows(SCHEMA)}
    missing = []
    for key, row in rows.items():
        rx = re.compile(re.escape(key).replace(re.escape("<name>"), r"[^.\[\]]+") + r"\Z")
        is_used = any(rx.match(k) for k in used)
        if is_used and not row[4] and not key.endswith("[]"):
            missing.append(key)
    assert not missing, missing
