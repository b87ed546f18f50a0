"""pymoo's population-based MOEAs behind one adapter: NSGA-II, NSGA-III, AGE-MOEA, SMS-EMOA and MOEA/D.

- NSGA-II: Deb, Pratap, Agarwal & Meyarivan (2002), IEEE TEC 6(2):182–197.
- NSGA-III: Deb & Jain (2014), IEEE TEC 18(4):577–601.
- AGE-MOEA: Panichella (2019), GECCO '19: 595–603 (pymoo compiles it with numba).
- SMS-EMOA: Beume, Naujoks & Emmerich (2007), EJOR 181(3):1653–1669.
- MOEA/D: Zhang & Li (2007), IEEE TEC 11(6):712–731; pymoo's batch variant, with constraints
  (:mod:`optim.solvers.moead`, imported only when it runs).

Sign conventions are converted in :class:`optim.pymoo_problem.PymooAdapter` and nowhere else:
pymoo minimises ``F`` and treats ``G ≤ 0`` as feasible; a maximised objective is negated on the way
in and back on the way out. Every algorithm runs through the same loop, driven by hand
(``setup``/``has_next``/``next``), so that each one reports progress, records one history row per
generation (hypervolume against one reference point fixed at the end:
:mod:`optim.solvers.generation_hypervolume`), checkpoints its whole state every
``checkpoint_every`` generations (:mod:`optim.solvers.population_checkpoint`; a resumed run ends
with the same front, byte for byte), stops cleanly on Ctrl-C and returns the feasible
non-dominated designs of its last population, re-evaluated. NSGA-II keeps its population as arrays after the
first generation (:mod:`optim.solvers.nsga2_arrays`: pymoo's mating, evaluation and survival without
``Individual`` objects; :mod:`optim.solvers.survival`, :mod:`optim.solvers.arrays`), the same populations as
pymoo's NSGA-II to the bit.
"""

from __future__ import annotations

import time

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.duplicate import DefaultDuplicateElimination
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.sampling.rnd import FloatRandomSampling
from pymoo.operators.selection.tournament import TournamentSelection

from optim import interrupts
from optim.checkpoint import Checkpoint, inject_fault
from optim.pareto import non_dominated_mask
from optim.problem import Problem
from optim.pymoo_problem import UNDEFINED_OBJECTIVE, IntegerRounding, PymooAdapter, decoded_designs
from optim.solver_settings import (
    AGEMOEASettings,
    MOEADSettings,
    NSGA2Settings,
    NSGA3Settings,
    PopulationSettings,
    ReferenceDirections,
    SMSEMOASettings,
    check_objectives,
)
from optim.solvers.arrays import ArrayEvaluator, binary_tournament, design_rows, population_rows
from optim.solvers.base import Progress, ProgressCallback, Result
from optim.solvers.generation_hypervolume import record_generation_hypervolume
from optim.solvers.nsga2_arrays import ArrayNSGA2
from optim.solvers.population_checkpoint import restore_state, save_state
from optim.solvers.survival import RankAndCrowdingOnArrays

#: each algorithm's name as the literature writes it (messages, the hybrid's summary)
LABELS = {"nsga2": "NSGA-II", "nsga3": "NSGA-III", "agemoea": "AGE-MOEA", "smsemoa": "SMS-EMOA", "moead": "MOEA/D"}


def _duplicate_elimination(eliminate: bool):
    return DefaultDuplicateElimination(func=design_rows) if eliminate else False


def build_algorithm(settings: PopulationSettings, n_obj: int, repair=None) -> Algorithm:
    """The pymoo algorithm ``settings.name`` with the configured operators (defaults are pymoo's).

    ``repair`` (a pymoo Repair) is applied to the sampled and the mated designs: :class:`~optim.pymoo_problem.
    IntegerRounding` for a problem with integer or choice variables. That is the integer encoding with rounding
    repair (Deb's, and pymoo's own for integers): an integer or a choice's position (a catalogue row) is varied by
    SBX and polynomial mutation as a real number and rounded back. It was chosen over pymoo's mixed-variable
    machinery (``MixedVariableGA`` with dict-valued designs) because that serves one algorithm, with its own
    sampling, mating and duplicate elimination on dictionaries; the encoding keeps every one of the five MOEAs, their
    configured operators, the array-based survival, the checkpoints and a resumed run's identical front. A
    catalogue's row order is then the neighbourhood the operators search: rows sorted by size (as a standard's
    table is) make a small step a similar part.
    """
    extra = {} if repair is None else {"repair": repair}  # without one, the algorithms exactly as before
    sampling = FloatRandomSampling()
    crossover = SBX(prob=settings.crossover.prob, prob_var=settings.crossover.prob_var, eta=settings.crossover.eta)
    mutation = PM(prob=settings.mutation.prob, prob_var=settings.mutation.prob_var, eta=settings.mutation.eta)
    if isinstance(settings, NSGA2Settings):
        kwargs = {}
        if settings.n_offsprings is not None:
            kwargs["n_offsprings"] = settings.n_offsprings
        return ArrayNSGA2(pop_size=settings.pop_size, sampling=sampling, crossover=crossover, mutation=mutation,
                     selection=TournamentSelection(func_comp=binary_tournament), survival=RankAndCrowdingOnArrays(),
                     eliminate_duplicates=_duplicate_elimination(settings.eliminate_duplicates),
                     evaluator=ArrayEvaluator(), **kwargs, **extra)
    if isinstance(settings, MOEADSettings):
        from optim.solvers.moead import ConstrainedMOEAD, decomposition

        return ConstrainedMOEAD(
            reference_directions(settings.reference_directions, n_obj), n_neighbors=settings.neighbour_count(n_obj),
            prob_neighbor_mating=settings.prob_neighbor_mating, decomposition=decomposition(settings.decomposition),
            sampling=sampling, crossover=crossover, mutation=mutation, **extra,
        )
    common = {"sampling": sampling, "crossover": crossover, "mutation": mutation,
              "eliminate_duplicates": _duplicate_elimination(settings.eliminate_duplicates),
              "n_offsprings": settings.n_offsprings, **extra}
    if isinstance(settings, NSGA3Settings):
        from pymoo.algorithms.moo.nsga3 import NSGA3

        return NSGA3(reference_directions(settings.reference_directions, n_obj), pop_size=settings.pop_size,
                     selection=TournamentSelection(func_comp=nsga3_tournament), **common)
    if isinstance(settings, AGEMOEASettings):
        from pymoo.algorithms.moo.age import AGEMOEA  # imports numba, which the config has checked

        return AGEMOEA(pop_size=settings.pop_size, **common)
    if isinstance(settings, SMSEMOASettings):
        from pymoo.algorithms.moo.sms import SMSEMOA

        return SMSEMOA(pop_size=settings.pop_size, normalize=settings.normalize, **common)
    raise ValueError(f"no pymoo algorithm '{settings.name}'")  # the config's discriminator prevents this


def nsga3_tournament(pop, P, random_state=None, **kwargs):
    """NSGA-III's binary tournament (pymoo's ``comp_by_cv_then_random``): the smaller violation wins, a tie
    or two feasible designs are drawn at random — here from the algorithm's seeded generator.

    pymoo 0.6.2 draws the tie between two equally infeasible designs from a new, unseeded generator
    (it does not pass ``random_state`` on to ``compare``), so that two runs with one seed can differ.
    """
    from pymoo.operators.selection.tournament import compare

    S = np.full(P.shape[0], np.nan)
    for i in range(P.shape[0]):
        a, b = P[i, 0], P[i, 1]
        if pop[a].CV > 0.0 or pop[b].CV > 0.0:
            S[i] = compare(a, pop[a].CV, b, pop[b].CV, method="smaller_is_better", return_random_if_equal=True,
                           random_state=random_state)
        else:
            S[i] = random_state.choice([a, b])
    return S[:, None].astype(int)


def reference_directions(settings: ReferenceDirections, n_obj: int) -> np.ndarray:
    """pymoo's reference directions for ``n_obj`` objectives, (count, n_obj), on the unit simplex."""
    from pymoo.util.ref_dirs import get_reference_directions

    if settings.name == "das-dennis":
        return get_reference_directions("das-dennis", n_obj, n_partitions=settings.n_partitions)
    return get_reference_directions("energy", n_obj, settings.n_points)


def __getattr__(name: str):
    """``ConstrainedMOEAD`` where a checkpoint of an earlier version pickled it: it lives in
    :mod:`optim.solvers.moead`, imported only for MOEA/D (its pymoo module imports scipy.spatial, a quarter of a
    second that a default run's start would otherwise pay)."""
    if name == "ConstrainedMOEAD":
        from optim.solvers.moead import ConstrainedMOEAD

        return ConstrainedMOEAD
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _feasible_front(pop_X, pop_F, pop_G):
    """Feasible, non-dominated rows of a population (pymoo's minimisation F), each design once."""
    feasible = np.all(pop_G <= 0.0, axis=1) if pop_G is not None and pop_G.size else np.ones(len(pop_X), bool)
    feasible &= np.all(pop_F < UNDEFINED_OBJECTIVE, axis=1)
    Xf, Ff = pop_X[feasible], pop_F[feasible]
    # MOEA/D may hold one design for several subproblems; the others never hold the same design twice
    _, first = np.unique(Xf, axis=0, return_index=True)
    if len(first) < len(Xf):
        Xf, Ff = Xf[np.sort(first)], Ff[np.sort(first)]
    keep = non_dominated_mask(Ff)
    return Xf[keep], Ff[keep], int(feasible.sum())


def _population_arrays(problem: Problem, algorithm: Algorithm) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(X, F, G) of the algorithm's population, pymoo's minimisation form; G is (size, 0) for a problem without
    constraints; None before there is a population. Read from :class:`~optim.solvers.nsga2_arrays.ArrayNSGA2`'s
    arrays where it keeps them (without building pymoo's Population from them)."""
    arrays = algorithm.population_arrays if isinstance(algorithm, ArrayNSGA2) else None
    if arrays is not None:
        G = arrays.values["G"] if problem.n_constr else np.zeros((len(arrays), 0))
        return arrays.X, arrays.F, G
    pop = algorithm.pop
    if pop is None:
        return None
    X = population_rows(pop, "X")
    G = population_rows(pop, "G") if problem.n_constr else np.zeros((len(X), 0))
    return X, population_rows(pop, "F"), G


def _progress_line(problem: Problem, row: dict[str, float], total: int | None) -> str:
    best = "  ".join(
        f"{o.name}={row[f'best_{o.name}']:.4g}" if np.isfinite(row[f"best_{o.name}"]) else f"{o.name}=–"
        for o in problem.objectives
    )
    of = f"/{total}" if total else ""
    return (f"gen {row['generation']:>4}{of}  evals {int(row['evaluations']):>7}  feasible {int(row['feasible']):>4}"
            f"  front {int(row['front_size']):>4}  best {best}")


def _set_up(settings: PopulationSettings, adapter: PymooAdapter, n_obj: int) -> Algorithm:
    """A new run: the algorithm built, seeded and given its termination (generations or evaluations)."""
    algorithm = build_algorithm(settings, n_obj, IntegerRounding(adapter.problem) if adapter.discrete else None)
    termination = ("n_gen", settings.termination.n_gen) if settings.termination.n_gen else (
        "n_eval", settings.termination.n_eval)
    algorithm.setup(adapter, termination=termination, seed=settings.seed, verbose=False)
    return algorithm


def _generation_row(problem: Problem, adapter: PymooAdapter, algorithm: Algorithm,
                    generation: int) -> tuple[dict[str, float], np.ndarray]:
    """history.csv's row of one generation (hypervolume aside) and its feasible front (minimisation form)."""
    X, F, G = _population_arrays(problem, algorithm)
    _, front_F, n_feasible = _feasible_front(X, F, G)
    row: dict[str, float] = {
        "generation": generation,
        "evaluations": adapter.n_evaluated,
        "feasible": n_feasible,
        "front_size": len(front_F),
        "min_violation": float(np.min(np.sum(np.maximum(G, 0.0), axis=1))) if G.size else 0.0,
    }
    for k, objective in enumerate(problem.objectives):
        best = np.min(front_F[:, k]) * adapter.signs[k] if len(front_F) else np.nan
        row[f"best_{objective.name}"] = float(best)
    return row, front_F


def _run_generations(problem: Problem, settings: PopulationSettings, algorithm: Algorithm, adapter: PymooAdapter,
                     history: list[dict[str, float]], fronts: list[np.ndarray], checkpoint: Checkpoint,
                     progress: ProgressCallback | None) -> bool:
    """Run the algorithm to its termination, a row and a front into ``history`` and ``fronts`` per generation,
    saving its state every ``checkpoint_every`` generations; True if it was interrupted (Ctrl-C, a signal)."""
    saved = len(history)  # the generations the checkpoint's journal already holds
    try:
        while algorithm.has_next():
            interrupts.check()
            inject_fault("mid_generation")
            algorithm.next()
            row, front_F = _generation_row(problem, adapter, algorithm, len(history) + 1)
            fronts.append(front_F)
            history.append(row)
            if settings.checkpoint_every and row["generation"] % settings.checkpoint_every == 0:
                save_state(checkpoint, algorithm, adapter, history, fronts, saved)
                saved = len(history)
            if progress is not None:
                progress(Progress("generation", row["generation"], dict(row),
                                  _progress_line(problem, row, settings.termination.n_gen)))
    except KeyboardInterrupt:
        return True
    return False


def _final_designs(problem: Problem, algorithm: Algorithm) -> np.ndarray:
    """The feasible non-dominated designs of the last population, in lexicographic order, (count, n_var)."""
    arrays = _population_arrays(problem, algorithm)
    if arrays is None:  # interrupted before the first generation
        return np.zeros((0, problem.n_var))
    X, F, G = arrays
    if F.shape != (len(X), problem.n_obj):  # interrupted while the first population was evaluated: F not yet set
        return np.zeros((0, problem.n_var))
    front_X, _, _ = _feasible_front(X, F, G)
    if any(v.is_discrete for v in problem.variables):
        front_X = decoded_designs(problem, front_X)  # integers, a list's values
    order = np.lexsort(front_X.T[::-1]) if len(front_X) else np.zeros(0, dtype=int)
    return front_X[order]


def _outcome(settings: PopulationSettings, partial: bool, front_size: int, generations: int,
             evaluations: int) -> tuple[str, str]:
    """The result's (status, message)."""
    if partial:
        return "interrupted", f"interrupted after {generations} generations"
    if front_size == 0:
        return "no_feasible_design", "no feasible design found; relax constraints or run longer"
    status = "max_generations" if settings.termination.n_gen else "max_evaluations"
    return status, f"terminated after {generations} generations, {evaluations} evaluations"


def solve_population(problem: Problem, settings: PopulationSettings, progress: ProgressCallback | None = None,
                     checkpoint: Checkpoint | None = None, keypath: str = "algorithm") -> Result:
    """Run the population algorithm ``settings.name``; return the feasible non-dominated designs of its last
    population.

    With a ``checkpoint``, the algorithm's whole state is saved every ``checkpoint_every``
    generations, and a run that has one resumes from it: same random state, same population, so
    the resumed run ends with the same front as an uninterrupted one. ``keypath`` is where the
    settings are in the config (the hybrid's ``algorithm.start``), for messages.
    """
    check_objectives(settings, problem.n_obj, problem.source, keypath)  # for a caller that skipped assembly
    checkpoint = checkpoint or Checkpoint(None)
    adapter = PymooAdapter(problem)
    restored = restore_state(checkpoint, adapter, problem.n_obj)
    if restored is not None:
        algorithm, history, fronts = restored.algorithm, restored.history, restored.fronts
    else:
        algorithm, history, fronts = _set_up(settings, adapter, problem.n_obj), [], []

    start = time.perf_counter()
    partial = _run_generations(problem, settings, algorithm, adapter, history, fronts, checkpoint, progress)
    loop_seconds = time.perf_counter() - start

    front_X = _final_designs(problem, algorithm)
    # Re-evaluate through the Problem so that the written objectives are exactly what
    # `optim evaluate` reports for the same designs (natural sense, the problem's units).
    ev = problem.evaluate(front_X) if len(front_X) else None
    F = ev.F if ev is not None else np.zeros((0, problem.n_obj))
    G = ev.G if ev is not None else np.zeros((0, problem.n_constr))
    hypervolume = record_generation_hypervolume(problem, history, fronts)
    status, message = _outcome(settings, partial, len(front_X), len(history), adapter.n_evaluated)
    return Result(
        X=front_X, F=F, G=G, history=history,
        success=(not partial and len(front_X) > 0), status=status, message=message,
        n_eval=adapter.n_evaluated, n_gen=len(history), partial=partial,
        timings_s={"evaluation": adapter.evaluation_seconds,
                   "solver": max(loop_seconds - adapter.evaluation_seconds, 0.0)},
        extra={
            **hypervolume,
            "infeasible_evaluations": adapter.infeasible_report(),
            "resumed_from_generation": restored.generations if restored is not None else None,
            **({"reference_directions": int(len(algorithm.ref_dirs))} if hasattr(algorithm, "ref_dirs") else {}),
        },
    )
