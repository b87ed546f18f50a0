"""optim.workers: the fork server's workers take the parent's environment; processes exit without the final
garbage collection, and still run their exit handlers."""

from __future__ import annotations

import multiprocessing.forkserver
import os
import subprocess
import sys

from optim.workers import adopt_environment, start_worker_server

#: an exit handler registered before the fast exit runs after it (atexit is last in, first out): it sees the
#: objects frozen, then proves that handlers still run by writing a line
EXIT_PROBE = """
import atexit, gc, sys
atexit.register(lambda: print("frozen at exit:", gc.get_freeze_count() > 10_000, flush=True))
import numpy
from optim.workers import exit_without_final_collection
exit_without_final_collection()
exit_without_final_collection()  # once is enough: a second call registers nothing more
print("frozen before exit:", gc.get_freeze_count() > 0)
"""


def test_a_process_freezes_its_objects_at_exit_and_runs_its_exit_handlers():
    done = subprocess.run([sys.executable, "-c", EXIT_PROBE], capture_output=True, text=True, timeout=120, check=True)
    assert done.stdout.splitlines() == ["frozen before exit: False", "frozen at exit: True"]
    assert done.stderr == ""


def test_the_cli_exits_without_the_final_collection():
    """Every command: ``optim list`` registers the fast exit (the probe's handler, registered first, runs last)."""
    probe = ("import atexit, gc, sys; "
             "atexit.register(lambda: sys.stderr.write(f'frozen {gc.get_freeze_count() > 0}')); "
             "from optim.cli import main; sys.exit(main(['list']))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and "qtt" in done.stdout
    assert done.stderr == "frozen True"


def test_a_worker_adopts_the_parents_environment_whole(monkeypatch):
    monkeypatch.setenv("OPTIM_SERVER_ONLY", "1")  # set in the server, not in the parent: must go
    parent = {key: value for key, value in os.environ.items() if key != "OPTIM_SERVER_ONLY"}
    original = dict(os.environ)
    parent["OPTIM_THREADS"] = "1"
    try:
        adopt_environment(parent)
        assert dict(os.environ) == parent
    finally:
        adopt_environment(original)


def test_workers_are_spawned_where_the_fork_server_cannot_start(monkeypatch):
    def refused() -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(multiprocessing.forkserver, "ensure_running", refused)
    assert start_worker_server().get_start_method() == "spawn"
