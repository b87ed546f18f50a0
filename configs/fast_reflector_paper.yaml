# FAST active reflector under the paper's reading (Tang, Wang & Wang 2003, ChJAA 3(5) §5): the same
# problem as configs/fast_reflector.yaml (panel side length against the RMS fitting error and the panel
# count) with the two readings under which the paper's published figures come out.
#   python -m optim analyze configs/fast_reflector_paper.yaml --out results/fast_reflector_paper/figures
#   python -m optim run configs/fast_reflector_paper.yaml
# What it reads differently from the default, and why:
# - edge_margin_to: side. §5.1.5 calls M "the distance from the movable platform edge to the reflector unit
#   edge"; read as the hexagon's side (the supports towards the sides' midpoints), r = sqrt(3)/2 sl - M
#   instead of eq (29)'s printed r = sl - M. The 1D RMS at 7.5 m then comes out 2.2 % below Fig 7's 3.75 mm
#   (3.67 mm; the default's 5.00 mm is 33 % above it). But a side's midpoint is shared by two panels, not
#   three, so the union plates of §2 could not give as many actuators as panels.
# - arc_position: through_supports. The 2D error is taken over an arc of radius K through the paraboloid
#   points C_1, C_2 a platform radius r either side of the centre: the closed region of Fig 5a and eq (36).
#   Its mean thickness is 4/3 of the 1D error, so the 2D lies above the 1D (x1.32, §5.2.4) and meets
#   3.75 mm only below 6.67 m (Fig 9, §6: below 7.0 m). No pair of the mechanism's supports lies at +-r in
#   the section, so this arc is not a pose of the mechanism: the 2D places the panel by it, the 1D by the
#   mechanism's three supports, though eq (30) says both use the same pose.
# Numbers (python -m optim analyze configs/fast_reflector_paper.yaml): 1D RMS 3.67 mm at 7.5 m, 1D limit
# 7.58 m (7.5 m meets 3.75 mm, §6); 2D/1D = 1.32 at every side length; 2D limit 6.67 m. Every other key is
# the default's; problems/fast_reflector/readings.py explains both readings, and the README tabulates them.
problem:
  name: fast_reflector
  parameters:
    sphere_radius_m: 300.0          # K, the base sphere (FAST)
    focal_ratio: 0.467              # f/K: eq (18); the text says 0.476, FAST as built 0.4611 (0.467 puts the
                                    # 300 m rim on the sphere; the RMS changes by ≤ 3.5 % between the three)
    aperture_diameter_m: 300.0      # panel centres over 0 ... 150 m of the meridian; the panel count's cap
    edge_margin_m: 0.5              # M of eq (29)
    edge_margin_to: side            # the paper's reading: M to the hexagon's side ("to the reflector unit edge"),
                                    # r = sqrt(3)/2 sl - M; the default corner: r = sl - M as eq (29) prints it
    arc_position: through_supports  # the paper's reading: the 2D arc through the section's supports at +-r on the
                                    # paraboloid (Fig 5a, eq 36); the default mechanism: where the 3-PSS puts it
    base_radius_ratio: 1.0          # R = r (eq 29)
    link_length_ratio: 0.5          # r = 2l (eq 29); the fitting error hardly depends on l (≈ 1e-4 mm)
    design_variables: [side_length_m]   # add edge_margin_m to optimise M too (then prefer error_span: panel)
    support_deviation: meridian     # ΔK at the supports' meridian projections (the paper's planar §5); or spatial
    error_span: supports            # 2D error between C_1 and C_2 (eq 36); or panel (the whole section)
    panel_weighting: profile        # panel centres uniform along the meridian; or area (every panel of the cap)
    input_error:                    # the composite RMS (eq 28, §5.2.3)
      max_mm: 1.0                   # δz_max
      model: worst_case             # per panel the worst of the 8 sign patterns; or all_equal (δz = [1, 1, 1] mm)
    max_stroke_mm: 700.0            # actuator travel from the base sphere (the largest |ΔK| is 654 mm)
    requirement_mm: 3.75            # 5 GHz: λ/16
    requirement_measure: rms_2d_mm  # used by the meets_requirement constraint (off below): with it on, the
                                    # largest side length meeting 3.75 mm is 6.67 m in 2D (7.58 m with rms_1d_mm)
    panel_nodes: 24                 # Gauss-Legendre nodes over the panel centres
    ray_nodes: 32                   # Gauss-Legendre nodes over a panel's section (2D error)
    newton_iterations: 4            # forward kinematics (eq 8); 2 already reach 1e-12 m
    fk_tolerance_m: 1.0e-9
    smoothing_mm: 0.01              # the smooth |x| and max (bias <= 0.01 mm)
    analysis_side_lengths_m: [4.0, 10.0, 0.25]   # rms.csv: start, stop, step
  variables:
    side_length_m: [4.0, 10.0]      # Figs 7 and 9
  objectives: [rms_2d_mm, n_panels] # or rms_1d_mm, rms_1d_composite_mm, rms_2d_composite_mm
  constraints:
    actuator_stroke: true
    forward_kinematics: true
    meets_requirement: false        # true: requirement_measure <= requirement_mm
  reference_design: {side_length_m: 7.5}   # §5.1.5: the paper reads 3.75 mm (1D) at 7.5 m; here 3.67 mm
  # a fixed box for the hypervolume (history.csv, run.json, compare): ideal → 0, nadir → 1, reference
  # point 10 % beyond the nadir; every run of this config is measured alike, so runs compare by it
  hypervolume_bounds:
    ideal: {rms_2d_mm: 1, n_panels: 280}
    nadir: {rms_2d_mm: 9, n_panels: 1850}

algorithm:
  name: nsga2
  pop_size: 40
  termination: {n_gen: 40}
  seed: 1

output:
  root: results
  progress_every: 10
