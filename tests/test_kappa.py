"""The QTT 2-norm condition number κ₂ computed inside the compiled model, against ``numpy.linalg.svd``.

The model computes κ₂ = √(λ_max(J_hᵀJ_h)·λ_max(J_h⁻ᵀJ_h⁻¹)) by two bisections on Householder
tridiagonal forms in its CasADi graph (``optim.problems.platform.spectral_condition``);
``condition_numbers`` (the batched SVD) is the reference. Measured by these tests (numpy 2.4.6,
CasADi 3.8.2): 15,075 design-poses with κ ≤ 1e5 agree to 1e-10 relative — the worst difference
is 1.3e-12 over 9,900 random design-poses (at κ ≈ 7.5e3), 1.3e-15 over the 891 of a short run's
front (κ ≤ 2.5) and 1.8e-11 over near-singular designs (at κ ≈ 9.2e4; κ > 1e3 and > 1e4 among
them). Above κ = 1e5 (to 8e10) they differ by at most 0.95·κ·ε, the order of the SVD's own error
(σ_min to about ε·σ_max). So the method is weakest near singularity, where both it and the SVD
lose accuracy in proportion to κ; against a 40-digit SVD (mpmath) it is the more accurate of the
two there (BENCHMARKS.md).
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import optim
from optim.problems.eigenvalues import BISECTION_STEPS, largest_eigenvalue
from optim.problems.platform import (
    SINGULAR_CONDITION,
    SINGULAR_RATIO,
    checked_condition_numbers,
    condition_numbers,
    frobenius_condition,
    spectral_condition,
)
from optim.problems.qtt import TABLE_3_DESIGN, QTTDimensionalProblem

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "qtt.yaml"
#: relative agreement with the SVD required where κ ≤ WELL_DEFINED
RTOL = 1e-10
#: above this κ the SVD's own error (about κ·ε) approaches RTOL; there both must agree to a few κ·ε
WELL_DEFINED = 1e5
EPS = np.finfo(float).eps
#: the bisection's own bound on λ_max (relative; κ₂ = √(λ₁λ₂) inherits it), and room for rounding
BISECTION_BOUND = 2.0 ** (1 - BISECTION_STEPS) + 1e-14
#: the angles that make legs 1 and 4 (and 2 and 3) coincide at 90°: a singular geometry
SINGULAR_ANGLES = ("alpha_1_deg", "alpha_2_deg", "alpha_4_deg", "alpha_5_deg")


@pytest.fixture(scope="module")
def short_run():
    """A short NSGA-II run of configs/qtt.yaml, in memory: its problem (the config's bounds) and front."""
    return optim.run(str(CONFIG), {"algorithm.pop_size": 40, "algorithm.termination.n_gen": 30})


def toward_singular(problem, X: np.ndarray, exponent: float) -> np.ndarray:
    """``X`` with the angles of SINGULAR_ANGLES taken towards 90° by the factor 10^−exponent; κ grows as 10^exponent."""
    Y = X.copy()
    for name in SINGULAR_ANGLES:
        j = problem.variable_names.index(name)
        Y[:, j] = 90.0 - (90.0 - X[:, j]) * 10.0 ** (-exponent)
    return Y


def model_and_reference(problem, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """κ₂ per design-pose: the compiled model's (with the singular rule) and the SVD's of the same J_h."""
    raw = problem.evaluate_points(problem.named(X))
    return checked_condition_numbers(raw["kappa_2"], raw["kappa_F"]), condition_numbers(raw["J_h"])


def test_kappa_agrees_with_the_svd_over_random_front_and_near_singular_designs(short_run):
    """≥ 10,000 design-poses: random designs in the config's bounds, a short run's front, near-singular designs."""
    problem = short_run.problem
    rng = np.random.default_rng(18)
    random = problem.xl + rng.random((300, problem.n_var)) * (problem.xu - problem.xl)
    front = short_run.pareto[problem.variable_names].to_numpy()
    assert len(front) >= 10
    sets = {"random": random, "front": front}
    sets.update({f"near-singular 10^{e}": toward_singular(problem, front, e) for e in (1.0, 1.5, 2.0, 2.5, 3.0)})
    compared, worst = 0, {}
    kappas = []
    for name, X in sets.items():
        model, svd = model_and_reference(problem, X)
        assert np.all(np.isfinite(svd)), name  # none of these is singular
        np.testing.assert_array_equal(np.isfinite(model), np.isfinite(svd))
        rel = np.abs(model - svd) / svd
        close = svd <= WELL_DEFINED
        assert np.all(rel[close] <= RTOL), (name, rel[close].max(), svd[close][np.argmax(rel[close])])
        assert np.all(rel[~close] <= 4 * EPS * svd[~close]), name
        compared += int(close.sum())
        worst[name] = rel.max()
        kappas.append(svd[close])
    kappas = np.concatenate(kappas)
    assert compared >= 10_000
    assert np.sum(kappas > 1e3) >= 100 and np.sum(kappas > 1e4) >= 10  # near-singular designs are in the 1e-10 set
    assert worst["front"] <= 1e-13


def test_kappa_far_beyond_the_conditioning_limit_is_as_accurate_as_the_svd(short_run):
    """κ up to about 1e10: the two differ by no more than a few κ·ε, the SVD's own accuracy."""
    problem = short_run.problem
    front = short_run.pareto[problem.variable_names].to_numpy()
    X = np.vstack([toward_singular(problem, front, e) for e in (4.0, 5.0, 6.0, 7.0)])
    model, svd = model_and_reference(problem, X)
    assert svd.max() > 1e9
    np.testing.assert_array_equal(np.isfinite(model), np.isfinite(svd))
    ok = np.isfinite(svd)
    assert np.all(np.abs(model[ok] - svd[ok]) <= 4 * EPS * svd[ok] ** 2)


def test_the_objective_is_the_worst_kappa_of_the_svd_over_the_workspace():
    """``max_condition_number`` of Problem.evaluate equals the SVD's worst κ over the poses (1e-10)."""
    problem = QTTDimensionalProblem()
    rng = np.random.default_rng(5)
    X = problem.xl + rng.random((200, problem.n_var)) * (problem.xu - problem.xl)
    F = problem.evaluate(X).F[:, problem.objective_names.index("max_condition_number")]
    svd = condition_numbers(problem.evaluate_points(problem.named(X))["J_h"]).max(axis=1)
    defined = np.isfinite(svd)
    np.testing.assert_array_equal(np.isfinite(F), defined)
    np.testing.assert_allclose(F[defined], svd[defined], rtol=RTOL)


def test_singular_designs_give_singular_condition_exactly_as_the_svd():
    """All angles 90°: legs coincide, J_h is singular at every pose → SINGULAR_CONDITION, an undefined design."""
    problem = QTTDimensionalProblem()
    design = dict(TABLE_3_DESIGN, **{f"alpha_{i}_deg": 90.0 for i in range(1, 7)})
    X = np.array([[design[n] for n in problem.variable_names]])
    model, svd = model_and_reference(problem, X)
    assert np.all(svd == SINGULAR_CONDITION)
    np.testing.assert_array_equal(model, svd)
    objectives, constraints, feasible = problem.evaluate_design(design)
    assert not feasible and np.isnan(objectives["max_condition_number"])  # undefined: never in a CSV
    assert np.isfinite(constraints["conditioning"]) and constraints["conditioning"] > 0


def test_singular_and_non_finite_matrices_follow_the_rule_of_condition_numbers():
    """Singular, non-finite, zero and nearly singular matrices: the in-model κ₂ gives what the SVD gives."""
    J = ca.SX.sym("J", 6, 6)
    J_inv = ca.solve(J, ca.SX.eye(6))
    kappa = ca.Function("kappa", [J], [spectral_condition(J, J_inv), frobenius_condition(J, J_inv)])
    rng = np.random.default_rng(2)
    regular = rng.standard_normal((6, 6))
    repeated = regular.copy()
    repeated[3] = repeated[1]
    nan, inf = regular.copy(), regular.copy()
    nan[2, 4], inf[0, 0] = np.nan, np.inf
    graded = regular @ np.diag([1, 1, 1, 1, 1, 1e-13])  # κ ≈ 1e13: beyond 1/SINGULAR_RATIO
    matrices = np.stack([regular, repeated, nan, inf, np.zeros((6, 6)), graded])
    values = np.array([[float(v) for v in kappa(m)] for m in matrices])
    result = checked_condition_numbers(values[:, 0], values[:, 1])
    reference = condition_numbers(matrices)
    assert np.all(reference[1:] == SINGULAR_CONDITION)
    np.testing.assert_array_equal(result[1:], reference[1:])
    np.testing.assert_allclose(result[0], reference[0], rtol=1e-13)
    assert 1.0 / SINGULAR_RATIO == 1e12


def test_largest_eigenvalue_of_matrices_with_clustered_singular_values():
    """λ_max within the bisection's bound (2^-36) for JᵀJ, J⁻ᵀJ⁻¹ and J⁻¹J⁻ᵀ of 6×6 matrices J whose singular
    values cluster (two or three of the smallest, or all six, within 1e-16…1 of each other), where Jacobi
    sweeps converge slowest; eigvalsh is the reference."""
    n = 20_000
    rng = np.random.default_rng(11)
    U, V = (np.linalg.qr(rng.standard_normal((n, 6, 6)))[0] for _ in range(2))
    sigma = np.sort(rng.random((n, 6)), axis=1)[:, ::-1]
    kind = np.arange(n) % 3
    close = 1 + 10.0 ** rng.uniform(-16, 0, (n, 6))
    sigma[kind < 2, 5] = 10.0 ** rng.uniform(-8, -1, (kind < 2).sum())
    sigma[kind == 0, 4] = sigma[kind == 0, 5] * close[kind == 0, 4]  # two smallest close
    sigma[kind == 1, 3:5] = sigma[kind == 1, 5:] * close[kind == 1, 3:5]  # three smallest close
    sigma[kind == 2] = close[kind == 2]  # all six close
    J = U @ (sigma[:, :, None] * V)
    B = np.linalg.inv(J)
    M = np.concatenate([J.transpose(0, 2, 1) @ J, B.transpose(0, 2, 1) @ B, B @ B.transpose(0, 2, 1)])
    A = ca.SX.sym("A", 6, 6)
    mapped = ca.Function("lmax", [A], [largest_eigenvalue(A)]).map(len(M))
    values = np.array(mapped(ca.DM(np.hstack(list(M))))).ravel()
    reference = np.linalg.eigvalsh(M)[:, -1]
    assert np.max(np.abs(values - reference) / reference) < BISECTION_BOUND


def test_largest_eigenvalue_of_a_zero_matrix_is_zero_and_a_nan_is_carried():
    """Edge cases of the bisection: the zero matrix (its bracket is empty), and a NaN in one off-diagonal entry,
    which comparisons and fmax alone would drop."""
    A = ca.SX.sym("A", 6, 6)
    f = ca.Function("lmax", [A], [largest_eigenvalue(A)])
    assert float(f(np.zeros((6, 6)))) == 0.0
    M = np.eye(6)
    M[1, 4] = M[4, 1] = np.nan
    assert np.isnan(float(f(M)))
    D = np.diag([3.0, 1.0, 7.0, 2.0, 0.5, 4.0])  # already diagonal: every Householder step reflects a zero column
    assert float(f(D)) == 7.0


def test_largest_eigenvector_is_numpys_including_clustered_and_structured_matrices():
    """Inverse iteration from the bisection's λ_max: the eigenvector of numpy's eigh to rounding, for random Gram
    matrices, for a λ_max one part in 10⁶ from the next, and for diagonal and permuted-diagonal matrices (a start
    vector orthogonal to the eigenvector for one of them is saved by the other)."""
    from optim.problems.eigenvalues import largest_eigenvector

    A = ca.SX.sym("A", 6, 6)
    symmetric = (A + A.T) / 2
    function = ca.Function("top", [A], [largest_eigenvector(symmetric, largest_eigenvalue(symmetric))])
    rng = np.random.default_rng(11)
    gram = [J.T @ J for J in rng.normal(size=(300, 6, 6))]
    Q, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    clustered = Q @ np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 5.0 * (1 + 1e-6)]) @ Q.T
    diagonal = np.diag([1.0, 3.0, 2.0, 9.0, 4.0, 5.0])
    permuted = np.eye(6)[[3, 0, 5, 1, 4, 2]] @ diagonal @ np.eye(6)[[3, 0, 5, 1, 4, 2]].T
    for matrix in [*gram, clustered, diagonal, permuted]:
        found = np.array(function(matrix), dtype=float).ravel()
        expected = np.linalg.eigh(matrix)[1][:, -1]
        assert abs(np.linalg.norm(found) - 1) < 1e-14
        assert 1 - abs(found @ expected) < 1e-12


def test_the_gradient_of_kappa_is_the_svd_formula_and_central_differences():
    """∂κ₂/∂J in the CasADi graph against κ₂ (u₁v₁ᵀ/σ₁ − u₆v₆ᵀ/σ₆) from numpy's SVD, and its directional derivative
    against central differences of the SVD's κ₂ (step 1e-6, where κ ≤ 1e3: error O(h²) relative).

    They agree to κ²ε relative (measured: 2e-11 at κ = 758, 2.4e-9 at κ = 1.2e4; 3.5e-15 over Table 3's poses,
    κ 2.6–3.3): the vectors come from JᵀJ and J⁻ᵀJ⁻¹, whose eigenvectors carry the error of a Gram matrix's, about
    κ times the SVD's own κε; far below what a spread needs."""
    from optim.problems.platform import spectral_condition_gradient

    J = ca.SX.sym("J", 6, 6)
    function = ca.Function("gradient", [J], [spectral_condition_gradient(J)])
    rng = np.random.default_rng(12)
    problem = QTTDimensionalProblem()
    X = {name: np.array([value]) for name, value in TABLE_3_DESIGN.items()}
    jacobians = [*rng.normal(size=(50, 6, 6)), *problem.evaluate_points(X)["J_h"][0]]
    for matrix in jacobians:
        gradient = np.array(function(matrix), dtype=float)
        U, sigma, Vt = np.linalg.svd(matrix)
        kappa = sigma[0] / sigma[-1]
        expected = kappa * (np.outer(U[:, 0], Vt[0]) / sigma[0] - np.outer(U[:, -1], Vt[-1]) / sigma[-1])
        assert np.max(np.abs(gradient - expected)) <= max(1e-12, kappa**2 * EPS) * np.max(np.abs(expected))
        if kappa > 1e3:
            continue
        direction = rng.normal(size=(6, 6))
        h = 1e-6
        finite = (condition_numbers((matrix + h * direction)[None])[0]
                  - condition_numbers((matrix - h * direction)[None])[0]) / (2 * h)
        assert abs(np.sum(gradient * direction) - finite) <= 1e-6 * max(1.0, abs(finite))
