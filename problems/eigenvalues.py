"""The largest eigenvalue of a small symmetric matrix as a branch-free CasADi graph, for compiled models.

:func:`largest_eigenvalue` gives QTT's 2-norm condition number inside the compiled model
(:func:`optim.problems.platform.spectral_condition`): Householder's tridiagonal form, bisection on
its Sturm sequence, one Newton step. Every operation is an SX instruction without a branch, so
the whole computation is compiled to C with the rest of the model and mapped over every design ×
pose in one call. Accuracy and cost against ``numpy.linalg.svd``: BENCHMARKS.md, tests/test_kappa.py.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

#: bisection steps of :func:`largest_eigenvalue`: each halves an interval that starts at most 2·λ_max wide
#: and holds λ_max, so the result is within 2^-36 ≈ 1.5e-11 of λ_max, relative, whatever the spacing of the
#: eigenvalues (BENCHMARKS.md, tests/test_kappa.py)
BISECTION_STEPS = 37


def tridiagonal_form(A: ca.SX) -> tuple[list[ca.SX], list[ca.SX]]:
    """Diagonal ``d`` (n) and off-diagonal ``e`` (n−1) of a tridiagonal T = QᵀAQ, Q orthogonal, of a symmetric A.

    Householder's reduction (Golub & Van Loan, *Matrix Computations*, 4th ed., Algorithm 8.3.1),
    written out entry by entry for the compiled model (no branch): step k reflects
    ``x = A[k+1:, k]`` onto ``α e₁`` with ``α = −sign(x₀)‖x‖`` (sign(0) = +1), ``v = x − α e₁``,
    ``vᵀv = 2‖x‖(‖x‖ + |x₀|)``, and updates the trailing block as ``B − v wᵀ − w vᵀ`` with
    ``p = β B v``, ``w = p − (β pᵀv / 2) v``, ``β = 2 / vᵀv``. A column that is already zero gives
    v = 0 and leaves the block as it is (the 1e-300 keeps β finite). Only the entries on and above
    the diagonal are read. Backward stable: T's eigenvalues are those of A + E, ‖E‖ ≈ ε‖A‖.
    """
    n = A.shape[0]
    a = [[A[min(i, j), max(i, j)] for j in range(n)] for i in range(n)]
    d, e = [], []
    for k in range(n - 2):
        x = [a[i][k] for i in range(k + 1, n)]
        norm = ca.sqrt(sum(xi * xi for xi in x))
        alpha = -ca.copysign(norm, x[0])
        v = [x[0] - alpha, *x[1:]]
        beta = 2.0 / (2.0 * norm * (norm + ca.fabs(x[0])) + 1e-300)
        m = len(v)
        block = [[a[k + 1 + i][k + 1 + j] for j in range(m)] for i in range(m)]
        p = [beta * sum(block[i][j] * v[j] for j in range(m)) for i in range(m)]
        half_beta_ptv = 0.5 * beta * sum(p[i] * v[i] for i in range(m))
        w = [p[i] - half_beta_ptv * v[i] for i in range(m)]
        for i in range(m):
            for j in range(i, m):
                a[k + 1 + i][k + 1 + j] = a[k + 1 + j][k + 1 + i] = block[i][j] - v[i] * w[j] - w[i] * v[j]
        d.append(a[k][k])
        e.append(alpha)
    d += [a[n - 2][n - 2], a[n - 1][n - 1]]
    e.append(a[n - 2][n - 1])
    return d, e


def largest_eigenvalue(A: ca.SX, steps: int = BISECTION_STEPS) -> ca.SX:
    """λ_max of a symmetric positive semi-definite matrix: Householder tridiagonalisation, then bisection.

    The method of Barth, Martin & Wilkinson (1967), *Numer. Math.* 9:386–393, for the largest
    eigenvalue only, without a branch (an SX graph compiled with the model):

    - ``T`` = :func:`tridiagonal_form` of A; λ_max(T) lies in ``[max dᵢ, max(dᵢ + |eᵢ₋₁| + |eᵢ|)]``
      (a diagonal entry of a symmetric matrix is at most λ_max; Gershgorin), an interval of width
      at most 2·max dᵢ when A is semi-definite (|eᵢ| ≤ √(dᵢ dᵢ₊₁)). T is scaled so that max dᵢ = 1.
    - Each step tests the midpoint μ: ``μI − T`` is positive definite, i.e. μ > λ_max, iff every
      leading principal minor ``f_k = (μ − d_k) f_{k−1} − e²_{k−1} f_{k−2}`` (f₀ = 1) is positive
      (the Sturm sequence; no division, and no overflow at the scale of 1). The half of the
      interval that holds λ_max is kept.
    - Last, one Newton step on f_n from the interval's upper end, which is ≥ λ_max. f_n is
      real-rooted, so the step does not pass λ_max; it is kept inside the interval.

    The result is within the final interval, 2^−(steps−1) of λ_max relative, whatever the spacing of
    the eigenvalues: unlike Jacobi or power iterations, bisection does not slow down when the
    largest eigenvalues cluster, as they do for a symmetric platform. Where λ_max stands apart, the
    Newton step takes the error from the interval's width to rounding (measured: 1e-15 on random
    6×6, tests/test_kappa.py). The Sturm count is exact for a matrix within a few ε‖T‖ of T
    (Wilkinson, *The Algebraic Eigenvalue Problem*, 1965, §5.39–5.41), and λ_max is perfectly
    conditioned, so rounding adds a few ε relative.
    """
    d, e = tridiagonal_form(A)
    n = len(d)
    lower = d[0]
    for di in d[1:]:
        lower = ca.fmax(lower, di)
    radius = [ca.fabs(ei) for ei in e]
    upper = d[0] + radius[0]
    for i in range(1, n):
        upper = ca.fmax(upper, d[i] + radius[i - 1] + (radius[i] if i < n - 1 else 0.0))
    scale = 1.0 / lower
    d_scaled = [di * scale for di in d]
    e2_scaled = [(ei * scale) ** 2 for ei in e]
    low, half = 1.0, (upper - lower) * scale
    for _ in range(steps):
        half = 0.5 * half
        mid = low + half
        minors, _ = leading_minors(mid, d_scaled, e2_scaled)
        above = minors[0] > 0
        for minor in minors[1:]:
            above = ca.logic_and(above, minor > 0)
        low = low + ca.if_else(above, 0.0, half)  # μ ≤ λ_max: λ_max is in the upper half
    # one Newton step on f_n from the interval's upper end, which is ≥ λ_max: it stays ≥ λ_max (f_n is
    # real-rooted) and takes the error from the interval's width to rounding where λ_max is not clustered
    top = low + half
    minors, slope = leading_minors(top, d_scaled, e2_scaled)
    newton = top - ca.if_else(slope > 0, minors[-1] / slope, 0.0)
    value = ca.fmin(ca.fmax(newton, low), top) * lower
    # a zero matrix (max dᵢ = 0) has λ_max = 0; a NaN anywhere in A reaches d or e, where fmax and the
    # comparisons would drop it: it makes the result NaN (a test CasADi cannot simplify away, unlike 0·x)
    finite = ca.fabs(sum(d) + sum(e)) < np.inf
    return ca.if_else(finite, ca.if_else(lower > 0, value, 0.0), np.nan)


def leading_minors(mu, d: list, e2: list) -> tuple[list, ca.SX]:
    """The leading principal minors f_1 … f_n of ``μI − T`` for the tridiagonal T (diagonal ``d``, squared
    off-diagonal ``e2``) by the three-term recurrence, and the derivative of f_n in μ (its recurrence
    differentiated). A symbolic graph keeps only what its outputs use: the bisection steps, which read
    the minors' signs, carry no derivative."""
    minors = [mu - d[0]]
    before, slope_before, slope = 1.0, 0.0, 1.0
    for k in range(1, len(d)):
        current = minors[-1]
        minors.append((mu - d[k]) * current - e2[k - 1] * before)
        slope_before, slope = slope, current + (mu - d[k]) * slope - e2[k - 1] * slope_before
        before = current
    return minors, slope


#: the shift of :func:`largest_eigenvector` above λ_max, relative: far above the bisection's error (1.5e-11), so that
#: ``μI − A`` stays positive definite, and small enough that one step multiplies the eigenvector's share against the
#: next eigenvalue's by (λ_max − λ₂)/(μ − λ_max) — 10⁵ for a gap of 1e-3 relative
EIGENVECTOR_SHIFT = 1e-8
#: inverse-iteration steps from each of two start vectors
EIGENVECTOR_STEPS = 3


def cholesky_solver(M):
    """``b ↦ M⁻¹b`` for a symmetric positive definite M, by its Cholesky factor written out entry by entry (no branch).

    M = LLᵀ (Golub & Van Loan, Algorithm 4.2.1), then the forward and back substitutions; only the lower triangle of
    M is read. The factor is formed once for every right-hand side the returned function is given.
    """
    n = M.shape[0]
    L = [[None] * n for _ in range(n)]
    for j in range(n):
        diagonal = M[j, j] - sum(L[j][k] * L[j][k] for k in range(j))
        L[j][j] = ca.sqrt(diagonal)
        for i in range(j + 1, n):
            L[i][j] = (M[i, j] - sum(L[i][k] * L[j][k] for k in range(j))) / L[j][j]

    def solve(b):
        y = []
        for i in range(n):
            y.append((b[i] - sum(L[i][k] * y[k] for k in range(i))) / L[i][i])
        x = [None] * n
        for i in reversed(range(n)):
            x[i] = (y[i] - sum(L[k][i] * x[k] for k in range(i + 1, n))) / L[i][i]
        return ca.vertcat(*x)

    return solve


def largest_eigenvector(A, largest, steps: int = EIGENVECTOR_STEPS):
    """A unit eigenvector of a symmetric positive semi-definite A for its largest eigenvalue ``largest``.

    Inverse iteration (Golub & Van Loan §8.2.2, *Matrix Computations*, 4th ed.) with the shift μ = λ_max(1 + δ),
    δ = :data:`EIGENVECTOR_SHIFT`, above λ_max so that ``μI − A`` is positive definite (:func:`cholesky_solver`,
    factored once): each step multiplies the share of the eigenvector against the next one's by
    ``(μ − λ₂)/(μ − λ_max)``. Two start vectors, neither of which a structured matrix makes orthogonal to the
    eigenvector for both, are iterated, and the one with the larger Rayleigh quotient is kept (no branch). The sign is
    arbitrary, as any eigenvector's. Where λ_max is repeated, the result is one vector of its eigenspace.
    """
    n = A.shape[0]
    solve = cholesky_solver(largest * (1.0 + EIGENVECTOR_SHIFT) * ca.DM.eye(n) - A + 1e-300 * ca.DM.eye(n))
    candidates = []
    for start in (ca.DM([1.0 / (k + 1) for k in range(n)]), ca.DM([(-1.0) ** k * (k + 2) / n for k in range(n)])):
        x = start
        for _ in range(steps):
            x = solve(x)
            x = x / ca.norm_2(x)
        candidates.append(x)
    first, second = candidates
    rayleigh = [ca.bilin(A, v, v) for v in candidates]
    return ca.if_else(rayleigh[0] >= rayleigh[1], first, second)
