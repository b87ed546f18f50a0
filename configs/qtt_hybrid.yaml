# QTT dimensional design: NSGA-II explores, then IPOPT polishes 16 points spread along its front
# (minimise each objective in turn with the other held at or below the point's value). Same model and objectives
# as configs/qtt_nlp.yaml (the smooth Frobenius condition measure). run.json records the
# hypervolume before and after polishing against one reference point; polish.csv has every solve.
#   python -m optim run configs/qtt_hybrid.yaml
problem:
  name: qtt
  parameters:
    r_P_mm: 1555.0
    payload_mass_kg: 4000.0
    gravity_m_s2: 9.8
    elevation_deg: [5.0, 88.0]
    workspace: {sampling: corners, include_centre: true}
    condition_number_limit: 1000.0
  objectives: [max_leg_force_kN, max_condition_number_frobenius]
  constraints: {r_B2_le_r_P: false, alpha_6_le_alpha_5: false}
  reference_design:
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
  # a fixed box for the hypervolume (history.csv, run.json, compare): ideal → 0, nadir → 1, reference
  # point 10 % beyond the nadir; every run of this config is measured alike, so runs compare by it
  hypervolume_bounds:
    ideal: {max_leg_force_kN: 15.5, max_condition_number: 1.75, max_condition_number_frobenius: 1.05}
    nadir: {max_leg_force_kN: 19.5, max_condition_number: 2.6, max_condition_number_frobenius: 1.3}

algorithm:
  name: hybrid
  pop_size: 40                # the front has ≤ pop_size points (38 here)
  termination: {n_gen: 100}
  seed: 1
  polish_points: 16           # polish 16 of the front's points, spread along it: hypervolume 0.8799 in 4.7 s on two
                              # cores; every point (null) gives 0.8842 in 9.1 s; NSGA-II 100 × 800 gives 0.8754 in
                              # 7.5 s (optim bench, BENCHMARKS.md)
  polish:
    tol: 1.0e-8
    max_iter: 200
    feasibility_margin: 1.0e-7
    options: {mu_init: 1.0e-4}  # each start is a feasible front point already: a small first barrier parameter
                                # takes 16 iterations per solve instead of 28, to the same optima (hypervolume
                                # 0.884248 for both when every point is polished)
    compile_derivatives: true # IPOPT's Hessian and Jacobian as cached C (shared with qtt_nlp.yaml's): the same front to
                              # the bit, 16-18 s instead of 40-53 s; the first run compiles for about 25 s

output:
  root: results
  progress_every: 20
