"""The Problem contract every mechanism model implements.

A problem **declares**

- its **variables** (:class:`Variable`: name with unit, paper symbol, bounds, description),
- its **objectives** (:class:`Objective`: name with unit, sense ``min`` or ``max``),
- its **constraints** (:class:`Constraint`: values dimensionless, ``g ≤ 0`` feasible, normalised
  by their limit; each switchable in the config),
- its fixed **parameters** as a pydantic model (``Parameters``, built on :mod:`optim.schema`),
- its **kind**: ``"design"`` (something to optimise) or ``"analysis"`` (no design variables:
  ``evaluate`` and ``analyze`` apply, ``run`` does not),

and evaluates a whole population at once. Objective values are returned in their natural sense
(a maximised objective is *not* negated) and in the unit its name carries; each solver adapter
converts senses in one place.

Two ways to provide the model:

:class:`Problem`
    Implement :meth:`Problem._evaluate` (every objective and constraint of a population, by
    name). Enough for NSGA-II.
:class:`ModelProblem`
    Write the model **once**, for one design at one operating point, as a CasADi function
    (:meth:`ModelProblem.build_point_function`), and the objectives and constraints once as
    *terms* over its outputs (:meth:`ModelProblem.terms`, against ``xp`` = numpy or CasADi).
    The framework derives the vectorised numeric evaluation (the function mapped over every
    design × point pair, aggregated in numpy) and the symbolic graph the ``nlp`` and ``hybrid``
    solvers differentiate. One source, two consumers (docs/design.md §3).

Optional capabilities are declared on the base class with defaults, never discovered:
:meth:`Problem.analyze` (tables and figures of one design; :attr:`Problem.has_analysis`),
:meth:`Problem.compare_with` (a side-by-side comparison with another problem's design),
:attr:`Problem.smooth_alternatives` (non-smooth objective → its smooth form for a gradient
solver), :meth:`Problem.modelling_choices` (recorded in run.json), :meth:`Problem.check_setup`
(checks of the parameters against each other).

The vocabulary (``n_var``, ``n_obj``, ``xl``, ``xu``) follows pymoo's ``Problem``; variables are
read by name, never by position.

Long because it is the whole contract in one file, as a newcomer reads it: the specs, the base
class with every declared capability, and the model-once base that derives both solver paths.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ValidationError

from optim.errors import (
    ConfigError,
    InputError,
    ProblemDefinitionError,
    did_you_mean,
    finite_number,
    key_text,
    one_of,
)
from optim.ops import CASADI, NUMPY
from optim.pareto import sense_signs
from optim.schema import StrictModel, describe_validation_error

#: what a problem is for: a design to optimise, or the analysis of a fixed geometry
ProblemKind = Literal["design", "analysis"]

#: Constraint value given to a design whose model could not be evaluated at all (degenerate
#: geometry: coincident joints, a singular matrix). Finite, so solvers rank such designs as badly
#: infeasible instead of propagating NaN.
INVALID_DESIGN_VIOLATION = 1.0e6


def stack_column(terms):
    """CasADi terms (matrices of any shape) stacked into one column: the symbolic side of :func:`max_of_terms`."""
    import casadi as ca

    return ca.vertcat(*[ca.vec(t) for t in terms])


def max_of_terms(terms: Sequence[NDArray[np.float64]], n: int) -> NDArray[np.float64]:
    """Per design (axis 0, length ``n``), the largest entry over every term array."""
    return np.max(np.concatenate([np.broadcast_to(t, (n, *np.shape(t)[1:])).reshape(n, -1) for t in terms],
                                 axis=1), axis=1)


def worst_of_terms(terms: Sequence[NDArray[np.float64]], n: int, sense: str) -> NDArray[np.float64]:
    """An objective's value from its terms: the largest if it is minimised, the smallest if maximised."""
    if sense == "min":
        return max_of_terms(terms, n)
    return -max_of_terms([-np.asarray(t) for t in terms], n)


@dataclass(frozen=True)
class Variable:
    """A design variable. ``name`` carries the unit (``r_B1_mm``)."""

    name: str
    lower: float
    upper: float
    unit: str
    description: str
    symbol: str = ""


@dataclass(frozen=True)
class Objective:
    """An objective. ``name`` carries the unit (``max_leg_force_kN``)."""

    name: str
    sense: Literal["min", "max"]
    unit: str
    description: str


@dataclass(frozen=True)
class Constraint:
    """A constraint ``g ≤ 0`` (feasible), dimensionless, normalised by its limit."""

    name: str
    description: str
    enabled: bool = True


@dataclass
class Evaluation:
    """Objectives and constraints of a population.

    Attributes
    ----------
    F : (n, n_obj) objectives, natural sense, in the units of their names; NaN only where the
        model could not be evaluated, and then the design is infeasible.
    G : (n, n_constr) constraints, finite, ``≤ 0`` feasible.
    """

    F: NDArray[np.float64]
    G: NDArray[np.float64]

    @property
    def feasible(self) -> NDArray[np.bool_]:
        ok = np.all(np.isfinite(self.F), axis=1)
        if self.G.shape[1]:
            ok &= np.all(self.G <= 0.0, axis=1)
        return ok

    @property
    def violation(self) -> NDArray[np.float64]:
        """Total constraint violation Σ max(g, 0), pymoo's CV."""
        if not self.G.shape[1]:
            return np.zeros(self.F.shape[0])
        return np.sum(np.maximum(self.G, 0.0), axis=1)


class Problem(ABC):
    """Base class of every mechanism problem (see the module docstring for the contract).

    Subclasses set the class attributes below and implement :meth:`_evaluate`, which returns *all*
    objectives and constraints by name; the base class selects the active ones. A problem whose
    declarations depend on its parameters (an objective named in the configured unit) overrides
    :meth:`declared_objectives` (or ``declared_variables``, ``declared_constraints``) instead.
    """

    #: short name used in configs (``problem: {name: qtt}``)
    name: ClassVar[str]
    #: one-line description for ``optim list``
    title: ClassVar[str]
    #: fixed parameters, validated from ``problem.parameters``
    Parameters: ClassVar[type[StrictModel]]
    #: ``"design"``, or ``"analysis"`` for a fixed geometry with no design variables
    kind: ClassVar[ProblemKind] = "design"
    variable_specs: ClassVar[tuple[Variable, ...]] = ()
    objective_specs: ClassVar[tuple[Objective, ...]] = ()
    constraint_specs: ClassVar[tuple[Constraint, ...]] = ()
    #: objectives active when the config does not list them (default: all)
    default_objectives: ClassVar[tuple[str, ...] | None] = None
    #: objectives that are not differentiable → the smooth alternative to use in a gradient solver
    smooth_alternatives: ClassVar[dict[str, str]] = {}
    #: whether :meth:`symbolic_terms` gives a CasADi graph for the ``nlp`` and ``hybrid`` solvers
    differentiable: ClassVar[bool] = False

    def __init__(
        self,
        parameters: BaseModel | Mapping[str, object] | None = None,
        *,
        bounds: Mapping[str, tuple[float, float]] | None = None,
        objectives: Sequence[str] | None = None,
        constraints: Mapping[str, bool] | None = None,
        reference_design: Mapping[str, float] | None = None,
        hypervolume_bounds: Mapping[str, Mapping[str, float]] | None = None,
        source: str = "<problem>",
    ) -> None:
        self.source = source
        if parameters is None or isinstance(parameters, Mapping):
            given = dict(parameters or {})
            try:
                parameters = self.Parameters.model_validate(given)
            except ValidationError as exc:
                raise ConfigError(describe_validation_error(
                    exc, self.Parameters, source, raw=given, prefix=("problem", "parameters"))) from None
        self.parameters = parameters
        #: every variable, objective and constraint the problem offers (active or not)
        self.all_variables: tuple[Variable, ...] = tuple(self.declared_variables())
        self.all_objectives: tuple[Objective, ...] = tuple(self.declared_objectives())
        self.all_constraints: tuple[Constraint, ...] = tuple(self.declared_constraints())
        if self.kind == "analysis" and self.all_variables:
            raise TypeError(f"{type(self).__name__}: an analysis problem declares no design variables")

        by_name = {v.name: v for v in self.all_variables}
        variables = dict(by_name)
        for name, (lower, upper) in (bounds or {}).items():
            if name not in by_name:
                listing = f"(variables: {', '.join(by_name)})" if by_name else "(the problem has no design variables)"
                raise ConfigError(
                    f"{source}: problem.variables.{key_text(name)}: unknown variable of problem '{self.name}'"
                    f"{did_you_mean(name, by_name)} {listing}"
                )
            variables[name] = replace(by_name[name], lower=float(lower), upper=float(upper))
        self.variables: tuple[Variable, ...] = tuple(variables.values())

        all_objectives = {o.name: o for o in self.all_objectives}
        chosen = list(objectives) if objectives is not None else list(self.default_objectives or all_objectives)
        for name in chosen:
            if name not in all_objectives:
                raise ConfigError(
                    f"{source}: problem.objectives: got {key_text(name)!r}, expected one of {one_of(all_objectives)}"
                    f"{did_you_mean(name, all_objectives)}"
                )
        self.objectives: tuple[Objective, ...] = tuple(all_objectives[n] for n in chosen)

        all_constraints = {c.name: c for c in self.all_constraints}
        switches = dict(constraints or {})
        for name in switches:
            if name not in all_constraints:
                raise ConfigError(
                    f"{source}: problem.constraints.{key_text(name)}: unknown constraint of problem '{self.name}'"
                    f"{did_you_mean(name, all_constraints)} (constraints: {', '.join(all_constraints)})"
                )
        self.constraints: tuple[Constraint, ...] = tuple(
            c for c in self.all_constraints if switches.get(c.name, c.enabled)
        )

        self.reference_design: dict[str, float] | None = None
        if reference_design is not None:
            self.reference_design = self.check_design(reference_design, f"{source}: problem.reference_design",
                                                      check_bounds=False)
        #: (ideal, nadir) of the objectives in natural sense, fixed by the config: every run of it normalises its
        #: hypervolume alike (history.csv, run.json, ``compare``), so runs can be compared; None = per run
        self.hypervolume_bounds: tuple[np.ndarray, np.ndarray] | None = None
        #: why :attr:`hypervolume_bounds` is None although the config gives some (run.json says it)
        self.hypervolume_bounds_note: str | None = None
        if hypervolume_bounds is not None:
            self.hypervolume_bounds = self._checked_hypervolume_bounds(hypervolume_bounds)
        self.check_setup()

    def minimised_hypervolume_bounds(self) -> tuple[np.ndarray, np.ndarray] | None:
        """:attr:`hypervolume_bounds` in minimisation form (a maximised objective's bounds negated), as the
        solvers and :func:`optim.indicators.bounded_hypervolume` take them; None without bounds."""
        if self.hypervolume_bounds is None:
            return None
        signs = sense_signs([o.sense for o in self.objectives])
        ideal, nadir = self.hypervolume_bounds
        return ideal * signs, nadir * signs

    def _checked_hypervolume_bounds(self, given: Mapping[str, Mapping[str, float]]
                                    ) -> tuple[np.ndarray, np.ndarray] | None:
        """``problem.hypervolume_bounds`` as (ideal, nadir) arrays of the active objectives, or None (with
        :attr:`hypervolume_bounds_note` saying why) when it does not bound every active objective.

        It may bound any of the problem's objectives, so that one config serves objective sets chosen by
        ``--set``; each bound must be finite with the ideal better than the nadir in the objective's sense.
        """
        where = f"{self.source}: problem.hypervolume_bounds"
        declared = {o.name: o for o in self.all_objectives}
        ideal, nadir = dict(given.get("ideal") or {}), dict(given.get("nadir") or {})
        for corner, values in (("ideal", ideal), ("nadir", nadir)):
            for name in values:
                if name not in declared:
                    raise ConfigError(f"{where}.{corner}.{key_text(name)}: unknown objective of problem '{self.name}'"
                                      f"{did_you_mean(name, declared)} (objectives: {', '.join(declared)})")
        if set(ideal) != set(nadir):
            odd = sorted(set(ideal) ^ set(nadir))[0]
            raise ConfigError(f"{where}: {odd} has {'an ideal' if odd in ideal else 'a nadir'} but no "
                              f"{'nadir' if odd in ideal else 'ideal'}; expected both for each objective bounded")
        for name in ideal:
            sense = declared[name].sense
            low, high = float(ideal[name]), float(nadir[name])
            better = low < high if sense == "min" else low > high
            if not (np.isfinite(low) and np.isfinite(high) and better):
                raise ConfigError(f"{where}: {name}: got ideal {low:g}, nadir {high:g}, expected finite values with "
                                  f"the ideal {'below' if sense == 'min' else 'above'} the nadir (the objective is "
                                  f"{sense}imised)")
        unbounded = [n for n in self.objective_names if n not in ideal]
        if unbounded:
            self.hypervolume_bounds_note = (f"problem.hypervolume_bounds gives no bounds for {', '.join(unbounded)}, "
                                            "so the hypervolume is normalised per run")
            return None
        return (np.array([float(ideal[n]) for n in self.objective_names]),
                np.array([float(nadir[n]) for n in self.objective_names]))

    # -- declarations (override where they depend on the parameters) --------------------------

    def declared_variables(self) -> Sequence[Variable]:
        """Every design variable, with its default bounds (default: :attr:`variable_specs`)."""
        return type(self).variable_specs

    def declared_objectives(self) -> Sequence[Objective]:
        """Every objective the problem offers (default: :attr:`objective_specs`)."""
        return type(self).objective_specs

    def declared_constraints(self) -> Sequence[Constraint]:
        """Every constraint, with its default switch (default: :attr:`constraint_specs`)."""
        return type(self).constraint_specs

    # -- hooks with defaults -------------------------------------------------------------------

    def check_setup(self) -> None:  # noqa: B027 - an optional hook, not abstract
        """Problem-specific checks of parameters against each other (raise ConfigError)."""

    @abstractmethod
    def _evaluate(
        self, X: Mapping[str, NDArray[np.float64]]
    ) -> tuple[dict[str, NDArray[np.float64]], dict[str, NDArray[np.float64]]]:
        """All objectives and constraints of a population, by name; ``X[name]`` has shape (n,)."""

    def symbolic_terms(self, x) -> tuple[dict[str, Any], dict[str, Any]]:
        """The active objectives' and constraints' CasADi terms for a design column ``x`` (config units).

        Each value is one column of terms whose largest is the objective (or constraint) value; the
        NLP bounds each term. Provided by :class:`ModelProblem`; here the problem has none.
        """
        raise NotImplementedError(f"problem '{self.name}' has no symbolic model (differentiable = False)")

    def check_differentiable(self) -> None:  # noqa: B027 - an optional hook, not abstract
        """Raise ConfigError when the parameters chosen leave the model without a smooth graph."""

    def modelling_choices(self) -> dict[str, object]:
        """Choices that change numbers (reference point, characteristic length…), for run.json."""
        return {}

    def analyze(self, design: Mapping[str, float], out_dir: Path) -> dict[str, str]:
        """Write the problem's own tables and figures for one design; return {path: description}."""
        raise InputError(f"{self.source}: problem '{self.name}' has no analysis")

    @property
    def has_analysis(self) -> bool:
        """Whether :meth:`analyze` is provided."""
        return type(self).analyze is not Problem.analyze

    def compare_with(self, design: Mapping[str, float], other: Problem, other_design: Mapping[str, float],
                     labels: tuple[str, str], out_dir: Path) -> tuple[dict[str, dict[str, float]], dict[str, str]]:
        """A side-by-side comparison of ``design`` with another problem's design.

        Returns the metrics ({label: {metric: value}}) and the files written ({path: description}).
        """
        raise InputError(f"{self.source}: problem '{self.name}' has no side-by-side comparison")

    @property
    def has_comparison(self) -> bool:
        """Whether :meth:`compare_with` is provided."""
        return type(self).compare_with is not Problem.compare_with

    # -- aggregation of per-sample terms ------------------------------------------------------

    def aggregate_terms(self, objective_terms, constraint_terms, n: int,
                        undefined: NDArray[np.bool_] | None = None, validity: Sequence[str] = ()):
        """Numeric values from per-sample terms (see :meth:`stack_terms` for the symbolic side).

        Each objective or constraint is given as a list of term arrays whose first axis is the
        design; its value is the worst term: the largest for a minimised objective or a constraint,
        the smallest for a maximised objective. One rule for both solver paths (docs/design.md §3).
        Designs marked ``undefined`` (the model could not be evaluated: a singular matrix…) get NaN
        objectives and an infinite — later a large finite — violation of the ``validity`` constraints.
        """
        senses = {o.name: o.sense for o in self.all_objectives}
        with np.errstate(invalid="ignore", divide="ignore"):
            objectives = {k: worst_of_terms(t, n, senses[k]) for k, t in objective_terms.items()}
            constraints = {k: max_of_terms(t, n) for k, t in constraint_terms.items()}
        if undefined is not None:
            objectives = {k: np.where(undefined, np.nan, v) for k, v in objectives.items()}
            for name in validity:
                constraints[name] = np.where(undefined, np.inf, constraints[name])
        return objectives, constraints

    def stack_terms(self, objective_terms, constraint_terms):
        """The active objectives' and constraints' CasADi terms, each stacked into one column."""
        return ({o.name: stack_column(objective_terms[o.name]) for o in self.objectives},
                {c.name: stack_column(constraint_terms[c.name]) for c in self.constraints})

    # -- contract ----------------------------------------------------------------------------

    @property
    def is_analysis(self) -> bool:
        return self.kind == "analysis"

    @property
    def n_var(self) -> int:
        return len(self.variables)

    @property
    def n_obj(self) -> int:
        return len(self.objectives)

    @property
    def n_constr(self) -> int:
        return len(self.constraints)

    @property
    def xl(self) -> NDArray[np.float64]:
        return np.array([v.lower for v in self.variables])

    @property
    def xu(self) -> NDArray[np.float64]:
        return np.array([v.upper for v in self.variables])

    @property
    def variable_names(self) -> list[str]:
        return [v.name for v in self.variables]

    @property
    def objective_names(self) -> list[str]:
        return [o.name for o in self.objectives]

    @property
    def constraint_names(self) -> list[str]:
        return [c.name for c in self.constraints]

    def named(self, X: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
        """A population (n, n_var) as columns by variable name."""
        return {v.name: X[:, j] for j, v in enumerate(self.variables)}

    def evaluate(self, X: NDArray[np.float64]) -> Evaluation:
        """Evaluate a population ``X`` of shape (n, n_var) (columns in :attr:`variables` order)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        if X.shape[1] != self.n_var:
            raise ValueError(f"{self.name}: X has {X.shape[1]} columns, expected n_var = {self.n_var}")
        objectives, constraints = self._evaluate(self.named(X))
        F = np.column_stack([np.asarray(objectives[o.name], dtype=float) for o in self.objectives])
        if self.constraints:
            G = np.column_stack([np.asarray(constraints[c.name], dtype=float) for c in self.constraints])
        else:
            G = np.zeros((X.shape[0], 0))
        G = np.where(np.isfinite(G), G, INVALID_DESIGN_VIOLATION)
        undefined = ~np.all(np.isfinite(F), axis=1)
        if np.any(undefined & np.all(G <= 0.0, axis=1)):
            # An objective the model cannot compute must come with a violated constraint that says
            # why. Without one, the fixed parameters have taken the model out of its range (an
            # overflow): that is bad input, named as such, never a NaN handed to a solver or a CSV.
            raise InputError(
                f"{self.source}: problem.parameters: the model of '{self.name}' overflows (non-finite objectives "
                "for designs that satisfy every constraint); expected parameters of a physical size"
            )
        return Evaluation(F=F, G=G)

    def to_pymoo(self):
        """This problem as a :class:`pymoo.core.problem.Problem` (every objective minimised, a maximised one
        negated; constraints ``G ≤ 0``): ``pymoo.optimize.minimize(problem.to_pymoo(), NSGA2(), …)``."""
        from optim.pymoo_problem import PymooAdapter

        return PymooAdapter(self)

    def objective_values(self, X: Mapping[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
        """Every objective the model computes for the designs ``X`` (arrays by variable name), active or not."""
        objectives, _ = self._evaluate(X)
        return objectives

    def design_values(self, design: Mapping[str, float]) -> dict[str, float]:
        """Every objective the model computes for one design given by name, active or not."""
        objectives = self.objective_values({k: np.array([v]) for k, v in design.items()})
        return {k: float(v[0]) for k, v in objectives.items()}

    def evaluate_design(self, design: Mapping[str, float]) -> tuple[dict[str, float], dict[str, float], bool]:
        """Objectives, constraints and feasibility of one design given by name."""
        x = np.array([[design[v.name] for v in self.variables]])
        ev = self.evaluate(x)
        objectives = {o.name: float(ev.F[0, k]) for k, o in enumerate(self.objectives)}
        constraints = {c.name: float(ev.G[0, k]) for k, c in enumerate(self.constraints)}
        return objectives, constraints, bool(ev.feasible[0])

    def check_design(
        self, design: Mapping[str, float], where: str, *, check_bounds: bool = True
    ) -> dict[str, float]:
        """Validate a design given by name: every variable present, finite, within bounds."""
        names = self.variable_names
        unknown = [k for k in design if k not in names]
        if unknown:
            raise InputError(
                f"{where}: unknown variable {key_text(unknown[0])!r}{did_you_mean(unknown[0], names)} "
                f"(variables: {', '.join(names)})"
            )
        missing = [n for n in names if n not in design]
        if missing:
            raise InputError(f"{where}: missing variable{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
        out: dict[str, float] = {}
        for v in self.variables:
            value = finite_number(design[v.name], f"{where}: {v.name}", v.unit)
            if check_bounds and not (v.lower <= value <= v.upper):
                raise InputError(
                    f"{where}: {v.name}: got {value:g}, expected a value within its bounds "
                    f"[{v.lower:g}, {v.upper:g}] {v.unit}"
                )
            out[v.name] = value
        return out


class ModelProblem(Problem):
    """A problem whose model is one CasADi function of one design at one operating point.

    Implement

    - :meth:`build_point_function`: a ``casadi.Function`` with inputs ``(design, point, *shared)``
      — the design column (SI, from :meth:`design_inputs`), one operating point (a pose, a panel
      position: a row of :meth:`operating_points`) and any inputs shared by every pair
      (:meth:`shared_inputs`, e.g. a parameter vector packed by :class:`optim.inputs.Struct`) —
      and named outputs;
    - :meth:`operating_points`: the (M, k) points each design is evaluated at;
    - :meth:`design_inputs`: the design column from the variables by name (numpy (n, d) for a
      population, CasADi (d, 1) for the NLP; :meth:`optim.inputs.Struct.columns` does both);
    - :meth:`terms`: every objective and constraint as a list of terms over the outputs whose
      worst is its value, written once against ``xp``.

    The outputs reach :meth:`terms` by name: numeric (n, M) for a scalar output, (n, M, r) for a
    column, (n, M, r, c) for a matrix; symbolic (1, M), (r, M) and (r, M·c). Terms written with
    elementwise operations and ``xp.rows``/``xp.column``/``xp.point_mean`` read both layouts.

    Derived: :meth:`_evaluate` (every design × point pair in one call of the compiled function,
    :class:`optim.batch.BatchFunction`, terms aggregated in numpy) and :meth:`symbolic_terms`
    (the same function mapped over the points in the NLP's graph). Optional hooks:
    :meth:`numeric_objective_terms` (non-smooth objectives computed from the outputs in numpy
    only, e.g. a statistic of the returned outputs), :meth:`undefined_designs` with
    :attr:`validity_constraints` (designs the model could not evaluate), :meth:`evaluate_points`
    (a numeric path whose points depend on the design).
    """

    differentiable = True
    #: constraints violated (infinitely, later by a large finite amount) where the model is undefined
    validity_constraints: ClassVar[tuple[str, ...]] = ()

    # -- to implement ------------------------------------------------------------------------

    @abstractmethod
    def build_point_function(self):
        """The model of one design at one operating point (a ``casadi.Function``, named outputs)."""

    @abstractmethod
    def operating_points(self) -> NDArray[np.float64]:
        """The (M, k) operating points every design is evaluated at (SI)."""

    @abstractmethod
    def design_inputs(self, X: Mapping[str, Any], xp) -> Any:
        """The point function's design input from the variables by name (numpy (n, d); CasADi (d, 1))."""

    @abstractmethod
    def terms(self, raw: Mapping[str, Any], X: Mapping[str, Any], xp) -> tuple[dict[str, list], dict[str, list]]:
        """Every objective and constraint by name, each a list of terms whose worst is its value."""

    # -- optional hooks ----------------------------------------------------------------------

    def shared_inputs(self) -> list[NDArray[np.float64]]:
        """Inputs after ``(design, point)`` shared by every pair, as 1-D arrays (default none)."""
        return []

    def numeric_objective_terms(self, raw: Mapping[str, Any], X: Mapping[str, Any]) -> dict[str, list]:
        """Objectives computed in numpy only (non-smooth; a gradient solver uses their smooth form)."""
        return {}

    def undefined_designs(self, raw: Mapping[str, Any], objective_terms: Mapping[str, list]
                          ) -> NDArray[np.bool_] | None:
        """Designs the model could not evaluate (a singular matrix), or None."""
        return None

    def symbolic_points(self) -> NDArray[np.float64]:
        """The operating points of the NLP's graph (default :meth:`operating_points`)."""
        return self.operating_points()

    # -- derived -----------------------------------------------------------------------------

    @cached_property
    def point_function(self):
        """The model of one design at one operating point (built once, checked against the other declarations)."""
        function = self.build_point_function()
        self._check_point_function(function)
        return function

    def contract_error(self, method: str, text: str) -> ProblemDefinitionError:
        """A :class:`ProblemDefinitionError` that names the class's file and the method at fault."""
        return ProblemDefinitionError(f"{definition_site(type(self))}.{method}: {text}")

    def _check_point_function(self, function) -> None:
        import casadi as ca

        if not isinstance(function, ca.Function):
            raise self.contract_error("build_point_function", f"returned {type(function).__name__}, "
                                                              "expected a casadi.Function")
        names = function.name_out()
        if all(name == f"o{k}" for k, name in enumerate(names)):
            raise self.contract_error("build_point_function", "the outputs have no names; expected "
                                      "ca.Function(name, inputs, outputs, input_names, output_names)")
        shared = self.shared_inputs()
        expected = 2 + len(shared)
        if function.n_in() != expected:
            raise self.contract_error("build_point_function", f"the function has {function.n_in()} inputs, expected "
                                      f"{expected}: (design, point{', shared' * len(shared)}) as shared_inputs() "
                                      f"gives {len(shared)}")
        middle = {v.name: np.array([0.5 * (v.lower + v.upper)]) for v in self.variables}
        sizes = [("design", np.shape(self.design_inputs(middle, NUMPY))[-1], "design_inputs"),
                 ("point", np.shape(self.operating_points())[-1], "operating_points")]
        sizes += [(f"shared input {k + 1}", np.size(value), "shared_inputs") for k, value in enumerate(shared)]
        for index, (label, size, source) in enumerate(sizes):
            if function.numel_in(index) != size:
                raise self.contract_error(
                    "build_point_function", f"input {index + 1} ({function.name_in(index)}) has "
                    f"{function.numel_in(index)} entries, but the {label} has {size} (from {source})")

    @cached_property
    def batch_function(self):
        """:attr:`point_function` compiled and mapped over many pairs (:class:`optim.batch.BatchFunction`)."""
        from optim.batch import BatchFunction

        return BatchFunction(self.point_function)

    def pair_inputs(self, X: Mapping[str, Any], points: NDArray[np.float64] | None = None) -> list:
        """The point function's inputs for every (design, point) pair, design-major (see optim.batch)."""
        from optim.batch import expand_pairs

        points = self.operating_points() if points is None else np.asarray(points, dtype=float)
        return [*expand_pairs(self.design_inputs(X, NUMPY), points), *self.shared_inputs()]

    def evaluate_points(self, X: Mapping[str, Any], points: NDArray[np.float64] | None = None
                        ) -> dict[str, NDArray[np.float64]]:
        """The point function's outputs by name over designs × points (numeric layout, see the class)."""
        points = self.operating_points() if points is None else np.asarray(points, dtype=float)
        inputs = self.pair_inputs(X, points)
        return self.outputs_by_name(self.batch_function(*inputs), len(inputs[0]) // max(1, len(points)))

    def outputs_by_name(self, outputs: Sequence[NDArray[np.float64]], n: int) -> dict[str, NDArray[np.float64]]:
        """Batch outputs (K, r, c) as arrays (n, M[, r[, c]]) by output name."""
        raw = PointOutputs(self)
        for name, value in zip(self.point_function.name_out(), outputs, strict=True):
            if value.shape[2] == 1:
                value = value[:, :, 0] if value.shape[1] > 1 else value[:, 0, 0]
            raw[name] = value.reshape(n, -1, *value.shape[1:])
        return raw

    def values_from_outputs(self, raw: Mapping[str, Any], X: Mapping[str, Any], n: int):
        """Every objective and constraint of ``n`` designs from the point function's outputs (numeric path).

        ``X[name]`` reaches :meth:`terms` as a column (n, 1), so that a variable combines with a scalar
        output (n, M) design by design.
        """
        columns = {name: np.reshape(np.asarray(value, dtype=float), (n, 1)) for name, value in X.items()}
        # a non-finite value is handled below (undefined designs) or refused by evaluate() (an overflow)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            objective_terms, constraint_terms = self.checked_terms(raw, columns, NUMPY)
            objective_terms.update(self.numeric_objective_terms(raw, columns))
            self._check_active_objectives(objective_terms)
            undefined = self.undefined_designs(raw, objective_terms)
            return self.aggregate_terms(objective_terms, constraint_terms, n, undefined, self.validity_constraints)

    def _evaluate(self, X):
        n = len(next(iter(X.values()))) if X else 1
        return self.values_from_outputs(self.evaluate_points(X), X, n)

    def checked_terms(self, raw, X, xp):
        """:meth:`terms`, checked: declared names only, every constraint, each a list of terms."""
        try:
            result = self.terms(raw, X, xp)
        except (TypeError, IndexError, NotImplementedError, RuntimeError) as exc:
            if not xp.symbolic:
                raise
            # numpy accepted what CasADi refuses: an operation outside xp, or an index into the outputs
            reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise self.contract_error("terms", f"fails on the NLP's CasADi symbols ({reason[:160]}); use only xp.* "
                                      "operations and xp.rows/xp.column instead of indexing the outputs") from None
        if not (isinstance(result, tuple) and len(result) == 2 and all(isinstance(r, dict) for r in result)):
            raise self.contract_error("terms", "expected a pair of dicts (objectives, constraints) of term lists")
        for kind, terms, declared in (("objective", result[0], self.all_objectives),
                                      ("constraint", result[1], self.all_constraints)):
            names = [d.name for d in declared]
            for name, value in terms.items():
                if name not in names:
                    raise self.contract_error("terms", f"{kind} '{name}' is not declared{did_you_mean(name, names)} "
                                              f"({kind}s: {', '.join(names) or 'none'})")
                if not isinstance(value, (list, tuple)):
                    raise self.contract_error("terms", f"{kind} '{name}': got a {type(value).__name__}, expected a "
                                              f"list of terms, e.g. [{name}_term]")
            if kind == "constraint":
                missing = [c.name for c in self.constraints if c.name not in terms]
                if missing:
                    raise self.contract_error("terms", f"constraint '{missing[0]}' is declared but has no terms")
        return result

    def _check_active_objectives(self, objective_terms) -> None:
        missing = [o.name for o in self.objectives if o.name not in objective_terms]
        if missing:
            raise self.contract_error("terms", f"objective '{missing[0]}' is declared but has no terms (from terms() "
                                      "or, numeric only, numeric_objective_terms())")

    def symbolic_terms(self, x):
        """The active objectives and constraints as CasADi terms of ``x`` (config units, :attr:`variables` order).

        The same :attr:`point_function` graph, mapped over :meth:`symbolic_points`.
        """
        self.check_differentiable()
        raw, X = self.symbolic_outputs(x)
        objective_terms, constraint_terms = self.checked_terms(raw, X, CASADI)
        self._check_active_objectives(objective_terms)
        return self.stack_terms(objective_terms, constraint_terms)

    def symbolic_outputs(self, x):
        """The point function mapped over :meth:`symbolic_points` in the NLP's graph: (outputs by name, X by name)."""
        import casadi as ca

        from optim.batch import default_threads

        X = {name: x[j] for j, name in enumerate(self.variable_names)}
        design = self.design_inputs(X, CASADI)
        points = self.symbolic_points()
        m = len(points)
        mapped = self.point_function.map(m, "thread", default_threads())
        outputs = mapped(ca.repmat(design, 1, m), ca.DM(points.T), *self.shared_inputs())
        if not isinstance(outputs, (list, tuple)):
            outputs = [outputs]
        return PointOutputs(self, zip(self.point_function.name_out(), outputs, strict=True)), X


class PointOutputs(dict):
    """The point function's outputs by name; a name it does not have is a contract error naming those it has."""

    def __init__(self, problem: ModelProblem, *args) -> None:
        super().__init__(*args)
        self.problem = problem

    def __missing__(self, name: str):
        outputs = list(self.problem.point_function.name_out())
        raise self.problem.contract_error(
            "terms", f"the point function has no output '{name}'{did_you_mean(name, outputs)} "
                     f"(outputs: {', '.join(outputs)})")


def definition_site(cls: type) -> str:
    """``file.py: Class`` for a message about a problem class (the file relative to the working directory)."""
    import inspect
    import os

    try:
        path = inspect.getsourcefile(cls) or cls.__module__
        relative = os.path.relpath(path)
        path = relative if not relative.startswith("..") else path
    except (TypeError, ValueError):
        path = cls.__module__
    return f"{path}: {cls.__name__}"
