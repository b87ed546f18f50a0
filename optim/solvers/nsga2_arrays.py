"""pymoo's NSGA-II with its population kept as arrays: the same generations, to the bit, without ``Individual`` objects.

pymoo keeps a population as an array of ``Individual`` objects and moves every value through them: a generation of
a default QTT run creates 100 individuals, sets and reads ``X``, ``F``, ``G``, ``CV``, rank and crowding on each
of them several times, and pickles them all for a checkpoint. Of that run's loop, this bookkeeping was half the
time pymoo took beside the model (BENCHMARKS.md). :class:`ArrayNSGA2` is pymoo's ``NSGA2`` whose generations after
the first run on :class:`~optim.solvers.arrays.PopulationArrays`:

- mating is pymoo's ``InfillCriterion.do`` / ``Mating._do`` loop on arrays — its tournament selection
  (``TournamentSelection.do`` with :func:`~optim.solvers.arrays.binary_tournament`), its crossover's ``_do`` (SBX)
  inside ``Crossover.do``'s draws (which matings cross), its mutation's ``_do`` (polynomial) inside
  ``Mutation.do``'s draws (which offspring mutate), the repair's ``_do``, and the configured duplicate elimination's
  own ``do`` on design rows — until the offspring are complete or pymoo's 100 matings are spent;
- evaluation is pymoo's ``Evaluator`` call of the problem (:func:`~optim.solvers.arrays.evaluated_arrays`), its
  count kept;
- survival is pymoo's rank and crowding (:func:`~optim.solvers.survival.rank_and_crowding_survivors`), and
  ``_post_advance`` (optimum, termination, display, callback, generation counter) pymoo's own.

Every random draw is pymoo's, from the algorithm's generator, in pymoo's order, and every value is computed by the
same operations, so that a run's final population and its generator state are pymoo's NSGA-II's exactly
(tests/test_algorithms.py, on constrained and unconstrained problems, with repair, odd offspring counts and
duplicates). The first generation (sampling, its evaluation and survival) is pymoo's own code. ``pop`` and ``opt``
stay pymoo's attributes: a ``Population`` is built from the arrays when one is read, and a checkpoint pickles the
arrays.
"""

from __future__ import annotations

import math

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.duplicate import DefaultDuplicateElimination, NoDuplicateElimination
from pymoo.core.mating import Mating
from pymoo.core.variable import get
from pymoo.operators.selection.tournament import TournamentSelection

from optim.solvers.arrays import ArrayEvaluator, PopulationArrays, binary_tournament, design_rows, evaluated_arrays
from optim.solvers.survival import RankAndCrowdingOnArrays, rank_and_crowding_survivors


class ArrayNSGA2(NSGA2):
    """pymoo's ``NSGA2`` with its population as :class:`~optim.solvers.arrays.PopulationArrays` after the first
    generation (the module's docstring says what runs where).

    Built with the operators :func:`optim.solvers.moea.build_algorithm` gives NSGA-II: ``TournamentSelection`` with
    :func:`~optim.solvers.arrays.binary_tournament`, a two-parent two-offspring crossover and a mutation without
    ``vtype`` or operator repair, :class:`~optim.solvers.survival.RankAndCrowdingOnArrays`,
    :class:`~optim.solvers.arrays.ArrayEvaluator` without callback, no archive, and pymoo's default or no duplicate
    elimination on design rows; :meth:`_setup` refuses others.
    """

    def __init__(self, *args, **kwargs) -> None:
        self._arrays: PopulationArrays | None = None
        self._population = None
        self._optimum = None
        super().__init__(*args, **kwargs)

    # pymoo's attributes, built from the arrays when read ------------------------------------------------------

    @property
    def pop(self):
        """pymoo's ``Population`` of the current designs (built from the arrays on first reading)."""
        if self._population is None and self._arrays is not None:
            self._population = self._arrays.population()
        return self._population

    @pop.setter
    def pop(self, value) -> None:  # pymoo's own code sets it up to the first generation's survival
        self._population, self._arrays = value, None

    @property
    def opt(self):
        """pymoo's NSGA-II optimum (``NSGA2._set_optimum``): the first front, or the least infeasible design."""
        if self._optimum is None and self._arrays is not None:
            arrays = self._arrays
            if np.any(arrays.CV <= 0.0):  # pymoo's has_feasible: FEAS is CV ≤ cv_eps (0)
                self._optimum = self.pop[arrays.rank == 0]
            else:
                self._optimum = self.pop[[int(np.argmin(arrays.CV))]]
        return self._optimum

    @opt.setter
    def opt(self, value) -> None:
        self._optimum = value

    def _set_optimum(self, **kwargs) -> None:
        if self._arrays is None:
            super()._set_optimum(**kwargs)
        else:
            self._optimum = None  # found from the arrays when read

    @property
    def population_arrays(self) -> PopulationArrays | None:
        """The current designs as arrays (None until the first generation has been run; read from pymoo's
        ``Population`` after the first generation, which pymoo's own code runs)."""
        if self._arrays is None and self.is_initialized and self._population is not None:
            self._arrays = PopulationArrays.of(self._population)
        return self._arrays

    def __getstate__(self):
        state = self.__dict__.copy()
        if state["_arrays"] is not None:  # the checkpoint holds the arrays; pymoo's objects are rebuilt from them
            state["_population"] = state["_optimum"] = None
        return state

    # the generation ---------------------------------------------------------------------------------------------

    def _setup(self, problem, **kwargs) -> None:
        super()._setup(problem, **kwargs)
        mating, crossover, mutation = self.mating, self.mating.crossover, self.mating.mutation
        supported = (
            type(mating) is Mating and isinstance(mating.selection, TournamentSelection)
            and mating.selection.func_comp is binary_tournament and mating.selection.pressure == 2
            and mating.selection.vtype is None and mating.selection.repair is None
            and crossover.n_parents == crossover.n_offsprings == 2
            and crossover.vtype is None and crossover.repair is None
            and mutation.vtype is None and mutation.repair is None
            and self.repair.vtype is None and self.repair.repair is None
            and type(self.survival) is RankAndCrowdingOnArrays
            and type(self.evaluator) is ArrayEvaluator and self.evaluator.callback is None
            and self.archive is None and not self.save_history
            and (type(mating.eliminate_duplicates) is NoDuplicateElimination
                 or (type(mating.eliminate_duplicates) is DefaultDuplicateElimination
                     and mating.eliminate_duplicates.func is design_rows))
        )
        if not supported:
            raise ValueError("ArrayNSGA2 runs the operators optim.solvers.moea.build_algorithm gives NSGA-II; "
                             "use pymoo's NSGA2 for others")

    def next(self) -> None:
        """One generation: pymoo's ``Algorithm.next`` (infill, evaluation, advance), on arrays after the first."""
        if not self.is_initialized:
            super().next()  # sampling, evaluation and the first survival: pymoo's code on its Population
            return
        current = self.population_arrays
        X = self._offspring_designs(current)
        if len(X) == 0:  # pymoo's _infill: nothing new could be mated; the population survives by itself
            self.termination.force_termination = True
            merged = current
        else:
            values, violation, evaluated = evaluated_arrays(self.problem, X, self.evaluator.evaluate_values_of,
                                                            algorithm=self)
            self.evaluator.n_eval += len(X)
            merged = current.merged(PopulationArrays.evaluated_designs(X, values, violation, evaluated))
        # ranks and crowding distances set in place, as pymoo sets them on its individuals
        survivors = rank_and_crowding_survivors(self.survival, self.problem, merged.F, merged.CV, self.pop_size,
                                                merged.rank, merged.crowding, self.random_state)
        self._arrays, self._population, self._optimum = merged.take(survivors), None, None
        self.off = None
        self._post_advance()
        if self.termination.has_terminated():
            self.finalize()

    def _offspring_designs(self, current: PopulationArrays) -> np.ndarray:
        """pymoo's ``InfillCriterion.do``: mate, repair and drop duplicates until ``n_offsprings`` new designs are
        made or ``n_max_iterations`` matings have been tried; the designs (count ≤ n_offsprings, n_var)."""
        mating = self.mating
        offspring = np.zeros((0, self.problem.n_var))
        for _ in range(mating.n_max_iterations):
            n_remaining = self.n_offsprings - len(offspring)
            made = self._mated(current, n_remaining)
            made = self.repair._do(self.problem, made, random_state=self.random_state, algorithm=self)
            made = mating.eliminate_duplicates.do(made, current.X, offspring)
            offspring = np.concatenate([offspring, made[:n_remaining]])
            if len(offspring) >= self.n_offsprings:
                break
        return offspring

    def _mated(self, current: PopulationArrays, n_offsprings: int) -> np.ndarray:
        """pymoo's ``Mating._do``: tournament, crossover (``Crossover.do``) and mutation (``Mutation.do``)."""
        mating, state, problem = self.mating, self.random_state, self.problem
        crossover, mutation = mating.crossover, mating.mutation
        n_matings = math.ceil(n_offsprings / crossover.n_offsprings)
        parents = mating.selection.do(problem, current, n_matings, n_parents=crossover.n_parents, to_pop=False,
                                      random_state=state, algorithm=self)
        X = np.swapaxes(current.X[parents], 0, 1)  # (n_parents, n_matings, n_var), as Crossover.do stacks them
        cross = state.random(n_matings) < get(crossover.prob, size=n_matings)
        children = X.copy()  # a mating that does not cross passes its parents on (n_offsprings == n_parents)
        if np.any(cross):
            crossed = crossover._do(problem, X, random_state=state, algorithm=self)
            children[:, cross] = crossed[:, cross]
        children = children.reshape(-1, X.shape[-1])
        mutated = mutation._do(problem, children.copy(), random_state=state, algorithm=self)
        mutate = state.random(size=len(children)) <= get(mutation.prob, size=len(children))
        children[mutate] = mutated[mutate]
        return children
