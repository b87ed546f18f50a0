"""Reading a run directory, bounded and validated like a config: run.json, config.yaml, pareto.csv, history.csv
and the checkpoint's header.

A run directory is written by ``optim run`` (:mod:`optim.results`), but read as a user may hand it over:
edited, copied from a colleague, truncated. Every reader here refuses a file beyond its bound before
parsing it, and anything malformed in one line naming the file, the key (or row and column), the value and
what was expected (:class:`~optim.errors.InputError`, exit code 2):

- regular files only, at most :data:`MAX_RUN_JSON_BYTES` for run.json, :func:`max_table_bytes` for a CSV
  (``OPTIM_MAX_TABLE_BYTES``), the config's limit for config.yaml
  (:func:`optim.yaml_reader.max_config_bytes`), :data:`MAX_CHECKPOINT_HEADER_BYTES` for the checkpoint's
  header line;
- JSON nested at most :data:`MAX_JSON_DEPTH` deep (Python's parser would recurse into a traceback);
- run.json validated by :class:`RunRecord` (its status, objectives with their senses, the bounds of its
  hypervolume, what the report shows), the checkpoint's header by :class:`CheckpointHeader`, the columns
  of history.csv that are drawn as numbers.

Files that a valid run wrote read exactly as before: the readers check, and hand back the same values.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, StrictStr, ValidationError, model_validator

from optim.errors import InputError, key_text, names_text, shown
from optim.schema import Float, Int, describe_validation_error, expected_choice, field_error
from optim.yaml_reader import MAX_BYTES_VARIABLE, file_kind, max_config_bytes, read_bounded_file

if TYPE_CHECKING:  # pandas is imported where a table is built or read, not on a run's way in
    import pandas as pd

PARETO_CSV = "pareto.csv"
HISTORY_CSV = "history.csv"
CONFIG_YAML = "config.yaml"
RUN_JSON = "run.json"

#: the largest run.json read [bytes]: a run writes 2-4 kB (its objectives, versions, modelling choices)
MAX_RUN_JSON_BYTES = 1_048_576
#: the largest CSV of a run directory read (pareto.csv, history.csv, a sweep's summary.csv) [bytes]: a front of
#: 12,000 designs of qtt's 22 columns; read and checked in under a second. The variable below sets another
MAX_TABLE_BYTES = 4_194_304
TABLE_BYTES_VARIABLE = "OPTIM_MAX_TABLE_BYTES"
#: the deepest nesting of JSON arrays and objects (run.json nests 3 deep; Python's json recurses per level)
MAX_JSON_DEPTH = 64
#: the longest header line of a checkpoint [bytes]: it holds the versions and two SHA-256s (about 400 bytes)
MAX_CHECKPOINT_HEADER_BYTES = 65_536

#: config.yaml's first line: the SHA-256 of the rest, so that ``--resume`` can tell an edited config
CONFIG_HEADER = "# optim run config; sha256 of the lines below: {digest} (--resume refuses an edited file)\n"
CONFIG_HEADER_PATTERN = re.compile(re.escape(CONFIG_HEADER.partition("{digest}")[0]) + r"([0-9a-f]{64})\b.*\n")

#: read_run_info's answer for a run directory whose run.json exists but cannot be read
UNREADABLE = {"status": "unreadable"}
#: the statuses a run records (:func:`optim.results.run_info`)
STATUSES = ("completed", "interrupted", "failed")


# ------------------------------------------------------------------------------------------------
# run.json

#: a count: a whole number ≥ 0
Count = Annotated[Int, Field(ge=0)]
#: a SHA-256 as hexadecimal digits
Sha256 = Annotated[StrictStr, Field(pattern=r"^[0-9a-f]{64}$")]


class ObjectiveRecord(BaseModel):
    """One of run.json's ``objectives``: its name (a column of pareto.csv), sense, unit and description."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)

    name: Annotated[StrictStr, Field(min_length=1)]
    sense: Literal["min", "max"]
    unit: StrictStr = ""
    description: StrictStr | None = None


class HypervolumeBoundsRecord(BaseModel):
    """run.json's ``hypervolume_bounds``: the ideal and nadir point, in the objectives' order and units."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)

    ideal: list[Float]
    nadir: list[Float]


class InfeasibleRecord(BaseModel):
    """run.json's ``infeasible_evaluations``: how many evaluations violated each constraint."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)

    evaluations: Count | None = None
    violating: dict[StrictStr, Count] = Field(default_factory=dict)


class RunRecord(BaseModel):
    """What the commands read of run.json (:func:`optim.results.run_info` writes it); its other keys (a solver's
    own, the modelling choices) are kept as they are. A number a run could not state is ``null``."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)

    status: Literal["completed", "interrupted", "failed"]
    objectives: Annotated[list[ObjectiveRecord], Field(min_length=1)]
    constraints: list[StrictStr] = Field(default_factory=list)
    message: StrictStr = ""
    problem: StrictStr = ""
    seed: Int | None = None
    evaluations: Count | None = None
    generations: Count | None = None
    front_size: Count | None = None
    wall_time_s: Annotated[Float, Field(ge=0)] | None = None
    hypervolume: Float | None = None
    hypervolume_bounds: HypervolumeBoundsRecord | None = None
    infeasible_evaluations: InfeasibleRecord | None = None
    versions: dict[StrictStr, StrictStr] = Field(default_factory=dict)
    git_commit: StrictStr | None = None
    finished_at: StrictStr | None = None

    @model_validator(mode="after")
    def _names_once_and_bounds_per_objective(self) -> RunRecord:
        names = [o.name for o in self.objectives]
        for index, name in enumerate(names):
            if name in names[:index]:
                raise field_error(("objectives", index, "name"), name, "expected each objective named once")
        if self.hypervolume_bounds is not None:
            for key in ("ideal", "nadir"):
                values = getattr(self.hypervolume_bounds, key)
                if len(values) != len(names):
                    raise field_error(("hypervolume_bounds", key), values,
                                      f"expected a list of {len(names)} numbers, one per objective "
                                      f"({names_text(names)})")
        return self


def _json_depth_problem(text: str) -> str | None:
    """Where ``text`` nests arrays and objects deeper than :data:`MAX_JSON_DEPTH`, as a message, or None.

    Counted over the text with its strings blanked (a bracket in a string is no nesting), in one pass of
    numpy over the characters: a megabyte of ``[`` costs milliseconds, not Python's recursion limit.
    """
    blanked = re.sub(r'"[^"\\]*(?:\\.[^"\\]*)*"', lambda match: " " * len(match.group()), text)
    codes = np.frombuffer(blanked.encode("utf-32-le", "surrogatepass"), dtype=np.uint32)
    steps = np.isin(codes, (ord("["), ord("{"))).astype(np.int32) - np.isin(codes, (ord("]"), ord("}")))
    too_deep = np.flatnonzero(np.cumsum(steps) > MAX_JSON_DEPTH)
    if not len(too_deep):
        return None
    position = int(too_deep[0])
    line, column = text.count("\n", 0, position) + 1, position - text.rfind("\n", 0, position)
    return (f"line {line}, column {column}: got arrays and objects nested more than {MAX_JSON_DEPTH} deep, "
            f"expected at most {MAX_JSON_DEPTH} levels")


def parse_json(text: str, path: Path | str) -> Any:
    """``text`` (the content of ``path``) as JSON, nested at most :data:`MAX_JSON_DEPTH` deep; one line otherwise."""
    problem = _json_depth_problem(text)
    if problem is not None:
        raise InputError(f"{path}: {problem}")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        reason = exc.msg[:1].lower() + exc.msg[1:]
        raise InputError(f"{path}: malformed JSON: line {exc.lineno}, column {exc.colno}: {reason}") from None


def read_run_json(run_dir: Path) -> dict[str, Any] | None:
    """A run directory's run.json as it is (None when there is none), read bounded: a regular file of at most
    :data:`MAX_RUN_JSON_BYTES`, UTF-8 JSON nested at most :data:`MAX_JSON_DEPTH` deep, holding an object.

    Its keys are checked by :func:`run_status` and :func:`checked_run_info`, in that order: whether the run
    finished is the first question, what it found the second.
    """
    path = Path(run_dir) / RUN_JSON
    if not os.path.lexists(path):
        return None
    data = read_bounded_file(path, RUN_JSON, MAX_RUN_JSON_BYTES, "(a run writes a few kB)", form="JSON",
                             error=InputError)
    document = parse_json(data.decode("utf-8"), path)
    if not isinstance(document, dict):
        raise InputError(f"{path}: got {shown(document)}, expected a JSON object, as `optim run` writes")
    return document


def run_status(info: dict[str, Any], run_dir: Path) -> str:
    """run.json's ``status`` (one of :data:`STATUSES`), or one line naming the file, the key and the value."""
    status = info.get("status")
    if status in STATUSES:
        return status
    given = "missing" if "status" not in info else f"got {shown(status)}"
    raise InputError(f"{Path(run_dir) / RUN_JSON}: status: {given}, expected {expected_choice(list(STATUSES))}")


def checked_run_info(info: dict[str, Any], run_dir: Path) -> dict[str, Any]:
    """``info`` (a run.json's content) once :class:`RunRecord` finds it valid; one line naming the first problem."""
    path = Path(run_dir) / RUN_JSON
    try:
        RunRecord.model_validate(info)
    except ValidationError as exc:
        raise InputError(describe_validation_error(exc, RunRecord, path, raw=info)) from None
    return info


def read_run_record(run_dir: Path) -> dict[str, Any] | None:
    """A run directory's run.json, checked whole (:func:`read_run_json`, :func:`run_status`,
    :func:`checked_run_info`); None when there is none."""
    info = read_run_json(run_dir)
    if info is not None:
        run_status(info, run_dir)
        checked_run_info(info, run_dir)
    return info


def read_run_info(run_dir: Path) -> dict[str, Any] | None:
    """A run directory's run.json for "is this run done?": None if it has none (killed or still running),
    :data:`UNREADABLE` if it cannot be read (not JSON, too large, too deep, not an object), else its content as
    it is. Every command that asks "is this run done?" asks here (or :func:`is_completed`)."""
    try:
        return read_run_json(run_dir)
    except InputError:
        return UNREADABLE


def is_completed(run_dir: Path) -> bool:
    """Whether the run directory's run.json records a completed run."""
    info = read_run_info(run_dir)
    return info is not None and info.get("status") == "completed"


def latest_run(root: Path, name: str) -> Path | None:
    """The most recent completed run directory under ``root/name`` (by run.json time), if any."""
    base = Path(root) / name
    if not base.is_dir():
        return None
    runs = [((d / RUN_JSON).stat().st_mtime, d) for d in base.iterdir() if d.is_dir() and is_completed(d)]
    return max(runs)[1] if runs else None


# ------------------------------------------------------------------------------------------------
# the tables


def max_table_bytes() -> int:
    """The size limit of a CSV of a run directory [bytes]: :data:`MAX_TABLE_BYTES`, or ``OPTIM_MAX_TABLE_BYTES``."""
    text = os.environ.get(TABLE_BYTES_VARIABLE, "").strip()
    if not text:
        return MAX_TABLE_BYTES
    if not re.fullmatch(r"[0-9]{1,15}", text) or int(text) < 1:
        raise InputError(f"{TABLE_BYTES_VARIABLE}: got {shown(text)}, expected a whole number of bytes ≥ 1, "
                         f"e.g. {MAX_TABLE_BYTES}")
    return int(text)


def check_table_file(path: Path, label: str | None = None) -> None:
    """Refuse, before it is read, a CSV beyond :func:`max_table_bytes` or that is not a regular file (a FIFO would
    block, a device never end), named ``label`` (default its path); a missing file or a directory is left to the
    reader, whose message says what it is."""
    path = Path(path)
    try:
        info = path.stat()
    except OSError:
        return
    kind = file_kind(info.st_mode)
    if kind == "a directory":
        return
    if kind is not None:
        raise InputError(f"{label or path}: is {kind}, expected a regular CSV file")
    limit = max_table_bytes()
    if info.st_size > limit:
        raise InputError(f"{label or path}: got {info.st_size} bytes, expected a {path.name} of at most {limit} bytes "
                         f"({TABLE_BYTES_VARIABLE} sets the limit)")


def read_run_table(path: Path, label: str | None = None) -> pd.DataFrame:
    """A CSV of a run directory (pareto.csv, a sweep's summary.csv) as :func:`optim.tables.read_csv_table` reads
    it (every cell as text, every row as long as the header), refused first if beyond :func:`max_table_bytes`."""
    from optim.tables import read_csv_table

    label = str(path) if label is None else label
    check_table_file(path, label)
    return read_csv_table(path, label)


def read_pandas_table(path: Path) -> pd.DataFrame:
    """A CSV of a run directory as pandas reads it (its numbers parsed as pandas parses them, so that a figure
    drawn from it is the one drawn before), bounded (:func:`check_table_file`); an empty table for an empty
    file, and one line for a file pandas cannot read."""
    import pandas as pd

    path = Path(path)
    check_table_file(path)
    try:
        return pd.read_csv(path)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        reason = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise InputError(f"{path}: not a readable CSV ({reason})") from None


def check_numbers(table: pd.DataFrame, columns: list[str], path: Path, empty_cells: bool = False) -> None:
    """Refuse, naming the row and column, a cell of ``columns`` that is not a finite number (an empty cell is a
    value the run could not state: refused too, unless ``empty_cells``)."""
    import pandas as pd

    for column in columns:
        given = table[column]
        values = pd.to_numeric(given, errors="coerce").to_numpy(float)
        bad = ~np.isfinite(values) & (given.notna().to_numpy() | (not empty_cells))
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            cell = given.iloc[row]
            cell = cell.item() if isinstance(cell, np.generic) else cell  # inf, not np.float64(inf)
            expected = "a finite number" + (" (or an empty cell)" if empty_cells else "")
            raise InputError(f"{path}, row {row}: {column}: got {shown(cell)}, expected {expected}")


#: the columns of history.csv drawn as numbers (optim plot's and optim report's convergence)
HISTORY_NUMBERS = ("generation", "evaluations", "hypervolume")


def read_history(path: Path) -> pd.DataFrame:
    """A history.csv a run may lack: its table as pandas reads it (:func:`read_pandas_table`), or an empty one
    when it is missing or empty; a cell of a column of :data:`HISTORY_NUMBERS` that is not a number is one line
    (an empty one is a hypervolume the run could not state, and stays NaN)."""
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        return pd.DataFrame()
    table = read_pandas_table(path)
    check_numbers(table, [c for c in HISTORY_NUMBERS if c in table.columns], path, empty_cells=True)
    return table


def variable_bounds(run_dir: Path) -> dict[str, list[float]]:
    """The design variables' bounds a run's config.yaml records (name → [lower, upper]; {} without a config.yaml
    or variables), each checked: a pair of finite numbers, lower below upper."""
    from optim.yaml_reader import read_yaml_file

    path = Path(run_dir) / CONFIG_YAML
    config = read_yaml_file(path) if os.path.lexists(path) else {}
    problem = config.get("problem") if isinstance(config, dict) else None
    variables = problem.get("variables") if isinstance(problem, dict) else None
    if variables is None:
        return {}
    if not isinstance(variables, dict):
        raise InputError(f"{path}: problem.variables: got {shown(variables)}, expected a mapping NAME: [lower, upper]")
    for name, bounds in variables.items():
        numbers = isinstance(bounds, list) and len(bounds) == 2 and all(
            isinstance(b, int | float) and not isinstance(b, bool) and np.isfinite(b) for b in bounds)
        if not numbers or not bounds[0] < bounds[1]:
            raise InputError(f"{path}: problem.variables.{key_text(name)}: got {shown(bounds)}, expected [lower, "
                             "upper], finite numbers with lower < upper")
    return variables


# ------------------------------------------------------------------------------------------------
# config.yaml and the checkpoint (run --resume)


def read_config_text(run_dir: Path, missing_ok: bool = True) -> str:
    """A run directory's config.yaml as text, bounded as a config is ("" when there is none and ``missing_ok``)."""
    path = Path(run_dir) / CONFIG_YAML
    if missing_ok and not os.path.lexists(path):
        return ""
    return read_bounded_file(path, "config", max_config_bytes(), f"({MAX_BYTES_VARIABLE} sets the limit)",
                             form="YAML").decode("utf-8")


def check_config_unedited(run_dir: Path) -> None:
    """Refuse (InputError) a run directory whose config.yaml is not the one its run started with.

    A resumed run continues the solver state of the settings it started with; under edited settings
    it would be neither the old run nor a new one, so the edit is refused and the message says how
    to run the edited settings as a new run.
    """
    path = Path(run_dir) / CONFIG_YAML
    text = read_config_text(run_dir, missing_ok=False)
    match = CONFIG_HEADER_PATTERN.match(text)
    new_run = f"to run the edited settings, start a new run from a copy: optim run {path}"
    if match is None:
        raise InputError(f"--resume {run_dir}: {CONFIG_YAML} has no recorded sha256 in its first line (edited, or "
                         f"written by an earlier version of optim), so it cannot be checked; {new_run}")
    body = text[match.end():]
    if hashlib.sha256(body.encode()).hexdigest() != match.group(1):
        raise InputError(f"--resume {run_dir}: {CONFIG_YAML} was edited after the run started (it no longer "
                         f"matches the sha256 recorded in its first line); {new_run}")


class JournalRecord(BaseModel):
    """The checkpoint header's ``journal``: the length and SHA-256 of the journal its states refer to."""

    model_config = ConfigDict(extra="forbid")

    bytes: Count
    sha256: Sha256


class CheckpointHeader(BaseModel):
    """The JSON line after a checkpoint's first (:func:`optim.checkpoint.encode` writes it)."""

    model_config = ConfigDict(extra="forbid")

    versions: dict[StrictStr, StrictStr]
    states_sha256: Sha256
    journal: JournalRecord | None = None


def check_checkpoint_header(run_dir: Path) -> None:
    """Refuse a checkpoint whose header line is longer than :data:`MAX_CHECKPOINT_HEADER_BYTES`, nested too deep,
    or of keys and values other than :class:`CheckpointHeader`'s, before the checkpoint is loaded.

    Only the first two lines are read. A file that is not a checkpoint of this format, or a header that is
    not a JSON object with ``versions``, is left to :class:`optim.checkpoint.Checkpoint`, whose messages say so.
    """
    from optim.checkpoint import CHECKPOINT, MAGIC

    path = Path(run_dir) / CHECKPOINT
    if not path.is_file():
        return
    with path.open("rb") as handle:
        data = handle.read(len(MAGIC) + MAX_CHECKPOINT_HEADER_BYTES + 1)
    if not data.startswith(MAGIC):
        return
    line, newline, _ = data[len(MAGIC):].partition(b"\n")
    refused, again = f"{path}: refused: its header", "; start the run again"
    if not newline and len(line) > MAX_CHECKPOINT_HEADER_BYTES:
        raise InputError(f"{refused} line is longer than {MAX_CHECKPOINT_HEADER_BYTES} bytes, expected at most "
                         f"{MAX_CHECKPOINT_HEADER_BYTES} (damaged or edited){again}")
    try:
        text = line.decode("utf-8")
    except UnicodeDecodeError:
        return
    problem = _json_depth_problem(text)
    if problem is not None:  # the header is one line: its column says where
        raise InputError(f"{refused}: {problem.removeprefix('line 1, ')}{again}")
    try:
        header = json.loads(text)
    except ValueError:
        return
    if not isinstance(header, dict) or not isinstance(header.get("versions"), dict):
        return
    try:
        CheckpointHeader.model_validate(header)
    except ValidationError as exc:
        raise InputError(describe_validation_error(exc, CheckpointHeader, refused, raw=header) + again) from None
