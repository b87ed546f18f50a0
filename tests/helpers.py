"""Helpers shared by the CLI tests."""

from __future__ import annotations

import pytest

from optim.cli import main
from optim.errors import EXIT_BAD_INPUT


def cli_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """Run the CLI in-process, check the bad-input contract and return the message after ``error: ``."""
    code = main(argv)
    captured = capsys.readouterr()
    assert code == EXIT_BAD_INPUT, captured
    assert captured.out == ""
    assert "Traceback" not in captured.err
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("error: ")
    return lines[0][len("error: "):]
