"""NSGA-II's survival on arrays: pymoo's rank and crowding, with its feasibility split read from the violations.

pymoo's ``Survival.do`` splits a population into feasible and infeasible designs through
``split_by_feasibility``, which asks every individual for ``F``, ``CV`` and ``FEAS`` through
``Individual.get``, and ``RankAndCrowding._do`` writes each ranked design's rank and crowding distance
back one individual at a time. :func:`rank_and_crowding_survivors` is pymoo 0.6.2's ``Survival.do`` and
``RankAndCrowding._do`` on arrays — the non-dominated sorting (``survival.nds``, moocore's ``pareto_rank``),
the crowding function and the randomised sort of the splitting front stay pymoo's own objects and draws —
and :class:`RankAndCrowdingOnArrays` is that function behind pymoo's ``Population`` interface. The survivors
are pymoo's, in pymoo's order, with pymoo's ranks and crowding distances (tests/test_algorithms.py).
"""

from __future__ import annotations

import numpy as np
from pymoo.core.population import Population
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding
from pymoo.util import default_random_state
from pymoo.util.randomized_argsort import randomized_argsort


def _ranked_survivors(survival: RankAndCrowding, F: np.ndarray, subset: np.ndarray, n_survive: int,
                      rank: np.ndarray, crowding: np.ndarray, random_state) -> list[int]:
    """pymoo's ``RankAndCrowding._do`` on the designs ``subset``: whole fronts while they fit, the splitting front
    by descending crowding distance (ties in random order); the rank and crowding of every design of the fronts
    sorted set in ``rank`` and ``crowding``. Returns the survivors as indices into the whole population."""
    F_subset = F[subset].astype(float, copy=False)
    survivors: list[int] = []
    for k, front in enumerate(survival.nds.do(F_subset, n_stop_if_ranked=n_survive)):
        order = np.arange(len(front))
        if len(survivors) + len(order) > n_survive:
            n_remove = len(survivors) + len(front) - n_survive
            crowding_of_front = survival.crowding_func.do(F_subset[front, :], n_remove=n_remove)
            order = randomized_argsort(crowding_of_front, order="descending", method="numpy",
                                       random_state=random_state)[:-n_remove]
        else:
            crowding_of_front = survival.crowding_func.do(F_subset[front, :], n_remove=0)
        rank[subset[front]] = k
        crowding[subset[front]] = crowding_of_front
        survivors.extend(subset[front[order]])
    return survivors


def rank_and_crowding_survivors(survival: RankAndCrowding, problem, F: np.ndarray, violation: np.ndarray,
                                n_survive: int | None, rank: np.ndarray, crowding: np.ndarray,
                                random_state) -> np.ndarray:
    """The survivors of NSGA-II's selection (pymoo's ``RankAndCrowding.do``) as indices, in pymoo's order.

    Parameters
    ----------
    survival : RankAndCrowding
        Its sorting and crowding function are used, and its ``filter_infeasible``.
    F, violation : numpy.ndarray
        Objectives (n, n_obj) and constraint violations (n,) of the population.
    rank, crowding : numpy.ndarray, shape (n,)
        Updated in place: the rank and crowding distance of every design the sorting reached, as pymoo sets them
        on its individuals (the others keep theirs).

    Feasible means a violation ≤ 0 (pymoo's ``cv_eps`` default); the infeasible designs fill the places the
    feasible ones leave, by increasing violation in the same stable order as pymoo's.
    """
    n = len(F)
    n_survive = n if n_survive is None else min(n_survive, n)
    if survival.filter_infeasible and problem.has_constraints():
        feasible = np.where(violation <= 0.0)[0]
        infeasible = np.where(~(violation <= 0.0))[0]
        infeasible = infeasible[np.argsort(violation[infeasible])]
        survivors = [] if len(feasible) == 0 else _ranked_survivors(
            survival, F, feasible, min(len(feasible), n_survive), rank, crowding, random_state)
        if n_survive > len(survivors):
            survivors.extend(infeasible[:n_survive - len(survivors)])
    else:
        survivors = _ranked_survivors(survival, F, np.arange(n), n_survive, rank, crowding, random_state)
    return np.asarray(survivors, dtype=int)


class RankAndCrowdingOnArrays(RankAndCrowding):
    """NSGA-II's survival (pymoo's ``RankAndCrowding``) on a pymoo ``Population``, computed by
    :func:`rank_and_crowding_survivors` and the ranks and crowding distances written back to the individuals."""

    @default_random_state
    def do(self, problem, pop, *args, n_survive=None, random_state=None, return_indices=False, **kwargs):
        if len(pop) == 0:
            return pop
        F = np.array([individual.F for individual in pop])
        violation = np.array([individual.CV[0] for individual in pop])
        rank, crowding = np.full(len(pop), np.nan), np.full(len(pop), np.nan)
        survivors = rank_and_crowding_survivors(self, problem, F, violation, n_survive, rank, crowding, random_state)
        for i in np.flatnonzero(~np.isnan(rank)):
            pop[i].set("rank", int(rank[i]))
            pop[i].set("crowding", crowding[i])
        if return_indices:
            return [int(i) for i in survivors]
        return pop[survivors] if len(survivors) else Population()
