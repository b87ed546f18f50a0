# corpus: zero gravity
problem:
  name: qtt_section
  parameters:
    geometry:
      type: modified
      design:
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
      design_from: null
      r_P_mm: 1555.0
    payload_mass_kg: 4000.0
    gravity_m_s2: 0.0
    elevation_deg:
    - 5.0
    - 88.0
    elevation_nodes: 8
    workspace:
      sampling: grid
      points_per_axis: 3
    material:
      youngs_modulus_GPa: 210.0
      density_kg_m3: 7850.0
      allowable_stress_MPa: 160.0
    wall_ratio: 0.5
    buckling:
      enabled: true
      safety_factor: 3.0
      effective_length_factor: 1.0
    stiffness_rotation_length_mm: 1.0
  variables:
    d1_mm:
    - 30.0
    - 150.0
    d2_mm:
    - 30.0
    - 150.0
    d3_mm:
    - 30.0
    - 150.0
  objectives:
  - mean_stiffness_kN_per_mm
  - mass_kg
  reference_design:
    d1_mm: 75.72
    d2_mm: 111.42
    d3_mm: 88.31
algorithm:
  name: nsga2
  pop_size: 60
  termination:
    n_gen: 60
  seed: 1
output:
  root: results
  progress_every: 10
