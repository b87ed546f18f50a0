"""The command line asks OpenBLAS for one thread, unless the user chose a number; the bench's peer runs with the
user's own environment."""

from __future__ import annotations

import subprocess
import sys

from optim.blas_threads import OPENBLAS_THREADS, SET_BY_OPTIM, limit_for_command_line, users_environment

#: what a child of ``python -m optim``'s process sees (the bench's processes, a sweep's workers)
SHOW = "import os, runpy, sys, optim.cli\n" \
       "optim.cli.main = lambda: print(os.environ.get('OPENBLAS_NUM_THREADS'), 'numpy' in sys.modules) or 0\n" \
       "runpy.run_module('optim', run_name='__main__')\n"


def test_one_thread_is_asked_for_and_marked_as_ours():
    environ: dict[str, str] = {"PATH": "/bin"}
    limit_for_command_line(environ)
    assert environ[OPENBLAS_THREADS] == "1" and environ[SET_BY_OPTIM] == "1"
    assert users_environment(environ) == {"PATH": "/bin"}


def test_a_users_own_value_is_kept_and_passed_on():
    environ = {OPENBLAS_THREADS: "4"}
    limit_for_command_line(environ)
    assert environ == {OPENBLAS_THREADS: "4"}
    assert users_environment(environ) == {OPENBLAS_THREADS: "4"}


def test_python_m_optim_sets_it_before_numpy_is_imported():
    env = users_environment()
    shown = subprocess.run([sys.executable, "-c", SHOW], env=env, capture_output=True, text=True, timeout=60)
    assert shown.stdout.split() == ["1", "False"]
    shown = subprocess.run([sys.executable, "-c", SHOW], env={**env, OPENBLAS_THREADS: "2"}, capture_output=True,
                           text=True, timeout=60)
    assert shown.stdout.split()[0] == "2"
