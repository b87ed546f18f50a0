"""Reading the CSV files users hand to the commands (a pareto.csv, a list of designs).

Every problem is an :class:`~optim.errors.InputError` naming the file and, where there is one,
the row and the column: a missing or empty file, a ragged row (pandas would silently take surplus
leading fields as an index and shift every column), a missing column, a cell that is not a number.
"""

from __future__ import annotations

import csv
import math
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from optim.errors import NUMBER, InputError, finite_number, key_text, parse_number

if TYPE_CHECKING:  # pandas is imported where a table is built or read, not on a run's way in
    import pandas as pd


def read_csv_table(path: Path, label: str) -> pd.DataFrame:
    """A CSV with a header and at least one data row, every row as long as the header.

    ``label`` is how the file is named in messages (e.g. ``--from-csv results/…/pareto.csv``).
    """
    import pandas as pd

    path = Path(path)
    if path.is_dir():
        raise InputError(f"{label}: is a directory, expected a CSV file")
    if not path.is_file():
        raise InputError(f"{label}: no such file")
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:  # -sig: the BOM spreadsheets write
            rows = list(csv.reader(handle))
    except UnicodeDecodeError:
        raise InputError(f"{label}: not a text CSV file (not UTF-8)") from None
    except csv.Error as exc:
        raise InputError(f"{label}: not a readable CSV ({exc})") from None
    rows = [r for r in rows if any(cell.strip() for cell in r)]
    if not rows:
        raise InputError(f"{label}: empty file, expected a header and at least one data row")
    header = rows[0]
    counts = Counter(header)
    repeated = [c for c in counts if counts[c] > 1]
    if repeated:
        raise InputError(f"{label}: column '{key_text(repeated[0])}' appears {counts[repeated[0]]} times in the "
                         "header; expected each column once")
    if len(rows) == 1:
        raise InputError(f"{label}: no data rows, only a header")
    for number, row in enumerate(rows[1:]):
        if len(row) != len(header):
            raise InputError(
                f"{label}: row {number} has {len(row)} field{'s' if len(row) != 1 else ''}, the header has "
                f"{len(header)}; "
                "expected every row as long as the header"
            )
    return pd.DataFrame(rows[1:], columns=header)


def _fields(line: str) -> list[str]:
    """A line of a headerless numeric file: fields separated by commas, or else by spaces and tabs."""
    return [f.strip() for f in line.split(",")] if "," in line else line.split()


def read_front_table(path: Path, label: str) -> tuple[pd.DataFrame, bool]:
    """A front's table and whether it had no header.

    A file whose first non-blank line is all numbers (moocore's and jMetal's fronts: whitespace- or
    comma-separated, no header) is read with the columns ``f1…fk``; any other file as a CSV with a
    header (:func:`read_csv_table`).
    """
    import pandas as pd

    path = Path(path)
    if path.is_file():
        try:
            with path.open(encoding="utf-8-sig") as handle:
                first = next((line for line in handle if line.strip()), "")
        except UnicodeDecodeError:
            first = ""
        fields = _fields(first)
        if fields and all(parse_number(f) is not None for f in fields):
            lines = [(n, _fields(line)) for n, line in enumerate(path.read_text(encoding="utf-8-sig").splitlines())
                     if line.strip()]
            width = len(lines[0][1])
            for n, row in lines:
                if len(row) != width:
                    raise InputError(f"{label}: line {n + 1} has {len(row)} numbers, the first has {width}; expected "
                                     "every line of a headerless front as long as the first")
            return pd.DataFrame([row for _, row in lines], columns=[f"f{k + 1}" for k in range(width)]), True
    return read_csv_table(path, label), False


def numeric_columns(
    frame: pd.DataFrame, names: Sequence[str], label: str, what: str, rows: Sequence[int] | None = None
) -> np.ndarray:
    """The named columns as floats, (rows, len(names)); every cell must be a finite number in ASCII digits
    (:func:`optim.errors.finite_number`: ``2_700`` or ``２７００``, which Python's float() takes, are refused).

    ``rows`` selects data rows (0 = first after the header; default all), kept in messages as numbered.
    """
    missing = [n for n in names if n not in frame.columns]
    if missing:
        raise InputError(f"{label}: missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} ({what})")
    selected = list(range(len(frame))) if rows is None else list(rows)
    out = np.empty((len(selected), len(names)))
    for j, name in enumerate(names):
        cells = frame[name].tolist()  # a list, not pandas' indexing per cell: a 4 MB front in a second, not a minute
        for k, i in enumerate(selected):
            number = _plain_number(cells[i])
            out[k, j] = number if number is not None else finite_number(cells[i], f"{label}, row {i}: {name}")
    return out


def _plain_number(cell: object) -> float | None:
    """A cell that is a finite number by :data:`optim.errors.NUMBER` as a float, else None (for
    :func:`optim.errors.finite_number` to read, or to refuse in its words): the common case, checked fast."""
    if not isinstance(cell, str):
        return None
    text = cell.strip(" \t")
    if NUMBER.fullmatch(text) is None:
        return None
    number = float(text)
    return number if math.isfinite(number) else None
