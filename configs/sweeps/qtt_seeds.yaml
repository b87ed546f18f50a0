# QTT dimensional design: three seeds × two population sizes, on a shorter run.
#   python -m optim sweep configs/sweeps/qtt_seeds.yaml --workers 2
#   python -m optim compare results/sweeps/qtt_seeds
base: ../qtt.yaml
set: {algorithm.termination.n_gen: 60}
grid:
  algorithm.pop_size: [40, 80]
seeds: [1, 2, 3]
