"""Uncertain inputs of a model-once problem: the same model as a function of the design and the parameters.

A sensitivity or tolerance study varies the design variables and the numeric parameters a problem
declares (:meth:`~optim.problem.ModelProblem.uncertain_parameters`: ``payload_mass_kg``, the components
of ``centre_of_mass_mm``, Young's modulus …). Each parameter is one entry of an input of the point
function — a field of a :class:`~optim.inputs.Struct` — and its value in the config's unit times
``si_per_unit`` is what that entry holds. :class:`UncertainModel` builds, from the problem's own point
function (:meth:`~optim.problem.ModelProblem.parameter_point_function`), one CasADi function of
``z = [design variables; parameters]`` (both in the config's units) and one operating point: the entry of
each parameter is its nominal SI value plus ``si_per_unit · (z_k − nominal_k)``, so that at the nominal
parameters the inputs are bit for bit the problem's own. No formula is written twice (docs/design.md §3):

- numerically, that function is compiled and mapped over samples × operating points by
  :class:`optim.batch.BatchFunction`, the outputs aggregated by the problem's own :meth:`terms` rule
  (:meth:`UncertainModel.evaluate`: a Monte Carlo sample of a thousand designs and parameter sets is one call);
- symbolically, the same function mapped over the operating points feeds the problem's :meth:`terms` with
  CasADi symbols, and CasADi differentiates it exactly (:meth:`UncertainModel.linearisation`): the value
  and gradient of each objective's and constraint's active term — the term whose worst is the value, by the
  aggregation rule of :mod:`optim.problem.terms`. An objective computed in numpy only (QTT's 2-norm condition
  number) gets its gradient from :meth:`UncertainModel.numeric_objective_gradient`, given the exact
  Jacobians of the outputs at its active operating point.

A parameter that :meth:`terms` reads from ``self.parameters`` directly (a limit that normalises a constraint)
is not an input of the point function and keeps its nominal value; a problem declares only those that are.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from optim.inputs import Struct
from optim.ops import CASADI
from optim.problem.named import DesignVariables, PointOutputs
from optim.problem.terms import stack_column

if TYPE_CHECKING:  # types only: the model-once base declares the hooks this module reads
    from optim.problem.model import ModelProblem

#: the most doubles of inputs and outputs one batch call holds (about 200 MB); a larger sample is split
BATCH_DOUBLES = 25_000_000
#: two terms closer than this (relative) to the worst are a tie: the derivative is one of several one-sided ones
TIE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class UncertainParameter:
    """A numeric parameter a sensitivity or tolerance study may vary, and where it enters the point function.

    Attributes
    ----------
    name : str
        Its name as the config has it, a vector's component suffixed (``payload_mass_kg``,
        ``centre_of_mass_mm_x``): the name of a tolerance and of a sensitivity row.
    unit : str
        The config's unit (``kg``, ``mm``).
    nominal : float
        Its value in the problem's parameters, in that unit.
    struct : Struct
        The point-function input it is an entry of; ``struct.name`` is that input's name.
    field : str
        The Struct's field.
    si_per_unit : float
        What the field holds per config unit (``1e-3`` for mm to m; ``g`` for a mass entering as a weight).
    component : int
        The entry within the field (0 for a scalar).
    description : str
        One line for tables.
    also : tuple of (str, int, float)
        Further entries of the same input that the config value sets, each ``(field, component, si_per_unit)``:
        QTT's platform radius is also the Jacobian's homogenising length where the config gives none.
    """

    name: str
    unit: str
    nominal: float
    struct: Struct
    field: str
    si_per_unit: float
    component: int = 0
    description: str = ""
    also: tuple[tuple[str, int, float], ...] = ()

    @property
    def entries(self) -> list[tuple[str, int, float]]:
        """Every entry it sets: ``(field, component, si_per_unit)``, its own first."""
        return [(self.field, self.component, self.si_per_unit), *self.also]

    @property
    def offsets(self) -> list[tuple[int, float]]:
        """Each entry's index in the packed input vector, with its SI per config unit."""
        return [(self.struct.offsets[field].start + component, scale) for field, component, scale in self.entries]


def vector_parameters(name: str, unit: str, values: Sequence[float], struct: Struct, field: str,
                      si_per_unit: float, suffixes: Sequence[str] = ("x", "y", "z"),
                      description: str = "") -> list[UncertainParameter]:
    """One :class:`UncertainParameter` per component of a vector parameter, named ``{name}_{suffix}``.

    Examples
    --------
    >>> p = Struct("p", {"mass": 1, "centre_of_mass": 3})
    >>> components = vector_parameters("centre_of_mass_mm", "mm", (0.0, 0.0, 5.0), p, "centre_of_mass", 1e-3)
    >>> [q.name for q in components], [q.offsets for q in components]  # (index in p, SI per mm)
    (['centre_of_mass_mm_x', 'centre_of_mass_mm_y', 'centre_of_mass_mm_z'], [[(1, 0.001)], [(2, 0.001)], [(3, 0.001)]])
    """
    return [UncertainParameter(f"{name}_{suffix}", unit, float(value), struct, field, si_per_unit, k,
                               f"{description} ({suffix})" if description else "")
            for k, (suffix, value) in enumerate(zip(suffixes, values, strict=True))]


@dataclass(frozen=True)
class Linearised:
    """The value and exact gradient of one objective's or constraint's active term at one design.

    Attributes
    ----------
    name : str
    kind : {"objective", "constraint"}
    value : float
        The active term's value: the objective's value in its unit, or the constraint's ``g``.
    gradients : numpy.ndarray or None, shape (1 + ties, n_inputs)
        The derivative of the active term (first row) and of each term tied with it (:data:`TIE_TOLERANCE`),
        with respect to each input of :attr:`UncertainModel.names`, per config unit; None for a numeric-only
        objective whose problem gives no gradient.
    term : int or None
        The active term's index among the entries (stacked as the NLP stacks them), None for a numeric-only
        objective.
    terms : int
        How many entries the value is the worst of.
    aggregate : {"max", "min"}
        Whether the value is their largest (a minimised objective, a constraint) or their smallest.
    source : str
        ``"graph"`` (CasADi's derivative of the terms), ``"numeric_objective_gradient"`` or ``"none"``.
    """

    name: str
    kind: str
    value: float
    gradients: NDArray[np.float64] | None
    term: int | None
    terms: int
    aggregate: str
    source: str

    @property
    def ties(self) -> int:
        """How many other entries share the worst value (0: the value is differentiable where its term is)."""
        return 0 if self.gradients is None else len(self.gradients) - 1

    @property
    def gradient(self) -> NDArray[np.float64] | None:
        """The active term's gradient (what a linearisation about the design uses)."""
        return None if self.gradients is None else self.gradients[0]

    @property
    def increase(self) -> NDArray[np.float64] | None:
        """The rate of change of the value as each input increases: the right derivative, over tied terms."""
        if self.gradients is None:
            return None
        return self.gradients.max(axis=0) if self.aggregate == "max" else self.gradients.min(axis=0)

    @property
    def decrease(self) -> NDArray[np.float64] | None:
        """The rate of change as each input decreases (the left derivative): equal to :attr:`increase` but at a
        tie whose terms change at different rates."""
        if self.gradients is None:
            return None
        return self.gradients.min(axis=0) if self.aggregate == "max" else self.gradients.max(axis=0)


def _tied(signed: NDArray[np.float64], position: int) -> NDArray[np.int64]:
    """The entries tied with the worst one (itself first): within :data:`TIE_TOLERANCE` of it, relative."""
    close = np.abs(signed - signed[position]) <= TIE_TOLERANCE * max(abs(float(signed[position])), 1e-300)
    others = [int(k) for k in np.flatnonzero(close) if k != position]
    return np.array([position, *others], dtype=np.int64)


class UncertainModel:
    """A :class:`~optim.problem.ModelProblem`'s model as a function of ``z = [design; parameters]``, numeric and exact.

    Parameters
    ----------
    problem : ModelProblem
        A problem whose numeric path is its operating points and point function (``check_differentiable``
        passes: no design-dependent inner solve, no numeric-only post-processing of the outputs).

    Attributes
    ----------
    names : list of str
        The inputs: the active design variables, then the declared parameters.
    parameters : tuple of UncertainParameter
    units : dict of str to str
        Each input's unit.

    Raises
    ------
    optim.errors.InputError
        A problem that refuses a gradient solver (its message names the parameter to change).
    optim.errors.ProblemDefinitionError
        A declared parameter whose input, field or component the point function has not, or whose name is
        given twice or is a variable's.
    """

    def __init__(self, problem: ModelProblem) -> None:
        problem.check_differentiable()
        discrete = [v.name for v in problem.variables if v.is_discrete]
        if discrete:
            from optim.errors import InputError

            raise InputError(f"{problem.source}: problem.variables.{discrete[0]}: takes only integers or choices, so "
                             "the model has no derivative with respect to it; expected continuous variables")
        self.problem = problem
        self.parameters: tuple[UncertainParameter, ...] = tuple(problem.uncertain_parameters())
        self.names = [*problem.variable_names, *(p.name for p in self.parameters)]
        self.units = {**{v.name: v.unit for v in problem.variables}, **{p.name: p.unit for p in self.parameters}}
        self.points = np.asarray(problem.operating_points(), dtype=float)
        self._check_declarations()

    @property
    def n_var(self) -> int:
        return self.problem.n_var

    def nominal(self, design: Mapping[str, float]) -> NDArray[np.float64]:
        """``z`` of a design at the nominal parameters: the design's variables, then the parameters' values."""
        return np.array([*(float(design[name]) for name in self.problem.variable_names),
                         *(p.nominal for p in self.parameters)])

    def _check_declarations(self) -> None:
        function, _ = self.problem.parameter_point_function()
        inputs = list(function.name_in())
        seen = set(self.problem.variable_names)
        for parameter in self.parameters:
            where = f"parameter '{parameter.name}'"
            if parameter.name in seen:
                raise self.problem.contract_error("uncertain_parameters", f"{where} is declared twice or is a "
                                                  "variable's name; expected one name per input")
            seen.add(parameter.name)
            name = parameter.struct.name
            if name not in inputs or inputs.index(name) == 1:
                raise self.problem.contract_error(
                    "uncertain_parameters", f"{where}: the point function has no input '{name}' to set, expected "
                    f"the design or a shared input ({', '.join(i for k, i in enumerate(inputs) if k != 1)}); "
                    "parameter_point_function() gives a function with one")
            index = inputs.index(name)
            for field, component, _ in parameter.entries:
                size = parameter.struct.shapes.get(field)
                if size is None or not 0 <= component < size[0] * size[1]:
                    raise self.problem.contract_error("uncertain_parameters", f"{where}: Struct '{name}' has no "
                                                      f"entry {component} of a field '{field}'")
            if function.numel_in(index) != parameter.struct.size:
                raise self.problem.contract_error(
                    "uncertain_parameters", f"{where}: Struct '{name}' has {parameter.struct.size} entries, the "
                    f"point function's input has {function.numel_in(index)}")

    # -- the function of z -------------------------------------------------------------------

    @cached_property
    def function(self) -> ca.Function:
        """The model of one ``z`` at one operating point: inputs ``(z, point)``, the point function's outputs."""
        function, after = self.problem.parameter_point_function()
        problem = self.problem
        z = ca.MX.sym("z", len(self.names))
        X = {name: z[j] for j, name in enumerate(problem.variable_names)}
        design = problem.checked_design_inputs(X, CASADI)
        point = ca.MX.sym(function.name_in(1), function.sparsity_in(1))
        args = [design, point, *(ca.reshape(ca.DM(np.asarray(value, dtype=float).ravel()), function.size1_in(k + 2),
                                            function.size2_in(k + 2)) for k, value in enumerate(after))]
        inputs = list(function.name_in())
        shift = z[self.n_var:] - ca.DM([p.nominal for p in self.parameters]) if self.parameters else None
        for index in sorted({inputs.index(p.struct.name) for p in self.parameters}):
            rows, cols, values = [], [], []
            for k, parameter in enumerate(self.parameters):
                if inputs.index(parameter.struct.name) == index:
                    for offset, scale in parameter.offsets:
                        rows.append(offset)
                        cols.append(k)
                        values.append(scale)
            spread = ca.DM(ca.Sparsity.triplet(function.numel_in(index), len(self.parameters), rows, cols), values)
            delta = ca.reshape(ca.mtimes(spread, shift), function.size1_in(index), function.size2_in(index))
            args[index] = args[index] + delta
        outputs = function(*args)
        outputs = list(outputs) if isinstance(outputs, (list, tuple)) else [outputs]
        wrapped = ca.Function(f"{function.name()}_uncertain", [z, point], outputs, ["z", function.name_in(1)],
                              list(function.name_out()))
        try:  # an SX model stays SX: a smaller graph to compile and a faster virtual machine
            return wrapped.expand()
        except RuntimeError:  # pragma: no cover - a model with MX-only operations
            return wrapped

    @cached_property
    def batch(self):
        """:attr:`function` compiled and mapped over many (z, point) pairs (:class:`optim.batch.BatchFunction`)."""
        from optim.batch import BatchFunction

        return BatchFunction(self.function)

    def raw_outputs(self, Z: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
        """The point function's outputs by name over every sample × operating point, numeric layout (n, M, …)."""
        from optim.batch import expand_pairs

        Z = np.atleast_2d(np.asarray(Z, dtype=float))
        n, m = len(Z), len(self.points)
        per_pair = sum(self.function.numel_in(i) for i in range(2)) + sum(
            self.function.numel_out(i) for i in range(self.function.n_out()))
        chunk = max(1, BATCH_DOUBLES // max(1, per_pair * m))
        parts: list[list[NDArray[np.float64]]] = []
        for start in range(0, n, chunk):  # whole samples per call; one call unless the sample is very large
            parts.append(self.batch(*expand_pairs(Z[start:start + chunk], self.points)))
        outputs = parts[0] if len(parts) == 1 else [np.concatenate(column) for column in zip(*parts, strict=True)]
        return self.problem.outputs_by_name(outputs, n)

    def evaluate(self, Z: NDArray[np.float64]) -> tuple[dict[str, NDArray[np.float64]],
                                                         dict[str, NDArray[np.float64]]]:
        """The active objectives and constraints of samples ``Z`` (n, len(:attr:`names`)), by the problem's rule.

        Returns
        -------
        objectives, constraints : dict of str to numpy.ndarray
            Each active one's values, shape (n,): NaN objectives and infinite validity constraints where the
            model is undefined, as :meth:`~optim.problem.ModelProblem.values_from_outputs` gives them.
        """
        Z = np.atleast_2d(np.asarray(Z, dtype=float))
        raw = self.raw_outputs(Z)
        X = {name: Z[:, j] for j, name in enumerate(self.problem.variable_names)}
        objectives, constraints = self.problem.values_from_outputs(raw, X, len(Z))
        return ({o.name: objectives[o.name] for o in self.problem.objectives},
                {c.name: constraints[c.name] for c in self.problem.constraints})

    # -- exact derivatives -------------------------------------------------------------------

    @cached_property
    def _terms_function(self) -> tuple[ca.Function, list[tuple[str, str]]]:
        """(z → every symbolic term column and its Jacobian, the (kind, name) of each column)."""
        problem = self.problem
        z = ca.MX.sym("z", len(self.names))
        m = len(self.points)
        mapped = self.function.map(m, "serial")
        outputs = mapped(ca.repmat(z, 1, m), ca.DM(self.points.T))
        outputs = list(outputs) if isinstance(outputs, (list, tuple)) else [outputs]
        raw = PointOutputs(problem, zip(self.function.name_out(), outputs, strict=True))
        X = DesignVariables(problem, "terms", {name: z[j] for j, name in enumerate(problem.variable_names)})
        objective_terms, constraint_terms = problem.checked_terms(raw, X, CASADI)
        keys = [("objective", o.name) for o in problem.objectives if o.name in objective_terms]
        keys += [("constraint", c.name) for c in problem.constraints]
        columns = [stack_column((objective_terms if kind == "objective" else constraint_terms)[name])
                   for kind, name in keys]
        columns = [ca.MX(c) if not isinstance(c, ca.MX) else c for c in columns]
        jacobians = [ca.jacobian(c, z) for c in columns]
        return ca.Function("uncertain_terms", [z], [*columns, *jacobians]), keys

    def linearisation(self, z0: NDArray[np.float64]) -> list[Linearised]:
        """Every active objective's and constraint's active term at ``z0``: its value and exact gradient.

        Parameters
        ----------
        z0 : numpy.ndarray
            The design's variables and the parameters, in :attr:`names` order and the config's units.

        Returns
        -------
        list of Linearised
            The objectives in order, then the constraints.
        """
        z0 = np.asarray(z0, dtype=float)
        function, keys = self._terms_function
        results = function(ca.DM(z0))
        results = list(results) if isinstance(results, (list, tuple)) else [results]
        found: dict[tuple[str, str], Linearised] = {}
        senses = {o.name: o.sense for o in self.problem.objectives}
        for k, (kind, name) in enumerate(keys):
            values = np.array(results[k], dtype=float).ravel()
            jacobian = np.array(ca.densify(results[len(keys) + k]), dtype=float)
            aggregate = "min" if kind == "objective" and senses[name] == "max" else "max"
            signed = values if aggregate == "max" else -values
            tied = _tied(signed, int(np.argmax(signed)))
            found[(kind, name)] = Linearised(name, kind, float(values[tied[0]]), jacobian[tied].copy(), int(tied[0]),
                                             len(values), aggregate, "graph")
        ordered = []
        for objective in self.problem.objectives:
            key = ("objective", objective.name)
            ordered.append(found[key] if key in found else self._numeric_objective(objective.name, objective.sense,
                                                                                   z0))
        ordered += [found[("constraint", c.name)] for c in self.problem.constraints]
        return ordered

    def _numeric_objective(self, name: str, sense: str, z0: NDArray[np.float64]) -> Linearised:
        """A numeric-only objective at ``z0``: its worst term located numerically, its gradient from the hook."""
        problem = self.problem
        raw = self.raw_outputs(z0[None, :])
        X = {v: np.array([z0[j]]) for j, v in enumerate(problem.variable_names)}
        columns = DesignVariables(problem, "numeric_objective_terms", {k: v[:, None] for k, v in X.items()})
        terms = problem.numeric_objective_terms(raw, columns)[name]
        shaped = [np.broadcast_to(np.asarray(t, dtype=float), (1, *np.shape(t)[1:])) for t in terms]
        flat = np.concatenate([t.reshape(1, -1) for t in shaped], axis=1)[0]
        signed = flat if sense == "min" else -flat
        tied = _tied(signed, int(np.argmax(signed)))
        sizes = np.cumsum([t[0].size for t in shaped])
        gradients = []
        for position in tied:
            term = int(np.searchsorted(sizes, position, side="right"))
            offset = int(position) - (int(sizes[term - 1]) if term else 0)
            shape = shaped[term].shape[1:]
            if not shape or shape[0] != len(self.points):
                break  # a term not over the operating points: no point to differentiate at
            point = int(np.unravel_index(offset, shape)[0])
            gradient = self.numeric_objective_gradient(name, self.point_outputs(z0, point),
                                                          lambda output, at=point: self.output_jacobian(z0, at, output))
            if gradient is None:
                break
            gradients.append(np.asarray(gradient, dtype=float).ravel())
        known = len(gradients) == len(tied)
        return Linearised(name, "objective", float(flat[tied[0]]), np.array(gradients) if known else None, None,
                          len(flat), "max" if sense == "min" else "min",
                          "numeric_objective_gradient" if known else "none")

    def numeric_objective_gradient(self, name: str, outputs: Mapping[str, NDArray[np.float64]],
                                   jacobian) -> NDArray[np.float64] | None:
        """The gradient of a numeric-only objective's active term: the problem's
        :meth:`~optim.problem.ModelProblem.numeric_objective_output_gradients` at one pair, times the exact Jacobians
        of those outputs.

        Parameters
        ----------
        name : str
            An objective of :meth:`~optim.problem.ModelProblem.numeric_objective_terms`.
        outputs : mapping of str to numpy.ndarray
            The point function's outputs at the active term's operating point, each in its own shape.
        jacobian : callable
            ``jacobian(output_name)``: the exact derivative of that output, vectorised column-major, with respect
            to the study's inputs, shape (numel, n_inputs), from the CasADi graph.

        Returns
        -------
        numpy.ndarray, shape (n_inputs,), or None (no derivative declared)
        """
        problem = self.problem
        if name not in problem.numeric_objective_outputs():
            return None
        needed = problem.numeric_objective_outputs()[name][1]
        values = {output: np.asarray(outputs[output], dtype=float) for output in needed}
        symbols = {output: ca.SX.sym(output, *(value.shape + (1, 1))[:2]) for output, value in values.items()}
        found = problem.numeric_objective_output_gradients(name, symbols)
        if found is None:
            return None
        gradient = ca.Function("gradient", list(symbols.values()), [ca.vertcat(*(ca.vec(found[o]) for o in needed))])
        at = np.asarray(gradient(*(ca.DM(values[o].reshape(symbols[o].shape)) for o in needed)), dtype=float).ravel()
        return at @ np.vstack([np.asarray(jacobian(output), dtype=float) for output in needed])

    def point_outputs(self, z0: NDArray[np.float64], point: int) -> dict[str, NDArray[np.float64]]:
        """The point function's outputs at ``z0`` and operating point ``point``, each in its own shape."""
        values = self.function(ca.DM(z0), ca.DM(self.points[point]))
        values = list(values) if isinstance(values, (list, tuple)) else [values]
        return {name: np.array(value, dtype=float) for name, value in zip(self.function.name_out(), values,
                                                                          strict=True)}

    def output_jacobian(self, z0: NDArray[np.float64], point: int, output: str) -> NDArray[np.float64]:
        """The exact derivative of one output at ``(z0, point)``, vectorised column-major: (numel, len(names))."""
        z = ca.MX.sym("z", len(self.names))
        value = self.function(z, ca.DM(self.points[point]))
        value = value[self.function.index_out(output)] if isinstance(value, (list, tuple)) else value
        jacobian = ca.Function("output_jacobian", [z], [ca.jacobian(ca.vec(value), z)])
        return np.array(ca.densify(jacobian(ca.DM(z0))), dtype=float)

