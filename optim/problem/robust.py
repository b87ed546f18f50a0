"""Robust design: each term of a model-once problem replaced by its counterpart under the inputs' tolerances.

A robust run optimises the designs that still meet their limits when built with the shop's tolerances and
loaded with an uncertain payload. Each objective term and each constraint term ``t`` (a leg's force at one
pose, a cable's tension at one trajectory point) becomes, *before* the worst over operating points and terms
is taken,

- ``mean_plus_k_sigma``: ``t + k·σ_t`` with ``σ_t² = Σ_j (∂t/∂u_j · s_j)²``, ``s_j`` the standard deviation
  of the uncertain input ``u_j``: the first-order second-moment measure (Beyer & Sendhoff 2007, *Comput.
  Methods Appl. Mech. Engrg.* 196:3190, §5.2; Du & Chen 2000, *J. Mech. Des.* 122:385);
- ``worst_case_linear``: ``t + Σ_j |∂t/∂u_j| · a_j``, ``a_j`` the half-width (3σ of a normal input): the
  linearised box bound, as the GBT memo propagates actuator errors;

(``t − …`` for a maximised objective), so that the value is the worst leg at the worst pose *with its own
uncertainty*, not the uncertainty of a maximum. The derivatives are CasADi's exact ones of the problem's own
graph (:class:`optim.problem.uncertain.UncertainModel`: the point function as a function of the design and the
declared parameters), never a second model (docs/explanation/model_once.md):

- numerically (NSGA-II), the spreads of every term at one operating point are one CasADi function of
  ``(z, point)`` with the Jacobian inside, compiled and mapped over design × operating point pairs like the
  model itself (:class:`optim.batch.BatchFunction`): one call per population; the nominal terms are the
  problem's own numeric ones, so with zero tolerances a robust run is the nominal run bit for bit;
- symbolically (NLP, the hybrid's polish), the same spread function mapped over the NLP's operating points and
  added to the problem's symbolic terms; IPOPT differentiates it again (second derivatives through the first).

A numeric-only objective (QTT's 2-norm condition number) takes the spread of the model output it is
(:meth:`~optim.problem.ModelProblem.numeric_objective_outputs`) by the chain rule: its gradient with respect to the
outputs it is a function of (:meth:`~optim.problem.ModelProblem.numeric_objective_output_gradients`, QTT's singular
vector formula, in numpy from the nominal outputs) is an input of the compiled spread function, which differentiates
⟨gradient, outputs⟩ with the other terms.
Terms must be computed operating point by
operating point (QTT's, the cables', GBT's; not a mean over poses or panels, as the section stiffness and
the reflector's RMS are); :class:`RobustModel` checks it at set-up, a one-line error otherwise.

The linearisation is checked, not trusted: :meth:`RobustModel.verify` samples every front design's tolerances
(scrambled Sobol points, seeded) through the same compiled model, and reports the share of samples meeting
every constraint and each objective's sampled 99.865 % quantile beside its robust value.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from optim.ops import CASADI
from optim.problem.named import DesignVariables, PointOutputs
from optim.problem.uncertain import UncertainModel
from optim.sampling import InputTolerance, sobol_points

if TYPE_CHECKING:  # types only
    from optim.problem.model import ModelProblem

#: the smoothing ε of σ = q/√(q + ε²), q = Σ (∂t/∂u·s)²: exactly 0 where no input moves a term, smooth there
SMOOTHING = 1e-12
#: the quantile of the verification beside each robust objective (the +3σ of a normal)
VERIFY_QUANTILE = 0.99865
#: a sampled quantile this far beyond the robust value (relative) flags the design's linearisation as poor
POOR_LINEARISATION = 0.10
#: front designs whose samples are evaluated together: their outputs (samples × operating points × outputs each)
#: are held at once before the objectives are aggregated
VERIFY_CHUNK_DESIGNS = 8


@dataclass(frozen=True)
class RobustSpec:
    """What a ``robust:`` section asks for, resolved against the problem's uncertain inputs.

    Attributes
    ----------
    inputs : tuple of InputTolerance
        The toleranced inputs (design variables and declared parameters, absolute widths).
    measure : {"mean_plus_k_sigma", "worst_case_linear"}
    k : float
        The multiple of σ (``mean_plus_k_sigma``); ignored by ``worst_case_linear``.
    samples : int
        Monte Carlo samples per front design in the verification.
    seed : int
        The verification's scrambling seed.
    source : str
        Where the tolerances came from (a file, or ``inline``), for run.json.
    description : str
    """

    inputs: tuple[InputTolerance, ...]
    measure: str = "mean_plus_k_sigma"
    k: float = 3.0
    samples: int = 2000
    seed: int = 1
    source: str = "inline"
    description: str = ""

    def scales(self) -> NDArray[np.float64]:
        """Each input's weight on its derivative: σ (``mean_plus_k_sigma``) or the half-width (the box bound)."""
        return np.array([t.std if self.measure == "mean_plus_k_sigma" else t.extent for t in self.inputs])

    @property
    def multiple(self) -> float:
        """What the spread is multiplied by: k, or 1 for the box bound."""
        return self.k if self.measure == "mean_plus_k_sigma" else 1.0

    def document(self) -> dict[str, Any]:
        """run.json's ``robust`` entry."""
        return {"measure": self.measure, "k": self.k if self.measure == "mean_plus_k_sigma" else None,
                "tolerances": self.source, "description": self.description,
                "inputs": {t.name: {key: value for key, value in t.document().items() if key != "nominal"}
                           for t in self.inputs},
                "verification": {"samples": self.samples, "seed": self.seed, "quantile": VERIFY_QUANTILE,
                                 "sampling": "scrambled Sobol points through each input's distribution, the same "
                                             "points for every design; the compiled model's batch path"}}


@dataclass(frozen=True)
class _Term:
    """One term of the problem's terms() at one operating point: where its spread is, and its shape there."""

    kind: str  #: "objective", "constraint" or "output" (a numeric-only objective's model output)
    name: str  #: the objective's or constraint's name (for "output", the objective's)
    index: int  #: its position in the name's term list (0 for an output)
    shape: tuple[int, int]  #: its CasADi shape at one operating point


class _SpreadFunctions(NamedTuple):
    """:attr:`RobustModel._functions`: what the numeric and the symbolic paths call."""

    spread: Any  #: (z, point, scales) → every term's spread, then the point function's outputs (casadi.Function)
    nominal: Any  #: (z, point) → every term's nominal value at one point
    terms: list  #: the _Term of each entry, in order
    spread_only: Any  #: (z, point, scales) → the spreads alone, for the NLP's graph


def _weighted(column, z, positions: Sequence[int], scales, reverse: bool = False):
    """The exact derivatives of a CasADi column along each uncertain input, weighted: ``J·diag(s)`` (numel, d).

    Forward mode by default: one direction per uncertain input (its weight ``scales[j]`` at its position in ``z``),
    without the Jacobian's columns of the inputs held at their nominal values. With ``reverse``, one adjoint sweep
    per entry of the column instead: a scalar's gradient costs a small multiple of the scalar whatever the number of
    inputs (the cheap gradient principle; Griewank & Walther 2008, *Evaluating Derivatives*, §4.6), where forward
    mode repeats the scalar's derivative graph once per input — for QTT's conditioning constraint, ‖J_h⁻¹‖_F through
    the inverse's elimination, 3.4 k instructions against 18 k for 15 inputs. ``scales`` is a symbol, so that other
    widths of the same inputs reuse the compiled function.
    """
    import casadi as ca

    symbol = type(z)  # SX or MX, as the model is
    if reverse:
        gradients = ca.jtimes(column, z, symbol.eye(column.numel()), True)  # (len(z), numel): one sweep per entry
        rows = ca.vertcat(*(gradients[position, :] for position in positions))  # (d, numel)
        return ca.transpose(rows) * ca.repmat(ca.transpose(scales), column.numel(), 1)
    directions = symbol(z.numel(), len(positions))
    for j, position in enumerate(positions):
        directions[position, j] = scales[j]
    return ca.jtimes(column, z, directions)


def combined_spread(weighted, measure: str):
    """σ (or the box bound) of each row of weighted derivatives (numel, d), a CasADi matrix.

    ``q/√(q + ε²) = σ (1 − ε²/2σ² …)``, ``q = Σ (∂t/∂u·s)²``: σ to rounding where σ ≫ ε, exactly 0 where every weight
    is 0 (zero tolerances give the nominal run), and differentiable there, unlike √q.
    """
    import casadi as ca

    if measure == "worst_case_linear":
        return ca.sum2(ca.fabs(weighted))
    variance = ca.sum2(weighted**2)
    return variance / ca.sqrt(variance + SMOOTHING**2)


class RobustModel:
    """The spreads of a :class:`~optim.problem.ModelProblem`'s terms under a :class:`RobustSpec`, numeric and exact.

    Parameters
    ----------
    problem : ModelProblem
        The nominal problem (differentiable: ``check_differentiable`` passes).
    spec : RobustSpec

    Raises
    ------
    optim.errors.ProblemDefinitionError
        Terms that combine operating points (their values at one point differ from the numeric path's), or a
        numeric-only objective without :meth:`~optim.problem.ModelProblem.numeric_objective_outputs`.
    """

    def __init__(self, problem: ModelProblem, spec: RobustSpec) -> None:
        self.problem = problem
        self.spec = spec
        self.model = UncertainModel(problem)
        self.positions = [self.model.names.index(t.name) for t in spec.inputs]
        self.points = self.model.points
        self.parameter_nominals = np.array([p.nominal for p in self.model.parameters])
        self.signs = {o.name: (-1.0 if o.sense == "max" else 1.0) for o in problem.objectives}
        numeric = problem.numeric_objective_outputs()
        self.outputs = {o.name: numeric[o.name] for o in problem.objectives if o.name in numeric}

    # -- the spread function of one operating point ------------------------------------------

    def _point_terms(self, z, outputs):
        """The problem's active terms at one operating point, as CasADi matrices of ``z`` and the point function's
        ``outputs`` there (in the order of its output names)."""
        problem = self.problem
        raw = PointOutputs(problem, zip(self.model.function.name_out(), outputs, strict=True))
        X = DesignVariables(problem, "terms", {name: z[j] for j, name in enumerate(problem.variable_names)})
        objective_terms, constraint_terms = problem.checked_terms(raw, X, CASADI)
        found: list[tuple[_Term, Any]] = []
        for objective in problem.objectives:
            if objective.name in self.outputs:  # its terms are an output; its derivative, of the outputs it needs
                output, needed = self.outputs[objective.name]
                found.append((_Term("output", objective.name, 0, raw[output].shape), raw[output],
                              [raw[name] for name in needed]))
                continue
            if objective.name not in objective_terms:
                raise problem.contract_error(
                    "numeric_objective_outputs", f"objective '{objective.name}' is numeric only; a robust run "
                    "needs its spread: name the model output it is in numeric_objective_outputs(), or choose an "
                    "objective of terms()")
            found += [(_Term("objective", objective.name, j, term.shape), term, None)
                      for j, term in enumerate(objective_terms[objective.name])]
        for constraint in problem.constraints:
            found += [(_Term("constraint", constraint.name, j, term.shape), term, None)
                      for j, term in enumerate(constraint_terms[constraint.name])]
        return found

    @cached_property
    def _functions(self):
        """The spread function, the nominal terms at one point, the term list and the spreads alone for the NLP.

        The spread function of ``(z, point, scales)`` returns every term's spread at that pair and, after them, the
        point function's own outputs there: a robust evaluation is one compiled call, and the nominal outputs are the
        model's own operations (bit for bit the problem's, tests/test_robust.py). A numeric-only objective's spread
        is that of ⟨g, outputs⟩, ``g`` its gradient with respect to the outputs it is a function of
        (:meth:`~optim.problem.ModelProblem.numeric_objective_output_gradients`, evaluated, not differentiated), the
        outputs' derivatives taken in the forward sweeps with the other terms'.
        """
        import casadi as ca

        symbol = ca.SX if self.model.function.is_a("SXFunction") else ca.MX  # an SX model stays SX: faster to run
        z = symbol.sym("z", len(self.model.names))
        point = symbol.sym("point", self.points.shape[1])
        scales = symbol.sym("scales", len(self.positions))
        outputs = self.model.function(z, point)
        outputs = list(outputs) if isinstance(outputs, (list, tuple)) else [outputs]
        found = self._point_terms(z, outputs)
        terms = [term for term, _, _ in found]
        columns = [ca.vec(symbol(value) if not isinstance(value, symbol) else value) for _, value, _ in found]
        gradients = []
        for term, (_, _, needed) in zip(terms, found, strict=True):
            if needed is None:
                gradients.append(None)
                continue
            named = dict(zip(self.outputs[term.name][1], needed, strict=True))
            found_gradients = self.problem.numeric_objective_output_gradients(term.name, named)
            if found_gradients is None:
                raise self.problem.contract_error(
                    "numeric_objective_output_gradients", f"objective '{term.name}' is in numeric_objective_outputs() "
                    "but has no gradient; expected each output's gradient, a CasADi matrix of its shape")
            gradients.append(ca.vertcat(*(ca.vec(found_gradients[name]) for name in named)))
        # what is differentiated: each term, or for a numeric-only objective the outputs it is a function of
        differentiated = [column if gradient is None else ca.vertcat(*(ca.vec(v) for v in needed))
                          for column, gradient, (_, _, needed) in zip(columns, gradients, found, strict=True)]
        spreads = self._spread_expressions(z, scales, differentiated, gradients)
        names = [f"{t.kind}_{t.name}_{t.index}" for t in terms]
        model_names = list(self.model.function.name_out())
        options = {"cse": True} if symbol is ca.SX else {}  # merges what the terms and the spreads both compute
        spread = ca.Function("robust_spreads", [z, point, scales], [*spreads, *outputs], ["z", "point", "scales"],
                             [*names, *(f"model_{name}" for name in model_names)], options)
        # the NLP's: the spreads alone (its graph has the model's outputs); the reverse sweeps pay there too (the
        # qtt_robust NLP with κ_F: 55 s, 83 s with forward sweeps only, 127 s before the SX with CSE; one front)
        spread_only = ca.Function("robust_spread_terms", [z, point, scales], spreads, ["z", "point", "scales"], names,
                                  options)
        nominal = ca.Function("robust_terms", [z, point], columns, ["z", "point"], names)
        if symbol is ca.MX:  # pragma: no cover - a model with MX-only operations stays MX
            try:
                spread, spread_only, nominal = spread.expand(), spread_only.expand(), nominal.expand()
            except RuntimeError:
                pass
        return _SpreadFunctions(spread, nominal, terms, spread_only)

    def _spread_expressions(self, z, scales, differentiated, gradients) -> list:
        """Each term's spread from its weighted derivatives: the terms with several entries (and the numeric-only
        objectives' outputs) by forward sweeps, together, so that the sweeps share the model's graph; each scalar term
        by one reverse sweep, which costs less than a forward sweep per input."""
        import casadi as ca

        modes = ["reverse" if value.numel() == 1 else "forward" for value in differentiated]
        weighted = {}
        for mode in ("forward", "reverse"):
            group = [value for value, m in zip(differentiated, modes, strict=True) if m == mode]
            if group:
                together = _weighted(ca.vertcat(*group), z, self.positions, scales, reverse=mode == "reverse")
                weighted[mode] = iter(ca.vertsplit(together, [0, *np.cumsum([v.numel() for v in group]).tolist()]))
        spreads = []
        for mode, gradient in zip(modes, gradients, strict=True):
            rows = next(weighted[mode])
            spreads.append(combined_spread(rows if gradient is None else ca.mtimes(gradient.T, rows),
                                           self.spec.measure))
        return spreads

    @property
    def terms(self) -> list[_Term]:
        return self._functions.terms

    @cached_property
    def batch(self):
        """The spread function compiled and mapped over (z, point) pairs (:class:`optim.batch.BatchFunction`)."""
        from optim.batch import BatchFunction

        return BatchFunction(self._functions.spread)

    def z_of(self, X) -> NDArray[np.float64]:
        """``z`` rows (n, len(names)) of designs by variable name at the nominal parameters."""
        columns = [np.asarray(X[name], dtype=float).reshape(-1) for name in self.problem.variable_names]
        n = len(columns[0]) if columns else 1
        return np.column_stack([*columns, np.repeat(self.parameter_nominals[None, :], n, axis=0)]) if \
            len(self.parameter_nominals) else np.column_stack(columns)

    # -- numeric ---------------------------------------------------------------------------

    def spreads(self, X, n: int) -> tuple[list[NDArray[np.float64]], dict[str, NDArray[np.float64]]]:
        """Every term's spread at every design × operating point, and the point function's outputs, in one call.

        Returns
        -------
        spreads : list of numpy.ndarray
            Arrays (n, M, numel) in :attr:`terms` order.
        raw : dict of str to numpy.ndarray
            The nominal outputs by name, as :meth:`~optim.problem.ModelProblem.evaluate_points` gives them.
        """
        from optim.batch import expand_pairs

        values = self.batch(*expand_pairs(self.z_of(X), self.points), self.spec.scales())
        spreads, outputs = values[:len(self.terms)], values[len(self.terms):]
        return ([np.asarray(v, dtype=float).reshape(n, len(self.points), -1) for v in spreads],
                self.problem.outputs_by_name(outputs, n))

    def aligned(self, term: _Term, spread: NDArray[np.float64], numeric: NDArray[np.float64]) -> NDArray[np.float64]:
        """A term's spreads (n, M, numel) in the layout of its numeric term array (n, …)."""
        n, m, numel = spread.shape
        shape = np.shape(numeric)
        rows, cols = term.shape
        if cols > 1:  # CasADi's column-major entries of a matrix term to numpy's row-major ones
            spread = spread.reshape(n, m, cols, rows).transpose(0, 1, 3, 2).reshape(n, m, numel)
        if len(shape) >= 2 and shape[1] == m and int(np.prod(shape[2:])) == numel:
            return spread.reshape(n, *shape[1:])
        if int(np.prod(shape[1:])) == numel:  # a term of the design alone (r_B1 ≤ r_B2): the same at every point
            return spread[:, 0, :].reshape(n, *shape[1:])
        raise self.problem.contract_error(
            "terms", f"{term.kind} '{term.name}' term {term.index + 1} has shape {shape[1:]} per design numerically "
            f"but {term.shape} at one operating point; a robust run needs terms computed point by point")

    def robust_values(self, X, n: int):
        """Every active objective and constraint of ``n`` designs, robust, and the nominal objectives.

        Returns
        -------
        objectives, constraints, nominal : dict of str to numpy.ndarray
            The robust values (each term shifted by its spread before the worst is taken), the robust constraints,
            and the nominal objectives (the problem's own values).
        """
        problem = self.problem
        spreads, raw = self.spreads(X, n)
        objective_terms, constraint_terms = problem.numeric_terms(raw, X, n)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            undefined = problem.undefined_designs(raw, objective_terms)
            nominal, _ = problem.aggregate_terms(objective_terms, constraint_terms, n, undefined,
                                                 problem.validity_constraints)
            shifted_objectives = {name: list(terms) for name, terms in objective_terms.items()}
            shifted_constraints = {name: list(terms) for name, terms in constraint_terms.items()}
            shifted_raw = None
            multiple = self.spec.multiple
            for term, spread in zip(self.terms, spreads, strict=True):
                if term.kind == "output":
                    output = self.outputs[term.name][0]
                    shifted_raw = PointOutputs(problem, raw) if shifted_raw is None else shifted_raw
                    shifted_raw[output] = raw[output] + self.signs[term.name] * multiple * self.aligned(
                        term, spread, raw[output])
                    continue
                target = shifted_objectives if term.kind == "objective" else shifted_constraints
                sign = self.signs[term.name] if term.kind == "objective" else 1.0
                value = np.asarray(target[term.name][term.index], dtype=float)
                value = np.broadcast_to(value, (n, *np.shape(value)[1:]))
                target[term.name][term.index] = value + sign * multiple * self.aligned(term, spread, value)
            if shifted_raw is not None:
                columns = {name: np.reshape(np.asarray(value, dtype=float), (n, 1)) for name, value in X.items()}
                shifted_objectives.update({name: terms for name, terms in problem.numeric_objective_terms(
                    shifted_raw, DesignVariables(problem, "numeric_objective_terms", columns)).items()
                    if name in self.outputs})
            objectives, constraints = problem.aggregate_terms(shifted_objectives, shifted_constraints, n, undefined,
                                                              problem.validity_constraints)
        return objectives, constraints, nominal

    def check_point_terms(self, design: dict[str, float] | None = None, rtol: float = 1e-9) -> float:
        """Check that the terms at one operating point are the numeric path's: the largest relative difference.

        Raises
        ------
        optim.errors.ProblemDefinitionError
            A term whose point-by-point values differ (a term that combines operating points).
        """
        import casadi as ca

        problem = self.problem
        if design is None:
            design = {v.name: 0.5 * (v.lower + v.upper) for v in problem.variables}
        X = {name: np.array([float(design[name])]) for name in problem.variable_names}
        raw = problem.evaluate_points(X)
        objective_terms, constraint_terms = problem.numeric_terms(raw, X, 1)
        m = len(self.points)
        mapped = self._functions.nominal.map(m)
        z = self.z_of(X)[0]
        values = mapped(ca.DM(np.repeat(z[:, None], m, axis=1)), ca.DM(self.points.T))
        values = list(values) if isinstance(values, (list, tuple)) else [values]
        worst = 0.0
        for term, value in zip(self.terms, values, strict=True):
            point_values = np.array(value, dtype=float).T[None, :, :]  # (1, M, numel)
            numeric = raw[self.outputs[term.name][0]] if term.kind == "output" else np.asarray(
                (objective_terms if term.kind == "objective" else constraint_terms)[term.name][term.index], dtype=float)
            numeric = np.broadcast_to(numeric, (1, *np.shape(numeric)[1:]))
            expected = self.aligned(term, point_values, numeric)
            finite = np.isfinite(expected) & np.isfinite(numeric)
            scale = np.maximum(np.abs(numeric[finite]), 1e-300)
            difference = float(np.max(np.abs(expected[finite] - numeric[finite]) / scale, initial=0.0))
            if difference > rtol:
                raise problem.contract_error(
                    "terms", f"{term.kind} '{term.name}' term {term.index + 1} computed at one operating point at a "
                    f"time differs from the numeric path's by {difference:.2g} (relative); a robust run needs terms "
                    "that do not combine operating points")
            worst = max(worst, difference)
        return worst

    # -- symbolic --------------------------------------------------------------------------

    def symbolic_terms(self, x, objective_terms, constraint_terms):
        """The problem's symbolic terms (over its NLP operating points) shifted by their spreads: term lists by name.

        ``objective_terms`` and ``constraint_terms`` are :meth:`~optim.problem.ModelProblem.terms`' symbolic ones of
        the design column ``x``; a numeric-only objective has none (the NLP refuses it before).
        """
        import casadi as ca

        points = self.problem.symbolic_points()
        m = len(points)
        z = ca.vertcat(x, ca.DM(self.parameter_nominals)) if len(self.parameter_nominals) else x
        spreads = self._functions.spread_only.map(m)(ca.repmat(z, 1, m), ca.DM(np.asarray(points, dtype=float).T),
                                            ca.repmat(ca.DM(self.spec.scales()), 1, m))
        spreads = list(spreads) if isinstance(spreads, (list, tuple)) else [spreads]
        shifted = {"objective": {k: list(v) for k, v in objective_terms.items()},
                   "constraint": {k: list(v) for k, v in constraint_terms.items()}}
        for term, spread in zip(self.terms, spreads, strict=True):
            if term.kind == "output":
                continue
            value = shifted[term.kind][term.name][term.index]
            numel = term.shape[0] * term.shape[1]
            column = ca.vec(spread) if value.numel() == numel * m else spread[:, 0]
            sign = self.signs[term.name] if term.kind == "objective" else 1.0
            shifted[term.kind][term.name][term.index] = ca.vec(value) + sign * self.spec.multiple * column
        return shifted["objective"], shifted["constraint"]

    # -- verification ----------------------------------------------------------------------

    def verify(self, X: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
        """Monte Carlo of each design's tolerances: its feasible share and each objective's sampled quantile.

        Parameters
        ----------
        X : numpy.ndarray, shape (n, n_var)

        Returns
        -------
        dict of str to numpy.ndarray, shape (n,)
            ``mc_feasible_share`` (the share of samples meeting every constraint, with every objective defined)
            and ``mc_q_high_<objective>`` (the sampled 99.865 % quantile; 0.135 % for a maximised objective).
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        n, samples = len(X), self.spec.samples
        u = sobol_points(samples, len(self.spec.inputs), self.spec.seed)
        deviations = np.column_stack([t.deviation(u[:, k]) for k, t in enumerate(self.spec.inputs)])
        z = self.z_of({name: X[:, j] for j, name in enumerate(self.problem.variable_names)})
        share = np.zeros(n)
        quantiles = {o.name: np.zeros(n) for o in self.problem.objectives}
        for start in range(0, n, VERIFY_CHUNK_DESIGNS):  # a few designs' samples per batch call
            block = z[start:start + VERIFY_CHUNK_DESIGNS]
            Z = np.repeat(block, samples, axis=0)
            Z[:, self.positions] += np.tile(deviations, (len(block), 1))
            objectives, constraints = self.model.evaluate(Z)
            ok = np.ones(len(Z), dtype=bool)
            for values in constraints.values():
                ok &= values <= 0.0
            for values in objectives.values():
                ok &= np.isfinite(values)
            share[start:start + len(block)] = ok.reshape(len(block), samples).mean(axis=1)
            for objective in self.problem.objectives:
                values = objectives[objective.name].reshape(len(block), samples)
                q = VERIFY_QUANTILE if objective.sense == "min" else 1.0 - VERIFY_QUANTILE
                with np.errstate(invalid="ignore"):
                    quantiles[objective.name][start:start + len(block)] = np.nanquantile(values, q, axis=1)
        return {"mc_feasible_share": share, **{f"mc_q_high_{name}": q for name, q in quantiles.items()}}


class RobustProblemMixin:
    """A problem's robust counterpart: its objectives and constraints from :class:`RobustModel`, in both paths.

    Made by :func:`robust_problem` (a copy of the nominal problem whose class gains this mixin), so that every
    other capability (worst cases, geometry, analysis, the report's figures) stays the problem's own. The
    objectives keep their names; :attr:`nominal_problem` is the problem as configured.
    """

    robust_model: RobustModel
    nominal_problem: Any

    def __reduce__(self):  # a worker rebuilds it from the nominal problem and the spec (the class is made here)
        return robust_problem, (self.nominal_problem, self.robust_model.spec)

    @property
    def robust_spec(self) -> RobustSpec | None:
        return self.robust_model.spec

    def _evaluate(self, X):
        n = len(next(iter(X.values()))) if X else 1
        objectives, constraints, _ = self.robust_model.robust_values(X, n)
        return objectives, constraints

    def symbolic_terms(self, x):
        self.check_differentiable()
        raw, X = self.symbolic_outputs(x)
        objective_terms, constraint_terms = self.checked_terms(raw, X, CASADI)
        self._check_active_objectives(objective_terms)
        return self.stack_terms(*self.robust_model.symbolic_terms(x, objective_terms, constraint_terms))

    def front_verification(self, X: NDArray[np.float64], partial: bool = False
                           ) -> tuple[dict[str, NDArray[np.float64]], dict[str, Any]]:
        """pareto.csv's columns beside each front design and run.json's ``robust`` entry.

        The columns: ``nominal_<objective>`` (the design's nominal values), ``mc_feasible_share``,
        ``mc_q_high_<objective>`` (:meth:`RobustModel.verify`) and ``mc_linearisation_poor`` (1 where a sampled
        quantile is more than :data:`POOR_LINEARISATION` beyond the robust value, relative). An interrupted run
        is not verified (its columns are the nominal values alone).
        """
        X = np.atleast_2d(np.asarray(X, dtype=float)).reshape(-1, self.n_var)
        document = self.robust_model.spec.document()
        nominal = self.nominal_problem.evaluate(X).F if len(X) else np.zeros((0, self.n_obj))
        columns = {f"nominal_{o.name}": nominal[:, k] for k, o in enumerate(self.objectives)}
        if partial or not len(X):
            document["verification"]["status"] = "skipped: the run was interrupted" if partial else "no designs"
            return columns, document
        found = self.robust_model.verify(X)
        robust = self.evaluate(X).F
        poor = np.zeros(len(X), dtype=bool)
        for k, objective in enumerate(self.objectives):
            sampled = found[f"mc_q_high_{objective.name}"]
            excess = (sampled - robust[:, k]) if objective.sense == "min" else (robust[:, k] - sampled)
            poor |= ~(excess <= POOR_LINEARISATION * np.abs(robust[:, k]))
        columns.update(found)
        columns["mc_linearisation_poor"] = poor.astype(int)
        share = found["mc_feasible_share"]
        document["verification"].update({
            "status": "done", "designs": int(len(X)), "min_feasible_share": float(share.min()),
            "median_feasible_share": float(np.median(share)),
            "designs_below_99_percent": int(np.sum(share < 0.99)),
            "designs_linearisation_poor": int(poor.sum())})
        return columns, document


_ROBUST_CLASSES: dict[type, type] = {}


def robust_problem(problem: ModelProblem, spec: RobustSpec):
    """``problem``'s robust counterpart under ``spec`` (:class:`RobustProblemMixin`); ``problem`` is left as it is.

    Examples
    --------
    >>> import optim
    >>> from optim.problem.robust import RobustSpec, robust_problem
    >>> from optim.problems.qtt import TABLE_3_DESIGN
    >>> from optim.sampling import InputTolerance
    >>> nominal = optim.load_problem("qtt")
    >>> spec = RobustSpec((InputTolerance("payload_mass_kg", "uniform", "kg", 4000.0, 200.0),), k=3.0)
    >>> robust = robust_problem(nominal, spec)
    >>> nominal_force = nominal.evaluate_design(TABLE_3_DESIGN)[0]["max_leg_force_kN"]
    >>> robust_force = robust.evaluate_design(TABLE_3_DESIGN)[0]["max_leg_force_kN"]
    >>> round(nominal_force, 3), round(robust_force / nominal_force, 4)  # + 3σ of ±5 % uniform: 1 + 3 × 0.05/√3
    (22.632, 1.0866)
    """
    base = type(problem)
    cls = _ROBUST_CLASSES.get(base)
    if cls is None:
        cls = type(base.__name__, (RobustProblemMixin, base), {"__module__": base.__module__,
                                                                "__qualname__": base.__qualname__})
        _ROBUST_CLASSES[base] = cls
    robust = copy.copy(problem)
    robust.__class__ = cls
    robust.nominal_problem = problem
    robust.robust_model = RobustModel(problem, spec)
    return robust
