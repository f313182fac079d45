"""A Snakemake that is imported once, for the suite's many short Snakemake calls.

Most of the suite's Snakemake calls are plans (``snakemake -n``) of about 2 s of CPU, of which
1.1 s is the interpreter start and the import of Snakemake's command line. This server
imports :func:`snakemake.cli.main` once; for each request it forks a child that runs
``main(args)`` exactly as the ``snakemake`` command would (its own process, working
directory, environment and exit status; stdout and stderr to the files the request names),
in a process group of its own, so that a call past its timeout is killed with its jobs.
The server is single-threaded, so forking it is safe, and a child never outlives its call.

Protocol (one JSON object per line): the client writes ``{"args", "cwd", "env", "stdout",
"stderr"}`` on the server's stdin; the server answers ``{"pid"}`` when the child started and
``{"returncode"}`` when it ended. ``tests/conftest.py:run_snakemake`` is the client.
"""

from __future__ import annotations

import json
import os
import sys
import traceback


def _child(req: dict, reply_fd: int) -> int:
    """Run one Snakemake call in this (forked) process; its exit status."""
    code = 1
    try:
        os.setpgid(0, 0)  # its own process group, killed as a whole past the call's timeout
        os.close(reply_fd)
        devnull = os.open(os.devnull, os.O_RDONLY)
        os.dup2(devnull, 0)
        for fd, path in ((1, req["stdout"]), (2, req["stderr"])):
            f = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
            os.dup2(f, fd)
            os.close(f)
        os.chdir(req["cwd"])
        os.environ.clear()
        os.environ.update(req["env"])
        sys.argv = ["snakemake", *req["args"]]
        from snakemake.cli import main

        try:
            main(list(req["args"]))
            code = 0
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    except BaseException:  # noqa: BLE001 - reported on the call's stderr, as a crash would be
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)
    return code  # pragma: no cover


def serve() -> None:
    import snakemake.cli  # noqa: F401 - the import every call shares

    reply = os.fdopen(os.dup(1), "w")
    os.dup2(os.open(os.devnull, os.O_WRONLY), 1)  # stray prints must not reach the protocol
    for line in sys.stdin:
        req = json.loads(line)
        pid = os.fork()
        if pid == 0:
            _child(req, reply.fileno())
        try:
            os.setpgid(pid, pid)  # as the child does: the group exists before the client may kill it
        except OSError:  # the child has already set it (or ended)
            pass
        reply.write(json.dumps({"pid": pid}) + "\n")
        reply.flush()
        _, status = os.waitpid(pid, 0)
        reply.write(json.dumps({"returncode": os.waitstatus_to_exitcode(status)}) + "\n")
        reply.flush()


if __name__ == "__main__":
    serve()
