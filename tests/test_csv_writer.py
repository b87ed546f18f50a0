"""optim.csv_writer against pandas' to_csv: the same text, character for character, on random tables of every
kind a run writes (float columns across magnitudes, integers, booleans, text that needs quoting, missing values,
records with keys some rows lack) and on the edge cases (no rows, no columns, a single empty field)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from optim.csv_writer import csv_text, rows_csv_text


def _floats(rng: np.random.Generator, n: int) -> np.ndarray:
    """Floats whose text takes every form: exponents from 1e-320 to 1e300, both signs, zeros, integers-valued,
    short decimals (0.1), the positional/scientific boundaries (1e-5, 1e16), and inf."""
    values = rng.standard_normal(n) * 10.0 ** rng.integers(-320, 300, n)
    special = np.array([0.0, -0.0, 1.0, 0.1, 1e-4, 1e-5, 9.999e15, 1e16, 123456789.0, 5e-324, np.inf, -np.inf,
                        2.5, 1e22, 0.30000000000000004])
    take = rng.random(n) < 0.3
    values[take] = rng.choice(special, take.sum())
    return values


TEXTS = ["CHS 114.3x6.3", "a,b", 'say "hi"', "line\nbreak", "", " padded ", "ü-µm", "x;y"]


@pytest.mark.parametrize("seed", range(12))
def test_columns_are_written_as_pandas_writes_them(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    floats = _floats(rng, n)
    with_nan = floats.copy()
    with_nan[rng.random(n) < 0.2] = np.nan
    columns = {
        "x_mm": floats, "y_kN": with_nan, "count": rng.integers(-5, 10**12, n),
        "flag": rng.random(n) < 0.5, "name": [str(rng.choice(TEXTS)) for _ in range(n)],
        "ints_as_list": [int(v) for v in rng.integers(0, 100, n)],
        "mixed_numbers": [int(v) if rng.random() < 0.5 else float(v) for v in rng.integers(0, 100, n)],
        "numbers_and_missing": [None if rng.random() < 0.3 else float(v) for v in floats],
        "bools_and_missing": [None if rng.random() < 0.3 else bool(v) for v in rng.random(n) < 0.5],
        "text, quoted name": [None if rng.random() < 0.2 else str(rng.choice(TEXTS)) for _ in range(n)],
    }
    for na_rep in ("", "NA"):
        assert csv_text(columns, na_rep) == pd.DataFrame(columns).to_csv(index=False, na_rep=na_rep)


@pytest.mark.parametrize("seed", range(8))
def test_records_are_written_as_pandas_writes_them(seed):
    """history.csv's and the tables' rows: dicts of Python and numpy numbers, a key some rows lack (then an
    integer column becomes a float one in pandas: 5.0)."""
    rng = np.random.default_rng(100 + seed)
    rows = []
    for generation in range(int(rng.integers(0, 30))):
        row = {"generation": generation + 1, "evaluations": np.int64(100 * (generation + 1)),
               "min_violation": float(rng.random()) if rng.random() < 0.8 else 0.0,
               "best_force_kN": float("nan") if rng.random() < 0.2 else np.float64(_floats(rng, 1)[0])}
        if rng.random() < 0.5:
            row["hypervolume"] = float(rng.random())
        if rng.random() < 0.3:
            row["sometimes_integer"] = int(rng.integers(0, 9))
        if rng.random() < 0.3:
            row["note"] = str(rng.choice(TEXTS))
        rows.append(row)
    assert rows_csv_text(rows) == pd.DataFrame(rows).to_csv(index=False, na_rep="")


@pytest.mark.parametrize("columns", [{}, {"a": []}, {"a": [None, None]}, {"a": [np.nan]}, {"a": [""]},
                                     {"a": np.array([np.nan, 1.0])}, {"a": [True, 2]}, {"a": [1.5, "x"]}])
def test_edge_cases_are_written_as_pandas_writes_them(columns):
    assert csv_text(columns) == pd.DataFrame(columns).to_csv(index=False)


def test_no_records_is_an_empty_table_as_in_pandas():
    assert rows_csv_text([]) == pd.DataFrame([]).to_csv(index=False, na_rep="")


def test_columns_of_different_lengths_are_refused():
    with pytest.raises(ValueError, match="different lengths"):
        csv_text({"a": [1, 2], "b": [1]})
