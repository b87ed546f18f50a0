"""Six-leg parallel platform: inverse kinematics, statics and the homogenised Jacobian.

Shared by every 6-leg mechanism of the project (the QTT modified Stewart platform, a traditional
symmetric 6-6 Stewart platform, the GBT sub-reflector positioner).

References
----------
.. [QTT] Kazezkhan G., Xu Q., Wang N., Xue F., Wang H. (2023), "Performance Analysis and
   Optimization of a Modified Stewart Platform for the Qitai Radio Telescope", RAA 23:095022,
   eq (1)–(8).

Conventions (docs/design.md §4, §8)
------------------------------
- Base points ``B`` (3×6) are in the base frame; platform points ``P`` (3×6) in the platform frame.
  The pose is the platform centre ``q`` in the base frame and the rotation ``R``; with Euler angles
  ``R = Rz(α)·Ry(β)·Rx(γ)`` (eq 2 as printed has two misprinted entries).
- Leg vector ``l_i n_i = q + R P_i − B_i`` (eq 1), ``n_i`` from base joint to platform joint.
- Leg force ``f_i > 0`` pushes the platform away from the base (compression), ``f_i < 0`` pulls it
  (tension). The legs balance an external wrench ``w`` on the platform: ``G f + w = 0``.
- Moments are taken about **one** point, the platform centre ``q``: column i of the static matrix
  ``G`` (eq 5–6) is ``[n_i; (R P_i) × n_i]``, and the wrench of a payload whose centre of mass sits
  at ``R c`` from ``q`` is ``[m g; (R c) × m g]``. Eq (17)'s ``q × mg`` mixed with arms about ``q``
  would combine two reference points (docs/design.md §8).
- ``J = Gᵀ`` maps the platform twist (velocity of ``q``, angular velocity ω) to leg rates.
  Its condition number depends on the length unit because it mixes translations and rotations;
  the *homogenised* Jacobian divides the rotational columns by a characteristic length ``L``
  (docs/design.md §4), which makes the condition number unit-independent.

Every function here works on CasADi symbols (SX/MX) and numbers (DM) alike, so the same formulas
feed the numeric batch path and the symbolic NLP path (docs/design.md §3).
"""

from __future__ import annotations

import itertools
from typing import Annotated, Literal

import casadi as ca
import numpy as np
from numpy.typing import NDArray
from pydantic import AfterValidator, Field, model_validator

from optim.ops import NUMPY
from optim.problems.eigenvalues import largest_eigenvalue, largest_eigenvector
from optim.schema import Bool, Float, Int, Range, StrictModel, field_error

N_LEGS = 6

#: Condition number reported for a pose whose Jacobian is singular or undefined.
SINGULAR_CONDITION = np.inf
#: a matrix with σ_min ≤ SINGULAR_RATIO·σ_max (κ₂ ≥ 1/SINGULAR_RATIO) counts as singular
SINGULAR_RATIO = 1e-12


def rotation_zyx(alpha: ca.SX, beta: ca.SX, gamma: ca.SX) -> ca.SX:
    """``R = Rz(α)·Ry(β)·Rx(γ)`` ([QTT] eq 2, with entries (2,3) and (3,2) corrected)."""
    ca_, sa = ca.cos(alpha), ca.sin(alpha)
    cb, sb = ca.cos(beta), ca.sin(beta)
    cg, sg = ca.cos(gamma), ca.sin(gamma)
    return ca.vertcat(
        ca.horzcat(ca_ * cb, ca_ * sb * sg - sa * cg, ca_ * sb * cg + sa * sg),
        ca.horzcat(sa * cb, sa * sb * sg + ca_ * cg, sa * sb * cg - ca_ * sg),
        ca.horzcat(-sb, cb * sg, cb * cg),
    )


def _cross_columns(a: ca.SX, b: ca.SX) -> ca.SX:
    """Column-wise cross product of two 3×n matrices."""
    return ca.vertcat(
        a[1, :] * b[2, :] - a[2, :] * b[1, :],
        a[2, :] * b[0, :] - a[0, :] * b[2, :],
        a[0, :] * b[1, :] - a[1, :] * b[0, :],
    )


def leg_geometry(base_points: ca.SX, platform_points: ca.SX, position: ca.SX, rotation: ca.SX):
    """Inverse kinematics ([QTT] eq 1).

    Returns
    -------
    lengths : 1×6 leg lengths ``l_i``
    units : 3×6 unit vectors ``n_i`` (base joint → platform joint)
    arms : 3×6 moment arms ``R P_i`` about the platform centre, in base orientation
    """
    arms = rotation @ platform_points
    legs = ca.repmat(position, 1, N_LEGS) + arms - base_points
    lengths = ca.sqrt(ca.sum1(legs * legs))
    units = legs / ca.repmat(lengths, 3, 1)
    return lengths, units, arms


def static_matrix(units: ca.SX, arms: ca.SX) -> ca.SX:
    """The 6×6 static matrix ``G`` ([QTT] eq 5–6), moments about the platform centre: ``G f = −w``."""
    return ca.vertcat(units, _cross_columns(arms, units))


def homogenised_jacobian(G: ca.SX, characteristic_length: ca.SX) -> ca.SX:
    """``J_h = Gᵀ`` with its rotational columns divided by the characteristic length (docs/design.md §4).

    ``J_h`` maps ``(v, L·ω)`` to leg rates, so all its entries are dimensionless.
    """
    J = G.T
    return ca.horzcat(J[:, 0:3], J[:, 3:6] / characteristic_length)


def frobenius_condition(J: ca.SX, J_inv: ca.SX | None = None) -> ca.SX:
    """Smooth condition measure ``‖J‖_F·‖J⁻¹‖_F / n`` of a square matrix (1 for an orthogonal J).

    Unlike the 2-norm condition number σ_max/σ_min it is differentiable wherever J is regular, so
    the NLP can use it; ``κ₂/n ≤ κ_F ≤ κ₂``. Pass ``J_inv`` when it is already at hand.
    """
    n = J.shape[0]
    if J_inv is None:
        J_inv = ca.solve(J, ca.SX.eye(n)) if isinstance(J, ca.SX) else ca.inv(J)
    return ca.norm_fro(J) * ca.norm_fro(J_inv) / n


def spectral_condition(J: ca.SX, J_inv: ca.SX) -> ca.SX:
    """The 2-norm condition number σ_max/σ_min of a square matrix, inside the compiled model.

    ``κ₂ = √(λ_max(JᵀJ)·λ_max(J⁻ᵀJ⁻¹))``: both are *largest* eigenvalues of symmetric positive
    semi-definite matrices (:func:`largest_eigenvalue`), which are well conditioned, so forming
    JᵀJ loses nothing (its smallest eigenvalue would: κ² ε). The error is the inverse's, about κ·ε
    relative — the order of the SVD's own σ_min (tests/test_kappa.py). Not differentiable (the NLP
    uses :func:`frobenius_condition`). Apply the singular rule with :func:`checked_condition_numbers`.
    """
    return ca.sqrt(largest_eigenvalue(J.T @ J) * largest_eigenvalue(J_inv.T @ J_inv))


def pose_error_sigma(J_inv: ca.SX, covariance: ca.SX) -> ca.SX:
    """Standard deviations of the pose components from actuator length errors (Schwab 1992, eq 6–8).

    The pose error covariance is ``J⁺ V J⁺ᵀ`` for actuator covariance ``V``; the result is the
    square root of its diagonal (a column of 6). Smooth wherever J is regular.
    """
    return ca.sqrt(ca.diag(J_inv @ covariance @ J_inv.T))


def worst_case_pose_error(J_inv: ca.SX, max_error: ca.SX) -> ca.SX:
    """Worst-case pose component errors ``|J⁺|·e_max`` for actuator errors bounded by ``e_max`` (Schwab eq 10).

    Each component's worst case is realised by the actuator errors ``e_max·sign(J⁺_ij)``. Not
    differentiable where an entry of J⁺ changes sign (the absolute value), so NSGA-II only.
    """
    return ca.mtimes(ca.fabs(J_inv), ca.DM.ones(J_inv.shape[1], 1)) * max_error


def stiffness_matrix(J: ca.SX, leg_stiffness: ca.SX) -> ca.SX:
    """Platform stiffness ``K = Jᵀ K_p J`` ([QTT] eq 9–14), ``K_p = diag(k_i)``: wrench = K · (δx, δθ).

    With J = Gᵀ in N/m, N and N·m/rad blocks; the sign of eq (14) is the reaction's, K itself is
    symmetric positive definite for a regular pose.
    """
    return J.T @ ca.diag(leg_stiffness) @ J


def section_properties(diameter: ca.SX, wall_ratio: float) -> tuple[ca.SX, ca.SX]:
    """Area and second moment of area of a round leg section of outer diameter ``d``.

    ``wall_ratio`` = wall thickness / d; 0.5 is the solid section of [QTT] eq (11)
    (``A = π d²/4``, ``I = π d⁴/64``), smaller values a tube of inner diameter ``d (1 − 2·ratio)``.
    """
    inner = (1.0 - 2.0 * wall_ratio) ** 2
    area = np.pi / 4.0 * diameter**2 * (1.0 - inner)
    second_moment = np.pi / 64.0 * diameter**4 * (1.0 - inner**2)
    return area, second_moment


def balancing_leg_forces(G: ca.SX, wrench: ca.SX) -> ca.SX:
    """Leg forces holding an external wrench (columns of ``wrench``, about the platform centre).

    Solves ``G f + w = 0`` ([QTT] eq 7, with the sign of an equilibrium): ``f > 0`` compression.
    """
    return -ca.solve(G, wrench)


def gravity_direction(elevation: ca.SX) -> ca.SX:
    """Unit vector of gravity in the base frame at elevation ``φ`` (rad), 90° = zenith.

    ``ĝ_B(φ) = −(cos φ·x̂_B + sin φ·ẑ_B)``: at zenith gravity points along −z_B (base near
    horizontal, the steep legs 1–4 carry the load), at the horizon along −x_B, the axis
    perpendicular to the elevation axis y_B (the nearly horizontal legs 5–6 carry it).
    This is the direction [QTT] §3 describes (the ``section_3`` reading, the default). It is eq (8)'s
    rotation with φ measured from the zenith: the load of eq (17), ``F = m·[0, 0, 9.8]`` (what the legs
    hold, ``G f = F``), turned by ``T_θ`` at θ = 90° − φ is ``m g (cos φ, 0, sin φ) = −m g ĝ_B(φ)``;
    the sign of the x component is eq (8)'s (T_θ·ẑ has x and z of one sign). Eq (8) as printed (θ = φ,
    ``eq_8_as_printed`` of the QTT parameters) gives ``−(sin φ·x̂_B + cos φ·ẑ_B)`` = ĝ_B(90° − φ): gravity
    along x_B at zenith, contradicting §3 (docs/design.md §8; :func:`optim.problems.qtt.elevation_columns`).
    Fig 8 does not tell the two apart (Table 3 at the zero pose: −18.86 … 14.98 kN, −19.02 … 14.98 kN
    printed; the paper −18.9 … 15.8 kN); §3's load sharing does (tests/test_qtt.py).
    """
    return ca.vertcat(-ca.cos(elevation), 0, -ca.sin(elevation))


def gravity_wrench_basis(mass: ca.SX, gravity: ca.SX, com_arm: ca.SX) -> ca.SX:
    """6×2 matrix ``[w_cos, w_sin]``: the payload's wrench at elevation φ is ``w_cos cos φ + w_sin sin φ``.

    Gravity is linear in (cos φ, sin φ) (:func:`gravity_direction`), so each leg force is
    ``a cos φ + b sin φ`` and its extremes over an elevation interval are exact (docs/design.md §3).
    ``com_arm`` is the centre of mass relative to the platform centre, in base orientation.
    """
    force_cos = ca.vertcat(-mass * gravity, 0, 0)
    force_sin = ca.vertcat(0, 0, -mass * gravity)
    return ca.horzcat(
        ca.vertcat(force_cos, ca.cross(com_arm, force_cos)),
        ca.vertcat(force_sin, ca.cross(com_arm, force_sin)),
    )


def platform_function() -> ca.Function:
    """Generic statics of a 6-leg platform at one pose, as a CasADi function.

    Inputs ``B`` (3×6), ``P`` (3×6), ``q`` (3), ``R`` (3×3), ``L`` (characteristic length),
    ``w`` (6×k wrenches about the platform centre). Outputs leg lengths (6), ``G`` (6×6),
    homogenised ``J_h`` (6×6) and the leg forces balancing each wrench (6×k).
    """
    B = ca.SX.sym("B", 3, N_LEGS)
    P = ca.SX.sym("P", 3, N_LEGS)
    q = ca.SX.sym("q", 3)
    R = ca.SX.sym("R", 3, 3)
    L = ca.SX.sym("L")
    w = ca.SX.sym("w", 6, 1)
    lengths, units, arms = leg_geometry(B, P, q, R)
    G = static_matrix(units, arms)
    return ca.Function(
        "platform_statics",
        [B, P, q, R, L, w],
        [lengths.T, G, homogenised_jacobian(G, L), balancing_leg_forces(G, w)],
        ["B", "P", "q", "R", "L", "w"],
        ["lengths", "G", "J_h", "forces"],
    )


# ---------------------------------------------------------------------------------------------
# actuator error model (Schwab 1992, eq 9) — numpy, built once per config

#: arc seconds per radian
ARCSEC_PER_RAD = 180.0 * 3600.0 / np.pi


class CorrelationGroup(StrictModel):
    """Actuators whose length errors are correlated with one coefficient γ (Schwab eq 9)."""

    actuators: list[Int] = Field(min_length=2, description="actuator numbers, 1-based")
    gamma: Float = Field(default=0.0, ge=0.0, lt=1.0, description="correlation coefficient")


def _disjoint_groups(groups: list[CorrelationGroup]) -> list[CorrelationGroup]:
    seen: set[int] = set()
    for group in groups:
        for actuator in group.actuators:
            if not 1 <= actuator <= N_LEGS or actuator in seen:
                raise ValueError(f"actuator {actuator} is out of 1…{N_LEGS} or in two groups; "
                                 f"expected disjoint groups of actuators 1…{N_LEGS}")
            seen.add(actuator)
    return groups


#: correlation groups of a config: disjoint, actuators numbered 1…6
CorrelationGroups = Annotated[list[CorrelationGroup], AfterValidator(_disjoint_groups)]


def actuator_covariance(
    sigma: NDArray[np.float64], groups: list[CorrelationGroup] | None = None
) -> NDArray[np.float64]:
    """Covariance of the actuator length errors: σ_i on the diagonal, γ·σ_i·σ_j within each group.

    Schwab's eq (9) is printed with a row missing; its text gives the structure used here:
    γ12 = γ13 = γ23 couple the y-actuators 1–3, γ45 the x-actuators 4–5, actuator 6 is uncorrelated.
    """
    sigma = np.asarray(sigma, dtype=float)
    correlation = np.eye(sigma.size)
    for group in groups or []:
        members = [a - 1 for a in group.actuators]
        for i in members:
            for j in members:
                if i != j:
                    correlation[i, j] = group.gamma
    return correlation * np.outer(sigma, sigma)


def sign_patterns(J_inv: NDArray[np.float64], relative_zero: float = 1e-9) -> list[str]:
    """For each pose component, the actuator error signs that realise its worst case (Schwab §3).

    ``'+'``/``'-'`` per actuator, ``'±'`` where the entry of J⁺ is zero to ``relative_zero`` of its
    row's largest entry (either sign gives the same error). The negated pattern is equally bad.
    """
    patterns = []
    for row in np.asarray(J_inv, dtype=float):
        scale = np.max(np.abs(row)) or 1.0
        patterns.append("".join("±" if abs(v) <= relative_zero * scale else ("+" if v > 0 else "-") for v in row))
    return patterns


# ---------------------------------------------------------------------------------------------
# numpy aggregates over (design, pose) batches


def condition_numbers(jacobians: NDArray[np.float64]) -> NDArray[np.float64]:
    """2-norm condition numbers of a stack of square matrices (…, n, n); ``inf`` where singular.

    A matrix with non-finite entries (degenerate geometry) or σ_min ≤ 1e-12·σ_max counts as
    singular: its condition number is reported as ``inf`` rather than NaN or a rounding artefact.
    The reference for :func:`spectral_condition`, which the QTT model computes compiled.
    """
    shape = jacobians.shape[:-2]
    flat = jacobians.reshape(-1, *jacobians.shape[-2:])
    out = np.full(flat.shape[0], SINGULAR_CONDITION)
    finite = np.all(np.isfinite(flat), axis=(1, 2))
    if np.any(finite):
        sv = np.linalg.svd(flat[finite], compute_uv=False)
        ok = sv[:, -1] > SINGULAR_RATIO * sv[:, 0]
        values = np.full(sv.shape[0], SINGULAR_CONDITION)
        values[ok] = sv[ok, 0] / sv[ok, -1]
        out[finite] = values
    return out.reshape(shape)


def spectral_condition_gradient(J, J_inv=None):
    """∂κ₂/∂J of the 2-norm condition number κ₂ = σ₁/σₙ of a square matrix, as a CasADi graph (no branch).

    dσᵢ = uᵢᵀ dJ vᵢ for a simple singular value (uᵢ, vᵢ its singular vectors), so
    ∂κ₂/∂J = κ₂ (u₁v₁ᵀ/σ₁ − uₙvₙᵀ/σₙ) = κ₂ (J v₁v₁ᵀ/σ₁² − uₙuₙᵀ J/σₙ²), with v₁ the eigenvector of JᵀJ and uₙ that
    of J⁻ᵀJ⁻¹ for their largest eigenvalues σ₁² and 1/σₙ² — the two of :func:`spectral_condition`
    (:func:`~optim.problems.eigenvalues.largest_eigenvalue`), the vectors by inverse iteration
    (:func:`~optim.problems.eigenvalues.largest_eigenvector`); only largest eigenvalues, which are well conditioned.
    Where σ₁ or σₙ is repeated κ₂ is not differentiable; the formula gives one of its one-sided derivatives.
    Against numpy's SVD and central differences: tests/test_kappa.py.
    """
    n = J.shape[0]
    if J_inv is None:
        J_inv = ca.solve(J, ca.DM.eye(n))
    gram, inverse_gram = J.T @ J, J_inv.T @ J_inv
    largest, inverse_largest = largest_eigenvalue(gram), largest_eigenvalue(inverse_gram)  # σ₁², 1/σₙ²
    v_1 = largest_eigenvector(gram, largest)
    u_n = largest_eigenvector(inverse_gram, inverse_largest)
    kappa = ca.sqrt(largest * inverse_largest)
    return kappa * ((J @ v_1) @ v_1.T / largest - u_n @ (u_n.T @ J) * inverse_largest)


def checked_condition_numbers(kappa: NDArray[np.float64], defined: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`spectral_condition`'s values with the singular rule of :func:`condition_numbers`.

    ``SINGULAR_CONDITION`` where κ₂ is not finite or ≥ 1/SINGULAR_RATIO (σ_min ≤ 1e-12·σ_max), or
    where ``defined`` (of the same shape: a value that is finite exactly when every entry of J and
    J⁻¹ is, such as the Frobenius measure ‖J‖_F‖J⁻¹‖_F/n) is not finite: a Jacobian with a
    non-finite entry, or one that the model's solve found singular.
    """
    ok = np.isfinite(defined) & (kappa < 1.0 / SINGULAR_RATIO)  # False for a NaN κ
    return np.where(ok, kappa, SINGULAR_CONDITION)


def elevation_peaks(a, b, lower: float, upper: float, xp=NUMPY):
    """``(max f, max −f)`` of ``f(φ) = a cos φ + b sin φ`` over ``φ ∈ [lower, upper]`` (rad), exact.

    In the frame of the interval's mid-point m (half-width h < 90°), ``f = p cos ψ + q sin ψ`` with
    ``p = a cos m + b sin m``, ``q = −a sin m + b cos m``, ``ψ ∈ [−h, h]``. The peak ``hypot(p, q)`` is
    inside the interval when ``p > 0`` and ``|q| ≤ p tan h``; otherwise the maximum is at the end
    point on the side of q, ``p cos h + |q| sin h``. Both branches meet with equal value and slope,
    so each peak is a C¹ function of (a, b) — usable by a gradient NLP (docs/design.md §3) — and the
    largest |f| over the interval is ``max(max f, max −f)``: two smooth constraints per leg and pose
    replace a grid in elevation. ``xp`` is :data:`optim.ops.NUMPY` or :data:`optim.ops.CASADI`.
    """
    if not (upper >= lower and upper - lower < np.pi):
        raise ValueError(f"elevation interval [{lower}, {upper}] must be non-empty and shorter than π")
    mid, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
    p = a * np.cos(mid) + b * np.sin(mid)
    q = -a * np.sin(mid) + b * np.cos(mid)
    amplitude = xp.sqrt(p * p + q * q)
    end = xp.abs(q) * np.sin(half)
    tan_half = np.tan(half)
    top = xp.where(xp.logical_and(p > 0, xp.abs(q) <= p * tan_half), amplitude, p * np.cos(half) + end)
    bottom = xp.where(xp.logical_and(-p > 0, xp.abs(q) <= -p * tan_half), amplitude, -p * np.cos(half) + end)
    return top, bottom


def peak_elevation(a: float, b: float, lower: float, upper: float) -> float:
    """Where ``f(φ) = a cos φ + b sin φ`` is largest over ``φ ∈ [lower, upper]`` (rad): the branch of
    :func:`elevation_peaks` that gives ``max f`` (for ``max −f``, pass ``−a, −b``).

    Inside, at ``m + atan2(q, p)`` when ``p > 0`` and ``|q| ≤ p tan h``; otherwise the end on the side of q
    (``m + h`` when q = 0: both ends are equal then). Used to state where a worst case is, never to compute it.
    """
    mid, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
    p = a * np.cos(mid) + b * np.sin(mid)
    q = -a * np.sin(mid) + b * np.cos(mid)
    if p > 0 and abs(q) <= p * np.tan(half):
        return float(mid + np.arctan2(q, p))
    return float(mid + (half if q >= 0 else -half))


def elevation_grid(lower_deg: float, upper_deg: float, step_deg: float = 1.0) -> NDArray[np.float64]:
    """Elevations [deg] from ``lower_deg`` in ``step_deg`` steps, and ``upper_deg`` itself (for tables and figures)."""
    return np.unique(np.r_[np.arange(lower_deg, upper_deg, step_deg), upper_deg])


def max_abs_sinusoid(
    a: NDArray[np.float64], b: NDArray[np.float64], lower: float, upper: float
) -> NDArray[np.float64]:
    """Exact ``max |a cos φ + b sin φ|`` over ``φ ∈ [lower, upper]`` (rad), elementwise."""
    top, bottom = elevation_peaks(np.asarray(a, float), np.asarray(b, float), lower, upper)
    return np.maximum(top, bottom)


def _check_elevation(value: tuple[float, float]) -> tuple[float, float]:
    lo, hi = value
    if not (-90.0 <= lo <= hi <= 180.0 and hi - lo < 180.0):
        raise ValueError("expected [lower, upper] with lower ≤ upper, within [-90, 180] and spanning < 180°")
    return value


#: an elevation range in degrees (90° = zenith); under 180° wide, as the exact maximum needs
ElevationRange = Annotated[tuple[Float, Float], AfterValidator(_check_elevation)]


# ---------------------------------------------------------------------------------------------
# workspace sampling


#: the most workspace poses (an analysis evaluates the design at each pose and elevation: about 1.5 GB at 10⁶)
MAX_POSES = 1_000_000


class PlatformWorkspace(StrictModel):
    """The required workspace about the zero pose, and how it is sampled.

    Ranges are offsets from the zero pose; a range with equal ends is held fixed. ``corners`` takes
    every corner of the box spanned by the ranges that are not fixed (2^k poses) and, with
    ``include_centre``, the centre; ``grid`` takes ``points_per_axis`` values along each such axis.
    """

    x_mm: Range = (-300.0, 300.0)
    y_mm: Range = (-300.0, 300.0)
    z_mm: Range = (-300.0, 300.0)
    rot_z_deg: Range = Field(default=(0.0, 0.0), description="α, about z (Euler angle 1)")
    rot_y_deg: Range = Field(default=(-5.0, 5.0), description="β, about y (Euler angle 2)")
    rot_x_deg: Range = Field(default=(-5.0, 5.0), description="γ, about x (Euler angle 3)")
    sampling: Literal["corners", "grid"] = "corners"
    points_per_axis: Int = Field(default=3, ge=2, le=15)
    include_centre: Bool = True

    @model_validator(mode="after")
    def _poses_bounded(self) -> PlatformWorkspace:
        """A grid of 15 points on all six axes would be 11 M poses (an analysis of many GB): at most MAX_POSES."""
        count = self.pose_count()
        if count > MAX_POSES:
            free = len(self._free_ranges())
            raise field_error(("points_per_axis",), self.points_per_axis,
                              f"expected at most {MAX_POSES} poses; {self.points_per_axis} points on each of {free} "
                              f"axes that are not fixed give {count}")
        return self

    def _free_ranges(self) -> list[tuple[float, float]]:
        ranges = (self.x_mm, self.y_mm, self.z_mm, self.rot_z_deg, self.rot_y_deg, self.rot_x_deg)
        return [r for r in ranges if r[0] != r[1]]

    def pose_count(self) -> int:
        """How many poses :meth:`poses` gives (without building them)."""
        free = len(self._free_ranges())
        per_axis = 2 if self.sampling == "corners" else self.points_per_axis
        # the centre is a pose of the box already when nothing is free, or on a grid of odd points per axis
        centre_in = free == 0 or (self.sampling == "grid" and per_axis % 2 == 1)
        return per_axis**free + (1 if self.include_centre and not centre_in else 0)

    def poses(self) -> NDArray[np.float64]:
        """(M, 6) poses ``[x, y, z, α, β, γ]`` in SI (m, rad), offsets from the zero pose."""
        ranges = [
            (np.array(self.x_mm) * 1e-3),
            (np.array(self.y_mm) * 1e-3),
            (np.array(self.z_mm) * 1e-3),
            np.deg2rad(self.rot_z_deg),
            np.deg2rad(self.rot_y_deg),
            np.deg2rad(self.rot_x_deg),
        ]
        axes = []
        for lower, upper in ranges:
            if lower == upper:
                axes.append(np.array([lower]))
            elif self.sampling == "corners":
                axes.append(np.array([lower, upper]))
            else:
                axes.append(np.linspace(lower, upper, self.points_per_axis))
        poses = np.array(list(itertools.product(*axes)), dtype=float)
        if self.include_centre:
            centre = np.array([(lo + hi) / 2 for lo, hi in ranges])
            if not np.any(np.all(np.isclose(poses, centre, atol=1e-15), axis=1)):
                poses = np.vstack([centre, poses])
        return poses


# ---------------------------------------------------------------------------------------------
# a traditional Stewart platform, for comparisons ([QTT] §6)


def symmetric_stewart_points(
    base_radius: float,
    platform_radius: float,
    base_separation_deg: float,
    platform_separation_deg: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Joint points of a traditional symmetric 6-6 Stewart platform (3×6 each, platform frame z = 0).

    Base joints come in three pairs centred on 0°, 120°, 240°, each pair ``base_separation_deg``
    apart; platform joints in three pairs centred on 60°, 180°, 300°. Leg i joins base joint i to
    the nearest platform joint of the neighbouring pair, giving the usual zig-zag legs. The
    platform sits at height h above the base (the pose's z), so the geometry is 3-fold symmetric
    about z and mirror-symmetric about the x–z plane.
    """
    half_b = np.deg2rad(base_separation_deg) / 2
    half_p = np.deg2rad(platform_separation_deg) / 2
    base_angles, platform_angles = [], []
    for k in range(3):
        centre_b = np.deg2rad(120.0 * k)
        base_angles += [centre_b - half_b, centre_b + half_b]
        # leg 2k joins the platform pair centred at centre_b − 60°, leg 2k+1 the pair at +60°
        platform_angles += [centre_b - np.deg2rad(60.0) + half_p, centre_b + np.deg2rad(60.0) - half_p]
    base_angles_a = np.array(base_angles)
    platform_angles_a = np.array(platform_angles)
    B = np.vstack([base_radius * np.cos(base_angles_a), base_radius * np.sin(base_angles_a), np.zeros(6)])
    P = np.vstack([
        platform_radius * np.cos(platform_angles_a),
        platform_radius * np.sin(platform_angles_a),
        np.zeros(6),
    ])
    return B, P
