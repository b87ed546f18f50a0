"""The operating system's refusals, and files that are not what they claim (issue 16).

- every OS error on a path the user gave or the run writes is one line ``error: <path>: <cause> (<ERRNO>)``,
  exit code 2, no traceback; mid-run (a file-size limit standing in for a full disk) the run stops with one
  line saying what was kept, exit code 1, and ``--resume`` then continues it to the uninterrupted front;
- a checkpoint that is empty, truncated, garbage or edited is refused in one line before anything in it is
  unpickled; an edited config.yaml is refused by ``--resume``; a damaged cached compiled model is rebuilt;
- the temporary files a killed writer leaves are removed by the next atomic write in their directory.
"""

from __future__ import annotations

import json
import os
import pickle
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from helpers import QTT_CONFIG, SHORT_RUN, cli_error, optim_child

from optim.atomic import atomic_write_text
from optim.checkpoint import CHECKPOINT, JOURNAL, MAGIC, decode
from optim.cli import main
from optim.config import load_config
from optim.errors import EXIT_RUN_FAILED

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("finished") / "run"
    assert main(["run", QTT_CONFIG, "--out", str(out), "--quiet", *SHORT_RUN]) == 0
    return out


@pytest.mark.parametrize("argv, path, cause", [
    (["run", QTT_CONFIG, "--out", "/proc/optim-test", "--quiet"], "/proc/optim-test",
     "No such file or directory (ENOENT)"),
    (["run", QTT_CONFIG, "--out", "{file}/x", "--quiet"], "{file}/x", "Not a directory (ENOTDIR)"),
    (["run", QTT_CONFIG, "--set", "output.root={file}/x", "--quiet"], "{file}/x/qtt", "Not a directory (ENOTDIR)"),
    (["analyze", QTT_CONFIG, "--out", "{file}/x"], "{file}/x", "Not a directory (ENOTDIR)"),
    (["plot", "{run}", "--out", "{file}/x"], "{file}/x", "Not a directory (ENOTDIR)"),
    (["compare", "{run}", "{other}", "--csv", "/nonexistent-dir/x.csv"], "/nonexistent-dir/x.csv",
     "No such file or directory (ENOENT)"),
    (["compare", "{run}", "{other}", "--csv", "{dir}"], "{dir}", "Is a directory (EISDIR)"),
], ids=["run-out-proc", "run-out-under-a-file", "output-root-under-a-file", "analyze-out", "plot-out",
        "compare-csv-missing-dir", "compare-csv-is-a-directory"])
def test_a_path_the_system_refuses_is_one_line(tmp_path, capsys, finished, argv, path, cause):
    file = tmp_path / "a_file.txt"
    file.write_text("not a directory\n", encoding="utf-8")
    other = tmp_path / "other"
    shutil.copytree(finished, other)
    names = {"file": str(file), "run": str(finished), "other": str(other), "dir": str(tmp_path)}
    argv = [a.format(**names) for a in argv]
    before = sorted(p.name for p in tmp_path.iterdir())
    assert cli_error(capsys, argv) == f"{path.format(**names)}: {cause}"
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written beside


def _limited_child(*args: str, max_file_bytes: int) -> subprocess.CompletedProcess:
    """`python -m optim …` that may not write a file larger than ``max_file_bytes`` (as on a nearly full disk)."""
    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (max_file_bytes, max_file_bytes))

    env = {k: v for k, v in os.environ.items() if not k.startswith("_OPTIM") and k != "OPTIM_KILL_AT"}
    return subprocess.run([sys.executable, "-m", "optim", *args], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=300, preexec_fn=limit)


def test_a_write_refused_mid_run_stops_it_keeping_the_last_checkpoint(tmp_path):
    """The checkpoint's states stay at about 19 kB while its journal grows (about 0.4 kB a generation): a 26 kB
    limit lets the first checkpoints through and refuses a later append (EFBIG, as ENOSPC on a full disk)."""
    longer = [*SHORT_RUN, "--set", "algorithm.termination.n_gen=80"]
    reference = tmp_path / "reference"
    assert optim_child("run", QTT_CONFIG, "--out", str(reference), "--quiet", *longer).returncode == 0
    assert (reference / "history.csv").read_text().count("\n") == 81
    out = tmp_path / "run"
    stopped = _limited_child("run", QTT_CONFIG, "--out", str(out), "--quiet", *longer, max_file_bytes=26_000)
    assert stopped.returncode == EXIT_RUN_FAILED and stopped.stdout == ""
    assert stopped.stderr.splitlines() == [
        f"error: {out / JOURNAL}: File too large (EFBIG); the run stopped; {out / CHECKPOINT} keeps its last "
        f"saved state: once the cause is mended, `optim run --resume {out}` continues it"]
    assert not (out / "run.json").exists() and not [p for p in out.iterdir() if ".tmp" in p.name]
    assert (out / CHECKPOINT).stat().st_size < 26_000 <= (out / JOURNAL).stat().st_size + 2_000
    resumed = optim_child("run", "--resume", str(out), "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    for name in ("pareto.csv", "history.csv"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name


class _Planted:
    """Unpickling this runs code: it creates the file ``path`` (what a tampered checkpoint could do)."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def __reduce__(self):
        return (Path.touch, (self.path,))


@pytest.mark.parametrize("damage, reason", [
    (lambda data, marker: b"", "it is not a checkpoint written by optim (empty, truncated or another file)"),
    (lambda data, marker: data[:40], "its header is damaged (truncated or edited)"),
    (lambda data, marker: data[: len(data) // 2], "its content does not match the SHA-256 its header records "
                                                   "(truncated or edited)"),
    (lambda data, marker: os.urandom(4096).replace(b"\x80", b"\x00"),
     "it is not a checkpoint written by optim (empty, truncated or another file)"),
    (lambda data, marker: states_replaced(data, pickle.dumps({"population": _Planted(marker)})),
     "its content does not match the SHA-256 its header records (truncated or edited)"),
    (lambda data, marker: pickle.dumps(_Planted(marker)),
     "it was written by an earlier version of optim, whose checkpoints record no hash, and a checkpoint that "
     "cannot be checked is not loaded"),
], ids=["empty", "truncated-header", "truncated", "garbage", "tampered-states", "bare-pickle"])
def test_a_damaged_or_tampered_checkpoint_is_refused_unread(killed, tmp_path, capsys, damage, reason):
    marker = tmp_path / "code-ran"
    path = killed / CHECKPOINT
    path.write_bytes(damage(path.read_bytes(), marker))
    assert cli_error(capsys, ["run", "--resume", str(killed)]) == f"{path}: refused: {reason}; start the run again"
    assert not marker.exists()  # nothing in the file was unpickled
    assert not (killed / "run.json").exists()


def states_replaced(data: bytes, states: bytes) -> bytes:
    """The checkpoint ``data`` with other pickled states under its header (an edit that keeps the recorded hash)."""
    decode(data)  # a checkpoint as optim wrote it
    return data[: data.index(b"\n", len(MAGIC)) + 1] + states


def test_resume_refuses_an_edited_config(killed, capsys):
    config = killed / "config.yaml"
    config.write_text(config.read_text(encoding="utf-8").replace("n_gen: 25", "n_gen: 30"), encoding="utf-8")
    assert cli_error(capsys, ["run", "--resume", str(killed)]) == (
        f"--resume {killed}: config.yaml was edited after the run started (it no longer matches the sha256 recorded "
        f"in its first line); to run the edited settings, start a new run from a copy: optim run {config}")
    config.write_text("\n".join(config.read_text(encoding="utf-8").splitlines()[1:]) + "\n", encoding="utf-8")
    assert cli_error(capsys, ["run", "--resume", str(killed)]) == (
        f"--resume {killed}: config.yaml has no recorded sha256 in its first line (edited, or written by an earlier "
        f"version of optim), so it cannot be checked; to run the edited settings, start a new run from a copy: "
        f"optim run {config}")


def test_config_yaml_reads_back_to_the_same_values(tmp_path):
    """A name YAML would read as a number is written quoted, so the run directory's config reproduces the run."""
    out = tmp_path / "run"
    assert main(["run", QTT_CONFIG, "--out", str(out), "--quiet", *SHORT_RUN, "--set", "output.name='1e5'",
                 "--set", "algorithm.termination.n_gen=2"]) == 0
    assert yaml.safe_load((out / "config.yaml").read_text(encoding="utf-8"))["output"]["name"] == "1e5"
    assert load_config(out / "config.yaml").config.output.name == "1e5"


def test_a_damaged_cached_model_is_rebuilt_with_one_line(tmp_path):
    cache = tmp_path / "cache"
    env_run = [sys.executable, "-m", "optim", "evaluate", QTT_CONFIG, "--json"]
    env = {**os.environ, "OPTIM_CACHE": str(cache)}
    first = subprocess.run(env_run, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300, check=True)
    libraries = sorted((cache / "jit").glob("*.so"))
    assert libraries and all(Path(f"{p}.sha256").is_file() for p in libraries)
    libraries[0].write_bytes(libraries[0].read_bytes()[:4096])  # truncated, as by a full disk
    again = subprocess.run(env_run, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0 and json.loads(again.stdout) == json.loads(first.stdout)
    assert again.stderr.splitlines() == [
        f"note: {libraries[0]}: the cached compiled model is damaged (its sha256 is not the one recorded beside "
        "it); rebuilding it"]
    third = subprocess.run(env_run, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert third.returncode == 0 and third.stderr == ""  # healed


def test_the_next_atomic_write_removes_what_dead_writers_left(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True,
                          check=True)
    orphan = tmp_path / f".pareto.csv.{dead.stdout.strip()}.abcd1234.tmp.csv"
    live = tmp_path / f".history.csv.{os.getppid()}.abcd1234.tmp.csv"  # a writer that still runs
    unrelated = tmp_path / ".notes.txt"
    for path in (orphan, live, unrelated):
        path.write_text("x", encoding="utf-8")
    atomic_write_text(tmp_path / "run.json", "{}\n")
    assert not orphan.exists() and live.exists() and unrelated.exists()
