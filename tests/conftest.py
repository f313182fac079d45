"""Shared fixtures: run the workflow on the small test config and assert on its outputs."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[1]
TEST_CONFIG = REPO / "tests" / "config" / "test.yaml"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def run_snakemake(
    workdir: Path,
    *args: str,
    config: Path | str = TEST_CONFIG,
    check: bool = True,
    cores: int = 2,
    timeout: float = 1800,
) -> subprocess.CompletedProcess[str]:
    """Run the repository's workflow with ``config`` in ``workdir``.

    The config replaces config/config.yaml entirely (``--replace-workflow-config``).
    Returns the completed process; with ``check`` a non-zero exit fails the test
    and shows snakemake's output.
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [
        str(SNAKEMAKE),
        "--snakefile",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(config),
        "--replace-workflow-config",
        "--cores",
        str(cores),
        *args,
    ]
    env = dict(os.environ, PYTHONHASHSEED="0", MPLBACKEND="Agg")
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, env=env, timeout=timeout)
    if check and proc.returncode != 0:
        pytest.fail(
            f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n"
            f"--- stdout ---\n{proc.stdout[-6000:]}\n--- stderr ---\n{proc.stderr[-12000:]}"
        )
    return proc


def files_config(tmp_path: Path, path: Path, name: str = "lab") -> Path:
    """The test config plus a files campaign ``name`` reading ``path``; written to
    ``tmp_path/<name>.yaml``, whose path is returned."""
    import yaml

    cfg = yaml.safe_load(TEST_CONFIG.read_text())
    cfg["campaigns"][name] = {"source": "files", "path": str(path)}
    out = tmp_path / f"{name}.yaml"
    out.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return out


# ------------------------------------------------------------------ background builds
# The large workflow builds of the suite (the session build, the interrupted rebuild, the
# hidden-effect matrices, ...) are independent of one another and of the unit tests. Each
# is registered with @background under the name of the fixture that returns it; when the
# tests are collected, every registered build that a selected test needs starts in its own
# thread (each one a snakemake process, so they run side by side on the cores), and the
# fixture waits for its build's result. A failure of the build fails the tests that use it,
# with the build's output, as if the fixture had run it itself.
_BUILDERS: dict[str, Callable[[Path], Any]] = {}
_STARTED: dict[str, Future] = {}
_POOL = ThreadPoolExecutor(max_workers=8, thread_name_prefix="build")


def background(name: str) -> Callable[[Callable[[Path], Any]], Callable[[Path], Any]]:
    """Register ``builder(workdir) -> result`` as the background build of fixture ``name``."""

    def deco(builder: Callable[[Path], Any]) -> Callable[[Path], Any]:
        _BUILDERS[name] = builder
        return builder

    return deco


def _start(name: str, factory: pytest.TempPathFactory) -> Future:
    if name not in _STARTED:
        _STARTED[name] = _POOL.submit(_BUILDERS[name], factory.mktemp(name))
    return _STARTED[name]


def prebuilt(name: str, factory: pytest.TempPathFactory) -> Any:
    """The result of background build ``name`` (started now if it was not yet)."""
    return _start(name, factory).result()


def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config, items: list) -> None:
    """Run the modules that need no background build first (while the builds run), then
    the others, each module contiguous and in its own order (its module fixtures are set
    up once)."""
    waits = {
        item.module.__name__
        for item in items
        if getattr(item, "module", None) is not None
        and set(getattr(item, "fixturenames", ())) & set(_BUILDERS)
    }
    items.sort(key=lambda item: getattr(getattr(item, "module", None), "__name__", "") in waits)


def pytest_collection_finish(session: pytest.Session) -> None:
    if session.config.option.collectonly:
        return
    wanted = set()
    for item in session.items:
        wanted.update(getattr(item, "fixturenames", ()))
    factory = session.config._tmp_path_factory  # type: ignore[attr-defined]
    for name in _BUILDERS:
        if name in wanted:
            _start(name, factory)


def pytest_sessionfinish(session: pytest.Session) -> None:
    _POOL.shutdown(wait=True, cancel_futures=True)


@background("built")
def _build_test_config(workdir: Path) -> Path:
    run_snakemake(workdir)
    return workdir


@pytest.fixture(scope="session")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Work directory holding a complete build of the small test config."""
    return prebuilt("built", tmp_path_factory)
