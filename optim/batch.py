"""Numeric evaluation of a CasADi model over many (design, operating point) pairs in one call.

The model-once rule (docs/design.md §3): a model is written once, for one design at one operating
point, as a ``casadi.Function``. The NLP solvers use that graph symbolically; the population-based
solvers evaluate it here, mapped over all columns at once (``Function.map(K, "thread", n)``), and
aggregate in numpy. No Python loop over designs or poses.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from optim.atomic import atomic_path, atomic_write_text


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
    ``-ffp-contract=off`` so that it computes the very operations the virtual machine does, and
    loaded only while it hashes to the digest recorded beside it (:func:`_cached_intact`).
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
        if not _cached_intact(library):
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
                built = target.read_bytes()
                with atomic_path(library) as tmp:  # concurrent sweep cases never load a half-written file
                    tmp.write_bytes(built)
                atomic_write_text(_digest_path(library), hashlib.sha256(built).hexdigest() + "\n")
        return ca.external(name, str(library))
    except (OSError, RuntimeError, subprocess.SubprocessError):
        return function


def _digest_path(library: Path) -> Path:
    return library.with_name(library.name + ".sha256")


def _cached_intact(library: Path) -> bool:
    """Whether ``library`` is in the cache as it was built: its SHA-256 is the one recorded beside it.

    Loading a damaged shared library (say, truncated by a full disk) kills the process with SIGBUS
    and no message, and would on every later run; so a library is loaded only if it hashes to the
    digest written after it was built. A missing digest means the library is being written by
    another process or predates the digests: it is built again, silently. A mismatch is reported
    in one line and the library rebuilt.
    """
    digest = _digest_path(library)
    if not library.is_file() or not digest.is_file():
        return False
    recorded = digest.read_text(encoding="utf-8").strip()
    if hashlib.sha256(library.read_bytes()).hexdigest() == recorded:
        return True
    print(f"note: {library}: the cached compiled model is damaged (its sha256 is not the one recorded beside it); "
          "rebuilding it", file=sys.stderr, flush=True)
    return False


#: most columns evaluated by one mapped function (see :meth:`BatchFunction.__call__`)
MAP_CHUNK = 32768


class BatchFunction:
    """Evaluate ``function`` column-wise over K columns, returning numpy arrays of shape (K, r, c).

    Parameters
    ----------
    function
        A ``casadi.Function`` of one design at one operating point; every input is a column
        vector or matrix of fixed shape.
    n_threads
        Kept for the map's parallelisation; CasADi's thread map gives no speed-up here (measured,
        BENCHMARKS.md), so the map is serial and the speed comes from compiled C and zero-copy
        buffers.
    jit
        Compile the function to C (:func:`compiled`).

    The mapped function is evaluated through CasADi's ``Function.buffer()``: numpy arrays are
    handed over as memory views, no ``DM`` is built (building and converting DMs cost more than
    the model itself). An input given 1-D is shared by every column (CasADi ``reduce_in``).
    """

    def __init__(self, function: ca.Function, n_threads: int | None = None, jit: bool = True) -> None:
        self.function = compiled(function) if jit else function
        self.n_threads = n_threads or default_threads()
        self._maps: dict[tuple[int, tuple[int, ...]], ca.Function] = {}

    def _mapped(self, k: int, shared: tuple[int, ...]) -> ca.Function:
        key = (k, shared)
        mapped = self._maps.get(key)
        if mapped is None:
            mapped = self.function.map(f"{self.function.name()}_map", "serial", k, list(shared), [])
            if len(self._maps) > 16:  # population sizes repeat; keep the cache small anyway
                self._maps.clear()
            self._maps[key] = mapped
        return mapped

    def __call__(self, *columns: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        """Each input has shape (K, n_in) — one row per evaluation; outputs are (K, r, c).

        Inputs may also be 1-D (shape (n_in,)): they are then the same for every row.
        """
        k = max(np.shape(c)[0] for c in columns if np.ndim(c) == 2)
        shared = tuple(i for i, c in enumerate(columns) if np.ndim(c) == 1)
        args = []
        for index, column in enumerate(columns):
            # casadi is column-major: a (n_in, K) matrix is, in memory, a C-contiguous (K, n_in) array
            column = np.ascontiguousarray(column, dtype=float)
            expected = self.function.size1_in(index) * self.function.size2_in(index)
            if column.shape != ((expected,) if index in shared else (k, expected)):
                raise ValueError(
                    f"{self.function.name()}: input {index} has shape {column.shape}, expected ({k}, {expected})"
                )
            args.append(column)
        out = [np.empty((k, self.function.size2_out(i), self.function.size1_out(i)))
               for i in range(self.function.n_out())]
        # Columns are independent, so they are evaluated in chunks of at most MAP_CHUNK: building a
        # map costs time and memory in proportion to its size (its output sparsity), 11 s for the
        # 1.45 M columns of 10 000 cable layouts × 145 poses, against 0.1 s for the chunks.
        for start in range(0, k, MAP_CHUNK):
            stop = min(start + MAP_CHUNK, k)
            mapped = self._mapped(stop - start, shared)
            chunk = [arg if index in shared else arg[start:stop] for index, arg in enumerate(args)]
            if not all(mapped.sparsity_out(i).is_dense() for i in range(mapped.n_out())):
                for result, value in zip(out, self._call_dm(mapped, chunk, shared, stop - start), strict=True):
                    result[start:stop] = value.transpose(0, 2, 1)
                continue
            buffer, evaluate = mapped.buffer()
            for index, arg in enumerate(chunk):
                buffer.set_arg(index, memoryview(arg))
            for index, result in enumerate(out):
                buffer.set_res(index, memoryview(result[start:stop]))
            evaluate()
        return [result.transpose(0, 2, 1) for result in out]

    def _call_dm(self, mapped: ca.Function, args, shared, k: int) -> list[NDArray[np.float64]]:
        """The plain call, for functions with sparse outputs."""
        results = mapped(*[ca.DM(a if i in shared else a.T) for i, a in enumerate(args)])
        if not isinstance(results, (list, tuple)):
            results = [results]
        out = []
        for index, value in enumerate(results):
            rows, cols = self.function.size1_out(index), self.function.size2_out(index)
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
