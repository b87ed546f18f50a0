# QTT leg cross-sections (RAA 23:095022 §4.2, §5.2): with the geometry fixed, choose the equivalent
# diameters of the leg pairs 1-2, 3-4, 5-6 to maximise the mean stiffness index over the workspace
# and elevation (eq 19) for the least leg mass (eq 20), within the allowable stress and Euler buckling.
#   python -m optim run configs/qtt_section.yaml
#   python -m optim analyze configs/qtt_section.yaml --out results/qtt_section/maps
#   python -m optim analyze configs/qtt_section.yaml --against configs/qtt_traditional.yaml --out results/compare
problem:
  name: qtt_section
  parameters:
    geometry:
      type: modified                    # the QTT platform of §5.1 ...
      design:                           # ... with Table 3's dimensions
        r_B1_mm: 2709.15
        r_B2_mm: 2885.22
        h_B_mm: 1280.37
        h_PB_mm: 2038.96
        alpha_1_deg: 5.0
        alpha_2_deg: 37.4
        alpha_3_deg: 59.1
        alpha_4_deg: 39.0
        alpha_5_deg: 58.6
        alpha_6_deg: 63.6
      design_from: null                 # or 'results/qtt/run-…/pareto.csv#row=N' to chain the two stages
      r_P_mm: 1555.0
    payload_mass_kg: 4000.0
    gravity_m_s2: 9.8
    elevation_deg: [5.0, 88.0]
    elevation_nodes: 8                  # Gauss-Legendre nodes for the elevation mean of eq (19)
    workspace:                          # Table 1, a 3-point grid on each of the five axes (243 poses)
      sampling: grid
      points_per_axis: 3
    material:                           # E (eq 11), ρ (eq 20), [σ] (§5.2.1): not in the paper; structural steel,
                                        # not fitted to Figs 9-10 (the stiffness scales with E, the mass with ρ)
      youngs_modulus_GPa: 210.0
      density_kg_m3: 7850.0
      allowable_stress_MPa: 160.0
    wall_ratio: 0.5                     # solid equivalent section (eq 11); < 0.5 for a tube
    buckling: {enabled: true, safety_factor: 3.0, effective_length_factor: 1.0}
    stiffness_rotation_length_mm: 1.0   # X in mm and rad, as the paper's kN/mm
  variables:
    d1_mm: [30.0, 150.0]
    d2_mm: [30.0, 150.0]
    d3_mm: [30.0, 150.0]
  objectives: [mean_stiffness_kN_per_mm, mass_kg]
  reference_design: {d1_mm: 75.72, d2_mm: 111.42, d3_mm: 88.31}   # §5.2.2
  # a fixed box for the hypervolume (history.csv, run.json, compare): ideal → 0, nadir → 1, reference
  # point 10 % beyond the nadir; every run of this config is measured alike, so runs compare by it
  hypervolume_bounds:
    ideal: {mean_stiffness_kN_per_mm: 2800, mass_kg: 150}
    nadir: {mean_stiffness_kN_per_mm: 150, mass_kg: 2200}

algorithm:
  name: nsga2
  pop_size: 60
  termination: {n_gen: 60}
  seed: 1

output:
  root: results
  progress_every: 10
