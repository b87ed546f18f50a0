# The three solvers on the same QTT objectives (leg force, Frobenius condition measure).
#   python -m optim sweep configs/sweeps/solvers.yaml --workers 2
#   python -m optim compare results/sweeps/solvers/*seed=1
base: ../qtt_nlp.yaml
cases:
  - {algorithm: {name: nsga2, pop_size: 100, termination: {n_gen: 200}}}
  - {algorithm: {name: nlp, n_levels: 20, multistart: 4}}
  - {algorithm: {name: hybrid, pop_size: 40, termination: {n_gen: 100}}}
seeds: [1]
