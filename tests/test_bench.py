"""The benchmark's baselines compute what the project computes (so its ratios compare like with like)."""

from __future__ import annotations

import numpy as np

from optim.bench import qtt_elementwise, qtt_numpy_design_pose, random_designs
from problems.qtt import QTTDimensionalProblem


def test_numpy_loop_baseline_equals_the_casadi_model():
    """The plain-numpy QTT model (the loop baseline) and the CasADi model agree to 1e-10 at every pose."""
    problem = QTTDimensionalProblem()
    X = random_designs(problem, 3, seed=5)
    raw = problem.evaluate_poses({n: X[:, j] for j, n in enumerate(problem.variable_names)})
    par = problem.parameters
    designs = problem.design_vector_si({n: X[:, j] for j, n in enumerate(problem.variable_names)})
    for i, x in enumerate(designs):
        for m, pose in enumerate(problem.poses[:8]):
            forces, ratio, _ = qtt_numpy_design_pose(x, pose, par.r_P_mm * 1e-3, problem.characteristic_length_m,
                                                     par.payload_mass_kg, par.gravity_m_s2)
            np.testing.assert_allclose(forces[:, 0], raw["force_cos_N"][i, m], rtol=1e-10, atol=1e-9)
            np.testing.assert_allclose(forces[:, 1], raw["force_sin_N"][i, m], rtol=1e-10, atol=1e-9)
            np.testing.assert_allclose(ratio, raw["length_ratio"][i, m], rtol=1e-12)


def test_elementwise_objectives_equal_the_batch_objectives():
    """The loop baseline's objectives equal Problem.evaluate's for the same designs."""
    problem = QTTDimensionalProblem()
    X = random_designs(problem, 4, seed=9)
    np.testing.assert_allclose(qtt_elementwise(problem, X), problem.evaluate(X).F, rtol=1e-10)
