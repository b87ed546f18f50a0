"""Writing files so that no reader ever sees half of one: a temporary name beside the target, then
an atomic rename (``os.replace``). A killed process leaves the old file or the new one, never a mix.

A process killed between creating its temporary file and the rename leaves that file behind:
``.<target>.<pid>.<random>.tmp<suffix>``. The name carries the writer's process id, so the next
atomic write in the same directory removes the temporary files of writers that no longer run
(:func:`remove_orphans`) and never one that another live process is still writing.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def default_file_mode() -> int:
    """rw-r--r-- less the umask: what ``open()`` would give (mkstemp's 0600 would hide results from others)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


#: the temporary files of :func:`atomic_path`: ``.<target>.<pid>.<mkstemp's 8 characters>.tmp<suffix>``
_TEMPORARY = re.compile(r"^\..+\.(\d+)\.[A-Za-z0-9_]{8}\.tmp(\.[^.]*)?$")


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def remove_orphans(directory: Path) -> None:
    """Remove the temporary files that writers which no longer run left in ``directory``."""
    try:
        names = os.listdir(directory)
    except OSError:
        return
    for name in names:
        match = _TEMPORARY.match(name)
        if match is not None and int(match.group(1)) != os.getpid() and not _running(int(match.group(1))):
            with contextlib.suppress(OSError):
                os.unlink(os.path.join(directory, name))


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path``, renamed onto it when the block completes (removed if it fails).

    The temporary name keeps the target's suffix, so writers that choose a format by it (matplotlib's
    ``savefig``) write the right one.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
    remove_orphans(path.parent)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=f".tmp{path.suffix}",
                                    dir=path.parent)
    except OSError as exc:  # name the file the user asked for, not the temporary one
        raise type(exc)(exc.errno, exc.strerror, str(path)) from None
    os.close(fd)
    tmp = Path(name)
    try:
        os.chmod(tmp, default_file_mode())
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        if exc.filename is None or os.fsdecode(exc.filename) == str(tmp):
            raise type(exc)(exc.errno, exc.strerror, str(path)) from None
        raise
    finally:
        tmp.unlink(missing_ok=True)


def _write(path: Path, data: str | bytes) -> None:
    with atomic_path(path) as tmp:
        mode = "wb" if isinstance(data, bytes) else "w"
        encoding = None if isinstance(data, bytes) else "utf-8"
        with open(tmp, mode, encoding=encoding, newline=None if isinstance(data, bytes) else "") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically, synced to disk before the rename."""
    _write(path, text)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically, synced to disk before the rename."""
    _write(path, data)


def _strict(value: Any) -> Any:
    """``value`` with numpy scalars and arrays as Python ones, paths as text, ±inf and NaN as null."""
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        value = value.tolist()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: _strict(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict(item) for item in value]
    if isinstance(value, Path):
        return str(value)
    return value


def json_text(document: Any) -> str:
    """``document`` as strict JSON (RFC 8259), indented: a non-finite number becomes ``null``.

    Python's ``json`` would write ``Infinity``/``NaN``, which other readers (jq, JavaScript,
    pandas with the C parser) reject; a number that cannot be stated is absent, not invented.
    """
    return json.dumps(_strict(document), indent=2, allow_nan=False)


def atomic_write_json(path: Path, document: Any) -> None:
    """Write ``document`` as strict JSON (:func:`json_text`) atomically."""
    _write(path, json_text(document) + "\n")
