"""CSV text of a table, character for character as ``pandas.DataFrame(...).to_csv(index=False)`` writes it.

A run writes pareto.csv and history.csv at its end, and importing pandas for that is a fifth of a second of
every run's start-up CPU time — as much as 40 generations of the solver. The table is small and its types plain
(floats, integers, booleans, text), so it is written here with the standard library's ``csv`` writer and numpy's
own float-to-text conversion, which is what pandas calls: a float column's values ``values.astype(str)`` (the
shortest text that reads back to the same float: ``0.1``, ``1e-05``, ``1e+16``, ``-0.0``, ``inf``), a missing
value as ``na_rep``, fields quoted only where needed (``csv.QUOTE_MINIMAL``), lines ended by ``\\n``. A column
given as a list has its type inferred as pandas infers it: all integers → integers; integers, floats and missing
values → floats (so ``5`` beside a missing value is ``5.0``); all booleans → booleans; anything else → text.
tests/test_csv_writer.py compares the text with pandas' on random tables of every such kind.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping, Sequence
from numbers import Integral, Real

import numpy as np


def _is_missing(value: object) -> bool:
    return value is None or (isinstance(value, float | np.floating) and np.isnan(value))


def _inferred(values: Sequence[object]) -> np.ndarray:
    """A list as the column pandas would make of it (int64, float64, bool or object)."""
    present = [value for value in values if not _is_missing(value)]
    if present and len(present) == len(values) and all(isinstance(v, bool | np.bool_) for v in present):
        return np.array(values, dtype=bool)
    numeric = all(isinstance(v, Real) and not isinstance(v, bool | np.bool_) for v in present)
    if numeric and len(present) == len(values) and all(isinstance(v, Integral) for v in present) and present:
        return np.array(values, dtype=np.int64)
    if numeric and present:
        return np.array([np.nan if _is_missing(v) else float(v) for v in values], dtype=float)
    return np.array(values, dtype=object)


def _cells(values: Sequence[object] | np.ndarray, na_rep: str) -> list[str]:
    """A column's fields: floats by numpy's ``astype(str)`` (pandas' own call), missing values as ``na_rep``."""
    array = values if isinstance(values, np.ndarray) else _inferred(list(values))
    if array.dtype.kind == "f":
        cells = array.astype(str)
        cells[np.isnan(array)] = na_rep
        return cells.tolist()
    if array.dtype.kind in "iub":
        return array.astype(str).tolist()
    return [na_rep if _is_missing(value) else str(value) for value in array.tolist()]


def csv_text(columns: Mapping[str, Sequence[object] | np.ndarray], na_rep: str = "") -> str:
    """``pandas.DataFrame(columns).to_csv(index=False, na_rep=na_rep)`` for columns of equal length."""
    names = list(columns)
    cells = [_cells(columns[name], na_rep) for name in names]
    lengths = {len(column) for column in cells}
    if len(lengths) > 1:
        raise ValueError(f"columns of different lengths {sorted(lengths)}")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    writer.writerows(zip(*cells, strict=True))
    return buffer.getvalue()


def rows_csv_text(rows: Sequence[Mapping[str, object]], na_rep: str = "") -> str:
    """``pandas.DataFrame(rows).to_csv(index=False, na_rep=na_rep)`` for a list of records: the columns in the
    order their keys first appear, a key a row lacks a missing value."""
    names: dict[str, None] = {}
    for row in rows:
        names.update(dict.fromkeys(row))
    return csv_text({name: [row.get(name) for row in rows] for name in names}, na_rep)
