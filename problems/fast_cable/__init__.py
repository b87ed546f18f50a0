"""FAST feed cabin on six (or more) cables: statics over the feed cap, layout design for cable tension.

Zheng Y., Zhu W., Liu X. (2007), "Mechanism design of a wire-driven parallel suspension system for
the feed cabin of FAST", Journal of Huaqiao University (Natural Science) 28(3):345–349 — §1 (the
feed cap and the pointing orientation), §2.2 (statics, eq 1–3: ``Jᵀ F + W = 0``), §3.1 (the example
IRPM6-3R3T layout), §3.3 (the translational trajectory with the orientation held at zero, Fig 5). More
than six cables: the closed-form force distribution of Pott, Bruckmann & Mikelsons (2009) and the improved
one of Pott (2014).

One concept per module, each citing its sections and stating its model and its readings of the paper:

- :mod:`.tensions`: the tension distribution ``S t + w = 0`` (m = 6 unique; m > 6 Pott 2009, Pott 2014).
- :mod:`.feasibility`: whether *any* distribution within [t_min, t_max] holds a pose (an LP per pose, stacked).
- :mod:`.geometry`: the frame, the design variables and the paper's layout, the layout rule for m cables,
  the structure matrix and the wrench, and the point model :func:`cable_function`.
- :mod:`.orientation`: the feed cap, the orientation modes (level, pointing, optimised tilt) and the
  per-pose tilt optimiser.
- :mod:`.problem`: the parameters and :class:`FASTCableProblem` (objectives and constraints as terms).
- :mod:`.analysis`: where a layout fails, the summary and the figures of ``optim analyze``.

Imports run one way: ``tensions`` ← ``geometry`` ← ``orientation`` ← ``problem`` → ``analysis`` (which
imports nothing of the package); ``tensions`` ← ``feasibility`` ← ``problem``. What the model gives for the
paper's layout and for others is pinned by tests/test_fast_cable.py and tests/test_cable_feasibility.py, not
stated in docstrings.
"""

from .analysis import NEGATIVE_TOLERANCE_KN, cap_map_figure, describe_failures, failure_regions, fig5_figure
from .feasibility import HIGHS_TOLERANCE, MARGIN_TOLERANCE, POSES_PER_LP, Distribution, max_margin_distribution
from .geometry import (
    DEG,
    FAST_APERTURE_RADIUS_M,
    FAST_REFLECTOR_RADIUS_M,
    LAYOUT,
    PAPER_LAYOUT,
    PARAMETERS,
    SI_SCALE,
    VARIABLE_NAMES,
    VARIABLES,
    anchor_angles_deg,
    axis_rotation,
    cable_function,
    cable_pairs,
    group_sizes,
    layout_points,
    segment_distance,
)
from .orientation import (
    ORIENTATIONS,
    TILT_PARAMETERS,
    Orientation,
    TiltOptimiser,
    Trajectory,
    cap_grid,
    cap_positions,
    pointing_axes,
)
from .problem import KN, Analysis, FASTCableParameters, FASTCableProblem
from .tensions import EQUILIBRIUM_TOLERANCE, closed_form, improved_closed_form

__all__ = [
    "DEG", "EQUILIBRIUM_TOLERANCE", "FAST_APERTURE_RADIUS_M", "FAST_REFLECTOR_RADIUS_M", "HIGHS_TOLERANCE", "KN",
    "LAYOUT", "MARGIN_TOLERANCE", "NEGATIVE_TOLERANCE_KN", "ORIENTATIONS", "PAPER_LAYOUT", "PARAMETERS",
    "POSES_PER_LP", "SI_SCALE", "TILT_PARAMETERS", "VARIABLES", "VARIABLE_NAMES", "Analysis", "Distribution",
    "FASTCableParameters", "FASTCableProblem", "Orientation", "TiltOptimiser", "Trajectory", "anchor_angles_deg",
    "axis_rotation", "cable_function", "cable_pairs", "cap_grid", "cap_map_figure", "cap_positions", "closed_form",
    "describe_failures", "failure_regions", "fig5_figure", "group_sizes", "improved_closed_form", "layout_points",
    "max_margin_distribution", "pointing_axes", "segment_distance",
]
