"""pymoo NSGA-II adapter (Deb, Pratap, Agarwal & Meyarivan 2002, IEEE TEC 6(2):182–197).

Sign conventions are converted here and nowhere else: pymoo minimises ``F`` and treats
``G ≤ 0`` as feasible; a maximised objective is negated on the way in and back on the way out.
The generation loop is driven by hand (``setup``/``has_next``/``next``) so that progress is
reported, history is recorded and Ctrl-C stops cleanly with the front found so far.
"""

from __future__ import annotations

import pickle
import time

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem as PymooProblem
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.sampling.rnd import FloatRandomSampling

from optim.checkpoint import Checkpoint, inject_fault
from optim.config import NSGA2Settings
from optim.pareto import non_dominated_mask, normalised_hypervolume, reference_point, sense_signs
from optim.problem import Problem
from optim.solvers.base import ProgressCallback, Result

CHECKPOINT_KEY = "nsga2"

#: objective value handed to pymoo for a design the model cannot evaluate; such a design always
#: violates a constraint, and pymoo ranks infeasible designs by violation only, so the value
#: never decides anything — it only keeps NaN out of pymoo's arithmetic.
UNDEFINED_OBJECTIVE = 1.0e30


class PymooAdapter(PymooProblem):
    """A :class:`optim.problem.Problem` seen by pymoo (minimisation, ``G ≤ 0``)."""

    def __init__(self, problem: Problem) -> None:
        super().__init__(
            n_var=problem.n_var, n_obj=problem.n_obj, n_ieq_constr=problem.n_constr,
            xl=problem.xl, xu=problem.xu,
        )
        self.problem = problem
        self.signs = sense_signs([o.sense for o in problem.objectives])
        self.evaluation_seconds = 0.0
        self.n_evaluated = 0
        #: evaluations violating each constraint, and those the model could not evaluate at all
        self.infeasible: dict[str, int] = {}

    def infeasible_report(self) -> dict[str, object]:
        return {"evaluations": self.n_evaluated, "violating": dict(self.infeasible)}

    def _evaluate(self, x, out, *args, **kwargs):
        start = time.perf_counter()
        ev = self.problem.evaluate(x)
        self.evaluation_seconds += time.perf_counter() - start
        self.n_evaluated += x.shape[0]
        for k, constraint in enumerate(self.problem.constraints):
            count = int(np.sum(ev.G[:, k] > 0))
            if count:
                self.infeasible[constraint.name] = self.infeasible.get(constraint.name, 0) + count
        undefined = int(np.sum(~np.all(np.isfinite(ev.F), axis=1)))
        if undefined:
            self.infeasible["model_not_evaluable"] = self.infeasible.get("model_not_evaluable", 0) + undefined
        F = ev.F * self.signs
        out["F"] = np.where(np.isfinite(F), F, UNDEFINED_OBJECTIVE)
        if self.problem.n_constr:
            out["G"] = ev.G


def build_algorithm(settings: NSGA2Settings) -> NSGA2:
    """NSGA-II with the configured operators (defaults are pymoo's)."""
    kwargs = {}
    if settings.n_offsprings is not None:
        kwargs["n_offsprings"] = settings.n_offsprings
    return NSGA2(
        pop_size=settings.pop_size,
        sampling=FloatRandomSampling(),
        crossover=SBX(prob=settings.crossover.prob, prob_var=settings.crossover.prob_var,
                      eta=settings.crossover.eta),
        mutation=PM(prob=settings.mutation.prob, prob_var=settings.mutation.prob_var,
                    eta=settings.mutation.eta),
        eliminate_duplicates=settings.eliminate_duplicates,
        **kwargs,
    )


def _feasible_front(pop_X, pop_F, pop_G):
    """Feasible, non-dominated rows of a population (pymoo's minimisation F)."""
    feasible = np.all(pop_G <= 0.0, axis=1) if pop_G is not None and pop_G.size else np.ones(len(pop_X), bool)
    feasible &= np.all(pop_F < UNDEFINED_OBJECTIVE, axis=1)
    Xf, Ff = pop_X[feasible], pop_F[feasible]
    keep = non_dominated_mask(Ff)
    return Xf[keep], Ff[keep], int(feasible.sum())


def _progress_line(problem: Problem, row: dict[str, float], total: int | None) -> str:
    best = "  ".join(
        f"{o.name}={row[f'best_{o.name}']:.4g}" if np.isfinite(row[f"best_{o.name}"]) else f"{o.name}=–"
        for o in problem.objectives
    )
    of = f"/{total}" if total else ""
    return (f"gen {row['generation']:>4}{of}  evals {int(row['evaluations']):>7}  feasible {int(row['feasible']):>4}"
            f"  front {int(row['front_size']):>4}  best {best}")


def _save_state(checkpoint: Checkpoint, algorithm, adapter: PymooAdapter, history, fronts) -> None:
    """The whole algorithm (population, random state, counters) without the problem it points at."""
    algorithm.problem = None
    try:
        blob = pickle.dumps(algorithm, protocol=pickle.HIGHEST_PROTOCOL)
    finally:
        algorithm.problem = adapter
    checkpoint.put(CHECKPOINT_KEY, {
        "algorithm": blob, "history": list(history), "fronts": list(fronts),
        "n_evaluated": adapter.n_evaluated, "evaluation_seconds": adapter.evaluation_seconds,
        "infeasible": dict(adapter.infeasible),
    })


def solve_nsga2(problem: Problem, settings: NSGA2Settings, progress: ProgressCallback | None = None,
                checkpoint: Checkpoint | None = None) -> Result:
    """Run NSGA-II; return the feasible non-dominated designs of the last population.

    With a ``checkpoint``, the algorithm's whole state is saved every ``checkpoint_every``
    generations, and a run that has one resumes from it: same random state, same population, so
    the resumed run ends with the same front as an uninterrupted one.
    """
    checkpoint = checkpoint or Checkpoint(None)
    adapter = PymooAdapter(problem)
    history: list[dict[str, float]] = []
    fronts: list[np.ndarray] = []
    state = checkpoint.get(CHECKPOINT_KEY)
    if state is not None:
        algorithm = pickle.loads(state["algorithm"])  # noqa: S301 - the run's own checkpoint
        algorithm.problem = adapter
        history, fronts = list(state["history"]), list(state["fronts"])
        adapter.n_evaluated, adapter.evaluation_seconds = state["n_evaluated"], state["evaluation_seconds"]
        adapter.infeasible.update(state["infeasible"])
    else:
        algorithm = build_algorithm(settings)
        termination = ("n_gen", settings.termination.n_gen) if settings.termination.n_gen else (
            "n_eval", settings.termination.n_eval)
        algorithm.setup(adapter, termination=termination, seed=settings.seed, verbose=False)

    partial = False
    start = time.perf_counter()
    try:
        while algorithm.has_next():
            inject_fault("mid_generation")
            algorithm.next()
            pop = algorithm.pop
            X, F = pop.get("X"), pop.get("F")
            G = pop.get("G") if problem.n_constr else np.zeros((len(X), 0))
            _, front_F, n_feasible = _feasible_front(X, F, G)
            fronts.append(front_F)
            row: dict[str, float] = {
                "generation": len(history) + 1,
                "evaluations": adapter.n_evaluated,
                "feasible": n_feasible,
                "front_size": len(front_F),
                "min_violation": float(np.min(np.sum(np.maximum(G, 0.0), axis=1))) if G.size else 0.0,
            }
            for k, objective in enumerate(problem.objectives):
                row[f"best_{objective.name}"] = (
                    float(np.min(front_F[:, k]) * adapter.signs[k]) if len(front_F) else float("nan")
                )
            history.append(row)
            if settings.checkpoint_every and row["generation"] % settings.checkpoint_every == 0:
                _save_state(checkpoint, algorithm, adapter, history, fronts)
            if progress is not None:
                progress(_progress_line(problem, row, settings.termination.n_gen), row["generation"])
    except KeyboardInterrupt:
        partial = True
    loop_seconds = time.perf_counter() - start

    if algorithm.pop is not None:
        pop = algorithm.pop
        X = pop.get("X")
        G = pop.get("G") if problem.n_constr else np.zeros((len(X), 0))
        front_X, _, _ = _feasible_front(X, pop.get("F"), G)
    else:
        front_X = np.zeros((0, problem.n_var))
    order = np.lexsort(front_X.T[::-1]) if len(front_X) else np.zeros(0, dtype=int)
    front_X = front_X[order]
    # Re-evaluate through the Problem so that the written objectives are exactly what
    # `optim evaluate` reports for the same designs (natural sense, the problem's units).
    ev = problem.evaluate(front_X) if len(front_X) else None
    F = ev.F if ev is not None else np.zeros((0, problem.n_obj))
    G = ev.G if ev is not None else np.zeros((0, problem.n_constr))

    # one fixed reference point for every generation's hypervolume: the union's nadir + 10 %
    ref = reference_point(fronts)
    ideal = np.min(np.vstack([f for f in fronts if len(f)]), axis=0) if ref is not None else None
    for row, front in zip(history, fronts, strict=True):
        row["hypervolume"] = normalised_hypervolume(front, ideal, ref) if ref is not None else 0.0

    if partial:
        status, message = "interrupted", f"interrupted after {len(history)} generations"
    elif len(front_X) == 0:
        status, message = "no_feasible_design", "no feasible design found; relax constraints or run longer"
    else:
        status, message = "max_generations" if settings.termination.n_gen else "max_evaluations", (
            f"terminated after {len(history)} generations, {adapter.n_evaluated} evaluations")
    signs = sense_signs([o.sense for o in problem.objectives])
    return Result(
        X=front_X, F=F, G=G, history=history,
        success=(not partial and len(front_X) > 0), status=status, message=message,
        n_eval=adapter.n_evaluated, n_gen=len(history), partial=partial,
        timings_s={"evaluation": adapter.evaluation_seconds,
                   "solver": max(loop_seconds - adapter.evaluation_seconds, 0.0)},
        extra={
            "hypervolume_reference_point": None if ref is None else (ref * signs).tolist(),
            "hypervolume_ideal_point": None if ideal is None else (ideal * signs).tolist(),
            "hypervolume_normalisation": "objectives scaled to [ideal, reference] of the union of all "
                                         "generations' fronts (natural sense); HV of the unit cube = 1",
            "infeasible_evaluations": adapter.infeasible_report(),
            "resumed_from_generation": len(state["history"]) if state is not None else None,
        },
    )
