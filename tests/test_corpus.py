"""A corpus of malformed inputs kept as files, each with the one-line error it must give.

DESIGN.md §2: bad input (a config, an argument, a CSV) exits with code 2 and a one-line message
naming the file, the location, the value and what was expected, never a traceback; §6: every error
message a user can meet has a test that pins its text. The inputs are plain files under
``tests/corpus/`` (``configs/*.yaml``, ``csv/*.csv``, ``runs/*/`` run directories) and
``tests/corpus/expected.yaml`` gives, for each, the command to run and the message after
``error: ``. Entries marked ``xfail`` are messages that are bad today: their ``error`` is what the
message should say, and the strict xfail turns into a failure once it does.

The CLI runs in-process (:func:`optim.cli.main`) from the repository root.
"""

from __future__ import annotations

import shlex
from pathlib import Path
from typing import Any

import pytest
import yaml

from optim.cli import main
from optim.errors import EXIT_BAD_INPUT
from optim.registry import PROBLEMS

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "corpus"
EXPECTED: dict[str, dict[str, Any]] = yaml.safe_load((CORPUS / "expected.yaml").read_text(encoding="utf-8"))
#: the registered problems as the messages list them
REGISTERED = ", ".join(repr(name) for name in PROBLEMS)
#: the corpus is meant to be large enough to cover every kind of bad input (see the module docstring)
MIN_ENTRIES = 50


def substitute(text: str, file: Path) -> str:
    """Fill in the placeholders of a command or an expected message."""
    return text.replace("{file}", str(file)).replace("{root}", str(ROOT)).replace("{registered}", REGISTERED)


def corpus_params() -> list[Any]:
    params = []
    for key, entry in EXPECTED.items():
        marks = [pytest.mark.xfail(strict=True, reason=entry["xfail"])] if "xfail" in entry else []
        params.append(pytest.param(key, entry, id=key, marks=marks))
    return params


@pytest.fixture(autouse=True)
def _at_repository_root(monkeypatch: pytest.MonkeyPatch) -> None:
    """Commands and paths inside corpus configs are relative to the repository root; no model is compiled."""
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("OPTIM_JIT", "0")


@pytest.mark.parametrize(("key", "entry"), corpus_params())
def test_malformed_input_gives_its_one_line_error(capsys: pytest.CaptureFixture[str], key: str,
                                                  entry: dict[str, Any]) -> None:
    """Exit code 2, nothing on stdout, exactly ``error: <expected>`` on stderr, no traceback."""
    file = CORPUS / key
    assert file.exists(), f"{key} is listed in expected.yaml but is not in tests/corpus"
    argv = [substitute(token, file) for token in shlex.split(entry["command"])]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse usage errors exit through SystemExit
        code = exc.code
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    assert captured.err.splitlines() == [f"error: {substitute(entry['error'], file)}"]
    assert captured.out == ""
    assert code == EXIT_BAD_INPUT


def test_corpus_is_large_and_every_file_is_listed() -> None:
    """At least 50 entries; every config, CSV and run directory of the corpus is in expected.yaml and vice versa."""
    assert len(EXPECTED) >= MIN_ENTRIES
    on_disk = {f"{sub}/{path.name}" for sub in ("configs", "csv", "runs") for path in (CORPUS / sub).iterdir()}
    assert on_disk - set(EXPECTED) == set(), "files in tests/corpus not listed in expected.yaml"
    assert set(EXPECTED) - on_disk == set(), "entries of expected.yaml without their file"
    for key, entry in EXPECTED.items():
        assert set(entry) <= {"command", "error", "xfail"}, key
        assert "\n" not in entry["error"], key
        assert key.startswith("runs/") or (CORPUS / key).is_file(), key
