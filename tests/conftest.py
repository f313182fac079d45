"""Shared fixtures: run the workflow on the small test config and assert on its outputs."""

from __future__ import annotations

import os

# One BLAS thread for the suite's own process (set before numpy loads; an explicit setting is
# kept). The fits that the tests run in-process (the diagnosis, the calibration) multiply small
# matrices, on which OpenBLAS's second thread only spins: the second rig's diagnoses took 128.6 s
# of CPU with two threads and 65.3 s with one, every document byte-identical
# (docs/performance.md). The workflow's jobs are unaffected: Snakemake sets each job's
# OPENBLAS_NUM_THREADS to the rule's threads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import shutil  # noqa: E402
import subprocess
import sys
import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[1]
TEST_CONFIG = REPO / "tests" / "config" / "test.yaml"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def snakemake_cmd(workdir: Path, *args: str, config: Path | str = TEST_CONFIG) -> list[str]:
    """The ``snakemake`` command of the repository's workflow in ``workdir``, with ``config``
    replacing config/config.yaml entirely (``--replace-workflow-config``)."""
    return [
        str(SNAKEMAKE),
        "--snakefile",
        str(REPO / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        str(config),
        "--replace-workflow-config",
        *args,
    ]


def snakemake_env() -> dict[str, str]:
    """The environment of the suite's Snakemake calls (fixed hash seed, Agg backend)."""
    return dict(os.environ, PYTHONHASHSEED="0", MPLBACKEND="Agg")


#: scales the time limits of the suite's Snakemake calls (``BRAKEFIV_TEST_TIMEOUT_FACTOR``, default 1):
#: the limits hold on an idle 2-core machine; a machine loaded by other work may need more
TIMEOUT_FACTOR = float(os.environ.get("BRAKEFIV_TEST_TIMEOUT_FACTOR", "1"))


def _run_group(cmd: list[str], env: dict[str, str], timeout: float) -> subprocess.CompletedProcess[str]:
    """``subprocess.run`` of ``cmd`` in its own process group; past ``timeout`` the whole group
    (Snakemake and its jobs) is killed, so that no job outlives its call."""
    import signal

    with subprocess.Popen(
        cmd,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
    ) as proc:
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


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
    and shows snakemake's output. Past ``timeout`` seconds (times ``TIMEOUT_FACTOR``) the
    call and its jobs are killed (``subprocess.TimeoutExpired``).
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = snakemake_cmd(workdir, "--cores", str(cores), *args, config=config)
    env = snakemake_env()
    timeout *= TIMEOUT_FACTOR
    if getattr(_LOCAL, "nice", 0) == 0 and threading.current_thread() is threading.main_thread():
        proc = _SERVER.run(cmd, env, timeout)
    else:
        proc = _run_group(niced(cmd), env, timeout)
    if check and proc.returncode != 0:
        pytest.fail(
            f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n"
            f"--- stdout ---\n{proc.stdout[-6000:]}\n--- stderr ---\n{proc.stderr[-12000:]}"
        )
    return proc


class _SnakemakeServer:
    """Client of ``tests/snakemake_server.py``: the tests' own Snakemake calls (main thread)
    run in children forked from one process that imported Snakemake once (1.1 s of CPU saved
    per call). Same arguments, working directory, environment, output and exit status as
    ``subprocess.run`` of the ``snakemake`` command."""

    def __init__(self) -> None:
        self._proc: subprocess.Popen[bytes] | None = None
        self._buf = b""
        self._lock = threading.Lock()

    def _start(self) -> subprocess.Popen[bytes]:
        if self._proc is None or self._proc.poll() is not None:
            self._proc = subprocess.Popen(
                [sys.executable, str(REPO / "tests" / "snakemake_server.py")],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                bufsize=0,
                cwd=REPO,
                env=snakemake_env(),
            )
            self._buf = b""
        return self._proc

    def _reply(self, proc: subprocess.Popen[bytes], timeout: float | None) -> dict[str, int]:
        """The server's next line (unbuffered reads, so that ``select`` sees every byte)."""
        import json
        import select
        import time

        assert proc.stdout is not None
        fd = proc.stdout.fileno()
        deadline = None if timeout is None else time.monotonic() + timeout
        while b"\n" not in self._buf:
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            if not select.select([fd], [], [], left)[0]:
                raise TimeoutError
            chunk = os.read(fd, 4096)
            if not chunk:
                raise RuntimeError(f"tests/snakemake_server.py ended (status {proc.wait()})")
            self._buf += chunk
        line, self._buf = self._buf.split(b"\n", 1)
        return json.loads(line)

    def run(self, cmd: list[str], env: dict[str, str], timeout: float) -> subprocess.CompletedProcess[str]:
        import json
        import signal
        import tempfile

        with self._lock, tempfile.TemporaryDirectory(prefix="smk-call-") as tmp:
            out, err = Path(tmp) / "stdout", Path(tmp) / "stderr"
            proc = self._start()
            assert proc.stdin is not None
            req = {"args": cmd[1:], "cwd": str(REPO), "env": env, "stdout": str(out), "stderr": str(err)}
            try:
                data = memoryview((json.dumps(req) + "\n").encode())
                while data:  # a raw pipe may take part of a write
                    data = data[proc.stdin.write(data) :]
                pid = self._reply(proc, 60)["pid"]
                try:
                    code = self._reply(proc, timeout)["returncode"]
                except TimeoutError:
                    os.killpg(pid, signal.SIGKILL)  # the call's own group: Snakemake and its jobs
                    self._reply(proc, 60)
                    raise subprocess.TimeoutExpired(cmd, timeout) from None
            except BaseException:
                # the protocol may be out of step (interrupt, timeout): start a new server next time
                proc.kill()
                proc.wait()
                self._proc = None
                raise
            text = {p: p.read_text(errors="replace") if p.exists() else "" for p in (out, err)}
            return subprocess.CompletedProcess(cmd, code, text[out], text[err])

    def close(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            assert self._proc.stdin is not None
            self._proc.stdin.close()
            self._proc.wait(timeout=60)


_SERVER = _SnakemakeServer()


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
#
# Priorities (CPU scheduling only, never results): the tests themselves run one after the
# other in this process, so they keep the default priority; a background build's processes
# run at its ``nice`` level, so the builds take the CPU the tests leave. The builds most
# tests wait for (the session build) have the smaller level; modules run in the order of
# the largest level among the builds they wait for (build-free modules first).
_BUILDERS: dict[str, Callable[[Path], Any]] = {}
_NICE: dict[str, int] = {}
_STARTED: dict[str, Future] = {}
_POOL = ThreadPoolExecutor(max_workers=8, thread_name_prefix="build")
_LOCAL = threading.local()
_NICE_BIN = shutil.which("nice")


def niced(cmd: list[str]) -> list[str]:
    """``cmd`` at the nice level of the background build running in this thread (if any)."""
    level = getattr(_LOCAL, "nice", 0)
    return [_NICE_BIN, "-n", str(level), *cmd] if level and _NICE_BIN else list(cmd)


def background(name: str, nice: int = 10) -> Callable[[Callable[[Path], Any]], Callable[[Path], Any]]:
    """Register ``builder(workdir) -> result`` as the background build of fixture ``name``,
    its processes run at ``nice`` (see above)."""

    def deco(builder: Callable[[Path], Any]) -> Callable[[Path], Any]:
        _BUILDERS[name] = builder
        _NICE[name] = nice
        return builder

    return deco


def _run_build(name: str, workdir: Path) -> Any:
    _LOCAL.nice = _NICE[name]
    try:
        return _BUILDERS[name](workdir)
    finally:
        _LOCAL.nice = 0


def _start(name: str, factory: pytest.TempPathFactory) -> Future:
    if name not in _STARTED:
        _STARTED[name] = _POOL.submit(_run_build, name, factory.mktemp(name))
    return _STARTED[name]


def prebuilt(name: str, factory: pytest.TempPathFactory) -> Any:
    """The result of background build ``name`` (started now if it was not yet)."""
    return _start(name, factory).result()


def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config, items: list) -> None:
    """Run the modules that need no background build first (while the builds run), then
    the others by the largest nice level of the builds they wait for, each module contiguous
    and in its own order (its module fixtures are set up once)."""
    rank: dict[str, int] = {}
    for item in items:
        module = getattr(getattr(item, "module", None), "__name__", "")
        levels = [_NICE[n] + 1 for n in set(getattr(item, "fixturenames", ())) & set(_BUILDERS)]
        rank[module] = max([rank.get(module, 0), *levels])
    items.sort(key=lambda item: rank[getattr(getattr(item, "module", None), "__name__", "")])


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
    _SERVER.close()


@background("built", nice=5)
def _build_test_config(workdir: Path) -> Path:
    run_snakemake(workdir)
    return workdir


@pytest.fixture(scope="session")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Work directory holding a complete build of the small test config."""
    return prebuilt("built", tmp_path_factory)
