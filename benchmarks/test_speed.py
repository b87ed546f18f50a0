"""pytest-benchmark suite: `python -m pytest benchmarks/ --benchmark-only` (timings, never pass/fail).

The same measurements as `python -m optim bench`, for pytest-benchmark's statistics and history.
"""

from __future__ import annotations

import pytest

from optim.bench import qtt_elementwise, random_designs
from problems.qtt import QTTDimensionalProblem
from problems.qtt_section import QTTSectionProblem


@pytest.fixture(scope="module")
def qtt():
    return QTTDimensionalProblem()


def test_qtt_batch(benchmark, qtt):
    X = random_designs(qtt, 100)
    benchmark(qtt.evaluate, X)


def test_qtt_elementwise_loop(benchmark, qtt):
    X = random_designs(qtt, 2)
    benchmark(qtt_elementwise, qtt, X)


def test_qtt_section_batch(benchmark):
    problem = QTTSectionProblem()
    X = random_designs(problem, 100)
    benchmark(problem.evaluate, X)
