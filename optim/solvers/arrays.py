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

from dataclasses import dataclass

import numpy as np
from pymoo.core.evaluator import Evaluator
from pymoo.core.individual import default_config
from pymoo.core.population import Population


def population_rows(pop, name: str) -> np.ndarray:
    """``pop.get(name)`` for ``X``, ``F`` or ``G``, read from each individual's attribute directly.

    pymoo's ``Population.get`` goes through ``Individual.get``, two attribute lookups and a list per
    individual; duplicate elimination asks for the designs of the offspring and the population
    several times a generation. The values are the same arrays.
    """
    return np.array([getattr(individual, name) for individual in pop])


def design_rows(pop) -> np.ndarray:
    """The designs of a population as rows: pymoo's duplicate elimination's ``func`` (its default is pop.get("X")).

    Designs given as rows already (a float array, as :class:`~optim.solvers.nsga2_arrays.ArrayNSGA2` hands pymoo's
    duplicate elimination) are those rows; a ``Population`` (an array of objects) is read individual by individual.
    """
    if isinstance(pop, np.ndarray) and pop.dtype != object:
        return pop
    return population_rows(pop, "X")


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


def evaluated_arrays(problem, X: np.ndarray, evaluate_values_of, **kwargs) -> tuple[dict[str, np.ndarray], np.ndarray,
                                                                                     frozenset[str]]:
    """The problem's values of the designs ``X`` (pymoo's ``problem.evaluate``, as its ``Evaluator`` calls it), their
    constraint violations by pymoo's default rule (:func:`pymoo_default_violation_rule`), and the keys evaluated.

    Returns
    -------
    values : dict of str to numpy.ndarray
        ``F``, ``G``, ``H``… as the problem returned them (the keys it returned None for left out).
    violation : numpy.ndarray, shape (n,)
        pymoo's ``calc_cv``: the positive parts of ``G`` plus those of ``|H| − 1e-4``, summed row by row.
    evaluated : frozenset of str
        What pymoo records in ``Individual.evaluated``: every key the problem answered, None or not.
    """
    out = problem.evaluate(X, return_values_of=evaluate_values_of, return_as_dictionary=True, **kwargs)
    config = default_config()
    values = {key: np.asarray(value) for key, value in out.items() if value is not None}
    G, H = values.get("G"), values.get("H")
    ieq = _violations(G, config["cv_ieq"]["eps"])
    eq = _violations(None if H is None else np.abs(H), config["cv_eq"]["eps"])
    violation = (np.zeros(len(X)) if ieq is None else ieq) + (0.0 if eq is None else eq)
    return values, violation, frozenset(out)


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
        set_evaluated(pop, *evaluated_arrays(problem, X, evaluate_values_of, **kwargs))


def set_evaluated(pop, values: dict[str, np.ndarray], violation: np.ndarray, evaluated: frozenset[str]) -> None:
    """Each individual's values, violation and evaluated keys, row by row, as pymoo's ``Evaluator`` leaves them."""
    for i, individual in enumerate(pop):
        for key, value in values.items():
            # a row of the problem's array is a view: copied, as pymoo's Population.set does (its issue #455)
            individual.set(key, value[i].copy() if value.ndim > 1 else value[i])
        individual.CV = violation[i:i + 1].copy()  # pymoo's cached CV: array([calc_cv(G, H)])
        individual.evaluated.update(evaluated)


@dataclass
class PopulationArrays:
    """A population as arrays, a row per design: what :class:`~optim.solvers.nsga2_arrays.ArrayNSGA2` keeps in
    place of pymoo's ``Population`` of ``Individual`` objects.

    ``rank`` and ``crowding`` are those the last survival gave a design (NaN in ``rank`` where none has: a new
    offspring, a design never ranked because it was infeasible), as pymoo's individuals keep theirs.
    """

    X: np.ndarray
    values: dict[str, np.ndarray]
    CV: np.ndarray
    rank: np.ndarray
    crowding: np.ndarray
    evaluated: frozenset[str] = frozenset()

    def __len__(self) -> int:
        return len(self.X)

    @property
    def F(self) -> np.ndarray:
        return self.values["F"]

    @classmethod
    def evaluated_designs(cls, X: np.ndarray, values: dict[str, np.ndarray], violation: np.ndarray,
                          evaluated: frozenset[str]) -> PopulationArrays:
        """New designs just evaluated: not ranked yet."""
        unset = np.full(len(X), np.nan)
        return cls(X, values, violation, unset, unset.copy(), evaluated)

    @classmethod
    def of(cls, pop) -> PopulationArrays:
        """The arrays of a pymoo ``Population`` whose individuals are all evaluated."""
        first = pop[0]
        keys = frozenset(first.evaluated)
        values = {key: np.array([individual.get(key) for individual in pop]) for key in sorted(keys)
                  if first.get(key) is not None}
        rank = np.array([np.nan if (r := individual.get("rank")) is None else r for individual in pop], dtype=float)
        crowding = np.array([np.nan if (c := individual.get("crowding")) is None else c for individual in pop],
                            dtype=float)
        return cls(np.array([individual.X for individual in pop]), values,
                   np.array([individual.CV[0] for individual in pop], dtype=float), rank, crowding, keys)

    def take(self, index: np.ndarray) -> PopulationArrays:
        """The designs ``index`` (an integer array), in its order."""
        return PopulationArrays(self.X[index], {key: value[index] for key, value in self.values.items()},
                                self.CV[index], self.rank[index], self.crowding[index], self.evaluated)

    def merged(self, other: PopulationArrays) -> PopulationArrays:
        """These designs followed by ``other``'s (pymoo's ``Population.merge``)."""
        return PopulationArrays(np.concatenate([self.X, other.X]),
                                {key: np.concatenate([value, other.values[key]]) for key, value in self.values.items()},
                                np.concatenate([self.CV, other.CV]), np.concatenate([self.rank, other.rank]),
                                np.concatenate([self.crowding, other.crowding]), self.evaluated | other.evaluated)

    def population(self):
        """pymoo's ``Population`` of these designs, each ``Individual`` as pymoo's NSGA-II leaves it (``X``, the
        evaluated values, ``CV``; ``rank`` and ``crowding`` where ranked)."""
        pop = Population.new("X", self.X.copy())
        set_evaluated(pop, self.values, self.CV, self.evaluated)
        for i in np.flatnonzero(~np.isnan(self.rank)):
            pop[i].set("rank", int(self.rank[i]))
            pop[i].set("crowding", self.crowding[i])
        return pop


def binary_tournament(pop, P, algorithm, random_state=None, **kwargs):
    """NSGA-II's binary tournament (pymoo's ``binary_tournament``, ``comp_by_dom_and_crowding``) on arrays.

    Parameters
    ----------
    pop : pymoo.core.population.Population or PopulationArrays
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
    arrays = pop if isinstance(pop, PopulationArrays) else PopulationArrays.of(pop)
    cv, F, crowding = arrays.CV, arrays.F, arrays.crowding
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
