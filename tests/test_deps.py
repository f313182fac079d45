"""Code inputs of the rules: derived from what each rule's script imports (brakefiv.deps)."""

from __future__ import annotations

import modulefinder
import sys
from pathlib import Path

import pytest
from conftest import REPO, TEST_CONFIG

from brakefiv.deps import module_closure

SRC = REPO / "src"
PKG = SRC / "brakefiv"


class _PackageFinder(modulefinder.ModuleFinder):
    """modulefinder restricted to the package: an independent (bytecode) reading of the imports."""

    def import_hook(self, name, caller=None, fromlist=None, level=-1):  # noqa: ANN001, ANN201
        if level <= 0 and name.split(".")[0] != "brakefiv":
            return None
        return super().import_hook(name, caller, fromlist, level)


def _found_by_modulefinder(script: Path) -> set[str]:
    finder = _PackageFinder(path=[str(SRC), *sys.path])
    finder.run_script(str(script))
    files = {m.__file__ for m in finder.modules.values() if m.__file__}
    return {str(Path(f).resolve()) for f in files if Path(f).resolve().is_relative_to(PKG.resolve())}


def test_closure_follows_relative_lazy_and_function_level_imports(tmp_path: Path) -> None:
    src = tmp_path / "src"
    pkg = src / "brakefiv"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from . import b\n")
    (pkg / "b.py").write_text("def f():\n    import brakefiv.c\n")
    (pkg / "c.py").write_text("")
    (pkg / "unused.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text('_API = {"Thing": "thing"}\n')
    (pkg / "sub" / "thing.py").write_text("from ..a import x\n")
    (pkg / "sub" / "other.py").write_text("")
    script = tmp_path / "script.py"
    script.write_text("import numpy\nfrom brakefiv.sub import Thing\n")
    got = {Path(p).relative_to(pkg).as_posix() for p in module_closure(script, src)}
    assert got == {"__init__.py", "sub/__init__.py", "sub/thing.py", "a.py", "b.py", "c.py"}


@pytest.fixture(scope="module")
def rules() -> dict[str, object]:
    """Every rule of the workflow (test config), loaded through Snakemake's API."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings, StorageSettings

    with SnakemakeApi(OutputSettings()) as api:
        wf = api.workflow(
            resource_settings=ResourceSettings(cores=1),
            config_settings=ConfigSettings(configfiles=[TEST_CONFIG], replace_workflow_config=True),
            storage_settings=StorageSettings(),
            snakefile=REPO / "Snakefile",
            workdir=REPO,
        )
        return {r.name: r for r in wf._workflow.rules}


def _declared(rule) -> set[str]:  # noqa: ANN001
    return {str(Path(f).resolve()) for f in rule.input if isinstance(f, str) and f.endswith(".py")}


def test_every_module_a_rule_script_imports_is_declared(rules: dict[str, object]) -> None:
    """For every rule with a script, each package module that modulefinder finds the script
    importing (transitively) is an input of the rule: editing it reruns the rule."""
    with_script = {n: r for n, r in rules.items() if r.script is not None}
    assert len(with_script) > 30
    for name, rule in with_script.items():
        script = (Path(rule.basedir.get_path_or_uri(secret_free=True)) / rule.script).resolve()
        found = _found_by_modulefinder(script)
        assert found, (name, script)
        missing = found - _declared(rule)
        assert not missing, (name, sorted(missing))


def test_seeds_module_is_an_input_of_identify_and_diagnose(rules: dict[str, object]) -> None:
    """The drift the issue names: brakefiv/seeds.py is imported by identify and diagnose."""
    seeds = str((PKG / "seeds.py").resolve())
    for name in ("identify_temperature_test", "diagnose", "condition_test_stop"):
        assert seeds in _declared(rules[name]), name
    assert str((PKG / "seeds.py").resolve()) not in _declared(rules["manifest"])
