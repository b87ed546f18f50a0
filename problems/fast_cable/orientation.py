"""The feed cap and the cabin's orientation over it: the poses a FAST cable layout must hold.

Zheng Y., Zhu W., Liu X. (2007), "Mechanism design of a wire-driven parallel suspension system for
the feed cabin of FAST", Journal of Huaqiao University (Natural Science) 28(3):345–349 — §1 (the feed
cap: a sphere of radius 160 m, Za ∈ [0°, 60°], Az ∈ [0°, 360°); the cabin axis pointing at the sphere
centre), §2.3 (type (4): a secondary rotation stage in the cabin), §3.3 (the trajectory simulated with the
orientation held at zero, Fig 5).

Model
-----
The feed (the cabin reference point P) sits at ``(−ρ sin Za cos Az, −ρ sin Za sin Az, −ρ cos Za)`` about
the sphere centre (§1; :func:`cap_positions`), sampled on a (Za, Az) grid with the pole once
(:func:`cap_grid`). Every orientation is written as the cabin axis ``n = (n_x, n_y, √(1 − n_x² − n_y²))``
and the smallest rotation taking z to n (:func:`.geometry.axis_rotation`), smooth in (n_x, n_y). Three
orientation modes:

- ``level``: R = I, n = (0, 0) (§3.3).
- ``pointing``: the cabin axis points at the sphere centre, Z-Y-Z Euler angles (Az, Za, −Az) (§1),
  R = Rz(Az)·Ry(Za)·Rz(−Az), i.e. n = (sin Za cos Az, sin Za sin Az) (:func:`pointing_axes`).
- ``optimised`` (not in the paper): per pose, the tilt of the cabin axis (no twist about it) within
  ``tilt_limit_deg`` of the vertical that maximises the smallest tension, solved by a small IPOPT problem
  per pose (:class:`TiltOptimiser`); the remaining pointing would be done by a secondary rotation stage
  (§2.3 type (4)).
"""

from __future__ import annotations

import math
from typing import Literal

import casadi as ca
import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator

from optim import interrupts
from optim.inputs import Struct
from optim.schema import Float, Int, Range, StrictModel

from .geometry import DEG, LAYOUT, PARAMETERS

#: the orientation modes (see the module docstring)
Orientation = Literal["level", "pointing", "optimised"]
ORIENTATIONS: tuple[str, ...] = ("level", "pointing", "optimised")


class Trajectory(StrictModel):
    """The feed cap (§1): a sphere of radius 160 m about O, Za ∈ [0°, 60°], Az ∈ [0°, 360°)."""

    sphere_radius_m: Float = Field(default=160.0, gt=0, description="radius of the feed cap (§1)")
    sphere_centre_m: tuple[Float, Float, Float] = Field(
        default=(0.0, 0.0, 0.0), description="centre of the feed sphere in OXYZ; the paper's origin")
    zenith_deg: Range = Field(default=(0.0, 60.0), description="zenith-angle range Za (§1)")
    zenith_points: Int = Field(default=7, ge=1, le=181, description="Za samples, evenly spaced, ends included")
    azimuth_points: Int = Field(default=24, ge=1, le=720, description="Az samples per Za ring, evenly over 360°")

    @field_validator("zenith_deg")
    @classmethod
    def _zenith(cls, value: tuple[float, float]) -> tuple[float, float]:
        if not (0.0 <= value[0] and value[1] < 90.0):
            raise ValueError("expected [lower, upper] within [0, 90)")
        return value


def cap_grid(zenith_deg: NDArray[np.float64], azimuth_deg: NDArray[np.float64]):
    """(Za, Az) pairs [deg] of a grid, the pole Za = 0 once (at Az = 0)."""
    za, az = [], []
    for z in zenith_deg:
        for a in ([0.0] if abs(z) < 1e-12 else azimuth_deg):
            za.append(float(z))
            az.append(float(a))
    return np.array(za), np.array(az)


def cap_positions(trajectory: Trajectory, za_deg, az_deg) -> NDArray[np.float64]:
    """Feed positions (M, 3) [m], §1: X = −ρ sin Za cos Az, Y = −ρ sin Za sin Az, Z = −ρ cos Za (about the centre)."""
    za, az = np.deg2rad(za_deg), np.deg2rad(az_deg)
    rho = trajectory.sphere_radius_m
    offset = np.column_stack([-np.sin(za) * np.cos(az), -np.sin(za) * np.sin(az), -np.cos(za)]) * rho
    return offset + np.array(trajectory.sphere_centre_m)


def pointing_axes(za_deg, az_deg) -> NDArray[np.float64]:
    """(n_x, n_y) of the cabin axis pointing at the sphere centre: Z-Y-Z Euler (Az, Za, −Az), §1."""
    za, az = np.deg2rad(za_deg), np.deg2rad(az_deg)
    return np.column_stack([np.sin(za) * np.cos(az), np.sin(za) * np.sin(az)])


#: the tilt optimiser's IPOPT parameter: one layout (SI), one feed position [m] and the model's ``p``
TILT_PARAMETERS = Struct("par", {"layout": LAYOUT.size, "position": 3, "p": PARAMETERS.size})


class TiltOptimiser:
    """Per pose, the cabin tilt within a limit that maximises the smallest tension (IPOPT, built once).

    ``max s  s.t.  t_i(n) / (m g) ≥ s,  n_x² + n_y² ≤ sin²(tilt limit)`` with t from the same
    :func:`cable_function`; poses are solved in order, each warm-started from the previous solution.
    """

    def __init__(self, function: ca.Function, n_cables: int, tilt_limit_deg: float, weight: float) -> None:
        v = ca.MX.sym("v", 3)  # n_x, n_y, s
        par = ca.MX.sym("par", TILT_PARAMETERS.size)
        given = TILT_PARAMETERS.unpack(par)
        tensions = function(given["layout"], ca.vertcat(given["position"], v[0], v[1]), given["p"])[0]
        self.weight = weight
        g = ca.vertcat(tensions / weight - v[2], v[0] ** 2 + v[1] ** 2)
        self.solver = ca.nlpsol("fast_cable_tilt", "ipopt", {"x": v, "p": par, "f": -v[2], "g": g}, {
            "ipopt.print_level": 0, "ipopt.sb": "yes", "print_time": False, "ipopt.tol": 1e-9,
            "ipopt.max_iter": 200})
        self._tension = ca.Function("tension", [v, par], [tensions / weight])
        self.lbg = np.r_[np.zeros(n_cables), 0.0]
        self.ubg = np.r_[np.full(n_cables, np.inf), math.sin(tilt_limit_deg * DEG) ** 2]
        self.bound = math.sin(tilt_limit_deg * DEG)

    def least_tension(self, axis: NDArray[np.float64], par: NDArray[np.float64]) -> float:
        """The smallest tension over m g at an axis (−inf where the statics are singular)."""
        value = float(np.min(np.array(self._tension(np.r_[axis, 0.0], par))))
        return value if np.isfinite(value) else -np.inf

    def solve(self, x_si: NDArray[np.float64], positions: NDArray[np.float64], p: NDArray[np.float64]):
        """Axes (M, 2) and IPOPT return statuses for one layout over the positions (M, 3)."""
        axes, statuses = np.zeros((len(positions), 2)), []
        start = np.zeros(2)
        lbx, ubx = [-self.bound, -self.bound, -np.inf], [self.bound, self.bound, np.inf]
        for k, position in enumerate(positions):
            # every step calls into CasADi (the tensions' Function and their DM as well as the IPOPT solve): a
            # Ctrl-C inside any of them is a stop, however CasADi returns it (Python 3.13: a SystemError whose
            # cause is the KeyboardInterrupt, also from DM.__array__)
            with interrupts.native_call():
                par = TILT_PARAMETERS.pack({"layout": x_si, "position": position, "p": p})
                candidates = [start, np.zeros(2)]
                s0 = self.least_tension(start, par)
                sol = self.solver(x0=np.r_[start, s0 if np.isfinite(s0) else 0.0], p=par, lbx=lbx, ubx=ubx,
                                  lbg=self.lbg, ubg=self.ubg)
                status = str(self.solver.stats().get("return_status", "unknown"))
                statuses.append(status)
                solution = np.array(sol["x"]).ravel()[:2]
                if np.all(np.isfinite(solution)) and solution @ solution <= self.bound ** 2 * (1 + 1e-9):
                    candidates.insert(0, solution)
                # keep the best admissible candidate: IPOPT's answer, the warm start or the level cabin
                values = [self.least_tension(c, par) for c in candidates]
                best = candidates[int(np.argmax(values))]
            axes[k] = best
            start = best
        return axes, statuses
