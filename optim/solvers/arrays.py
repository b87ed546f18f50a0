"""pymoo's per-individual steps of a generation, on arrays: evaluation bookkeeping and NSGA-II's tournament.

pymoo keeps a population as an array of ``Individual`` objects and reads and writes them one by one: its
``Evaluator`` sets ``F`` and ``G`` through ``Population.set`` (two attribute lookups and a copy per individual and
key) and leaves each constraint violation to be computed on first use (``Individual.CV``, ``calc_cv`` per
individual); NSGA-II's ``binary_tournament`` compares the two candidates of each tournament in a Python loop. Of a
default QTT run's solver time these were about a third (``cProfile``, BENCHMARKS.md). Both are replaced here
through pymoo's own extension points — ``Algorithm(evaluator=…)`` and ``TournamentSelection(func_comp=…)`` — by
array code that computes the very same values in the same order:

- :class:`ArrayEvaluator` sets ``F``, ``G``, ``H`` and ``CV`` of every individual from the problem's arrays, the
  violation by pymoo's own rule (``calc_cv`` with the individuals' default config: the sum of the positive parts
  of ``G`` plus that of ``|H| − 1e-4``), row by row as pymoo sums it;
- :func:`binary_tournament` is pymoo 0.6.2's ``binary_tournament`` (``comp_by_dom_and_crowding``) on arrays: the
  smaller violation wins where either candidate is infeasible, else Pareto dominance, else the larger crowding
  distance; a tie is drawn by ``random_state.choice([a, b])`` exactly as pymoo draws it, tie by tie in tournament
  order, so that the generator's stream — and the whole run — is pymoo's to the bit (tests/test_algorithms.py).
"""

from __future__ import annotations

import numpy as np
from pymoo.core.evaluator import Evaluator
from pymoo.core.individual import default_config


def _violations(values: np.ndarray | None, eps: float) -> np.ndarray | None:
    """pymoo's ``constr_to_cv`` (positive parts summed, no scale or power) of each row, or None without columns."""
    if values is None or values.ndim != 2 or values.shape[1] == 0:
        return None
    return np.sum(np.maximum(0.0, values - eps), axis=1)


def pymoo_default_violation_rule() -> bool:
    """Whether pymoo's default constraint-violation config is the one :class:`ArrayEvaluator` reproduces."""
    config = default_config()
    ieq, eq = config["cv_ieq"], config["cv_eq"]
    return (config["cache"] and ieq["scale"] is None and ieq["pow"] is None and ieq["func"] is np.sum
            and eq["scale"] is None and eq["pow"] is None and eq["func"] is np.sum)


class ArrayEvaluator(Evaluator):
    """pymoo's ``Evaluator`` with the results set on the individuals from arrays, their violations computed once.

    The counts, the skipping of evaluated individuals and the callback stay pymoo's (``Evaluator.eval``); only
    ``_eval`` — the problem's call and the writing back — is replaced. Where pymoo's violation config is not its
    default (:func:`pymoo_default_violation_rule`), pymoo's own ``_eval`` runs.
    """

    def _eval(self, problem, pop, evaluate_values_of, **kwargs):
        if not pymoo_default_violation_rule():  # pragma: no cover - a pymoo with another default
            return super()._eval(problem, pop, evaluate_values_of, **kwargs)
        X = np.array([individual.X for individual in pop])
        out = problem.evaluate(X, return_values_of=evaluate_values_of, return_as_dictionary=True, **kwargs)
        config = default_config()
        arrays = {key: np.asarray(value) for key, value in out.items() if value is not None}
        G, H = arrays.get("G"), arrays.get("H")
        ieq = _violations(G, config["cv_ieq"]["eps"])
        eq = _violations(None if H is None else np.abs(H), config["cv_eq"]["eps"])
        n = len(pop)
        violation = (np.zeros(n) if ieq is None else ieq) + (0.0 if eq is None else eq)
        keys = set(out)
        for i, individual in enumerate(pop):
            for key, value in arrays.items():
                # a row of the problem's array is a view: copied, as pymoo's Population.set does (its issue #455)
                individual.set(key, value[i].copy() if value.ndim > 1 else value[i])
            individual.CV = violation[i:i + 1].copy()  # pymoo's cached CV: array([calc_cv(G, H)])
            individual.evaluated.update(keys)


def binary_tournament(pop, P, algorithm, random_state=None, **kwargs):
    """NSGA-II's binary tournament (pymoo's ``binary_tournament``, ``comp_by_dom_and_crowding``) on arrays.

    Parameters
    ----------
    pop : pymoo.core.population.Population
    P : numpy.ndarray, shape (n, 2)
        The candidates of each tournament (indices into ``pop``).
    algorithm : pymoo.core.algorithm.Algorithm
        Its ``random_state`` draws the ties, as in pymoo.

    Returns
    -------
    numpy.ndarray, shape (n, 1)
        The winner of each tournament.
    """
    n_tournaments, n_parents = P.shape
    if n_parents != 2:
        raise ValueError("Only implemented for binary tournament!")
    if algorithm.tournament_type != "comp_by_dom_and_crowding":  # pragma: no cover - NSGA-II's only type
        raise ValueError(f"tournament type {algorithm.tournament_type!r} is not NSGA-II's")
    cv = np.array([individual.CV[0] for individual in pop], dtype=float)
    F = np.array([individual.F for individual in pop], dtype=float)
    crowding = np.array([np.nan if (c := individual.get("crowding")) is None else c for individual in pop],
                        dtype=float)
    a, b = P[:, 0], P[:, 1]
    winner = np.full(n_tournaments, -1, dtype=P.dtype)
    tie = np.zeros(n_tournaments, dtype=bool)
    infeasible = (cv[a] > 0.0) | (cv[b] > 0.0)
    # at least one infeasible: the smaller violation wins (pymoo's compare, smaller_is_better)
    winner = np.where(infeasible & (cv[a] < cv[b]), a, winner)
    winner = np.where(infeasible & (cv[a] > cv[b]), b, winner)
    tie |= infeasible & ~(cv[a] < cv[b]) & ~(cv[a] > cv[b])
    # both feasible: Pareto dominance (Dominator.get_relation without violations), then the larger crowding
    a_better, b_better = np.any(F[a] < F[b], axis=1), np.any(F[b] < F[a], axis=1)
    feasible = ~infeasible
    winner = np.where(feasible & a_better & ~b_better, a, winner)
    winner = np.where(feasible & b_better & ~a_better, b, winner)
    undecided = feasible & ~(a_better ^ b_better)
    winner = np.where(undecided & (crowding[a] > crowding[b]), a, winner)
    winner = np.where(undecided & (crowding[a] < crowding[b]), b, winner)
    tie |= undecided & ~(crowding[a] > crowding[b]) & ~(crowding[a] < crowding[b])
    state = algorithm.random_state
    for i in np.flatnonzero(tie):  # in tournament order, one draw each, as pymoo's loop draws them
        winner[i] = state.choice([a[i], b[i]])
    return winner[:, None].astype(int, copy=False)
