"""One design given by a user: ``--design NAME=VALUE,…`` or a row of a CSV with the variables as columns.

Both give the variables by name; the problem's :meth:`~optim.problem.Problem.check_design` then
checks them (every variable, finite, within bounds). Every bad input is an
:class:`~optim.errors.InputError` with a one-line message naming the argument, the value and what
was expected.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from optim.errors import InputError, key_text, number_expected, parse_number, shown


def parse_design_argument(text: str) -> dict[str, float]:
    """``NAME=VALUE,NAME=VALUE`` → dict (values must be numbers in ASCII digits, :func:`optim.errors.parse_number`;
    NaN or inf are left to :meth:`~optim.problem.Problem.check_design` to refuse)."""
    design: dict[str, float] = {}
    for item in filter(None, (part.strip() for part in text.split(","))):
        if "=" not in item:
            raise InputError(f"--design: {shown(item)} is not NAME=VALUE")
        name, value = (s.strip() for s in item.split("=", 1))
        number = parse_number(value)  # ASCII digits: float() would also take '2_700' or full-width digits
        if number is None:
            raise InputError(f"--design: {key_text(name)}: got {shown(value)}, expected {number_expected(value)}")
        if name in design:
            raise InputError(f"--design: {key_text(name)} is given twice")
        design[name] = number
    if not design:
        raise InputError("--design: empty; expected NAME=VALUE,NAME=VALUE,…")
    return design


def design_from_csv(path: Path, row: int, names: Sequence[str]) -> dict[str, float]:
    """The variables of one row of a CSV (e.g. a pareto.csv); row 0 is the first data row."""
    from optim.tables import numeric_columns, read_csv_table

    label = f"--from-csv {path}"
    frame = read_csv_table(path, label)
    if not 0 <= row < len(frame):
        raise InputError(f"{label}: --row {row} is out of range; the file has {len(frame)} data "
                         f"row{'s' if len(frame) > 1 else ''} (0 … {len(frame) - 1})")
    values = numeric_columns(frame, names, label, "the problem's variables", rows=[row])
    return dict(zip(names, values[0].tolist(), strict=True))
