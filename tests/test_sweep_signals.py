"""`optim sweep` as a user drives it: interrupts, a dying worker, its case directories, and a sweep file checked whole.

The signal tests run ``python -m optim sweep …`` in a child process and signal it once its stderr says that the
first case finished; every worker process it had must be gone when it exits.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml
from helpers import child_env, cli_error

from optim.cli import main
from optim.results import config_file_text
from optim.sweep import SweepConfig, expand_cases, run_sweep
from optim.workers import start_worker_server

ROOT = Path(__file__).resolve().parents[1]
QTT = ROOT / "configs" / "qtt.yaml"
#: the one-line message of every invalid case name
DIRECTORY_NAME = ("expected a single directory name (not empty, no '/' or '\\', not '.' or '..', printable, at most "
                  "255 bytes)")
#: two short cases and two of about a second: the signal comes after the first finished, while others run
SIGNAL_SWEEP = {"base": str(QTT), "set": {"algorithm.pop_size": 12},
                "grid": {"algorithm.termination.n_gen": [2, 100]}, "seeds": [1, 2]}


def write_sweep(tmp_path: Path, content: dict) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(content), encoding="utf-8")
    return path


def sweep_child(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "optim", "sweep", *args, "--quiet"], cwd=ROOT, env=env or child_env(),
                          capture_output=True, text=True, timeout=300)


def _stat(pid: int) -> list[str] | None:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (OSError, IndexError):
        return None


def descendants(pid: int) -> set[int]:
    """Every live process below ``pid`` (from /proc: the pool's or the LocalCluster's workers, the resource tracker)."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and (fields := _stat(int(entry.name))) is not None:
            parents[int(entry.name)] = int(fields[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def running(pid: int) -> bool:
    fields = _stat(pid)
    return fields is not None and fields[0] != "Z"  # a zombie has ended (orphans may wait for a reaper)


def signalled_sweep(tmp_path: Path, how: str, *args: str) -> tuple[int, str, set[int]]:
    """Start the sweep, send the signal ``how`` after the first case finished; (exit code, stderr, its workers)."""
    err = tmp_path / "stderr.txt"
    ignore = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if how == "background SIGINT" else None
    with err.open("w") as handle:
        child = subprocess.Popen([sys.executable, "-m", "optim", "sweep", *args], cwd=ROOT, env=child_env(),
                                 stdout=subprocess.DEVNULL, stderr=handle, start_new_session=True, preexec_fn=ignore)
    try:
        deadline = time.monotonic() + 120
        while "[1/" not in err.read_text() and child.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        workers = descendants(child.pid)
        if how == "Ctrl-C":  # a terminal sends it to the whole foreground process group
            os.killpg(child.pid, signal.SIGINT)
        else:
            child.send_signal(signal.SIGTERM if how == "SIGTERM" else signal.SIGINT)
        code = child.wait(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
    deadline = time.monotonic() + 10
    while any(running(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    return code, err.read_text(), workers


@pytest.mark.slow
@pytest.mark.parametrize("how", ["SIGTERM", "Ctrl-C", "background SIGINT"])
def test_an_interrupt_stops_the_workers_writes_the_summary_and_a_rerun_finishes(tmp_path, how):
    """SIGTERM, Ctrl-C to the process group, or SIGINT to a job started with SIGINT ignored: exit 130, one line, no
    traceback (the workers ignore SIGINT), summary.csv with the unfinished cases marked, no worker left running."""
    path, out = write_sweep(tmp_path, SIGNAL_SWEEP), tmp_path / "out"
    code, stderr, workers = signalled_sweep(tmp_path, how, str(path), "--out", str(out), "--workers", "2")
    assert code == 130, stderr
    assert "Traceback" not in stderr
    last = stderr.splitlines()[-1]
    assert last.startswith(f"interrupted by {'SIGTERM' if how == 'SIGTERM' else 'SIGINT'}: ")
    assert last.endswith(f"→ {out / 'summary.csv'}; the same command again finishes the sweep")
    assert len(workers) >= 2 and not [pid for pid in workers if running(pid)]
    summary = pd.read_csv(out / "summary.csv").set_index("case")
    assert len(summary) == 4 and (summary["status"] == "ok").sum() >= 1
    unfinished = summary[summary["status"] != "ok"]
    assert len(unfinished) >= 1 and set(unfinished["status"]) <= {"interrupted", "not_run"}
    # interrupted: it had begun (its config.yaml, or the temporary file of one, which the rerun removes)
    for case, status in unfinished["status"].items():
        assert any((out / case).glob("*config.yaml*")) if status == "interrupted" else not (out / case).exists()
    if how == "SIGTERM":
        assert main(["sweep", str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
        assert (pd.read_csv(out / "summary.csv")["status"] == "ok").all()


@pytest.mark.slow
def test_ctrl_c_stops_a_dask_sweep_and_closes_its_cluster(tmp_path):
    """On a LocalCluster too: exit 130, no traceback from its workers, none left running."""
    path, out = write_sweep(tmp_path, SIGNAL_SWEEP), tmp_path / "out"
    code, stderr, workers = signalled_sweep(tmp_path, "Ctrl-C", str(path), "--out", str(out), "--executor", "dask",
                                            "--workers", "2")
    assert code == 130, stderr
    assert "Traceback" not in stderr and stderr.splitlines()[-1].startswith("interrupted by SIGINT: ")
    assert len(workers) >= 2 and not [pid for pid in workers if running(pid)]
    assert set(pd.read_csv(out / "summary.csv")["status"]) - {"ok"} <= {"interrupted", "not_run"}


#: four short cases, checkpointed every 5 generations; OPTIM_KILL_CASE picks the one whose worker is SIGKILLed
KILL_SWEEP = {"base": str(QTT), "set": {"algorithm.pop_size": 12, "algorithm.termination.n_gen": 20,
                                        "algorithm.checkpoint_every": 5}, "seeds": [1, 2, 3, 4]}


@pytest.mark.slow
def test_a_worker_killed_mid_case_is_one_failed_case_and_a_rerun_resumes_it(tmp_path):
    """SIGKILL of the worker running seed=2 (after its second checkpoint): that case failed in one line, the others
    ok (seed=3 into the empty directory that was there), summary.csv written; a rerun resumes seed=2 at generation 10.
    """
    path, out = write_sweep(tmp_path, KILL_SWEEP), tmp_path / "out"
    (out / "seed=3").mkdir(parents=True)
    killed = sweep_child(str(path), "--out", str(out), "--workers", "2",
                         env=child_env(OPTIM_KILL_AT="after_checkpoint:2", OPTIM_KILL_CASE="seed=2"))
    assert killed.returncode == 1, killed.stderr
    summary = pd.read_csv(out / "summary.csv").set_index("case")
    assert summary.loc["seed=2", "error"] == ("worker process died (signal 9, SIGKILL); running the sweep again "
                                              "resumes the case")
    assert list(summary["status"]) == ["ok", "failed", "ok", "ok"]
    assert (out / "seed=2" / "checkpoint.pkl").is_file()
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    assert json.loads((out / "seed=2" / "run.json").read_text())["resumed_from_generation"] == 10


@pytest.mark.slow
def test_a_killed_fork_server_fails_the_cases_it_ran_and_leaves_no_worker(tmp_path):
    """The workers' fork server SIGKILLed while two cases run: those two fail in one line, the third runs in a new
    pool from a new server, no process of the sweep is left, and a rerun resumes the two from their checkpoints."""
    sweep = {"base": str(QTT), "set": {"algorithm.pop_size": 12, "algorithm.termination.n_gen": 400,
                                       "algorithm.checkpoint_every": 20}, "seeds": [1, 2, 3]}
    path, out = write_sweep(tmp_path, sweep), tmp_path / "out"
    child = subprocess.Popen([sys.executable, "-m", "optim", "sweep", str(path), "--out", str(out), "--workers", "2",
                              "--quiet"], cwd=ROOT, env=child_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while len(list(out.glob("*/checkpoint.pkl"))) < 2 and time.monotonic() < deadline:  # both cases run
            time.sleep(0.02)
        servers = [pid for pid in descendants(child.pid)  # its workers, forked from it, share its command line
                   if b"multiprocessing.forkserver" in Path(f"/proc/{pid}/cmdline").read_bytes()
                   and int(_stat(pid)[1]) == child.pid]
        assert len(servers) == 1
        workers = descendants(servers[0])
        os.kill(servers[0], signal.SIGKILL)
        _, stderr = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    assert child.returncode == 1 and "Traceback" not in stderr, stderr
    assert len(workers) == 2 and not [pid for pid in workers | descendants(child.pid) if running(pid)]
    summary = pd.read_csv(out / "summary.csv").set_index("case")
    failed = summary.index[summary["status"] == "failed"]
    assert len(failed) == 2 and summary["status"].value_counts()["ok"] == 1
    assert all(summary.loc[case, "error"].startswith("worker process died") for case in failed)
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    assert all(json.loads((out / case / "run.json").read_text())["resumed_from_generation"] > 0 for case in failed)


@pytest.mark.slow
def test_the_workers_take_the_environment_of_the_sweep_not_of_their_fork_server(tmp_path, monkeypatch):
    """The fork server runs already, started with this process's environment; a setting made afterwards (here the
    test hook that kills seed=2's worker) still reaches the workers forked from it, as it would spawned ones."""
    start_worker_server()
    monkeypatch.setenv("OPTIM_KILL_AT", "after_checkpoint:2")
    monkeypatch.setenv("OPTIM_KILL_CASE", "seed=2")
    summary = run_sweep(write_sweep(tmp_path, {**KILL_SWEEP, "seeds": [1, 2]}), tmp_path / "out", workers=2)
    assert list(summary["status"]) == ["ok", "failed"]
    assert summary.set_index("case").loc["seed=2", "error"].startswith("worker process died (signal 9, SIGKILL)")


@pytest.mark.slow
def test_dask_retries_a_killed_case_in_its_own_directory(tmp_path):
    """The worker running seed=2 dies; Dask runs the task again, which resumes the half-written directory."""
    path, out = write_sweep(tmp_path, {**KILL_SWEEP, "seeds": [1, 2]}), tmp_path / "out"
    done = sweep_child(str(path), "--out", str(out), "--executor", "dask", "--workers", "2",
                       env=child_env(OPTIM_KILL_AT="after_checkpoint:2", OPTIM_KILL_CASE="seed=2"))
    assert done.returncode == 0, done.stderr
    assert (pd.read_csv(out / "summary.csv")["status"] == "ok").all()
    assert json.loads((out / "seed=2" / "run.json").read_text())["resumed_from_generation"] == 10


# ------------------------------------------------------------------------------------------------
# case directories: nothing is deleted


UNCHECKED = "its config.yaml was edited, or not written by this version of optim (no matching sha256 header)"
KEEP = "; move it away or choose another --out to run the case (nothing is deleted)"


@pytest.mark.parametrize(("content", "expected"), ids=["foreign", "no header", "edited", "other settings"], argvalues=[
    ({"notes.txt": "mine"}, "holds files optim did not write for this case (no config.yaml)"),
    ({"config.yaml": "problem: {name: qtt}\n"}, UNCHECKED),
    ({"config.yaml": config_file_text("problem: {name: qtt}\n").replace("qtt}", "gbt}")}, UNCHECKED),
    ({"config.yaml": config_file_text("problem: {name: qtt}\n")}, "holds a run of other settings (its config.yaml is "
                                                                 "not this case's: the sweep file or the base config "
                                                                 "changed since it ran)"),
])
def test_a_case_directory_that_is_not_this_cases_run_is_refused_and_kept(tmp_path, capsys, content, expected):
    """Foreign files, an edited config.yaml or a run of other settings: exit 2 before any case runs, nothing touched."""
    path, out = write_sweep(tmp_path, {**KILL_SWEEP, "seeds": [1, 2]}), tmp_path / "out"
    (out / "seed=2").mkdir(parents=True)
    for name, text in content.items():
        (out / "seed=2" / name).write_text(text, encoding="utf-8")
    assert cli_error(capsys, ["sweep", str(path), "--out", str(out)]) == f"{out / 'seed=2'}: {expected}{KEEP}"
    assert sorted(p.name for p in out.iterdir()) == ["seed=2"]
    assert {p.name: p.read_text(encoding="utf-8") for p in (out / "seed=2").iterdir()} == content


# ------------------------------------------------------------------------------------------------
# the sweep file, checked whole before any case runs


@pytest.mark.parametrize(("change", "expected"), ids=["key typo", "bad case", "negative seed", "empty grid",
                                                      "grid and cases", "sweep name", "case name", "same names"],
                         argvalues=[
    ({"grid": {"algorithm.pop_sise": [12]}},
     "case pop_sise=12-seed=1: --set algorithm.pop_sise=12 (on {base}): algorithm.pop_sise: unknown key; did you mean "
     "'pop_size'?"),
    ({"cases": [{"algorithm.pop_size": 12}, {"algorithm.pop_size": 2}]},
     "case pop_size=2-seed=1: --set algorithm.pop_size=2 (on {base}): algorithm.pop_size: got 2, expected a number "
     "greater than or equal to 4"),
    ({"seeds": [1, -1]}, "seeds.1: got -1, expected a number greater than or equal to 0"),
    ({"grid": {"algorithm.pop_size": []}}, "grid.algorithm.pop_size: got [], expected a list of at least 1 item"),
    ({"grid": {"algorithm.pop_size": [12]}, "cases": [{"algorithm.pop_size": 12}]},
     "cases: given beside grid, expected 'grid' or 'cases', not both"),
    ({"name": "../elsewhere"}, f"name: got '../elsewhere', {DIRECTORY_NAME}"),
    ({"grid": {"a./elsewhere/x": [1]}},
     f"case name (from the overrides' keys and the seed): got '/elsewhere/x=1-seed=1', {DIRECTORY_NAME}"),
    ({"seeds": [1, 1]}, "two cases are both named 'seed=1'; make the overrides distinct"),
])
def test_a_bad_sweep_file_is_one_line_and_no_case_runs(tmp_path, capsys, change, expected):
    """Every case is validated first: the first bad one is one line, exit 2, and nothing is created."""
    path, out = write_sweep(tmp_path, {**KILL_SWEEP, **change}), tmp_path / "out"
    message = cli_error(capsys, ["sweep", str(path), "--out", str(out)])
    assert message == f"{path}: " + expected.format(base=QTT.resolve())
    assert not out.exists()


def test_case_names_are_single_directory_names():
    """Values become one flat name each: `a/b` and `..` cannot make nested directories or climb out."""
    sweep = SweepConfig(base="x.yaml", grid={"output.name": ["a/b", "..", "/etc"]})
    assert [name for name, _, _ in expand_cases(sweep)] == ["name=a_b-seed=1", "name=..-seed=1", "name=etc-seed=1"]


def test_the_scheduler_address_is_checked_and_a_connection_failure_is_one_line(tmp_path, capsys, monkeypatch):
    path, out = write_sweep(tmp_path, KILL_SWEEP), tmp_path / "out"
    assert cli_error(capsys, ["sweep", str(path), "--out", str(out), "--executor", "dask", "--scheduler",
                              "not a url"]) == ("--scheduler 'not a url': expected a scheduler address like "
                                                "tcp://HOST:8786 or HOST:8786 (what `dask scheduler` prints)")
    pytest.importorskip("distributed")
    monkeypatch.setattr("optim.sweep.CONNECT_TIMEOUT", "1s")
    assert cli_error(capsys, ["sweep", str(path), "--out", str(out), "--executor", "dask", "--scheduler",
                              "tcp://127.0.0.1:1"]) == (
        "--scheduler 'tcp://127.0.0.1:1': cannot connect (Timed out trying to connect to tcp://127.0.0.1:1 after 1 s); "
        "is `dask scheduler` running there?")
    assert not out.exists()
