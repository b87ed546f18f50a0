"""optim.batch: the compiled column loop gives the virtual machine's numbers to the bit, whatever the thread
count, survives pickling (sweeps and checkpoints), and falls back to CasADi's map where it cannot run."""

from __future__ import annotations

import pickle

import casadi as ca
import numpy as np
import pytest

from optim.batch import BatchFunction
from optim.bench import random_designs
from optim.problems.qtt import QTTDimensionalProblem


@pytest.fixture(scope="module")
def qtt_inputs():
    problem = QTTDimensionalProblem()
    X = random_designs(problem, 60, seed=4)
    return problem, problem.pair_inputs(problem.named(X))


def test_compiled_loop_equals_the_virtual_machine_for_any_thread_count(qtt_inputs):
    problem, inputs = qtt_inputs
    virtual = BatchFunction(problem.point_function, jit=False)(*inputs)
    for threads in (1, 2, 3, 7):
        compiled = BatchFunction(problem.point_function, n_threads=threads)
        assert compiled._columns is not None, "the compiled column loop was not built"
        for expected, got in zip(virtual, compiled(*inputs), strict=True):
            np.testing.assert_array_equal(got, expected)  # -ffp-contract=off: the very same operations


def test_a_small_batch_and_a_shared_input(qtt_inputs):
    problem, inputs = qtt_inputs
    batch = BatchFunction(problem.point_function, n_threads=2)
    few = [inputs[0][:3], inputs[1][:3], inputs[2]]  # fewer columns than one thread's share
    virtual = BatchFunction(problem.point_function, jit=False)(*few)
    for expected, got in zip(virtual, batch(*few), strict=True):
        np.testing.assert_array_equal(got, expected)


def test_pickled_batch_function_rebuilds_its_loop(qtt_inputs):
    problem, inputs = qtt_inputs
    batch = problem.batch_function
    again = pickle.loads(pickle.dumps(batch))
    assert again._columns is not None
    for expected, got in zip(batch(*inputs), again(*inputs), strict=True):
        np.testing.assert_array_equal(got, expected)


def test_threads_from_the_environment(monkeypatch):
    monkeypatch.setenv("OPTIM_THREADS", "1")
    x = ca.SX.sym("x", 2)
    assert BatchFunction(ca.Function("f", [x], [x * 2.0])).n_threads == 1


def test_sparse_output_falls_back_to_casadi_map():
    x = ca.SX.sym("x", 3)
    function = ca.Function("diagonal", [x], [ca.diag(x)])  # a 3×3 output with 6 structural zeros
    batch = BatchFunction(function)
    assert batch._columns is None
    values = np.arange(12.0).reshape(4, 3)
    out = batch(values)[0]
    np.testing.assert_array_equal(out, np.stack([np.diag(v) for v in values]))


def test_a_keyed_point_function_is_cached_and_loaded_bit_for_bit(tmp_path, monkeypatch):
    """QTT's graph is saved at its first build and loaded the next time (no rebuild), the same graph to the byte;
    a damaged file is built again; a subclass that builds its own graph is never served by its base's key."""
    import casadi as ca

    from optim.problems.qtt import QTTDimensionalProblem

    monkeypatch.setenv("OPTIM_CACHE", str(tmp_path))
    built = QTTDimensionalProblem().point_function
    saved = list((tmp_path / "jit" / "graphs").glob("*.casadi"))
    assert len(saved) == 1
    calls = []
    monkeypatch.setattr(QTTDimensionalProblem, "build_point_function",
                        lambda self: calls.append(1) or ca.Function("never", [], []))
    loaded = QTTDimensionalProblem().point_function
    assert calls == [] and loaded.serialize() == built.serialize()
    saved[0].write_text("damaged", encoding="utf-8")
    monkeypatch.undo()
    monkeypatch.setenv("OPTIM_CACHE", str(tmp_path))
    assert QTTDimensionalProblem().point_function.serialize() == built.serialize()

    class Other(QTTDimensionalProblem):
        def build_point_function(self):
            calls.append(1)
            return super().build_point_function()

    assert Other().point_function.name_out() == QTTDimensionalProblem().point_function.name_out()
    assert calls == [1]


def test_threads_are_chosen_by_measurement_and_never_change_the_numbers(monkeypatch):
    """The column loop alternates all threads and one for a few calls, keeps the faster, measures again later;
    every choice gives the same bits. With OPTIM_THREADS set, nothing is chosen."""
    from optim.batch import ThreadChoice
    from optim.problems.qtt import QTTDimensionalProblem

    choice = ThreadChoice(2)
    counts = []
    for _ in range(2):
        counts.append(choice.next_count())
        choice.record(counts[-1], 1.0 if counts[-1] == 2 else 0.5)  # one thread faster: a busy second core
    assert counts == [2, 1] and choice.chosen == 1  # a clear verdict: one pair
    assert {choice.next_count() for _ in range(ThreadChoice.KEEP)} == {1}
    assert choice.next_count() == 2  # measured again

    problem = QTTDimensionalProblem()
    X = random_designs(problem, 60)
    assert choice.chosen == 1
    results = [problem.evaluate(X).F for _ in range(2 * ThreadChoice.TRIALS + 2)]  # trials with 2 and 1 threads
    assert all(np.array_equal(results[0], other) for other in results[1:])
    monkeypatch.setenv("OPTIM_THREADS", "2")
    assert QTTDimensionalProblem().batch_function._threads is None


def _measure(choice, one_thread_time: float, pairs: int) -> list[int]:
    """Run one measurement of ``pairs`` pairs through a ThreadChoice (two threads taking 1.0 s a column)."""
    counts = []
    for _ in range(2 * pairs):
        counts.append(choice.next_count())
        choice.record(counts[-1], 1.0 if counts[-1] == 2 else one_thread_time)
    return counts


def _kept(choice) -> int:
    """The calls the current choice is kept before the next measurement begins."""
    kept = 0
    while (choice.next_count(), choice._cycle)[1] != 0 and kept < 10_000:
        kept += 1
    choice._cycle = -1  # the trial call just asked for is asked again by the next measurement
    return kept


def test_a_clear_choice_is_confirmed_by_one_pair_and_kept_longer_each_time():
    """Measuring costs the slower count's calls: a clear first pair (one count 1.2× faster) decides, and a clear
    verdict is confirmed by a single pair and kept twice as long each time it holds, up to LONGEST_KEEP; a
    confirmation that fails is followed at once by a full measurement, which alone may change the choice; a close
    pair is extended to a full measurement, and a close verdict is measured in full each time."""
    from optim.batch import ThreadChoice

    choice = ThreadChoice(2)
    assert _measure(choice, 0.5, 1) == [2, 1] and choice.chosen == 1
    keeps = [_kept(choice)]
    for _ in range(4):
        assert _measure(choice, 0.5, 1) == [2, 1] and choice.chosen == 1
        keeps.append(_kept(choice))
    assert keeps == [ThreadChoice.KEEP, 120, 240, ThreadChoice.LONGEST_KEEP, ThreadChoice.LONGEST_KEEP]
    # the second core becomes free: the confirmation fails, the choice stands until the full measurement made at once
    _measure(choice, 1.5, 1)
    assert choice.chosen == 1 and _kept(choice) == 0
    assert _measure(choice, 1.5, ThreadChoice.TRIALS) == [2, 1] * ThreadChoice.TRIALS and choice.chosen == 2
    assert _kept(choice) == ThreadChoice.KEEP
    # a close first pair (1.1×) is extended to a full measurement; a close verdict is measured in full every time
    close = ThreadChoice(2)
    assert _measure(close, 1.1, ThreadChoice.TRIALS) == [2, 1] * ThreadChoice.TRIALS and close.chosen == 2
    for _ in range(3):
        assert _kept(close) == ThreadChoice.KEEP
        assert _measure(close, 1.1, ThreadChoice.TRIALS) == [2, 1] * ThreadChoice.TRIALS and close.chosen == 2
