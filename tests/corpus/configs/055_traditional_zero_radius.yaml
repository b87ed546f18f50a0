# corpus: traditional geometry with a zero base radius
problem:
  name: qtt_section
  parameters:
    geometry:
      type: traditional
      base_radius_mm: 0.0
      platform_radius_mm: 1555.0
      base_separation_deg: 20.0
      platform_separation_deg: 20.0
      height_mm: 2038.96
    payload_mass_kg: 4000.0
    gravity_m_s2: 9.8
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
    d1_mm: 89.5
    d2_mm: 89.5
    d3_mm: 89.5
algorithm:
  name: nsga2
  pop_size: 60
  termination:
    n_gen: 60
  seed: 1
output:
  root: results
