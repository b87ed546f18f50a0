"""Writing files so that no reader ever sees half of one: a temporary name beside the target, then
an atomic rename (``os.replace``). A killed process leaves the old file or the new one, never a mix.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def default_file_mode() -> int:
    """rw-r--r-- less the umask: what ``open()`` would give (mkstemp's 0600 would hide results from others)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path``, renamed onto it when the block completes (removed if it fails).

    The temporary name keeps the target's suffix, so writers that choose a format by it (matplotlib's
    ``savefig``) write the right one.
    """
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        os.chmod(tmp, default_file_mode())
        yield tmp
        os.replace(tmp, path)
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
