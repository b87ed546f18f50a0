"""Reproducible dependencies (issue 15): bounded ranges, exact pins for CI, versions in checkpoints.

- pyproject.toml's ranges admit the versions constraints.txt pins, every dependency (and every
  extra's) is pinned there exactly, and .ci/run installs with it;
- a checkpoint records the versions of Python, optim and the libraries the numbers come from;
- ``run --resume`` under other versions (here: the recorded pymoo version tampered with, as after
  an upgrade) is refused with one line, exit code 2;
  ``--force`` resumes anyway, with a one-line warning, and ends with the uninterrupted front;
- the packaging metadata: SPDX licence and its file, py.typed, the extras README names.
"""

from __future__ import annotations

import json
import pickle
import tomllib
from pathlib import Path

import pymoo
import pytest
from helpers import QTT_CONFIG as QTT
from helpers import cli_error
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

from optim.checkpoint import CHECKPOINT, RECORDED, Checkpoint, decode, encode, library_versions
from optim.cli import main

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
#: a pymoo version other than this one, as if the checkpoint had been written before an upgrade
OTHER_PYMOO = "0.6.1" if pymoo.__version__ != "0.6.1" else "0.6.0"


def pins() -> dict[str, Version]:
    """constraints.txt as {canonical name: pinned version}; every line must be an exact ``==`` pin."""
    out: dict[str, Version] = {}
    for number, line in enumerate((ROOT / "constraints.txt").read_text(encoding="utf-8").splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        requirement = Requirement(line)
        specs = list(requirement.specifier)
        assert len(specs) == 1 and specs[0].operator == "==", f"constraints.txt:{number}: {line!r} is no exact pin"
        name = canonicalize_name(requirement.name)
        assert name not in out, f"constraints.txt:{number}: {requirement.name} pinned twice"
        out[name] = Version(specs[0].version)
    return out


def requirements() -> list[tuple[str, Requirement]]:
    """(where, requirement) of every dependency in pyproject.toml: the project's and each extra's."""
    project = PYPROJECT["project"]
    found = [("dependencies", Requirement(r)) for r in project["dependencies"]]
    for extra, listed in project["optional-dependencies"].items():
        found += [(f"optional-dependencies.{extra}", Requirement(r)) for r in listed]
    return [(where, r) for where, r in found if canonicalize_name(r.name) != canonicalize_name(project["name"])]


def test_every_dependency_is_pinned_within_the_bounds_of_pyproject():
    pinned = pins()
    for where, requirement in requirements():
        name = canonicalize_name(requirement.name)
        assert name in pinned, f"pyproject {where}: {requirement} is not pinned in constraints.txt"
        assert requirement.specifier.contains(pinned[name], prereleases=True), (
            f"pyproject {where}: {requirement} does not admit the pinned {requirement.name}=={pinned[name]}")


def test_runtime_and_0x_dependencies_have_upper_bounds():
    """A library release beyond the tested range cannot arrive through an ordinary install."""
    pinned = pins()
    for where, requirement in requirements():
        bounded = any(spec.operator in ("<", "<=", "==", "~=") for spec in requirement.specifier)
        zero_x = pinned[canonicalize_name(requirement.name)].major == 0
        if where == "dependencies" or zero_x:
            assert bounded, f"pyproject {where}: {requirement} has no upper bound"


def test_ci_installs_with_the_constraints():
    assert '-c constraints.txt -e ".[test]"' in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def test_packaging_metadata():
    project = PYPROJECT["project"]
    assert project["license"] == "MIT" and project["license-files"] == ["LICENSE"]
    licence = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert licence.startswith("MIT License") and "Copyright (c) 2026 the radiotelescope-optim authors" in licence
    assert (ROOT / "optim" / "py.typed").is_file()
    assert "py.typed" in PYPROJECT["tool"]["setuptools"]["package-data"]["optim"]
    extras = project["optional-dependencies"]
    assert {"test", "dask", "bench", "dev"} <= set(extras)
    named = {extra: {canonicalize_name(Requirement(r).name) for r in listed} for extra, listed in extras.items()}
    assert "pytest-benchmark" in named["bench"] and "ruff" in named["dev"]
    assert any(Requirement(r).extras >= {"test"} for r in extras["dev"]), "dev includes the test extra"


# ------------------------------------------------------------------------------------------------
# versions in the checkpoint


def raw_checkpoint(run_dir: Path) -> tuple[dict, bytes]:
    """(header, pickled states) of a run's checkpoint, checked against its recorded hash."""
    return decode((run_dir / CHECKPOINT).read_bytes())


def write_raw_checkpoint(run_dir: Path, versions: dict, states: bytes, journal: dict | None) -> None:
    """A checkpoint as a process with ``versions`` would have written it (its hash and journal recorded)."""
    (run_dir / CHECKPOINT).write_bytes(encode(versions, states, journal))


def test_a_checkpoint_records_the_versions(killed_once):
    header, _ = raw_checkpoint(killed_once)
    assert set(header["versions"]) == set(RECORDED) == {"python", "optim", "numpy", "scipy", "pymoo", "casadi",
                                                     "moocore", "pydantic"}
    assert header["versions"] == library_versions()
    assert header["versions"]["pymoo"] == pymoo.__version__
    checkpoint = Checkpoint(killed_once / CHECKPOINT)
    assert checkpoint.versions == library_versions() and checkpoint.version_difference() is None
    assert checkpoint.resumed  # the solver's state is there beside the versions


def test_resume_under_another_pymoo_is_refused_and_force_resumes(killed, uninterrupted, capsys):
    header, states = raw_checkpoint(killed)
    write_raw_checkpoint(killed, {**header["versions"], "pymoo": OTHER_PYMOO}, states, header["journal"])
    before = (killed / CHECKPOINT).read_bytes()

    difference = (f"the checkpoint was written with pymoo {OTHER_PYMOO}, this is pymoo {pymoo.__version__}; "
                  "a resumed run would not be the uninterrupted one")
    assert cli_error(capsys, ["run", "--resume", str(killed), "--quiet"]) == (
        f"--resume {killed}: {difference} (--force resumes anyway)")
    assert (killed / CHECKPOINT).read_bytes() == before and not (killed / "run.json").exists()  # untouched

    assert main(["run", "--resume", str(killed), "--quiet", "--force"]) == 0
    assert capsys.readouterr().err.splitlines() == [
        f"warning: --resume {killed}: {difference}; resuming anyway (--force)"]
    for name in ("pareto.csv", "history.csv"):  # the libraries did not really change: the same front
        assert (killed / name).read_bytes() == (uninterrupted / name).read_bytes(), name
    info = json.loads((killed / "run.json").read_text(encoding="utf-8"))
    assert info["status"] == "completed" and info["resumed_from_generation"] == 5
    assert info["resumed_from_versions"]["pymoo"] == OTHER_PYMOO
    assert info["versions"]["pymoo"] == pymoo.__version__ and "pydantic" in info["versions"]


def test_a_checkpoint_of_an_earlier_version_is_refused_unread(killed, capsys):
    """Before format 3 a checkpoint was a bare pickle with no hash: it cannot be checked, so it is not loaded,
    --force or not (a pickle runs code when loaded)."""
    _, states = raw_checkpoint(killed)
    (killed / CHECKPOINT).write_bytes(pickle.dumps({"optim_checkpoint_format": 2, "versions": library_versions(),
                                                    "states": states}, protocol=pickle.HIGHEST_PROTOCOL))
    refused = (f"{killed / CHECKPOINT}: refused: it was written by an earlier version of optim, whose checkpoints "
               "record no hash, and a checkpoint that cannot be checked is not loaded; start the run again")
    assert cli_error(capsys, ["run", "--resume", str(killed)]) == refused
    assert cli_error(capsys, ["run", "--resume", str(killed), "--force"]) == refused
    assert not (killed / "run.json").exists()


def test_every_differing_version_is_named(tmp_path):
    path = tmp_path / CHECKPOINT
    Checkpoint(path).put("state", [1, 2, 3])
    header, states = decode(path.read_bytes())
    versions = {**header["versions"], "numpy": "1.0.0", "pymoo": OTHER_PYMOO}
    del versions["moocore"]
    path.write_bytes(encode(versions, states))
    now = library_versions()
    checkpoint = Checkpoint(path)
    assert checkpoint.version_difference() == (
        f"the checkpoint was written with numpy 1.0.0, pymoo {OTHER_PYMOO} and moocore (not recorded), "
        f"this is numpy {now['numpy']}, pymoo {now['pymoo']} and moocore {now['moocore']}; "
        "a resumed run would not be the uninterrupted one")
    assert checkpoint.get("state") == [1, 2, 3]


def test_force_is_for_resume_only_and_documented(capsys):
    assert cli_error(capsys, ["run", QTT, "--force"]) == "--force: only with --resume RUN_DIR"
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    assert "--force" in capsys.readouterr().out
