"""Comparing groups of runs (e.g. seeds of two settings) by a quality indicator, soundly for small groups.

Optimisers are compared over a handful of seeds, and a rank-sum test on 3 runs against 3 can never
be significant: the smallest two-sided p of the Mann–Whitney U test for groups of sizes m and n is
2 / C(m + n, m) (all of one group's values above all of the other's), 0.1 for 3 against 3. So a
comparison reports, beside the medians and interquartile ranges:

- the Vargha–Delaney effect size A12 = P(X > Y) + ½ P(X = Y) (Vargha & Delaney 2000, *J. Educ.
  Behav. Stat.* 25(2), 101–132): 0.5 no difference, 1 every run of A above every run of B; by
  their thresholds |A12 − 0.5| ≥ 0.06 small, 0.14 medium, 0.21 large;
- the exact two-sided rank-sum p (SciPy's ``mannwhitneyu(method="exact")`` without ties) only where
  the group sizes can reach the significance level α; otherwise how many runs per group would be
  needed (:func:`runs_needed`).
"""

from __future__ import annotations

from collections.abc import Sequence
from math import comb

import numpy as np

#: the default significance level of a rank-sum test between groups
ALPHA = 0.05
#: Vargha & Delaney's thresholds on |A12 − 0.5|: (magnitude, smallest distance from 0.5)
EFFECT_SIZES = (("large", 0.21), ("medium", 0.14), ("small", 0.06))


def a12(a: Sequence[float], b: Sequence[float]) -> float:
    """The Vargha–Delaney A12 of ``a`` over ``b``: the probability that a value of ``a`` exceeds one of ``b``
    (ties count half)."""
    x, y = np.asarray(a, dtype=float)[:, None], np.asarray(b, dtype=float)[None, :]
    return float(np.mean((x > y) + 0.5 * (x == y)))


def effect_magnitude(value: float) -> str:
    """``negligible``, ``small``, ``medium`` or ``large`` (Vargha & Delaney's thresholds)."""
    distance = abs(value - 0.5)
    return next((name for name, at_least in EFFECT_SIZES if distance >= at_least), "negligible")


def smallest_p(m: int, n: int) -> float:
    """The smallest two-sided p the exact rank-sum test can give for groups of ``m`` and ``n`` runs."""
    return min(1.0, 2.0 / comb(m + n, m))


def runs_needed(alpha: float = ALPHA) -> int:
    """The fewest runs per group (equal groups) for which the rank-sum test can reach p < ``alpha``."""
    n = 1
    while smallest_p(n, n) >= alpha:
        n += 1
    return n


def rank_sum(a: Sequence[float], b: Sequence[float], alpha: float = ALPHA) -> dict[str, object]:
    """The comparison of two groups: A12 and its magnitude, and the rank-sum test where it can reach ``alpha``.

    ``p_value`` is None when the group sizes cannot reach ``alpha``; ``note`` then says why and how
    many runs per group would be needed.
    """
    from scipy.stats import mannwhitneyu

    m, n = len(a), len(b)
    effect = a12(a, b)
    out: dict[str, object] = {"runs": [m, n], "a12": effect, "effect": effect_magnitude(effect),
                              "smallest_possible_p": smallest_p(m, n), "alpha": alpha}
    if m < 1 or n < 1 or smallest_p(m, n) >= alpha:
        out.update(statistic=None, p_value=None, significant=None,
                   note=f"{m} and {n} runs cannot reach p < {alpha:g} (the smallest possible two-sided p is "
                        f"{smallest_p(m, n):.3g}); at least {runs_needed(alpha)} runs per group are needed")
        return out
    ties = len(np.unique(np.r_[a, b])) < m + n
    test = mannwhitneyu(a, b, alternative="two-sided", method="asymptotic" if ties else "exact")
    out.update(statistic=float(test.statistic), p_value=float(test.pvalue), significant=bool(test.pvalue < alpha),
               note="" if not ties else "ties: the p value is the normal approximation's")
    return out
