"""One OpenBLAS thread for the command line: the model's threads are the run's own, and BLAS's pool only costs.

numpy's OpenBLAS starts a pool of threads when numpy is imported — a tenth of a CPU-second before a command has
read its config, on this project's two-core machine — and would run a large matrix product on them. This
project's linear algebra is on batches of small matrices (6 × 6 Jacobians, stiffness and wrench matrices), which
OpenBLAS runs on one thread whatever the pool, while the model's own parallelism is chosen by measurement
(:class:`optim.batch.ThreadChoice`); a second pool could only compete with it, and with the other processes of a
sweep. So ``python -m optim`` asks OpenBLAS for one thread before numpy is imported, unless the user has set
``OPENBLAS_NUM_THREADS`` (their value is kept). Importing :mod:`optim` as a library changes nothing.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping

#: the variable OpenBLAS reads when it is loaded
OPENBLAS_THREADS = "OPENBLAS_NUM_THREADS"
#: set beside it when the value is this module's, not the user's (child processes inherit both)
SET_BY_OPTIM = "_OPTIM_SET_OPENBLAS_NUM_THREADS"


def limit_for_command_line(environ: MutableMapping[str, str] = os.environ) -> None:
    """One OpenBLAS thread unless the user chose a number; call before numpy is imported."""
    if OPENBLAS_THREADS not in environ:
        environ[OPENBLAS_THREADS] = "1"
        environ[SET_BY_OPTIM] = "1"


def users_environment(environ: MutableMapping[str, str] = os.environ) -> dict[str, str]:
    """The environment as the user gave it: without the OpenBLAS limit :func:`limit_for_command_line` added (what
    ``optim bench`` runs its pymoo peer with, as a pymoo user runs it)."""
    copy = dict(environ)
    if copy.pop(SET_BY_OPTIM, None) is not None:
        copy.pop(OPENBLAS_THREADS, None)
    return copy
