"""Every interrupt honoured (issue 16): Ctrl-C and SIGTERM stop every solver at its next step, exit 130,
and ``--resume`` continues to the front of the uninterrupted run, byte for byte.

CasADi catches a KeyboardInterrupt raised inside an IPOPT solve and reports the solve as failed
(``NonIpopt_Exception_Thrown``); the solvers check :mod:`optim.interrupts` after every solve, so such a solve is
an interruption: not logged, not checkpointed, solved again on resume.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import QTT_CONFIG, SHORT_RUN, child_env, optim_child, signalled_child

from optim import interrupts
from optim.assembly import assemble
from optim.checkpoint import CHECKPOINT, Checkpoint
from optim.errors import EXIT_INTERRUPTED, EXIT_OK
from optim.solver_settings import NLPSettings
from optim.solvers.nlp import StepLog, SubproblemCache

ROOT = Path(__file__).resolve().parents[1]
NLP = str(ROOT / "configs" / "qtt_nlp.yaml")
HYBRID = str(ROOT / "configs" / "qtt_hybrid.yaml")
SHORT_NLP = ["--set", "algorithm.n_levels=4", "--set", "algorithm.multistart=1"]
SHORT_HYBRID = ["--set", "algorithm.pop_size=10", "--set", "algorithm.termination.n_gen=10"]
#: "within a few seconds": the longest one step (an IPOPT solve, a generation) may take here, with margin
PROMPT_S = 10.0


def _interrupted_then_resumed(tmp_path: Path, config: str, settings: list[str], when: str, signum: int,
                              ignore_sigint: bool = False) -> Path:
    """Run, signal at ``when``, check the interrupted run, resume it; returns the run directory."""
    out = tmp_path / "interrupted"
    code, stderr, seconds = signalled_child("run", config, "--out", str(out), *settings, when=when, signum=signum,
                                            ignore_sigint=ignore_sigint)
    assert code == EXIT_INTERRUPTED, stderr
    assert seconds < PROMPT_S and "Traceback" not in stderr
    info = json.loads((out / "run.json").read_text(encoding="utf-8"))
    assert info["status"] == "interrupted" and info["partial"] is True
    rows = [json.dumps(row) for row in (info.get("history") or [])]
    assert not any("NonIpopt_Exception_Thrown" in row for row in rows)
    resumed = optim_child("run", "--resume", str(out), "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((out / "run.json").read_text(encoding="utf-8"))["status"] == "completed"
    return out


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_nlp_interrupted_mid_sweep_resumes_to_the_uninterrupted_front(tmp_path, signum):
    reference = tmp_path / "reference"
    assert optim_child("run", NLP, "--out", str(reference), "--quiet", *SHORT_NLP).returncode == 0
    out = _interrupted_then_resumed(tmp_path, NLP, SHORT_NLP, "ε level 1/", signum)
    assert (out / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    # the interrupted solve was solved again on resume, not kept as a failure
    assert "NonIpopt_Exception_Thrown" not in (out / "history.csv").read_text(encoding="utf-8")
    assert _same_but_times(reference / "history.csv", out / "history.csv")


def _same_but_times(a: Path, b: Path) -> bool:
    """The two CSVs agree in every column but the measured times."""
    import pandas as pd

    left, right = pd.read_csv(a), pd.read_csv(b)
    columns = [c for c in left.columns if c != "time_s"]
    return list(left.columns) == list(right.columns) and left[columns].equals(right[columns])


@pytest.mark.slow
def test_hybrid_interrupted_while_polishing_resumes_to_the_uninterrupted_front(tmp_path):
    reference = tmp_path / "reference"
    assert optim_child("run", HYBRID, "--out", str(reference), "--quiet", *SHORT_HYBRID).returncode == 0
    out = _interrupted_then_resumed(tmp_path, HYBRID, SHORT_HYBRID, "polish 2/", signal.SIGINT)
    assert (out / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    assert _same_but_times(reference / "polish.csv", out / "polish.csv")


def test_sigint_is_honoured_when_it_arrives_ignored(tmp_path, uninterrupted):
    """A run started with SIGINT ignored (a background job of a script) still stops on it, and resumes exactly."""
    out = _interrupted_then_resumed(tmp_path, QTT_CONFIG, [*SHORT_RUN, "--set", "output.progress_every=1"],
                                    "gen   12", signal.SIGINT, ignore_sigint=True)
    for name in ("pareto.csv", "history.csv"):
        assert (out / name).read_bytes() == (uninterrupted / name).read_bytes(), name


def test_an_interrupted_ipopt_solve_is_not_logged_or_checkpointed(tmp_path):
    """In-process: SIGINT while IPOPT iterates. CasADi swallows the KeyboardInterrupt; the solver still stops,
    and the solve is neither in the step log nor in the checkpoint."""
    problem = assemble(NLP).problem
    cache = SubproblemCache(problem, NLPSettings(name="nlp", max_iter=3000, tol=1e-14), verbose=False)
    subproblem = cache[0]  # built before the signal, so that it arrives inside IPOPT
    free = np.full(len(subproblem.others), np.inf)
    x0 = 0.5 * (problem.xl + problem.xu)
    steps = StepLog(Checkpoint(tmp_path / CHECKPOINT), "nlp", cache)
    timer = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
    with interrupts.handling():
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            subproblem_seconds = [steps.solve(0, x0, free).seconds for _ in range(100)]  # until the signal
        timer.join()
    assert "subproblem_seconds" not in locals()
    assert all(step.status != "NonIpopt_Exception_Thrown" for step in steps.steps)
    assert len(Checkpoint(tmp_path / CHECKPOINT).get("nlp", [])) == len(steps.steps)
    assert interrupts.requested() is None  # cleared on leaving the block


def test_ctrl_c_inside_the_cable_orientation_solves_stops_the_analysis():
    """The optimised cabin orientation solves IPOPT per pose (analyze, report, evaluate): CasADi swallows a Ctrl-C
    there too, and the analysis must stop rather than go on with the solve reported as failed."""
    config = Path(QTT_CONFIG).with_name("fast_cable.yaml")
    problem = assemble(config, ["problem.parameters.orientation=optimised"]).problem
    design = dict(problem.reference_design)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    with interrupts.handling():
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            for _ in range(50):  # 145 IPOPT solves each: the signal arrives inside one of them
                problem.evaluate_design(design)
        timer.join()


def test_a_stop_inside_a_native_call_is_a_keyboard_interrupt_however_the_extension_returns_it():
    """CasADi returns a Ctrl-C inside IPOPT differently by Python version; every form leaves as KeyboardInterrupt."""
    def returned_with_the_exception_set():  # CasADi on Python 3.13
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as handler_raised:
            raise SystemError("<built-in function Function_call> returned a result with an exception set") \
                from handler_raised

    with pytest.raises(KeyboardInterrupt) as caught, interrupts.native_call():
        returned_with_the_exception_set()
    assert isinstance(caught.value.__cause__, SystemError)
    with interrupts.handling():
        interrupts.request(signal.SIGTERM)
        with pytest.raises(KeyboardInterrupt), interrupts.native_call():
            pass  # swallowed: the call returned as if nothing happened (CasADi on 3.11), the request remains
        with pytest.raises(KeyboardInterrupt), interrupts.native_call():
            raise RuntimeError("Error in Function::call for 'solver' [IpoptInterface] at .../casadi/core/...")
    with pytest.raises(RuntimeError, match="not an interrupt"), interrupts.native_call():
        raise RuntimeError("not an interrupt")  # without a stop request, an extension's error stays what it is


def test_a_signal_inside_deferred_is_recorded_and_raised_by_the_next_raising_block():
    with interrupts.handling(), interrupts.deferred():
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.01)  # the handler runs here, between bytecodes; it must not raise
        assert interrupts.requested() == signal.SIGTERM
        with pytest.raises(KeyboardInterrupt), interrupts.raising():
            raise AssertionError("the block must not start once a stop was requested")
    assert interrupts.requested() is None


def test_an_interrupt_caught_inside_a_string_exec_leaves_python_m_optim_its_exit_code(tmp_path):
    """A stop that raised its KeyboardInterrupt inside code run from a string (scipy's ``exec("from numpy import
    *")`` at import, a dataclass's generated ``__init__``) and was answered by main() still exits 130: CPython
    3.11-3.13 marked such an interrupt unhandled, and ``python -m optim`` then died of SIGINT (-2) after its cleanup."""
    (tmp_path / "interrupted_in_exec.py").write_text(
        "import runpy\n"
        "import optim.cli\n"
        "def main():\n"
        "    try:\n"
        "        exec('raise KeyboardInterrupt')  # where the signal handler raised it\n"
        "    except KeyboardInterrupt:\n"
        "        return 130\n"
        "optim.cli.main = main\n"
        "runpy.run_module('optim', run_name='__main__')  # optim/__main__.py, with this main()\n",
        encoding="utf-8")
    env = {**child_env(), "PYTHONPATH": os.pathsep.join([str(tmp_path), *sys.path])}
    done = subprocess.run([sys.executable, "-m", "interrupted_in_exec"], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=60)
    assert (done.returncode, done.stderr) == (EXIT_INTERRUPTED, "")


#: one short run per kind of solver: the settings and the files an uninterrupted run writes byte for byte
#: (the NLP's and the polish's measured times aside)
EARLY_RUNS = {
    "nsga2": (QTT_CONFIG, SHORT_RUN, ("pareto.csv", "history.csv", "config.yaml")),
    "smsemoa": (QTT_CONFIG, [*SHORT_RUN, "--set", "algorithm.name=smsemoa"], ("pareto.csv", "history.csv",
                                                                             "config.yaml")),
    "nlp": (NLP, SHORT_NLP, ("pareto.csv", "config.yaml")),
    "hybrid": (HYBRID, SHORT_HYBRID, ("pareto.csv", "history.csv", "config.yaml")),
}


@pytest.fixture(scope="module")
def early_references(tmp_path_factory) -> dict[str, Path]:
    """The uninterrupted short run of each solver, made on first use."""
    made: dict[str, Path] = {}

    def reference(solver: str) -> Path:
        if solver not in made:
            config, settings, _ = EARLY_RUNS[solver]
            out = tmp_path_factory.mktemp(f"early-{solver}") / "run"
            done = optim_child("run", config, "--out", str(out), "--quiet", *settings)
            assert done.returncode == 0, done.stderr
            made[solver] = out
        return made[solver]

    return reference


def _signalled_after(seconds: float, *args: str) -> tuple[int, str]:
    """`python -m optim …` sent SIGTERM ``seconds`` after it started; (exit code, stderr)."""
    child = subprocess.Popen([sys.executable, "-m", "optim", *args], cwd=ROOT, env=child_env(),
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(seconds)
        child.send_signal(signal.SIGTERM)
        _, stderr = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    return child.returncode, stderr


def _check_early_stop(solver: str, out: Path, code: int, stderr: str, reference: Path) -> None:
    """A run signalled early: no directory (stopped before it was made) or an interrupted run.json, never a
    half-made directory; resumed, it is the uninterrupted run. A short run on a quiet machine may also have
    completed before the signal came (exit 0): then it is the uninterrupted run as it stands."""
    if not out.exists():
        assert code in (EXIT_INTERRUPTED, -signal.SIGTERM), stderr  # before the handlers, the default kills
        return
    assert code in (EXIT_OK, EXIT_INTERRUPTED) and "Traceback" not in stderr, stderr
    info = json.loads((out / "run.json").read_text(encoding="utf-8"))
    if code == EXIT_OK:  # the signal came after the run: nothing to resume
        assert (info["status"], info["partial"]) == ("completed", False)
    else:
        assert (info["status"], info["partial"]) == ("interrupted", True)
        resumed = optim_child("run", "--resume", str(out), "--quiet")
        assert resumed.returncode == 0, resumed.stderr
        assert json.loads((out / "run.json").read_text(encoding="utf-8"))["status"] == "completed"
    for name in EARLY_RUNS[solver][2]:
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    if solver == "nlp":
        assert _same_but_times(reference / "history.csv", out / "history.csv")
    if solver == "hybrid":
        assert _same_but_times(reference / "polish.csv", out / "polish.csv")


@pytest.mark.parametrize("solver", list(EARLY_RUNS))
def test_sigterm_as_the_run_directory_is_made_leaves_an_interrupted_run_that_resumes_exactly(tmp_path, solver,
                                                                                              early_references):
    """SIGTERM right after the run announces its directory, while the solver sets up (imports, builds the NLP):
    before, the run exited 130 leaving config.yaml alone, a directory that looked killed."""
    config, settings, _ = EARLY_RUNS[solver]
    out = tmp_path / "run"
    code, stderr, _ = signalled_child("run", config, "--out", str(out), *settings, when=f"→ {out}",
                                      signum=signal.SIGTERM)
    assert {p.name for p in out.iterdir()} >= {"config.yaml", "history.csv", "pareto.csv", "run.json"}
    _check_early_stop(solver, out, code, stderr, early_references(solver))


@pytest.mark.slow
@pytest.mark.parametrize("seconds", [0.5, 1.0, 1.5, 2.0])
@pytest.mark.parametrize("solver", list(EARLY_RUNS))
def test_sigterm_in_the_first_two_seconds_leaves_no_directory_or_an_interrupted_one(tmp_path, solver, seconds,
                                                                                    early_references):
    config, settings, _ = EARLY_RUNS[solver]
    out = tmp_path / "run"
    code, stderr = _signalled_after(seconds, "run", config, "--out", str(out), *settings)
    _check_early_stop(solver, out, code, stderr, early_references(solver))


def test_a_stop_that_breaks_a_solvers_first_import_is_an_interrupted_run(monkeypatch):
    """SIGTERM 1.5 s into a hybrid run landed while the hybrid imported scipy.stats on first use: HiGHS's C module
    failed with ``ImportError: initialization failed`` raised from the KeyboardInterrupt, and the run ended in a
    traceback with exit 1 (CI, Python 3.11). Such an exception is the stop: the run is interrupted, not failed; an
    ImportError of its own stays an error."""
    from optim import runner

    assembled = assemble(QTT_CONFIG, [])

    def import_broken_by_the_signal(*args, **kwargs):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as stop:
            raise ImportError("initialization failed") from stop

    monkeypatch.setattr(runner, "solve", import_broken_by_the_signal)
    result = runner._interruptible_solve(assembled.problem, assembled.config.algorithm, None, False, Checkpoint(None))
    assert result.partial and result.status == "interrupted" and len(result.X) == 0

    def missing_module(*args, **kwargs):
        raise ImportError("No module named 'not_installed'")

    monkeypatch.setattr(runner, "solve", missing_module)
    with pytest.raises(ImportError, match="not_installed"):
        runner._interruptible_solve(assembled.problem, assembled.config.algorithm, None, False, Checkpoint(None))
