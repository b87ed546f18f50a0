"""The Examples of the public API's docstrings run as written: each module's doctests pass, and it has some.

The API reference (docs/reference/api.md) renders these docstrings; an example that no longer runs, or
prints other numbers than it shows, fails here. To cover a module, add it to :data:`MODULES`.
"""

from __future__ import annotations

import doctest
import importlib

import pytest

#: the modules whose docstrings' Examples are run (the public contract and API)
MODULES = (
    "optim.api",
    "optim.api_uncertainty",
    "optim.inputs",
    "optim.problem.base",
    "optim.problem.evaluation",
    "optim.problem.geometry",
    "optim.problem.margins",
    "optim.problem.model",
    "optim.problem.robust",
    "optim.problem.specs",
    "optim.problem.uncertain",
    "optim.problem.worst_cases",
    "optim.sensitivity",
    "optim.timing",
)


@pytest.mark.parametrize("name", MODULES)
def test_the_examples_of_the_docstrings_pass(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} fail (printed above)"
