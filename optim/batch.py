"""Numeric evaluation of a CasADi model over many (design, operating point) pairs in one call.

The model-once rule (DESIGN.md §3): a model is written once, for one design at one operating
point, as a ``casadi.Function``. The NLP solvers use that graph symbolically; the population-based
solvers evaluate it here, mapped over all columns at once (``Function.map(K, "thread", n)``), and
aggregate in numpy. No Python loop over designs or poses.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.typing import NDArray


def default_threads() -> int:
    """Threads for mapped evaluation: the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def jit_cache_dir() -> Path:
    """Where compiled model functions are kept between runs (``OPTIM_CACHE`` or ~/.cache/optim)."""
    return Path(os.environ.get("OPTIM_CACHE") or Path.home() / ".cache" / "optim") / "jit"


def compiled(function: ca.Function) -> ca.Function:
    """``function`` compiled to C and loaded back (``ca.external``), or ``function`` itself.

    The SX virtual machine evaluates a QTT design-pose in about 8 µs; the same graph as C takes
    about 3 µs (benchmarks: ``optim bench``). The shared library is cached by a hash of the
    function's serialisation, so generations, runs and sweep cases reuse it; it is built with
    ``-ffp-contract=off`` so that it computes the very operations the virtual machine does.
    ``OPTIM_JIT=0`` (or no C compiler) falls back to the virtual machine.
    """
    if os.environ.get("OPTIM_JIT", "1") == "0":
        return function
    compiler = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
    if compiler is None:
        return function
    try:
        key = hashlib.sha256(function.serialize().encode()).hexdigest()[:20]
        name = f"{function.name()}_{key}"
        library = jit_cache_dir() / f"{name}.so"
        if not library.exists():
            library.parent.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryDirectory() as work:
                source = Path(work) / f"{name}.c"
                renamed = ca.Function(name, function.sx_in(), function.call(function.sx_in()),
                                      function.name_in(), function.name_out())
                renamed.generate(source.name, {"with_header": False})
                shutil.move(source.name, source)
                target = Path(work) / f"{name}.so"
                subprocess.run([compiler, "-O2", "-ffp-contract=off", "-fPIC", "-shared", str(source), "-o",
                                str(target), "-lm"], check=True, capture_output=True, timeout=300)
                fd, tmp = tempfile.mkstemp(dir=library.parent, suffix=".so.tmp")
                os.close(fd)
                shutil.copyfile(target, tmp)
                os.replace(tmp, library)  # atomic: concurrent sweep cases never load a half-written file
        return ca.external(name, str(library))
    except (OSError, RuntimeError, subprocess.SubprocessError):
        return function


class BatchFunction:
    """Evaluate ``function`` column-wise over K columns, returning numpy arrays of shape (K, r, c).

    Parameters
    ----------
    function
        A ``casadi.Function`` of one design at one operating point; every input is a column
        vector or matrix of fixed shape.
    n_threads
        Threads for ``Function.map(..., "thread", n)``; default: the available cores.
    """

    def __init__(self, function: ca.Function, n_threads: int | None = None, jit: bool = True) -> None:
        self.function = compiled(function) if jit else function
        self.n_threads = n_threads or default_threads()
        self._maps: dict[int, ca.Function] = {}

    def _mapped(self, k: int) -> ca.Function:
        mapped = self._maps.get(k)
        if mapped is None:
            if self.n_threads > 1 and k > 1:
                mapped = self.function.map(k, "thread", min(self.n_threads, k))
            else:
                mapped = self.function.map(k, "serial")
            if len(self._maps) > 16:  # population sizes repeat; keep the cache small anyway
                self._maps.clear()
            self._maps[k] = mapped
        return mapped

    def __call__(self, *columns: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        """Each input has shape (K, n_in) — one row per evaluation; outputs are (K, r, c).

        Inputs may also be 1-D (shape (n_in,)): they are then the same for every row.
        """
        k = max(np.shape(c)[0] for c in columns if np.ndim(c) == 2)
        args = []
        for index, column in enumerate(columns):
            column = np.asarray(column, dtype=float)
            expected = self.function.size1_in(index) * self.function.size2_in(index)
            if column.ndim == 1:
                column = np.broadcast_to(column, (k, column.size))
            if column.shape != (k, expected):
                raise ValueError(
                    f"{self.function.name()}: input {index} has shape {column.shape}, expected ({k}, {expected})"
                )
            args.append(ca.DM(np.ascontiguousarray(column.T)))
        results = self._mapped(k)(*args)
        if not isinstance(results, (list, tuple)):
            results = [results]
        out = []
        for index, value in enumerate(results):
            rows, cols = self.function.size1_out(index), self.function.size2_out(index)
            # the map concatenates outputs horizontally: (rows, cols*k)
            out.append(np.asarray(value).reshape(rows, k, cols).transpose(1, 0, 2))
        return out


def expand_pairs(
    designs: NDArray[np.float64], points: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """All (design, point) pairs, design-major: row ``i*M + j`` is design i at point j."""
    n, m = designs.shape[0], points.shape[0]
    return np.repeat(designs, m, axis=0), np.tile(points, (n, 1))


def reshape_pairs(values: NDArray[np.float64], n_designs: int) -> NDArray[np.float64]:
    """(N*M, …) → (N, M, …), undoing :func:`expand_pairs`."""
    return values.reshape(n_designs, -1, *values.shape[1:])


__all__: Sequence[str] = ["BatchFunction", "default_threads", "expand_pairs", "reshape_pairs"]
