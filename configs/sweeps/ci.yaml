# The regression gate of CI (.ci/run): a short QTT run, three seeds, compared with the committed
# baseline in tests/baselines/qtt_ci. Refresh the baseline deliberately (README, "Regression gate").
base: ../qtt.yaml
set: {algorithm.pop_size: 40, algorithm.termination.n_gen: 40}
seeds: [1, 2, 3]
