# A traditional symmetric 6-6 Stewart platform for the QTT payload, to compare with the modified
# platform (RAA 23:095022 §6). The paper compares with Tianma's 65 m platform without giving its
# geometry, so this one is a documented stand-in: the same mobile-platform radius (1555 mm),
# payload, workspace and platform height as Table 3, a base ring of 2700 mm (Table 3's r_B1),
# joint pairs 20° apart on both rings, and one diameter for all legs chosen so that the six legs
# weigh what the modified platform's §5.2.2 legs weigh (807.5 kg): 89.5 mm.
#   python -m optim analyze configs/qtt_section.yaml --against configs/qtt_traditional.yaml --out results/compare
problem:
  name: qtt_section
  parameters:
    geometry:
      type: traditional
      base_radius_mm: 2700.0
      platform_radius_mm: 1555.0
      base_separation_deg: 20.0
      platform_separation_deg: 20.0
      height_mm: 2038.96
    payload_mass_kg: 4000.0
    gravity_m_s2: 9.8
    elevation_deg: [5.0, 88.0]
    elevation_nodes: 8
    workspace: {sampling: grid, points_per_axis: 3}
    material: {youngs_modulus_GPa: 210.0, density_kg_m3: 7850.0, allowable_stress_MPa: 160.0}
    wall_ratio: 0.5
    buckling: {enabled: true, safety_factor: 3.0, effective_length_factor: 1.0}
    stiffness_rotation_length_mm: 1.0
  variables:
    d1_mm: [30.0, 150.0]
    d2_mm: [30.0, 150.0]
    d3_mm: [30.0, 150.0]
  objectives: [mean_stiffness_kN_per_mm, mass_kg]
  reference_design: {d1_mm: 89.5, d2_mm: 89.5, d3_mm: 89.5}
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
