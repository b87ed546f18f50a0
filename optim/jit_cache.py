"""The cache of compiled CasADi functions: shared libraries kept between runs, keyed by a hash of what they compute.

The model's point function (:mod:`optim.batch`) and IPOPT's derivatives (:mod:`optim.solvers.compiled_derivatives`)
are generated as C by CasADi, compiled once per machine and kept in :func:`jit_cache_dir`, each beside
the SHA-256 of its bytes. A library is loaded only while it hashes to that digest
(:func:`is_intact`): loading a damaged shared library (say, truncated by a full disk) kills the
process with SIGBUS and no message, and would on every later run. Libraries are written atomically
(:func:`store`), so concurrent sweep cases never load a half-written file.

A build is said on stderr in one line before it starts (:func:`compile_note`), once per process, so that
a first run that takes seconds longer than the next says why; a warm cache prints nothing, and
``OPTIM_QUIET=1`` (which ``--quiet`` sets, and sweep workers inherit) silences it.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

from optim.atomic import atomic_path, atomic_write_text

#: the environment variable that silences :func:`compile_note` (``--quiet`` sets it; sweep workers inherit it)
QUIET_ENV = "OPTIM_QUIET"
#: what has been compiled in this process and said so (one note of each kind: the model, IPOPT's derivatives)
_noted: set[str] = set()
#: in ``_noted``: a damaged library was reported as being rebuilt, which the next compile note would repeat
REBUILDING = "rebuilding"


def compile_note(kind: str, text: str) -> None:
    """Print ``note: compiling <text>`` on stderr, the first time in this process that ``kind`` is compiled.

    Called by the compile steps just before they start the C compiler (never on a warm cache), so that a
    first run's seconds of compilation are explained; nothing under ``OPTIM_QUIET=1``.
    """
    if REBUILDING in _noted:  # is_intact has just said that a library is rebuilt: one line is enough
        _noted.discard(REBUILDING)
        _noted.add(kind)
        return
    if kind in _noted or os.environ.get(QUIET_ENV, "") not in ("", "0"):
        return
    _noted.add(kind)
    print(f"note: compiling {text}; cached in {jit_cache_dir()}", file=sys.stderr, flush=True)


@contextlib.contextmanager
def compile_notes_silenced() -> Iterator[None]:
    """No :func:`compile_note` inside, in this process and the processes it starts (the CLI's ``--quiet``)."""
    before = os.environ.get(QUIET_ENV)
    os.environ[QUIET_ENV] = "1"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(QUIET_ENV, None)
        else:
            os.environ[QUIET_ENV] = before


def jit_cache_dir() -> Path:
    """Where compiled functions are kept between runs (``OPTIM_CACHE`` or ~/.cache/optim)."""
    return Path(os.environ.get("OPTIM_CACHE") or Path.home() / ".cache" / "optim") / "jit"


def c_compiler() -> str | None:
    """The C compiler to build with (``CC``, else cc or gcc), or None: none found, or ``OPTIM_JIT=0`` (then the
    virtual machine evaluates, with the same numbers, slower)."""
    if os.environ.get("OPTIM_JIT", "1") == "0":
        return None
    return shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")


def write_c_source(function, symbol: str, directory: Path) -> Path:
    """CasADi's C of ``function`` under the name ``symbol`` (a wrapper of the same graph, so that no two cached
    libraries export one symbol), written into ``directory``, never the working directory: ``symbol``.c."""
    import casadi as ca

    inputs = function.sx_in() if function.is_a("SXFunction") else function.mx_in()
    named = ca.Function(symbol, inputs, function.call(inputs), function.name_in(), function.name_out())
    generator = ca.CodeGenerator(f"{symbol}.c", {"with_header": False})
    generator.add(named)
    generator.generate(f"{directory}{os.sep}")
    return Path(directory) / f"{symbol}.c"


def digest_path(library: Path) -> Path:
    return library.with_name(library.name + ".sha256")


def is_intact(library: Path) -> bool:
    """Whether ``library`` is in the cache as it was built: its SHA-256 is the one recorded beside it.

    A missing digest means the library is being written by another process or predates the digests:
    it is built again, silently. A mismatch is reported in one line and the library rebuilt.
    """
    digest = digest_path(library)
    if not library.is_file() or not digest.is_file():
        return False
    recorded = digest.read_text(encoding="utf-8").strip()
    if hashlib.sha256(library.read_bytes()).hexdigest() == recorded:
        return True
    print(f"note: {library}: the cached compiled model is damaged (its sha256 is not the one recorded beside it); "
          "rebuilding it", file=sys.stderr, flush=True)
    _noted.add(REBUILDING)
    return False


def store(library: Path, built: bytes) -> Path:
    """Put a freshly built library into the cache: atomically, then its digest (which makes it loadable)."""
    library.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(library) as tmp:
        tmp.write_bytes(built)
    atomic_write_text(digest_path(library), hashlib.sha256(built).hexdigest() + "\n")
    return library


#: part of a cached graph's key: a graph saved by an earlier layout of the cache is not taken for one of this
GRAPH_VERSION = "graph-1"


def source_digest(sources: list[Path]) -> str:
    """SHA-256 of ``sources`` — files, and every ``.py`` file under the folders among them (names and bytes, in
    sorted order): what a cached graph was built by. The framework's and the models' sources take 7 ms."""
    digest = hashlib.sha256()
    for source in sorted({Path(s).resolve() for s in sources}):
        for path in sorted(source.rglob("*.py")) if source.is_dir() else [source]:
            digest.update(str(path).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def cached_graph(key: str, sources: list[Path], build):
    """``build()`` — a CasADi Function — saved in the cache and loaded from it the next time (5 ms against the
    0.2 s QTT's graph takes to build), keyed by ``key`` (what the graph depends on besides the code: the problem,
    its build switches), the CasADi version and :func:`source_digest` of ``sources``.

    A loaded graph is the saved one, bit for bit (CasADi's serialisation; its C and its numbers are the same). A
    file that does not load (damaged, or from another CasADi) is built again and replaced; a cache that cannot be
    written costs only the build.
    """
    import casadi as ca

    name = hashlib.sha256("\n".join([GRAPH_VERSION, ca.__version__, key, source_digest(sources)]).encode()).hexdigest()
    path = jit_cache_dir() / "graphs" / f"{name[:32]}.casadi"
    if path.is_file():
        try:
            return ca.Function.deserialize(path.read_text(encoding="utf-8"))
        except (RuntimeError, OSError, UnicodeDecodeError):
            pass  # built again below
    function = build()
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, function.serialize())
    return function


def problem_graph(problem):
    """A model-once problem's point function: :meth:`~optim.problem.ModelProblem.build_point_function`, through
    :func:`cached_graph` when the problem gives a :meth:`~optim.problem.ModelProblem.point_function_key`, keyed by
    it, the class, and the sources of the framework, the built-in models and the class's own file."""
    cls = type(problem)
    builder = next(c for c in cls.__mro__ if "build_point_function" in vars(c))
    # a subclass that builds another graph is not served by its base's key, which cannot know its switches
    key = problem.point_function_key() if "point_function_key" in vars(builder) else None
    if key is None:
        return problem.build_point_function()
    import inspect

    own = Path(inspect.getfile(cls)).resolve()
    framework = Path(__file__).resolve().parent
    sources = [framework, own, *([own.parent] if cls.__module__.startswith("optim.problems.") else [])]
    return cached_graph(f"{cls.__module__}.{cls.__qualname__}:{key}", sources, problem.build_point_function)
