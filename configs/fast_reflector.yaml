# FAST active reflector (Tang, Wang & Wang 2003, ChJAA 3(5) §5): the side length of the hexagonal
# spherical panels, each carried by a 3-PSS mechanism with a passive leg, against the RMS error of
# fitting the 300 m paraboloid and the number of panels (= actuators) to cover the aperture.
#   python -m optim run configs/fast_reflector.yaml
#   python -m optim run configs/fast_reflector.yaml --set 'algorithm={name: nlp, n_levels: 10}'
#   python -m optim analyze configs/fast_reflector.yaml --out results/fast_reflector/figures
# The self-consistent model: every panel is where its 3-PSS puts it, in 1D and in 2D alike. The paper's
# own count fixes where the supports are: a union driven plate carries one link of each of the three panels
# meeting at a node, so there are as many actuators as panels (§2); only the hexagons' corners are shared by
# three panels, so the supports point at corners and M is measured to the corner, r = sl - M, as eq (29)
# prints it. The 2D error is taken over the panel as the mechanism places it (eq 30-37). Under this model
# the paper's figures do not come out: at sl = 7.5 m the 1D RMS is 5.00 mm (Fig 7: 3.75 mm), the 2D is
# below the 1D (x0.59; §5.2.4: above), and the largest side length meeting 3.75 mm is 6.56 m in 1D and
# 8.39 m in 2D (Fig 9, §6: below 7.0 m).
# configs/fast_reflector_paper.yaml takes the two readings under which they do (3.67 mm, x1.32, 6.67 m);
# problems/fast_reflector/readings.py explains both, and the README tabulates them.
problem:
  name: fast_reflector
  parameters:
    sphere_radius_m: 300.0          # K, the base sphere (FAST)
    focal_ratio: 0.467              # f/K: eq (18); the text says 0.476, FAST as built 0.4611 (0.467 puts the
                                    # 300 m rim on the sphere; the RMS changes by ≤ 3.5 % between the three)
    aperture_diameter_m: 300.0      # panel centres over 0 ... 150 m of the meridian; the panel count's cap
    edge_margin_m: 0.5              # M of eq (29): r = sl - M
    edge_margin_to: corner          # M to the hexagon's corner, where the supports point (§2: three panels share
                                    # each union node): r = sl - M, eq (29) as printed; side: r = sqrt(3)/2 sl - M
    arc_position: mechanism         # 2D: the panel where its 3-PSS puts it (eq 30-33), as the 1D; through_supports:
                                    # an arc through the paraboloid points at +-r (Fig 5a, eq 36), not a pose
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
                                    # largest side length meeting 3.75 mm is 8.39 m in 2D (6.56 m with rms_1d_mm)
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
  reference_design: {side_length_m: 7.5}   # §5.1.5: the paper reads 3.75 mm (1D) at 7.5 m; here 5.00 mm
  # a fixed box for the hypervolume (history.csv, run.json, compare): ideal → 0, nadir → 1, reference
  # point 10 % beyond the nadir; every run of this config is measured alike, so runs compare by it
  hypervolume_bounds:
    ideal: {rms_2d_mm: 0.5, n_panels: 280}
    nadir: {rms_2d_mm: 6, n_panels: 1850}

algorithm:
  name: nsga2
  pop_size: 40
  termination: {n_gen: 40}
  seed: 1

output:
  root: results
  progress_every: 10
