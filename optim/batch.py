"""Numeric evaluation of a CasADi model over many (design, operating point) pairs in one call.

The model-once rule (docs/design.md §3): a model is written once, for one design at one operating
point, as a ``casadi.Function``. The NLP solvers use that graph symbolically; the population-based
solvers evaluate it here over all (design, point) columns at once — compiled to C, in a C loop over
the columns shared out to the cores (:class:`BatchFunction`) — and aggregate in numpy. No Python loop
over designs or poses.
"""

from __future__ import annotations

import ctypes
import hashlib
import itertools
import os
import subprocess
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from optim.jit_cache import c_compiler, compile_note, is_intact, jit_cache_dir, store, write_c_source
from optim.timing import cores


def default_threads() -> int:
    """Threads for mapped evaluation: the cores this process may use."""
    return cores()


#: appended to every generated model: one call evaluates n columns in C, so that no Python runs per column
#: and ctypes can release the GIL while it runs (threads then share the columns, :class:`BatchFunction`).
#: Inputs and outputs are dense column blocks; a step of 0 shares one block with every column.
COLUMN_LOOP_C = r"""
#include <stdlib.h>
CASADI_SYMBOL_EXPORT int {name}_columns(long long n, const casadi_real** in, const long long* in_step,
                                        casadi_real** out, const long long* out_step) {{
  casadi_int sz_arg, sz_res, sz_iw, sz_w, i, j, n_in = {name}_n_in(), n_out = {name}_n_out();
  const casadi_real** arg; casadi_real** res; casadi_int* iw; casadi_real* w; int flag = 0;
  if ({name}_work(&sz_arg, &sz_res, &sz_iw, &sz_w)) return 1;
  arg = (const casadi_real**) malloc(sizeof(*arg) * (sz_arg > n_in ? sz_arg : n_in));
  res = (casadi_real**) malloc(sizeof(*res) * (sz_res > n_out ? sz_res : n_out));
  iw = (casadi_int*) malloc(sizeof(*iw) * (sz_iw > 0 ? sz_iw : 1));
  w = (casadi_real*) malloc(sizeof(*w) * (sz_w > 0 ? sz_w : 1));
  if (!arg || !res || !iw || !w) flag = 2;
  for (i = 0; i < n && !flag; ++i) {{
    for (j = 0; j < n_in; ++j) arg[j] = in[j] + i * in_step[j];
    for (j = 0; j < n_out; ++j) res[j] = out[j] + i * out_step[j];
    flag = {name}(arg, res, iw, w, 0);
  }}
  free(arg); free(res); free(iw); free(w);
  return flag;
}}
"""
#: part of the cache key: a library built before the column loop existed is not taken for one with it
BUILD_VERSION = "columns-1"
#: compile time [s] per character of a function's serialisation at -O2, measured on a free core of a 2-core
#: host (qtt's 0.52 M characters in 2.1 s, fast_panel's 0.56 M in 2.4 s, fast_cable's 0.08 M in 0.3 s)
COMPILE_SECONDS_PER_CHARACTER = 4e-6


def compiled_library(function: ca.Function) -> tuple[str, Path] | None:
    """``function`` compiled to C (with :data:`COLUMN_LOOP_C`) as a cached shared library: (symbol name, path).

    The SX virtual machine evaluates a QTT design-pose in about 8 µs; the same graph as C takes
    about 3 µs (benchmarks: ``optim bench``). The shared library is cached by a hash of the
    function's serialisation, so generations, runs and sweep cases reuse it; it is built with
    ``-ffp-contract=off`` so that it computes the very operations the virtual machine does (the two
    agree to the bit), and loaded only while it hashes to the digest recorded beside it
    (:func:`optim.jit_cache.is_intact`). A build says so first, in one line on stderr with an estimate of its
    time (:func:`optim.jit_cache.compile_note`, :func:`compile_estimate`). None when ``OPTIM_JIT=0``, no C
    compiler is found or the build fails: then the virtual machine evaluates, with the same numbers, slower.
    """
    compiler = c_compiler()
    if compiler is None:
        return None
    try:
        serialized = function.serialize()
        key = hashlib.sha256((BUILD_VERSION + serialized).encode()).hexdigest()[:20]
        name = f"{function.name()}_{key}"
        library = jit_cache_dir() / f"{name}.so"
        if not is_intact(library):
            compile_note("model", f"the model {function.name()} to C (once, {compile_estimate(len(serialized))})")
            with tempfile.TemporaryDirectory() as work:
                source = write_c_source(function, name, Path(work))
                with source.open("a", encoding="utf-8") as handle:
                    handle.write(COLUMN_LOOP_C.format(name=name))
                target = Path(work) / f"{name}.so"
                subprocess.run([compiler, "-O2", "-ffp-contract=off", "-fPIC", "-shared", str(source), "-o",
                                str(target), "-lm"], check=True, capture_output=True, timeout=300)
                store(library, target.read_bytes())
        return name, library
    except (OSError, RuntimeError, subprocess.SubprocessError):
        return None


def compile_estimate(characters: int) -> str:
    """How long compiling a function of ``characters`` serialised characters takes, in words for a note."""
    seconds = characters * COMPILE_SECONDS_PER_CHARACTER
    return "a few seconds" if seconds < 5 else f"about {seconds:.0f} s"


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
        Threads sharing the columns of one call (default: the cores this process may use, or
        ``OPTIM_THREADS``). Only the compiled column loop runs in threads.
    jit
        Compile the function to C (:func:`compiled_library`).

    Compiled, the columns are evaluated by the library's own C loop (:data:`COLUMN_LOOP_C`) called
    through ctypes, which releases the GIL: the columns are split into ``n_threads`` contiguous
    blocks, one per thread. Every column runs the very same compiled code whichever thread takes
    it, so the numbers do not depend on the thread count. (CasADi's ``map(…, "thread")`` and its
    buffers hold the GIL or start threads per call, and gave no speed-up, BENCHMARKS.md.)
    Uncompiled, the mapped function is evaluated through CasADi's ``Function.buffer()``: numpy
    arrays are handed over as memory views, no ``DM`` is built. An input given 1-D is shared by
    every column (CasADi ``reduce_in``).
    """

    def __init__(self, function: ca.Function, n_threads: int | None = None, jit: bool = True) -> None:
        self._given = (function, n_threads, jit)
        built = compiled_library(function) if jit else None
        self.function = function
        self._columns = None
        if built is not None:
            try:
                self.function = ca.external(built[0], str(built[1]))
                self._columns = _column_loop(built[1], built[0], function)
            except (RuntimeError, OSError, AttributeError):
                self.function, self._columns = function, None
        self.n_threads = n_threads or int(os.environ.get("OPTIM_THREADS") or 0) or default_threads()
        # threads chosen by measurement unless the caller or OPTIM_THREADS fixed them (ThreadChoice)
        fixed = bool(n_threads or os.environ.get("OPTIM_THREADS"))
        self._threads = ThreadChoice(self.n_threads) if self.n_threads > 1 and not fixed else None
        self._maps: dict[tuple[int, tuple[int, ...]], ca.Function] = {}

    def __getstate__(self):
        # the ctypes loop is a pointer into this process's copy of the library: pickle what built it
        return {"given": self._given}

    def __setstate__(self, state) -> None:
        self.__init__(*state["given"])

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
        if self._columns is not None:
            self._run_columns(k, args, shared, out)
            return [result.transpose(0, 2, 1) for result in out]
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

    #: fewer columns than this per thread are not worth a thread's start (about 20 µs)
    MIN_COLUMNS_PER_THREAD = 64
    #: blocks per thread of one call: the threads take the next block as they finish one, so that a thread whose core
    #: another process shares takes fewer blocks instead of holding the call back (a static split waits for it)
    BLOCKS_PER_THREAD = 4

    def _run_columns(self, k: int, args, shared, out) -> None:
        """Evaluate all ``k`` columns with the compiled C loop, in up to ``n_threads`` threads.

        The columns are cut into contiguous blocks (:data:`BLOCKS_PER_THREAD` per thread, at least
        :data:`MIN_COLUMNS_PER_THREAD` columns each) that the threads take in turn from a shared counter: on a machine
        where another process holds a core, the thread on it does less of the work, and two threads are never much
        slower than one (``optim bench``, the busy-core row). Each column is the same compiled code whoever runs it.
        """
        n_in, n_out = len(args), len(out)
        in_step = (ctypes.c_longlong * n_in)(*(0 if i in shared else arg.shape[1] for i, arg in enumerate(args)))
        out_step = (ctypes.c_longlong * n_out)(*(result[0].size for result in out))
        threads = max(1, min(self.n_threads, k // self.MIN_COLUMNS_PER_THREAD))
        trial = self._threads.next_count() if self._threads is not None and threads > 1 else None
        threads = min(trial, threads) if trial is not None else threads
        blocks = max(1, min(threads * self.BLOCKS_PER_THREAD, k // self.MIN_COLUMNS_PER_THREAD))
        started = time.perf_counter()
        bounds = np.linspace(0, k, blocks + 1).astype(int)

        def block(start: int, stop: int) -> int:
            inputs = (ctypes.c_void_p * n_in)(*(arg.ctypes.data if i in shared else arg[start:].ctypes.data
                                                for i, arg in enumerate(args)))
            outputs = (ctypes.c_void_p * n_out)(*(result[start:].ctypes.data for result in out))
            return self._columns(stop - start, inputs, in_step, outputs, out_step)

        if threads == 1:
            flags = [block(0, k)]
        else:  # the caller's thread works too; next() on a count is atomic under the GIL
            taken = itertools.count()

            def work() -> int:
                flag = 0
                while (j := next(taken)) < blocks:
                    flag = max(flag, block(int(bounds[j]), int(bounds[j + 1])))
                return flag

            pool = _thread_pool(threads - 1)
            futures = [pool.submit(work) for _ in range(threads - 1)]
            flags = [work(), *(future.result() for future in futures)]
        if trial is not None and threads == trial:  # a call too small for the trial's threads is no sample
            self._threads.record(trial, (time.perf_counter() - started) / k)
        if any(flags):
            raise RuntimeError(f"{self.function.name()}: the compiled model failed (flag {max(flags)})")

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


_POOL: dict[str, object] = {}


class ThreadChoice:
    """How many threads the column loop uses, chosen by measuring: threads that never cost.

    Two threads are faster on a quiet machine (1.2–1.3× for the default QTT run here) but not when another process
    holds the second core. So the calls alternate between all threads and one, and the faster per column (median)
    is kept for :data:`KEEP` calls, then measured again — a busy spell that starts later is seen within those calls.
    Measuring costs the slower count's calls (with the other core busy, each call with all threads waits for a
    starved one), so a measurement is one pair when its verdict is clear (one count :data:`CLEAR` × faster) and
    :data:`TRIALS` pairs when it is close; a clear verdict is confirmed by one pair and, while it holds, kept twice as
    long each time (up to :data:`LONGEST_KEEP` calls); a confirmation that fails is followed at once by a full
    measurement, which alone changes the choice. The numbers do not depend on the choice (every column is the same
    compiled code); only the time does.
    """

    #: pairs of calls (all threads, one) in a measurement whose first pair was close, or after a failed confirmation
    TRIALS = 3
    #: calls that use a new or close choice before it is measured again
    KEEP = 60
    #: the longest a confirmed choice is kept [calls]
    LONGEST_KEEP = 480
    #: the ratio of the two counts' times that makes a verdict clear
    CLEAR = 1.2

    def __init__(self, most: int) -> None:
        self.most = most
        self.chosen = most
        self._times: dict[int, list[float]] = {most: [], 1: []}
        self._pairs = 1  # pairs in the current measurement: the first is one pair, extended when it is close
        self._keep = self.KEEP  # calls the choice is kept after it
        self._decided = False  # whether a measurement has chosen yet
        self._cycle = -1  # the last call's position in its measure-then-keep cycle

    def next_count(self) -> int:
        """The thread count of the next call: a trial while measuring, else the choice."""
        self._cycle += 1
        if self._cycle >= 2 * self._pairs + self._keep:  # a new measurement
            self._cycle = 0
        if self._cycle < 2 * self._pairs:
            return self.most if self._cycle % 2 == 0 else 1
        return self.chosen

    def record(self, threads: int, seconds_per_column: float) -> None:
        """A trial call's time; after the last trial of a measurement, the faster count is chosen."""
        cycle = self._cycle
        if cycle >= 2 * self._pairs:
            return
        self._times[threads].append(seconds_per_column)
        if cycle == 2 * self._pairs - 1:
            if not all(self._times.values()):  # a trial call too small to be a sample: measured again at once
                self._pairs, self._keep, self._times = self.TRIALS, 0, {self.most: [], 1: []}
                return
            medians = {count: float(np.median(values)) for count, values in self._times.items()}
            chosen = self.most if medians[self.most] <= medians[1] else 1
            clear = max(medians.values()) >= self.CLEAR * min(medians.values())
            if self._pairs == 1 and not self._decided and not clear:
                self._pairs = self.TRIALS  # the first pair was close: the measurement goes on to its full length
                return
            if self._pairs == 1 and self._decided and not (clear and chosen == self.chosen):
                # a confirmation that failed: measured in full at once, the choice unchanged until then
                self._pairs, self._keep = self.TRIALS, 0
            else:
                confirmed = self._pairs == 1 and self._decided
                self._keep = min(2 * self._keep, self.LONGEST_KEEP) if confirmed else self.KEEP
                self._pairs = 1 if clear else self.TRIALS
                self.chosen, self._decided = chosen, True
            self._cycle = 2 * self._pairs - 1  # the keep starts with the next call
            self._times = {self.most: [], 1: []}


def _thread_pool(size: int):
    """One pool of ``size`` threads per process, kept between calls: starting threads for each call of a
    population's evaluation cost about 1 ms, a tenth of the evaluation itself."""
    from concurrent.futures import ThreadPoolExecutor

    pool = _POOL.get("pool")
    if pool is None or _POOL.get("size") != size or _POOL.get("pid") != os.getpid():
        pool = ThreadPoolExecutor(size, thread_name_prefix="optim-columns")
        _POOL.update(pool=pool, size=size, pid=os.getpid())
    return pool


def _column_loop(library: Path, name: str, function: ca.Function):
    """The library's ``<name>_columns`` through ctypes, or None where an input or output is not dense
    (the loop steps over dense column blocks; CasADi's map handles the rest)."""
    dense = all(function.sparsity_in(i).is_dense() for i in range(function.n_in())) and all(
        function.sparsity_out(i).is_dense() for i in range(function.n_out()))
    if not dense:
        return None
    loop = getattr(ctypes.CDLL(str(library)), f"{name}_columns")
    loop.restype = ctypes.c_int
    loop.argtypes = [ctypes.c_longlong, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    return loop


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
