# QTT dimensional design solved by the ε-constraint method with IPOPT (exact CasADi derivatives).
# Same model as configs/qtt.yaml; the condition number is the smooth Frobenius measure
# ‖J‖_F‖J⁻¹‖_F/6 (the 2-norm one is not differentiable), so that NSGA-II, NLP and hybrid can be
# compared on the same objectives (configs/qtt.yaml with
# --set 'problem.objectives=[max_leg_force_kN, max_condition_number_frobenius]', configs/qtt_hybrid.yaml).
#   python -m optim run configs/qtt_nlp.yaml
problem:
  name: qtt
  parameters:
    r_P_mm: 1555.0
    payload_mass_kg: 4000.0
    gravity_m_s2: 9.8
    elevation_deg: [5.0, 88.0]
    workspace: {sampling: corners, include_centre: true}   # Table 1 box, 2^5 corners + centre
    condition_number_limit: 1000.0
  objectives: [max_leg_force_kN, max_condition_number_frobenius]
  constraints: {r_B2_le_r_P: false, alpha_6_le_alpha_5: false}
  reference_design:           # Table 3; also the first starting point of the NLP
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
  name: nlp
  primary_objective: max_leg_force_kN   # minimised; the condition measure is held ≤ ε
  n_levels: 20                          # ε levels from the nadir to the ideal
  multistart: 4                         # Latin-hypercube starts for each individual optimum (with 0 to 3 the force
                                        # optimum is missed: hypervolume 0.256 against 0.883)
  seed: 1
  tol: 1.0e-8
  max_iter: 60                          # IPOPT iterations per subproblem: every solve that converges here needs ≤ 43
  multistart_max_iter: 40               # ... and each Latin-hypercube start that converges ≤ 31; the 4th never does, for
                                        # either objective (it heads for a singular platform: 15 876 kN and a condition
                                        # measure of 550 after 400 iterations), so it is given up at 40 (same front)
  feasibility_margin: 1.0e-7
  options: {}                           # any IPOPT option, e.g. {hessian_approximation: limited-memory}
  compile_derivatives: true             # IPOPT's Hessian of the Lagrangian and constraint Jacobian as C: the same front to
                                        # the bit in 6.8 s instead of 16 s on two cores, once compiled (the first run, about
                                        # 25 s more) and cached (~/.cache/optim/jit; OPTIM_JIT=0 evaluates in CasADi's VM)

output:
  root: results
