"""The model-once base: a problem written as one CasADi function of one design at one operating point.

The framework derives from it both solver paths (docs/design.md §3): the vectorised numeric
evaluation and the symbolic graph the ``nlp`` and ``hybrid`` solvers differentiate.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from optim.errors import ProblemDefinitionError, did_you_mean, parameters_overflow
from optim.jit_cache import problem_graph
from optim.ops import CASADI, NUMPY
from optim.problem.base import Problem
from optim.problem.mistakes import definition_site, mistakes_located
from optim.problem.named import DesignVariables, PointOutputs
from optim.problem.worst_cases import WorstCase, located_worst_cases

if TYPE_CHECKING:  # a type only: optim.problem.uncertain builds on this module
    from optim.problem.uncertain import UncertainParameter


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

    A mistake inside these methods is one :class:`~optim.errors.ProblemDefinitionError` line naming
    the file, class, method and line and what to do (a variable name ``X`` does not hold, a
    :class:`~optim.inputs.Struct` without one of its fields, a Python ``if`` on a CasADi symbol);
    ``optim check`` runs the checks of :mod:`optim.model_check` before a long run.

    Parameters
    ----------
    parameters, bounds, objectives, constraints, reference_design, hypervolume_bounds, source
        As :class:`~optim.problem.Problem`.

    Examples
    --------
    The QTT platform's model: one design at one of 33 poses, its outputs over a population:

    >>> import numpy as np
    >>> import optim
    >>> from optim.problems.qtt import TABLE_3_DESIGN
    >>> problem = optim.load_problem("qtt")
    >>> problem.point_function.name_in(), problem.point_function.name_out()
    (['x', 'pose', 'p'], ['length_ratio', 'forces', 'J_h', 'kappa_F', 'kappa_2'])
    >>> problem.operating_points().shape
    (33, 6)
    >>> raw = problem.evaluate_points({name: np.array([value]) for name, value in TABLE_3_DESIGN.items()})
    >>> raw["kappa_F"].shape, raw["forces"].shape  # (n, M) for a scalar output, (n, M, r, c) for a matrix
    ((1, 33), (1, 33, 6, 2))
    """

    differentiable = True
    #: constraints violated (infinitely, later by a large finite amount) where the model is undefined
    validity_constraints: ClassVar[tuple[str, ...]] = ()

    # -- to implement ------------------------------------------------------------------------

    @abstractmethod
    def build_point_function(self):
        """The model of one design at one operating point, written once for both solver paths.

        Plain CasADi expressions of its input symbols (:meth:`optim.inputs.Struct.symbol` and
        :meth:`~optim.inputs.Struct.unpack` read them by name); a decision is ``ca.if_else``, never a
        Python ``if``. Built once per problem (:attr:`point_function`).

        Returns
        -------
        casadi.Function
            Inputs ``(design, point, *shared)`` — the design column in SI (:meth:`design_inputs`), one
            row of :meth:`operating_points`, each of :meth:`shared_inputs` — and named outputs:
            ``ca.Function(name, inputs, outputs, input_names, output_names)``.

        Examples
        --------
        >>> import optim
        >>> function = optim.load_problem("qtt").build_point_function()
        >>> function.n_in(), function.numel_in(0), function.numel_in(1)
        (3, 10, 6)
        """

    @abstractmethod
    def operating_points(self) -> NDArray[np.float64]:
        """The operating points every design is evaluated at: poses, elevations, panel positions.

        Returns
        -------
        numpy.ndarray, shape (M, k)
            One point per row, in SI, as the point function's second input takes it.

        Examples
        --------
        >>> import optim
        >>> optim.load_problem("qtt").operating_points().shape  # 33 poses (x, y, z, three angles)
        (33, 6)
        """

    @abstractmethod
    def design_inputs(self, X: Mapping[str, Any], xp) -> Any:
        """The point function's design input from the variables by name, for a population or the NLP.

        Parameters
        ----------
        X : mapping of str to numpy.ndarray or casadi.MX
            Each variable by name, in its unit (the config's mm, deg): arrays (n,) with ``xp`` =
            :data:`optim.ops.NUMPY`, scalar symbols with :data:`optim.ops.CASADI`. A name the
            problem does not declare is a one-line contract error with a did-you-mean.
        xp : namespace
            :data:`optim.ops.NUMPY` or :data:`optim.ops.CASADI`.

        Returns
        -------
        numpy.ndarray or casadi.MX
            The (n, d) design matrix, or the (d, 1) design column, in SI
            (:meth:`optim.inputs.Struct.columns` gives both).

        Examples
        --------
        >>> import numpy as np
        >>> import optim
        >>> from optim.ops import NUMPY
        >>> from optim.problems.qtt import TABLE_3_DESIGN
        >>> problem = optim.load_problem("qtt")
        >>> design = problem.design_inputs({k: np.array([v]) for k, v in TABLE_3_DESIGN.items()}, NUMPY)
        >>> design.shape, design[0, :2].round(4)  # r_B1, r_B2 in m
        ((1, 10), array([2.7092, 2.8852]))
        """

    @abstractmethod
    def terms(self, raw: Mapping[str, Any], X: Mapping[str, Any], xp) -> tuple[dict[str, list], dict[str, list]]:
        """Every objective and constraint as terms over the point function's outputs, written once against ``xp``.

        Parameters
        ----------
        raw : mapping of str to array
            The outputs by name: numeric (n, M) for a scalar output, (n, M, r) for a column, (n, M, r, c)
            for a matrix; symbolic (1, M), (r, M) and (r, M·c). Never index them (the layouts differ):
            use ``xp.rows``, ``xp.column``, ``xp.point_mean``.
        X : mapping of str to array
            Each variable by name: a column (n, 1) numerically, so that it pairs with each design's
            outputs; a scalar symbol in the NLP's graph.
        xp : namespace
            :data:`optim.ops.NUMPY` or :data:`optim.ops.CASADI`; a decision is ``xp.where``, never a
            Python ``if``.

        Returns
        -------
        objectives, constraints : dict of str to list
            Each declared objective and every active constraint by name, as a list of terms whose worst
            is its value: the largest for a minimised objective and a constraint (``≤ 0`` feasible), the
            smallest for a maximised one. An objective left out must come from
            :meth:`numeric_objective_terms`.

        Examples
        --------
        >>> import numpy as np
        >>> import optim
        >>> from optim.ops import NUMPY
        >>> from optim.problems.qtt import TABLE_3_DESIGN
        >>> problem = optim.load_problem("qtt")
        >>> X = {name: np.array([value]) for name, value in TABLE_3_DESIGN.items()}
        >>> objectives, constraints = problem.terms(problem.evaluate_points(X), {k: v[:, None] for k, v in X.items()},
        ...                                         NUMPY)
        >>> sorted(objectives)
        ['max_condition_number_frobenius', 'max_leg_force_kN']
        >>> round(max(float(np.max(term)) for term in objectives["max_leg_force_kN"]), 2)  # the worst term, kN
        22.63
        """

    # -- optional hooks ----------------------------------------------------------------------

    def shared_inputs(self) -> list[NDArray[np.float64]]:
        """The point function's inputs after ``(design, point)``, the same for every pair (optional).

        Returns
        -------
        list of numpy.ndarray
            Each a 1-D array, e.g. the fixed parameters in SI packed by :meth:`optim.inputs.Struct.pack`
            (default none).

        Examples
        --------
        >>> import optim
        >>> [vector.shape for vector in optim.load_problem("qtt").shared_inputs()]
        [(44,)]
        """
        return []

    def numeric_objective_terms(self, raw: Mapping[str, Any], X: Mapping[str, Any]) -> dict[str, list]:
        """Objectives computed in numpy only, from the numeric outputs (optional).

        For a non-smooth objective (a 2-norm condition number); a gradient solver uses its smooth form
        (:attr:`~optim.problem.Problem.smooth_alternatives`).

        Parameters
        ----------
        raw : mapping of str to numpy.ndarray
            The outputs by name, numeric layout (:meth:`terms`).
        X : mapping of str to numpy.ndarray
            Each variable by name, a column (n, 1).

        Returns
        -------
        dict of str to list
            Objectives by name, each a list of term arrays as :meth:`terms` gives them (default none).
        """
        return {}

    def numeric_objective_outputs(self) -> dict[str, tuple[str, tuple[str, ...]]]:
        """Objective name → (the point-function output whose entries are its terms, the outputs its derivative is a
        function of) for each numeric-only objective (optional, :mod:`optim.problem.robust`; default none). QTT's
        2-norm condition number is ``("kappa_2", ("J_h",))``."""
        return {}

    def numeric_objective_output_gradients(self, name: str, outputs: Mapping[str, Any]) -> Mapping[str, Any] | None:
        """The gradient of a numeric-only objective's term with respect to each output it is a function of, CasADi
        expressions of ``outputs`` (those :meth:`numeric_objective_outputs` names, at one pair), each of its output's
        shape (optional; default None). Evaluated, never differentiated: with the graph's exact derivatives of the
        outputs it gives a robust run's spreads (:mod:`optim.problem.robust`) and a sensitivity's gradient
        (:mod:`optim.problem.uncertain`).
        QTT's κ₂ = σ₁/σ₆ of J_h has κ₂ (u₁v₁ᵀ/σ₁ − u₆v₆ᵀ/σ₆)."""
        return None

    def undefined_designs(self, raw: Mapping[str, Any], objective_terms: Mapping[str, list]
                          ) -> NDArray[np.bool_] | None:
        """The designs the model could not evaluate (a singular matrix), or None (optional).

        Such designs get NaN objectives and an infinite (later a large finite) violation of each of
        :attr:`validity_constraints`.

        Parameters
        ----------
        raw : mapping of str to numpy.ndarray
            The outputs by name, numeric layout.
        objective_terms : mapping of str to list
            The objectives' terms.

        Returns
        -------
        numpy.ndarray of bool, shape (n,), or None
            True where the design is undefined (default None: every design is defined).
        """
        return None

    def symbolic_points(self) -> NDArray[np.float64]:
        """The operating points of the NLP's graph (optional).

        Returns
        -------
        numpy.ndarray, shape (M, k)
            Default :meth:`operating_points`; fewer for a model whose graph would be too large.
        """
        return self.operating_points()

    def uncertain_parameters(self) -> Sequence[UncertainParameter]:
        """The numeric parameters a sensitivity or tolerance study may vary (optional; :mod:`optim.problem.uncertain`).

        Returns
        -------
        sequence of UncertainParameter
            Each a config parameter (``payload_mass_kg``; a vector's components ``centre_of_mass_mm_x`` …) with
            its nominal value and the entry of a point-function input it sets (default none).
        """
        return ()

    def parameter_point_function(self):
        """The point function with every :meth:`uncertain_parameters` entry an input, and its inputs after the point.

        Default :attr:`point_function` and :meth:`shared_inputs`; a problem that folds a parameter into its graph
        as a constant returns the same model built with that parameter as one more input, by the same code.

        Returns
        -------
        function : casadi.Function
            Inputs ``(design, point, *after)``, the outputs of :attr:`point_function`.
        after : list of numpy.ndarray
            The nominal values of the inputs after the point.
        """
        return self.point_function, self.checked_shared_inputs()

    # -- derived -----------------------------------------------------------------------------

    @cached_property
    def point_function(self):
        """The model of one design at one operating point: :meth:`build_point_function`, built once and checked.

        Its inputs are checked against :meth:`design_inputs`, :meth:`operating_points` and
        :meth:`shared_inputs` (count and sizes) and its outputs for names; a mismatch is one
        :class:`~optim.errors.ProblemDefinitionError` line.
        """
        try:
            with mistakes_located(type(self), "build_point_function"):
                function = problem_graph(self)
        except OverflowError as exc:  # Python floats of the parameters (1e300 squared) raise where numpy gives inf
            raise parameters_overflow(self.source, self.name, self.parameters.model_dump(), exc) from None
        self._check_point_function(function)
        return function

    def point_function_key(self) -> str | None:
        """What :meth:`build_point_function`'s graph depends on besides the code (optional; default None: built each
        time). With a key the graph is cached (:func:`optim.jit_cache.problem_graph`); it must name every switch and
        constant the build reads (parameters that enter as inputs need not be). QTT's: its two switches."""
        return None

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
        shared = self.checked_shared_inputs()
        expected = 2 + len(shared)
        if function.n_in() != expected:
            raise self.contract_error("build_point_function", f"the function has {function.n_in()} inputs, expected "
                                      f"{expected}: (design, point{', shared' * len(shared)}) as shared_inputs() "
                                      f"gives {len(shared)}")
        middle = {v.name: np.array([0.5 * (v.lower + v.upper)]) for v in self.variables}
        sizes = [("design", np.shape(self.checked_design_inputs(middle, NUMPY))[-1], "design_inputs"),
                 ("point", np.shape(self.operating_points())[-1], "operating_points")]
        sizes += [(f"shared input {k + 1}", np.size(value), "shared_inputs") for k, value in enumerate(shared)]
        for index, (label, size, source) in enumerate(sizes):
            if function.numel_in(index) != size:
                raise self.contract_error(
                    "build_point_function", f"input {index + 1} ({function.name_in(index)}) has "
                    f"{function.numel_in(index)} entries, but the {label} has {size} (from {source})")

    def checked_design_inputs(self, X: Mapping[str, Any], xp) -> Any:
        """:meth:`design_inputs`, ``X`` refusing an undeclared name and a recognisable mistake made one line."""
        with mistakes_located(type(self), "design_inputs"):
            return self.design_inputs(DesignVariables(self, "design_inputs", X), xp)

    def checked_shared_inputs(self) -> list[NDArray[np.float64]]:
        """:meth:`shared_inputs`, a recognisable mistake in it (a Struct field missing) made one line."""
        with mistakes_located(type(self), "shared_inputs"):
            return self.shared_inputs()

    @cached_property
    def batch_function(self):
        """:attr:`point_function` compiled and mapped over many pairs (:class:`optim.batch.BatchFunction`)."""
        from optim.batch import BatchFunction

        return BatchFunction(self.point_function)

    def pair_inputs(self, X: Mapping[str, Any], points: NDArray[np.float64] | None = None) -> list:
        """The point function's inputs for every (design, point) pair, design-major (see optim.batch)."""
        from optim.batch import expand_pairs

        points = self.operating_points() if points is None else np.asarray(points, dtype=float)
        return [*expand_pairs(self.checked_design_inputs(X, NUMPY), points), *self.checked_shared_inputs()]

    def evaluate_points(self, X: Mapping[str, Any], points: NDArray[np.float64] | None = None
                        ) -> dict[str, NDArray[np.float64]]:
        """The point function's outputs by name over every design × point pair, in one compiled call.

        Parameters
        ----------
        X : mapping of str to numpy.ndarray
            Each variable's values by name, shape (n,).
        points : numpy.ndarray, shape (M, k), optional
            The operating points (default :meth:`operating_points`).

        Returns
        -------
        dict of str to numpy.ndarray
            Each output: (n, M) when scalar, (n, M, r) for a column, (n, M, r, c) for a matrix. A name
            the function has not is a one-line contract error.
        """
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

    def numeric_terms(self, raw: Mapping[str, Any], X: Mapping[str, Any], n: int) -> tuple[dict[str, list],
                                                                                          dict[str, list]]:
        """Every objective's and constraint's numeric terms of ``n`` designs: what :meth:`values_from_outputs`
        aggregates and :meth:`worst_cases` locates the worst entry of (one rule, :mod:`optim.problem.terms`).

        ``X[name]`` reaches :meth:`terms` as a column (n, 1), so that a variable combines with a scalar
        output (n, M) design by design.
        """
        columns = {name: np.reshape(np.asarray(value, dtype=float), (n, 1)) for name, value in X.items()}
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            objective_terms, constraint_terms = self.checked_terms(raw, DesignVariables(self, "terms", columns), NUMPY)
            with mistakes_located(type(self), "numeric_objective_terms"):
                objective_terms.update(self.numeric_objective_terms(
                    raw, DesignVariables(self, "numeric_objective_terms", columns)))
        self._check_active_objectives(objective_terms)
        return objective_terms, constraint_terms

    def worst_cases(self, design: Mapping[str, float]) -> dict[str, WorstCase]:
        """Where each active objective and constraint of one design reaches its value, from :meth:`numeric_terms`.

        The worst entry by the aggregation of the values (:func:`optim.problem.worst_cases.locate_worst`),
        named by the hooks :meth:`describe_operating_point`, :meth:`describe_term` and
        :meth:`refine_worst_case` (:mod:`optim.problem.worst_cases`).

        Examples
        --------
        >>> import optim
        >>> from optim.problems.qtt import TABLE_3_DESIGN
        >>> worst = optim.load_problem("qtt").worst_cases(TABLE_3_DESIGN)["max_leg_force_kN"]
        >>> round(worst.value, 3), worst.term, round(worst.operating_point["elevation_deg"], 2)
        (22.632, 'leg 6 (pull)', 5.0)
        >>> worst.operating_point["x_mm"], worst.operating_point["rot_y_deg"]
        (-300.0, 5.0)
        """
        return located_worst_cases(self, design)

    def values_from_outputs(self, raw: Mapping[str, Any], X: Mapping[str, Any], n: int):
        """Every objective and constraint of ``n`` designs from the point function's outputs (numeric path).

        The worst of each one's :meth:`numeric_terms`.
        """
        objective_terms, constraint_terms = self.numeric_terms(raw, X, n)
        # a non-finite value is handled below (undefined designs) or refused by evaluate() (an overflow)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            with mistakes_located(type(self), "undefined_designs"):
                undefined = self.undefined_designs(raw, objective_terms)
            return self.aggregate_terms(objective_terms, constraint_terms, n, undefined, self.validity_constraints)

    def _evaluate(self, X):
        n = len(next(iter(X.values()))) if X else 1
        return self.values_from_outputs(self.evaluate_points(X), X, n)

    def checked_terms(self, raw, X, xp):
        """:meth:`terms`, checked: declared names only, every constraint, each a list of terms."""
        try:
            with mistakes_located(type(self), "terms"):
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
        """The active objectives and constraints as CasADi terms of a design column: the NLP's graph.

        The same :attr:`point_function`, mapped over :meth:`symbolic_points`, and the same :meth:`terms`.

        Parameters
        ----------
        x : casadi.MX
            The design column (``n_var`` × 1), in the variables' units and :attr:`variables` order.

        Returns
        -------
        objectives, constraints : dict of str to casadi.MX
            Each active objective and constraint as one column of terms whose worst is its value.

        Raises
        ------
        optim.errors.ProblemDefinitionError
            An active objective that has no symbolic terms (numeric only: choose its smooth form).

        Examples
        --------
        >>> import casadi as ca
        >>> import optim
        >>> problem = optim.load_problem("qtt", objectives=["max_leg_force_kN", "max_condition_number_frobenius"])
        >>> objectives, constraints = problem.symbolic_terms(ca.MX.sym("x", problem.n_var))
        >>> {name: column.shape for name, column in objectives.items()}
        {'max_leg_force_kN': (396, 1), 'max_condition_number_frobenius': (33, 1)}
        """
        return self.symbolic_terms_named({name: x[j] for j, name in enumerate(self.variable_names)})

    def symbolic_terms_named(self, X):
        """:meth:`symbolic_terms` of the variables by name: each a CasADi scalar, a catalogue's its row weights.

        The mixed-integer subproblems (:mod:`optim.solvers.mixed_integer`) give a catalogue variable as one binary
        per row, which :meth:`optim.problem.catalogue.Catalogue.take` reads as ``Σ w_r c_r``.
        """
        self.check_differentiable()
        raw, X = self.symbolic_outputs_named(X)
        objective_terms, constraint_terms = self.checked_terms(raw, X, CASADI)
        self._check_active_objectives(objective_terms)
        return self.stack_terms(objective_terms, constraint_terms)

    def symbolic_outputs(self, x):
        """The point function mapped over :meth:`symbolic_points` in the NLP's graph: (outputs by name, X by name)."""
        return self.symbolic_outputs_named({name: x[j] for j, name in enumerate(self.variable_names)})

    def symbolic_outputs_named(self, X):
        """:meth:`symbolic_outputs` of the variables by name."""
        import casadi as ca

        from optim.batch import default_threads

        design = self.checked_design_inputs(X, CASADI)
        points = self.symbolic_points()
        m = len(points)
        mapped = self.point_function.map(m, "thread", default_threads())
        outputs = mapped(ca.repmat(design, 1, m), ca.DM(points.T), *self.checked_shared_inputs())
        if not isinstance(outputs, (list, tuple)):
            outputs = [outputs]
        return PointOutputs(self, zip(self.point_function.name_out(), outputs, strict=True)), DesignVariables(
            self, "terms", X)

