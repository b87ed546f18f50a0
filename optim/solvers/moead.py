"""MOEA/D with constraints for the population loop (:mod:`optim.solvers.moea`), imported only when MOEA/D runs.

- MOEA/D: Zhang & Li (2007), IEEE TEC 11(6):712–731; pymoo's batch variant (``ParallelMOEAD``), with Deb's
  feasibility rule in the replacement (:class:`ConstrainedMOEAD`).

pymoo's MOEA/D module imports ``scipy.spatial`` (a quarter of a second), which no other algorithm needs: a default
NSGA-II run does not pay it before its first generation.
"""

from __future__ import annotations

import numpy as np
from pymoo.algorithms.moo.moead import ParallelMOEAD
from scipy.spatial.distance import cdist


def decomposition(name: str):
    """MOEA/D's scalarisation; None lets pymoo choose (Tchebicheff for 2 objectives, PBI for more)."""
    if name == "tchebicheff":
        from pymoo.decomposition.tchebicheff import Tchebicheff

        return Tchebicheff()
    if name == "pbi":
        from pymoo.decomposition.pbi import PBI

        return PBI()
    if name == "weighted-sum":
        from pymoo.decomposition.weighted_sum import WeightedSum

        return WeightedSum()
    return None


class ConstrainedMOEAD(ParallelMOEAD):
    """pymoo's batch MOEA/D with constraints: an offspring replaces a neighbour that violates them more,
    or as much and has a worse decomposed value (Deb's feasibility rule).

    pymoo's MOEA/D asserts that the problem has no constraints; its ``_replace`` carries the same
    idea commented out (the parameter-less penalty). Without constraints every violation is 0 and
    the rule is pymoo's: replace where the offspring's decomposed value is lower.
    """

    def _setup(self, problem, **kwargs):
        from pymoo.algorithms.moo.moead import default_decomp

        self.pop_size = len(self.ref_dirs)
        # the neighbourhood includes the subproblem itself, as in pymoo
        distances = cdist(self.ref_dirs, self.ref_dirs)
        self.neighbors = np.argsort(distances, axis=1, kind="quicksort")[:, : self.n_neighbors]
        if self.decomposition is None:
            self.decomposition = default_decomp(problem)

    def _replace(self, k, off):
        pop = self.pop
        N = self.neighbors[k]
        FV = self.decomposition.do(pop[N].get("F"), weights=self.ref_dirs[N, :], ideal_point=self.ideal)
        off_FV = self.decomposition.do(off.F[None, :], weights=self.ref_dirs[N, :], ideal_point=self.ideal)
        CV, off_CV = pop[N].get("CV")[:, 0], off.CV[0]
        better = (off_CV < CV) | ((off_CV == CV) & (off_FV < FV))
        pop[N[np.where(better)[0]]] = off
