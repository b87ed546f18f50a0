"""Killed runs resume exactly; incomplete run directories are recognisable and refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import QTT_CONFIG as QTT
from helpers import SHORT_RUN as SHORT
from helpers import optim_child as optim

from optim.cli import main

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("stage", [
    "after_checkpoint:1",     # right after the first checkpoint (generation 5)
    "after_checkpoint:3",     # after the third (generation 15)
    "after_journal:2",        # generations 6-10 appended to the journal, their state not yet saved
    "mid_generation:13",      # inside generation 13, between two checkpoints
    "between_result_files",   # the run finished: pareto.csv written, history.csv and run.json not
])
def test_sigkill_then_resume_gives_the_uninterrupted_front(tmp_path, uninterrupted, stage):
    """SIGKILL at a given point, `run --resume`: pareto.csv and history.csv byte-identical to the uninterrupted run."""
    out = tmp_path / "run"
    killed = optim("run", QTT, "--out", str(out), "--quiet", *SHORT, kill_at=stage)
    assert killed.returncode == -9
    assert not (out / "run.json").exists()  # a killed run is recognisable: no run.json
    resumed = optim("run", "--resume", str(out), "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    for name in ("pareto.csv", "history.csv"):
        assert (out / name).read_bytes() == (uninterrupted / name).read_bytes(), name
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "completed" and not (out / "checkpoint.pkl").exists()
    assert info["evaluations"] == json.loads((uninterrupted / "run.json").read_text())["evaluations"]


def test_nlp_resumes_at_the_next_unfinished_subproblem(tmp_path):
    """Killed after 4 IPOPT subproblems, the ε-constraint run replays them and finishes with the same front."""
    config = str(ROOT / "configs" / "qtt_nlp.yaml")
    short = ["--set", "algorithm.n_levels=4", "--set", "algorithm.multistart=0"]
    reference = tmp_path / "reference"
    assert optim("run", config, "--out", str(reference), "--quiet", *short).returncode == 0
    out = tmp_path / "killed"
    assert optim("run", config, "--out", str(out), "--quiet", *short, kill_at="after_checkpoint:4").returncode == -9
    resumed = optim("run", "--resume", str(out), "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    assert (out / "pareto.csv").read_bytes() == (reference / "pareto.csv").read_bytes()
    assert json.loads((out / "run.json").read_text())["resumed_after_subproblems"] == 4


def test_resume_refuses_a_completed_run_and_extra_settings(uninterrupted, capsys):
    """--resume of a finished run, or with a config or --set beside it, is bad input."""
    assert main(["run", "--resume", str(uninterrupted)]) == 2
    assert capsys.readouterr().err.strip() == (
        f"error: --resume {uninterrupted}: the run is already completed; nothing to resume")
    assert main(["run", QTT, "--resume", str(uninterrupted)]) == 2
    assert "give the run directory alone" in capsys.readouterr().err
    assert main(["run"]) == 2
    assert capsys.readouterr().err.strip() == "error: run: expected CONFIG (or --resume RUN_DIR)"


def test_compare_and_plot_refuse_an_incomplete_run(tmp_path, uninterrupted, capsys):
    """A run directory without run.json is refused by compare and plot unless --allow-partial."""
    out = tmp_path / "killed"
    optim("run", QTT, "--out", str(out), "--quiet", *SHORT, kill_at="between_result_files")
    assert main(["compare", str(uninterrupted), str(out)]) == 2
    message = capsys.readouterr().err.strip()
    assert message == f"error: {out}: run is incomplete (no run.json: the run was killed or is still running); " \
                      "its front may be partial (use --allow-partial to compare it)"
    assert main(["plot", str(out), "--out", str(tmp_path / "p")]) == 2
    assert main(["compare", str(uninterrupted), str(out), "--allow-partial"]) == 0


def test_run_json_counts_infeasible_evaluations_by_reason(uninterrupted):
    """run.json says how many evaluations violated each constraint (and how many could not be evaluated)."""
    report = json.loads((uninterrupted / "run.json").read_text())["infeasible_evaluations"]
    assert report["evaluations"] == 20 * 25
    assert set(report["violating"]) <= {"leg_length_min", "leg_length_max", "conditioning", "r_B1_le_r_B2",
                                        "h_B_le_h_PB", "alpha_4_le_alpha_3", "model_not_evaluable"}
    assert sum(report["violating"].values()) > 0  # random initial designs break the orderings


def test_a_checkpoint_save_does_not_grow_with_the_run(tmp_path):
    """The states (population, random state) are rewritten at each save; the history rows and fronts are appended
    to the journal, one line a generation. The states vary with the size of the population's front (pymoo's
    ``opt``), not with the generation: at 120 generations they are not 6 times those at 20, the journal is."""
    from optim.assembly import assemble
    from optim.checkpoint import CHECKPOINT, JOURNAL, Checkpoint
    from optim.solvers.nsga2 import solve_population

    sizes = {}
    for generations in (20, 120):
        loaded = assemble(QTT, ["algorithm.pop_size=20", f"algorithm.termination.n_gen={generations}",
                                "algorithm.checkpoint_every=10"])
        directory = tmp_path / str(generations)
        directory.mkdir()
        checkpoint = Checkpoint(directory / CHECKPOINT)
        result = solve_population(loaded.problem, loaded.config.algorithm, checkpoint=checkpoint)
        sizes[generations] = (directory / CHECKPOINT).stat().st_size, (directory / JOURNAL).stat().st_size
        journal = (directory / JOURNAL).read_bytes().splitlines()
        assert len(journal) == generations == len(result.history)
        rows = [record["row"] for record in Checkpoint(directory / CHECKPOINT).records("nsga2")]
        assert rows == [{k: v for k, v in row.items() if k != "hypervolume"} for row in result.history]
    assert sizes[120][0] < 1.5 * sizes[20][0] and sizes[120][1] > 5 * sizes[20][1], sizes


def test_a_checkpoint_from_before_the_journal_resumes_through_a_second_kill(tmp_path, uninterrupted):
    """A format-3 checkpoint (the history and fronts inside the state, no journal), resumed, killed again, resumed:
    the first save after the old state journals every generation, so the second resume finds them all."""
    import pickle

    from optim.checkpoint import CHECKPOINT, JOURNAL, MAGIC, MAGIC_3, Checkpoint, decode, encode
    from optim.solvers.nsga2 import _saved_generations

    out = tmp_path / "run"
    assert optim("run", QTT, "--out", str(out), "--quiet", *SHORT, kill_at="after_checkpoint:2").returncode == -9
    header, states = decode((out / CHECKPOINT).read_bytes())
    data = pickle.loads(states)  # noqa: S301 - the test's own checkpoint
    state = data["nsga2"]
    history, fronts = _saved_generations(Checkpoint(out / CHECKPOINT), state, 2)
    data["nsga2"] = {**{k: v for k, v in state.items() if k != "generations"}, "history": history, "fronts": fronts}
    old = encode(header["versions"], pickle.dumps(data, protocol=pickle.HIGHEST_PROTOCOL))
    (out / CHECKPOINT).write_bytes(MAGIC_3 + old[len(MAGIC):])
    (out / JOURNAL).unlink()
    assert len(history) == 10
    assert optim("run", "--resume", str(out), "--quiet", kill_at="after_checkpoint:1").returncode == -9
    assert (out / CHECKPOINT).read_bytes().startswith(MAGIC)  # rewritten in the current format, with its journal
    resumed = optim("run", "--resume", str(out), "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    for name in ("pareto.csv", "history.csv"):
        assert (out / name).read_bytes() == (uninterrupted / name).read_bytes(), name
