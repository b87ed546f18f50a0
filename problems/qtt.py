"""QTT sub-reflector modified Stewart platform: dimensional design for leg force and conditioning.

Kazezkhan G., Xu Q., Wang N., Xue F., Wang H. (2023), "Performance Analysis and Optimization of a
Modified Stewart Platform for the Qitai Radio Telescope", Research in Astronomy and Astrophysics
23:095022 — §3 (the mechanism), §4.1 (statics, eq 3–8), §5.1 (design variables, attachment points,
objectives eq 17–18, Tables 1–3).

The modified platform has four steep legs (1–4) from a base ring at z = 0 and two nearly
horizontal legs (5–6) from a second base ring at height h_B, so that the load is shared at every
elevation from 5° to 88° (§3). The paper's optimum (Table 3) is carried by ``configs/qtt.yaml`` as
the reference design.

The paper's published figures (Fig 8's leg-force range, the symmetric pairs, §3's load sharing at
zenith and horizon) are reproduced, with stated tolerances, by tests/test_qtt.py; the README lists
the values. Gravity in the base frame is the direction §3 describes, which is eq (8) with φ measured
from the zenith (``gravity_direction: section_3``; :func:`~optim.problems.platform.gravity_direction`
derives it); ``eq_8_as_printed`` takes eq (8) literally, which puts gravity along x_B at zenith.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cached_property
from typing import Literal

import casadi as ca
import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator

from optim.errors import ConfigError
from optim.inputs import Struct
from optim.problem import Constraint, ModelProblem, Objective, Variable, WorstCase
from optim.problem.uncertain import UncertainParameter, vector_parameters
from optim.problems.platform import (
    ARCSEC_PER_RAD,
    CorrelationGroups,
    ElevationRange,
    PlatformWorkspace,
    actuator_covariance,
    balancing_leg_forces,
    checked_condition_numbers,
    elevation_peaks,
    frobenius_condition,
    gravity_direction,
    gravity_wrench_basis,
    homogenised_jacobian,
    leg_geometry,
    peak_elevation,
    pose_error_sigma,
    rotation_zyx,
    spectral_condition,
    spectral_condition_gradient,
    static_matrix,
    worst_case_pose_error,
)
from optim.problems.platform_drawing import (
    PLATFORM_OPERATING_POINT,
    platform_geometry,
    point_of_pose,
    pose_of,
    pose_text,
    zero_pose_point,
)
from optim.schema import Float, StrictModel

MM = 1e-3  # m per mm
KN = 1e-3  # kN per N

#: design variables in the order of the CasADi function's input ``x`` (paper §5.1, Table 2)
VARIABLES = (
    Variable("r_B1_mm", 1555.0, 3000.0, "mm", "radius of the lower base ring (joints B1–B4)", "r_B1"),
    Variable("r_B2_mm", 1555.0, 3000.0, "mm", "radius of the upper base ring (joints B5–B6)", "r_B2"),
    Variable("h_B_mm", 0.0, 3000.0, "mm", "height of joints B5–B6 above the base plane", "h_B"),
    Variable("h_PB_mm", 1000.0, 3000.0, "mm", "height of the mobile platform above the base (zero pose)",
             "h_PB"),
    Variable("alpha_1_deg", 5.0, 90.0, "deg", "angle of B1/B2 from the x axis", "α1"),
    Variable("alpha_2_deg", 5.0, 90.0, "deg", "angle of B3/B4 from the −x axis", "α2"),
    Variable("alpha_3_deg", 5.0, 90.0, "deg", "angle of B5/B6 from the x axis", "α3"),
    Variable("alpha_4_deg", 5.0, 90.0, "deg", "angle of P1/P2 from the x axis", "α4"),
    Variable("alpha_5_deg", 5.0, 90.0, "deg", "angle of P3/P4 from the −x axis", "α5"),
    Variable("alpha_6_deg", 5.0, 90.0, "deg", "angle of P5/P6 from the −x axis", "α6"),
)
VARIABLE_NAMES = tuple(v.name for v in VARIABLES)
UM = 1e-6  # m per µm
DEG = np.pi / 180.0  # rad per deg
#: the design input ``x`` of :func:`design_pose_function`, by name, from the config units (mm, deg) to SI
DESIGN = Struct("x", {name: 1 for name in VARIABLE_NAMES},
                scale={name: MM if name.endswith("_mm") else DEG for name in VARIABLE_NAMES})
#: config units (mm, deg) → SI (m, rad), per variable
SI_SCALE = np.array([DESIGN.scale[name] for name in VARIABLE_NAMES])
#: the fixed-parameter input ``p`` of :func:`design_pose_function` (SI)
PARAMETERS = Struct("p", {
    "r_P": 1,                      # platform radius [m]
    "characteristic_length": 1,    # homogenising length of the Jacobian [m]
    "mass": 1,                     # payload mass [kg]
    "gravity": 1,                  # g [m/s²]
    "centre_of_mass": 3,           # payload centre of mass in the platform frame [m]
    "actuator_max_error": 1,       # bound on each actuator's length error [m]
    "actuator_covariance": (6, 6),  # covariance of the actuator errors [m²]
})

#: readings of the gravity direction of eq (8) (``gravity_direction``; docs/design.md §8)
GravityReading = Literal["section_3", "eq_8_as_printed"]
#: run.json's ``gravity_direction_base_frame`` for each reading of eq (8) (``gravity_direction``)
GRAVITY_DIRECTION_TEXT = {
    "section_3": "-(cos(elevation) x_B + sin(elevation) z_B); 90 deg = zenith",
    "eq_8_as_printed": "-(sin(elevation) x_B + cos(elevation) z_B); 90 deg = zenith; eq (8) as printed",
}


def elevation_columns(reading: GravityReading) -> tuple[int, int]:
    """The columns of a ``[·_cos, ·_sin]`` output (``gravity_wrench_basis``) that multiply cos φ and sin φ.

    ``section_3``: ``(0, 1)``, the basis as built. ``eq_8_as_printed``: ``(1, 0)``, since its gravity at
    elevation φ is :func:`~optim.problems.platform.gravity_direction` at 90° − φ: ``w_cos sin φ + w_sin cos φ``.
    """
    return (0, 1) if reading == "section_3" else (1, 0)


#: Table 3 of the paper (the published NSGA-II optimum)
TABLE_3_DESIGN = {
    "r_B1_mm": 2709.15, "r_B2_mm": 2885.22, "h_B_mm": 1280.37, "h_PB_mm": 2038.96,
    "alpha_1_deg": 5.0, "alpha_2_deg": 37.4, "alpha_3_deg": 59.1,
    "alpha_4_deg": 39.0, "alpha_5_deg": 58.6, "alpha_6_deg": 63.6,
}


class QTTParameters(StrictModel):
    """Fixed parameters of the QTT dimensional problem (``problem.parameters``)."""

    r_P_mm: Float = Field(default=1555.0, gt=0, description="mobile platform radius, fixed by the antenna (§5.1)")
    payload_mass_kg: Float = Field(default=4000.0, gt=0, le=1e7, description="sub-reflector mass (Table 1)")
    gravity_m_s2: Float = Field(default=9.8, gt=0, le=100.0, description="g as in eq (17)")
    centre_of_mass_mm: tuple[Float, Float, Float] = Field(
        default=(0.0, 0.0, 0.0),
        description="payload centre of mass in the platform frame; the paper puts it at the centre",
    )
    elevation_deg: ElevationRange = Field(default=(5.0, 88.0), description="elevation range, 90° = zenith")
    gravity_direction: GravityReading = Field(
        default="section_3",
        description="gravity in the base frame: section_3, −(cos φ x_B + sin φ z_B) as §3 describes (eq 8 with φ "
                    "from the zenith); eq_8_as_printed, −(sin φ x_B + cos φ z_B), eq (8) literally "
                    "(optim.problems.platform.gravity_direction)")
    workspace: PlatformWorkspace = Field(default_factory=PlatformWorkspace)
    characteristic_length_mm: Float | None = Field(
        default=None, gt=0, description="length homogenising the Jacobian; default r_P"
    )
    leg_length_ratio: tuple[Float, Float] = Field(
        default=(2.0 / 3.0, 4.0 / 3.0), description="allowed leg length over its zero-pose length (§5.1.1)"
    )
    actuator_sigma_um: Float = Field(
        default=10.0, gt=0, le=1e5, description="r.m.s. actuator length error, for the accuracy objectives (the paper "
                                        "gives none; 10 µm is typical of a ball-screw actuator)")
    actuator_max_error_um: Float = Field(default=30.0, gt=0, le=1e6, description="bound on each actuator's error (3σ)")
    actuator_correlation_groups: CorrelationGroups = Field(
        default_factory=list, description="groups of legs with correlated errors (Schwab eq 9); none by default")
    accuracy_rotation_axes: list[Literal["x", "y", "z"]] = Field(
        default=["x", "y"], min_length=1,
        description="rotations counted by the rotational error objectives; z is left out because the "
                    "sub-reflector is axisymmetric (§2)")
    condition_number_limit: Float = Field(
        default=1.0e3, gt=1, description="worst homogenised condition number above which a design is rejected"
    )

    @field_validator("leg_length_ratio")
    @classmethod
    def _ratio_range(cls, value: tuple[float, float]) -> tuple[float, float]:
        if not (0 < value[0] < 1 < value[1]):
            raise ValueError("expected [lower, upper] with 0 < lower < 1 < upper")
        return value


def attachment_points(x: ca.SX, r_P: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Base points B (base frame) and platform points P (platform frame), [QTT] §5.1.

    ``x`` is the design input packed by :data:`DESIGN` (r_B1, r_B2, h_B, h_PB in m, α1 … α6 in
    rad). B6 is taken as the mirror image of B5, ``[r_B2 cos α3, r_B2 sin α3, h_B]``: the printed
    ``sin(−α3)`` would put B6 on B5 (docs/design.md §8).
    """
    d = DESIGN.unpack(x)
    r_B1, r_B2, h_B = d["r_B1_mm"], d["r_B2_mm"], d["h_B_mm"]
    a1, a2, a3, a4, a5, a6 = (d[f"alpha_{k}_deg"] for k in range(1, 7))
    B = ca.horzcat(
        ca.vertcat(r_B1 * ca.cos(a1), r_B1 * ca.sin(a1), 0),
        ca.vertcat(r_B1 * ca.cos(a1), -r_B1 * ca.sin(a1), 0),
        ca.vertcat(-r_B1 * ca.cos(a2), -r_B1 * ca.sin(a2), 0),
        ca.vertcat(-r_B1 * ca.cos(a2), r_B1 * ca.sin(a2), 0),
        ca.vertcat(r_B2 * ca.cos(a3), -r_B2 * ca.sin(a3), h_B),
        ca.vertcat(r_B2 * ca.cos(a3), r_B2 * ca.sin(a3), h_B),
    )
    P = ca.horzcat(
        ca.vertcat(r_P * ca.cos(a4), r_P * ca.sin(a4), 0),
        ca.vertcat(r_P * ca.cos(a4), -r_P * ca.sin(a4), 0),
        ca.vertcat(-r_P * ca.cos(a5), -r_P * ca.sin(a5), 0),
        ca.vertcat(-r_P * ca.cos(a5), r_P * ca.sin(a5), 0),
        ca.vertcat(-r_P * ca.cos(a6), -r_P * ca.sin(a6), 0),
        ca.vertcat(-r_P * ca.cos(a6), r_P * ca.sin(a6), 0),
    )
    return B, P


#: the objectives computed from the pose-error outputs ``pose_sigma`` and ``pose_worst``
ACCURACY_OBJECTIVES = ("rms_position_error_um", "rms_rotation_error_arcsec", "worst_position_error_um",
                       "worst_rotation_error_arcsec")


def design_pose_function(spectral: bool = False, accuracy: bool = True) -> ca.Function:
    """The QTT model of one design at one pose — the single source of its formulas (docs/design.md §3).

    Inputs (SI): ``x`` the design by name (:data:`DESIGN`: r_B1, r_B2, h_B, h_PB [m], α1…α6 [rad]);
    ``pose`` (6: offsets x, y, z [m] from the zero pose and Euler angles α, β, γ [rad],
    R = Rz·Ry·Rx); ``p`` the fixed parameters by name (:data:`PARAMETERS`).

    Outputs: ``length_ratio`` (6) leg length over its zero-pose length; ``forces`` (6×2) leg
    forces [N] per unit cos φ and sin φ, so that f(φ) = forces[:,0] cos φ + forces[:,1] sin φ with
    the §3 gravity direction (the columns swap for ``gravity_direction: eq_8_as_printed``,
    :func:`elevation_columns`);
    ``J_h`` (6×6) the homogenised Jacobian; ``kappa_F`` its Frobenius condition measure;
    ``pose_sigma`` (6) and ``pose_worst`` (6) the r.m.s. and worst-case pose errors [m, rad] from
    actuator errors (Schwab 1992 eq 8–10 through J⁻¹ = (Gᵀ)⁻¹; rotations about the base axes).
    Without ``accuracy`` the two pose-error outputs are left out (9 % of the compiled model's
    instructions, for a problem none of whose objectives reads them, :data:`ACCURACY_OBJECTIVES`).
    With ``spectral``, also ``kappa_2``: the 2-norm condition number of J_h from J_h and its inverse
    (:func:`~optim.problems.platform.spectral_condition`, about 0.6 µs of the compiled model per
    design-pose, so built only when the objective is active). It is numeric only: marked not
    differentiable (``is_diff_out``), so that an NLP's derivatives never carry it.
    """
    x = DESIGN.symbol()
    pose = ca.SX.sym("pose", 6)
    p = PARAMETERS.symbol()
    par = PARAMETERS.unpack(p)
    length, mass, gravity, com = par["characteristic_length"], par["mass"], par["gravity"], par["centre_of_mass"]
    max_error, covariance = par["actuator_max_error"], par["actuator_covariance"]
    B, P = attachment_points(x, par["r_P"])
    zero_position = ca.vertcat(0, 0, DESIGN.unpack(x)["h_PB_mm"])
    lengths_0, _, _ = leg_geometry(B, P, zero_position, ca.SX.eye(3))
    R = rotation_zyx(pose[3], pose[4], pose[5])
    lengths, units, arms = leg_geometry(B, P, zero_position + pose[0:3], R)
    G = static_matrix(units, arms)
    forces = balancing_leg_forces(G, gravity_wrench_basis(mass, gravity, R @ com))
    J_h = homogenised_jacobian(G, length)
    J_h_inv = ca.solve(J_h, ca.SX.eye(6))
    # J_h = J·diag(1, 1, 1, 1/L, 1/L, 1/L), so J⁻¹ is J_h⁻¹ with its rotational rows divided by L
    J_inv = ca.vertcat(J_h_inv[0:3, :], J_h_inv[3:6, :] / length)
    outputs = [(lengths / lengths_0).T, forces, J_h, frobenius_condition(J_h, J_h_inv)]
    names = ["length_ratio", "forces", "J_h", "kappa_F"]
    name = "qtt_design_pose"
    if accuracy:
        outputs += [pose_error_sigma(J_inv, covariance), worst_case_pose_error(J_inv, max_error)]
        names += ["pose_sigma", "pose_worst"]
    else:
        name += "_no_errors"
    if not spectral:
        return ca.Function(name, [x, pose, p], outputs, ["x", "pose", "p"], names)
    return ca.Function(f"{name}_kappa", [x, pose, p], [*outputs, spectral_condition(J_h, J_h_inv)],
                       ["x", "pose", "p"], [*names, "kappa_2"], {"is_diff_out": [True] * len(outputs) + [False]})


class QTTDimensionalProblem(ModelProblem):
    """Dimensional synthesis of the QTT modified Stewart platform ([QTT] §5.1).

    Variables (Table 2; Table 2's header ``r_PB`` is h_PB, its lower limit "r_P" is 1555 mm)

    ============  ======  ====  ===============
    name          symbol  unit  bounds
    ============  ======  ====  ===============
    r_B1_mm       r_B1    mm    [1555, 3000]
    r_B2_mm       r_B2    mm    [1555, 3000]
    h_B_mm        h_B     mm    [0, 3000]
    h_PB_mm       h_PB    mm    [1000, 3000]
    alpha_i_deg   α_i     deg   [5, 90], i = 1…6
    ============  ======  ====  ===============

    Objectives (both minimised)

    - ``max_leg_force_kN``: the largest |f_i| over the sampled workspace (Table 1) and the
      elevation range 5°–88°, exact in elevation (eq 17 with one moment reference point);
    - ``max_condition_number``: the worst 2-norm condition number of the homogenised Jacobian over
      the sampled workspace (eq 18; characteristic length r_P unless configured).

    Constraints (``g ≤ 0`` feasible)

    - ``leg_length_min`` / ``leg_length_max``: every leg within [2/3, 4/3] of its zero-pose length
      over the workspace: ``g = 1 − (l/l0)/(2/3)``, ``g = (l/l0)/(4/3) − 1``;
    - ``conditioning``: the worst Frobenius condition measure κ_F (smooth, so that the NLP can use
      the same constraint; κ₂/6 ≤ κ_F ≤ κ₂) below ``condition_number_limit``,
      ``g = log10(κ_F/κ_limit)``; a singular or degenerate design gets a large finite violation;
    - the orderings of eq (18), each switchable: ``r_B1_le_r_B2`` (on), ``h_B_le_h_PB`` (on),
      ``alpha_4_le_alpha_3`` (on), ``r_B2_le_r_P`` (off: it contradicts Table 2's lower limits and
      Table 3), ``alpha_6_le_alpha_5`` (off: Table 3 breaks it, 63.6° > 58.6°); ``g = lhs/rhs − 1``.

    Reference design: Table 3, r_B1 = 2709.15, r_B2 = 2885.22, h_B = 1280.37, h_PB = 2038.96 mm,
    α = (5, 37.4, 59.1, 39.0, 58.6, 63.6)°; its leg forces span −18.9 … 15.8 kN (Fig 8).
    """

    name = "qtt"
    title = "QTT sub-reflector modified Stewart platform: max leg force vs condition number (RAA 23:095022 §5.1)"
    Parameters = QTTParameters
    variable_specs = VARIABLES
    objective_specs = (
        Objective("max_leg_force_kN", "min", "kN",
                  "largest absolute leg force over the workspace and elevation range"),
        Objective("max_condition_number", "min", "1",
                  "worst 2-norm condition number of the homogenised Jacobian over the workspace"),
        Objective("max_condition_number_frobenius", "min", "1",
                  "worst Frobenius condition measure ‖J‖_F‖J⁻¹‖_F/6 of the homogenised Jacobian (smooth)"),
        Objective("rms_position_error_um", "min", "µm",
                  "largest r.m.s. error of x, y or z over the workspace for actuator_sigma_um (smooth)"),
        Objective("rms_rotation_error_arcsec", "min", "arcsec",
                  "largest r.m.s. error of the accuracy_rotation_axes rotations over the workspace (smooth)"),
        Objective("worst_position_error_um", "min", "µm",
                  "largest worst-case x, y or z error for actuator errors within ±actuator_max_error_um"),
        Objective("worst_rotation_error_arcsec", "min", "arcsec",
                  "largest worst-case rotation error (accuracy_rotation_axes) for errors within the bound"),
    )
    default_objectives = ("max_leg_force_kN", "max_condition_number")  # eq (17), (18)
    smooth_alternatives = {
        "max_condition_number": "max_condition_number_frobenius",
        "worst_position_error_um": "rms_position_error_um",
        "worst_rotation_error_arcsec": "rms_rotation_error_arcsec",
    }
    validity_constraints = ("conditioning",)
    constraint_specs = (
        Constraint("leg_length_min", "every leg at least leg_length_ratio[0] of its zero-pose length"),
        Constraint("leg_length_max", "every leg at most leg_length_ratio[1] of its zero-pose length"),
        Constraint("conditioning", "worst Frobenius condition measure below condition_number_limit (non-singular)"),
        Constraint("r_B1_le_r_B2", "r_B1 ≤ r_B2 (eq 18)"),
        Constraint("h_B_le_h_PB", "h_B ≤ h_PB (eq 18)"),
        Constraint("alpha_4_le_alpha_3", "α4 ≤ α3 (eq 18)"),
        Constraint("r_B2_le_r_P", "r_B2 ≤ r_P (eq 18; contradicts Table 2 and Table 3)", enabled=False),
        Constraint("alpha_6_le_alpha_5", "α6 ≤ α5 (eq 18; Table 3 breaks it)", enabled=False),
    )

    parameters: QTTParameters
    #: a worst case's pose as ``evaluate`` names it (offsets from the zero pose; α about z, β about y, γ about x)
    operating_point_names = ("x_mm", "y_mm", "z_mm", "rot_z_deg", "rot_y_deg", "rot_x_deg")
    operating_point_scale = (1 / MM, 1 / MM, 1 / MM, 1 / DEG, 1 / DEG, 1 / DEG)

    def check_setup(self) -> None:
        if len(self.poses) == 0:  # pragma: no cover - a box always has a corner
            raise ConfigError(f"{self.source}: problem.parameters.workspace: no poses sampled")

    # -- model -------------------------------------------------------------------------------

    def build_point_function(self) -> ca.Function:
        """The CasADi model of one design at one pose (see :func:`design_pose_function`), with κ₂ and the pose
        errors only if an objective needs them (so :meth:`objective_values` reports the accuracy objectives of a
        problem that has one of them active)."""
        return design_pose_function(spectral="max_condition_number" in self.objective_names,
                                    accuracy=any(name in self.objective_names for name in ACCURACY_OBJECTIVES))

    def point_function_key(self) -> str:
        """The graph's two switches (its parameters are an input): cached between runs."""
        return (f"spectral={'max_condition_number' in self.objective_names},"
                f"accuracy={any(name in self.objective_names for name in ACCURACY_OBJECTIVES)}")

    @cached_property
    def poses(self) -> NDArray[np.float64]:
        """Sampled workspace poses (M, 6), SI."""
        return self.parameters.workspace.poses()

    def operating_points(self) -> NDArray[np.float64]:
        return self.poses

    @property
    def characteristic_length_m(self) -> float:
        par = self.parameters
        return (par.characteristic_length_mm or par.r_P_mm) * MM

    @property
    def parameter_vector(self) -> NDArray[np.float64]:
        """The function's ``p`` input (SI), packed by name (:data:`PARAMETERS`)."""
        par = self.parameters
        return PARAMETERS.pack({
            "r_P": par.r_P_mm * MM,
            "characteristic_length": self.characteristic_length_m,
            "mass": par.payload_mass_kg,
            "gravity": par.gravity_m_s2,
            "centre_of_mass": np.array(par.centre_of_mass_mm) * MM,
            "actuator_max_error": par.actuator_max_error_um * UM,
            "actuator_covariance": actuator_covariance(np.full(6, par.actuator_sigma_um * UM),
                                                       par.actuator_correlation_groups),
        })

    def shared_inputs(self) -> list[NDArray[np.float64]]:
        return [self.parameter_vector]

    @property
    def _rotation_rows(self) -> list[int]:
        return [3 + "xyz".index(axis) for axis in self.parameters.accuracy_rotation_axes]

    def design_inputs(self, X, xp):
        """The design input ``x`` in SI (m, rad) from the named variables in mm and deg."""
        return DESIGN.columns(X, xp)

    def terms(self, raw, X, xp):
        """Every objective and constraint as terms whose maximum is its value (one source for both paths).

        ``raw`` holds the model outputs over the sampled poses by name (:func:`design_pose_function`),
        ``X`` the variables by name; ``xp`` is :data:`optim.ops.NUMPY` or :data:`optim.ops.CASADI`.
        The numeric path takes the maximum over the terms of each design; the NLP bounds each term.
        """
        par = self.parameters
        lo, hi = np.deg2rad(par.elevation_deg)
        cos_column, sin_column = elevation_columns(par.gravity_direction)
        push, pull = elevation_peaks(xp.column(raw["forces"], cos_column, 2), xp.column(raw["forces"], sin_column, 2),
                                     lo, hi, xp)
        rmin, rmax = par.leg_length_ratio
        rows = self._rotation_rows
        position = slice(0, 3)
        objectives = {
            "max_leg_force_kN": [push * KN, pull * KN],
            "max_condition_number_frobenius": [raw["kappa_F"]],
        }
        if "pose_sigma" in raw:  # the model has the pose errors when an accuracy objective is active
            objectives.update({
                "rms_position_error_um": [xp.rows(raw["pose_sigma"], position) / UM],
                "rms_rotation_error_arcsec": [xp.rows(raw["pose_sigma"], rows) * ARCSEC_PER_RAD],
                "worst_position_error_um": [xp.rows(raw["pose_worst"], position) / UM],
                "worst_rotation_error_arcsec": [xp.rows(raw["pose_worst"], rows) * ARCSEC_PER_RAD],
            })
        constraints = {
            "leg_length_min": [1.0 - raw["length_ratio"] / rmin],
            "leg_length_max": [raw["length_ratio"] / rmax - 1.0],
            "conditioning": [xp.log10(raw["kappa_F"] / par.condition_number_limit)],
            "r_B1_le_r_B2": [X["r_B1_mm"] / X["r_B2_mm"] - 1.0],
            "h_B_le_h_PB": [X["h_B_mm"] / X["h_PB_mm"] - 1.0],
            "alpha_4_le_alpha_3": [X["alpha_4_deg"] / X["alpha_3_deg"] - 1.0],
            "r_B2_le_r_P": [X["r_B2_mm"] / par.r_P_mm - 1.0],
            "alpha_6_le_alpha_5": [X["alpha_6_deg"] / X["alpha_5_deg"] - 1.0],
        }
        return objectives, constraints

    def numeric_objective_terms(self, raw, X):
        """The 2-norm condition number (numeric only, not smooth): the compiled model's ``kappa_2``.

        Computed inside the model (:func:`~optim.problems.platform.spectral_condition`, agreeing with
        ``numpy.linalg.svd`` to 1e-10 relative, tests/test_kappa.py) only when it is an objective;
        singular or undefined poses get ``SINGULAR_CONDITION`` as ``condition_numbers`` gives them.
        """
        if "max_condition_number" not in self.objective_names:
            return {}
        return {"max_condition_number": [checked_condition_numbers(raw["kappa_2"], raw["kappa_F"])]}

    def numeric_objective_outputs(self):
        """κ₂'s terms are the model's ``kappa_2``; its derivative is a function of ``J_h``."""
        return {"max_condition_number": ("kappa_2", ("J_h",))}

    def describe_term(self, name, term, inner, n_terms):
        """``leg 5 (pull)`` for a leg force (push: compression, pull: tension), ``leg 3`` for a length, the pose
        component of an accuracy objective; the Jacobian's measures are the same at every elevation."""
        if name == "max_leg_force_kN":
            return f"leg {inner[0] + 1} ({('push', 'pull')[term]})"
        if name in ("leg_length_min", "leg_length_max"):
            return f"leg {inner[0] + 1}"
        if name in ("rms_position_error_um", "worst_position_error_um"):
            return f"{'xyz'[inner[0]]} error"
        if name in ("rms_rotation_error_arcsec", "worst_rotation_error_arcsec"):
            return f"rotation about {self.parameters.accuracy_rotation_axes[inner[0]]}"
        if name in ("max_condition_number", "max_condition_number_frobenius", "conditioning"):
            return "J_h (the same at every elevation)"
        return super().describe_term(name, term, inner, n_terms)

    def refine_worst_case(self, worst: WorstCase, raw) -> WorstCase:
        """The largest leg force's elevation: where its leg's a cos φ + b sin φ peaks (:func:`peak_elevation`)."""
        if worst.name != "max_leg_force_kN" or worst.point_index is None or worst.location is None:
            return worst
        lo, hi = np.deg2rad(self.parameters.elevation_deg)
        columns = list(elevation_columns(self.parameters.gravity_direction))
        a, b = raw["forces"][0, worst.point_index, worst.inner[0], columns]
        sign = 1.0 if worst.location.term == 0 else -1.0  # the pull term is max −f
        elevation = np.rad2deg(peak_elevation(sign * a, sign * b, lo, hi))
        return worst.with_point(elevation_deg=float(f"{elevation:.12g}"))  # 5.0, not 4.999999999999995

    def undefined_designs(self, raw, objective_terms):
        """A singular Jacobian at some pose: no force distribution, no condition number."""
        singular = ~np.all(np.isfinite(raw["kappa_F"]), axis=1)
        for term in objective_terms.get("max_condition_number", []):
            singular |= ~np.all(np.isfinite(term), axis=1)
        return singular

    # -- uncertain inputs (optim.problem.uncertain) --------------------------------------------

    def uncertain_parameters(self) -> list[UncertainParameter]:
        """The parameters of ``p`` a sensitivity or tolerance study varies, in the config's units.

        ``r_P_mm`` moves the platform joints, and the homogenising length of the Jacobian with them where
        ``characteristic_length_mm`` is null (it is r_P then), as the config changed would. The actuator r.m.s.
        error enters the covariance squared, so it is not declared; its bound ``actuator_max_error_um`` is. With the
        constraint ``r_B2_le_r_P`` on, which :meth:`terms` computes from the configured r_P, r_P is not declared.
        """
        par = self.parameters
        length = (("characteristic_length", 0, MM),) if par.characteristic_length_mm is None else ()
        radius = [] if "r_B2_le_r_P" in self.constraint_names else [
            UncertainParameter("r_P_mm", "mm", par.r_P_mm, PARAMETERS, "r_P", MM, description="platform radius",
                               also=length)]
        return [
            *radius,
            UncertainParameter("payload_mass_kg", "kg", par.payload_mass_kg, PARAMETERS, "mass", 1.0,
                               description="payload mass"),
            UncertainParameter("gravity_m_s2", "m/s²", par.gravity_m_s2, PARAMETERS, "gravity", 1.0,
                               description="gravitational acceleration"),
            *vector_parameters("centre_of_mass_mm", "mm", par.centre_of_mass_mm, PARAMETERS, "centre_of_mass", MM,
                               description="payload centre of mass, platform frame"),
            UncertainParameter("actuator_max_error_um", "µm", par.actuator_max_error_um, PARAMETERS,
                               "actuator_max_error", UM, description="bound on each actuator's length error"),
        ]

    def numeric_objective_output_gradients(self, name, outputs):
        """∂κ₂/∂J_h, a CasADi graph of J_h (:func:`~optim.problems.platform.spectral_condition_gradient`)."""
        if name != "max_condition_number":
            return None
        return {"J_h": spectral_condition_gradient(outputs["J_h"])}

    # -- analysis ----------------------------------------------------------------------------

    def leg_forces_vs_elevation(
        self, design: Mapping[str, float], elevations_deg: NDArray[np.float64], pose: NDArray[np.float64] | None = None
    ) -> NDArray[np.float64]:
        """Leg forces [kN] at a pose (SI, default the zero pose), shape (len(elevations), 6); f > 0 compression."""
        X = {k: np.array([v]) for k, v in design.items()}
        at = np.zeros((1, 6)) if pose is None else np.asarray(pose, dtype=float).reshape(1, 6)
        forces = self.evaluate_points(X, at)["forces"][0, 0]
        phi = np.deg2rad(np.asarray(elevations_deg, dtype=float))[:, None]
        cos_column, sin_column = elevation_columns(self.parameters.gravity_direction)
        return (forces[:, cos_column] * np.cos(phi) + forces[:, sin_column] * np.sin(phi)) * KN

    # -- the machine drawn (optim.problem.geometry) ----------------------------------------------

    def operating_point_specs(self):
        """A pose about the zero pose and an elevation (:data:`.platform_drawing.PLATFORM_OPERATING_POINT`)."""
        return PLATFORM_OPERATING_POINT

    def default_operating_point(self) -> dict[str, float]:
        """The zero pose at the middle of the elevation range."""
        return zero_pose_point(0.5 * sum(self.parameters.elevation_deg))

    def geometry_views(self, design: Mapping[str, float]) -> dict[str, dict[str, float]]:
        """The zero pose at the ends of the elevation range and at 45° (5°, 45°, 88° by default), and the pose and
        elevation of the largest leg force (:meth:`worst_cases`) if ``max_leg_force_kN`` is an objective."""
        lower, upper = self.parameters.elevation_deg
        middle = 45.0 if lower < 45.0 < upper else 0.5 * (lower + upper)
        views = {f"zero pose, elevation {e:g}°": zero_pose_point(e) for e in (lower, middle, upper)}
        worst = self.worst_cases(design).get("max_leg_force_kN") if "max_leg_force_kN" in self.objective_names else None
        if worst is not None and worst.point_index is not None:
            elevation = worst.operating_point.get("elevation_deg", middle)
            views[f"largest leg force: {worst.value:.4g} kN, {worst.term}"] = point_of_pose(
                self.operating_points()[worst.point_index], elevation)
        return views

    def geometry(self, design: Mapping[str, float], operating_point: Mapping[str, float] | None = None):
        """The platform at a pose and elevation: §5.1's joints moved by the inverse kinematics of eq (1), legs
        coloured by the model's forces there (:func:`~optim.problems.platform_drawing.platform_geometry`)."""
        point = self.check_operating_point(operating_point)
        par = self.parameters
        x = np.array([float(design[name]) for name in VARIABLE_NAMES]) * SI_SCALE
        B, P = attachment_points(ca.DM(x), par.r_P_mm * MM)
        pose = pose_of(point)
        forces = self.leg_forces_vs_elevation(dict(zip(VARIABLE_NAMES, x / SI_SCALE, strict=True)),
                                              np.array([point["elevation_deg"]]), pose)[0]
        phi = np.deg2rad(point["elevation_deg"])
        # eq (8) as printed is §3's gravity at 90° − φ (elevation_columns)
        gravity = gravity_direction(phi if par.gravity_direction == "section_3" else np.pi / 2 - phi)
        return platform_geometry(
            np.array(B), np.array(P), float(x[3]), pose, forces, title=f"{self.name}: {pose_text(point)}",
            operating_point=point, centre_of_mass_m=np.array(par.centre_of_mass_mm) * MM,
            gravity=np.array(gravity).ravel(), payload_kN=par.payload_mass_kg * par.gravity_m_s2 * KN)

    def modelling_choices(self) -> dict[str, object]:
        par = self.parameters
        return {
            "gravity_direction_base_frame": GRAVITY_DIRECTION_TEXT[par.gravity_direction],
            "moment_reference_point": "platform centre q; payload centre of mass at R*centre_of_mass_mm",
            "leg_force_sign": "positive = compression (leg pushes the platform)",
            "characteristic_length_mm": self.characteristic_length_m / MM,
            "workspace_sampling": par.workspace.sampling,
            "workspace_poses": int(len(self.poses)),
            "elevation_deg": list(par.elevation_deg),
            "elevation_treatment": "exact maximum of a*cos(phi)+b*sin(phi) over the interval",
            "rotation_convention": "R = Rz(alpha) Ry(beta) Rx(gamma)",
            "b6_reading": "B6 = [r_B2 cos a3, r_B2 sin a3, h_B] (mirror of B5)",
        }

    def analyze(self, design: Mapping[str, float], out_dir) -> dict[str, str]:
        """Leg forces against elevation at the pose of the largest leg force, its leg marked, and at the zero pose
        (Fig 8 of [QTT]): a CSV and a figure each (:mod:`optim.problems.qtt_analysis`)."""
        from optim.problems.qtt_analysis import analyze_leg_forces

        return analyze_leg_forces(self, design, out_dir)
