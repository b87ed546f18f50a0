"""Timings that can be trusted: ratios of alternating pairs, words that say which way, and the machine's load.

A ratio of two timings taken minutes apart says as much about the machine as about the code: another process on
the second core, a CPU that clocks down, a cache warmed by the first. :func:`paired_timings` therefore times the
two (or more) actions in alternating rounds — A B, A B … — so that whatever the machine does falls on both alike,
and :class:`PairedRatio` reports the median of the rounds' ratios with their range, in words that are right
(:func:`speed_text`: "1.36× slower", never "0.74× faster"). :func:`load_average` and :func:`busy_warning` say when
the machine was not quiet, before and after; a bench on a busy machine says so instead of printing a good day's
figure (``optim bench``, BENCHMARKS.md).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

#: timed calls of an action per round (their median is the round's time)
REPEATS = 5
#: alternating rounds of a paired comparison: the issue's "at least 3 alternating pairs", with room for one outlier
ROUNDS = 5


def speed_text(measured_s: float, baseline_s: float, width: int = 0, digits: int = 2) -> str:
    """How ``measured_s`` compares with ``baseline_s`` in words, the factor always at least 1.

    ``"3.50× faster"`` when the measured takes 1/3.5 of the baseline's time, ``"1.36× slower"`` when it takes
    1.36 times as long (never ``"0.74× faster"``: a factor below 1 reads as its opposite). ``width`` right-aligns
    the factor in a column of the bench's table.

    Examples
    --------
    >>> speed_text(1.0, 3.5)
    '3.50× faster'
    >>> speed_text(1.36, 1.0)
    '1.36× slower'
    >>> speed_text(0.85, 1.0, digits=3)
    '1.176× faster'
    """
    if not (measured_s > 0 and baseline_s > 0):
        return f"{'n/a':>{width}}"
    faster = measured_s <= baseline_s
    factor = baseline_s / measured_s if faster else measured_s / baseline_s
    return f"{factor:>{width}.{digits}f}× {'faster' if faster else 'slower'}"


def median_time(action: Callable[[], object], repeats: int = REPEATS) -> float:
    """The median wall time [s] of ``repeats`` calls of ``action``, after one untimed call (compilation, caches)."""
    action()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def paired_timings(actions: Mapping[str, Callable[[], object]], rounds: int = ROUNDS,
                   repeats: int = REPEATS) -> dict[str, list[float]]:
    """Each action's time per round [s]: ``rounds`` alternating rounds, each the median of ``repeats`` calls.

    Every action is called once untimed first. In each round the actions run in turn, each its ``repeats`` calls
    in a block whose first call is not timed either: a block of calls, not calls interleaved one by one, because
    numpy's BLAS threads keep spinning for a while after a call and would take the core the next action's second
    thread uses.
    """
    for action in actions.values():
        action()
    times: dict[str, list[float]] = {name: [] for name in actions}
    for _ in range(rounds):
        for name, action in actions.items():
            times[name].append(median_time(action, repeats))
    return times


@dataclass(frozen=True)
class PairedRatio:
    """Measured against baseline over alternating rounds: the round-by-round ratios and their median.

    Attributes
    ----------
    measured_s, baseline_s : tuple of float
        The time of each round [s].
    """

    measured_s: tuple[float, ...]
    baseline_s: tuple[float, ...]

    @classmethod
    def of(cls, times: Mapping[str, list[float]], measured: str, baseline: str) -> PairedRatio:
        return cls(tuple(times[measured]), tuple(times[baseline]))

    @property
    def ratios(self) -> list[float]:
        """Measured over baseline in each round (below 1: the measured is faster)."""
        return [m / b for m, b in zip(self.measured_s, self.baseline_s, strict=True)]

    @property
    def ratio(self) -> float:
        return statistics.median(self.ratios)

    @property
    def measured(self) -> float:
        """The median round's measured time [s]."""
        return statistics.median(self.measured_s)

    @property
    def baseline(self) -> float:
        return statistics.median(self.baseline_s)

    def text(self, width: int = 10, digits: int = 2) -> str:
        """``"3.50× faster (3.41–3.62 in 5 pairs)"``: the median ratio in words, the range of the rounds' factors.

        Where the rounds disagree on the direction, the range says both: ``(1.05× slower to 1.08× faster …)``.

        Examples
        --------
        >>> PairedRatio((1.0, 1.1, 0.9), (3.5, 3.5, 3.5)).text(0)
        '3.50× faster (3.18–3.89 in 3 pairs)'
        >>> PairedRatio((1.0, 1.1, 0.9), (1.0, 1.0, 1.0)).text(0)
        '1.00× faster (1.10× slower to 1.11× faster in 3 pairs)'
        """
        ratios = sorted(self.ratios)
        low, high = ratios[0], ratios[-1]
        median = speed_text(self.ratio, 1.0, width, digits)
        if high <= 1.0:  # every round faster: the factors are the inverse ratios
            spread = f"{1 / high:.{digits}f}–{1 / low:.{digits}f}"
        elif low > 1.0:
            spread = f"{low:.{digits}f}–{high:.{digits}f}"
        else:
            spread = f"{speed_text(high, 1.0, 0, digits)} to {speed_text(low, 1.0, 0, digits)}"
        return f"{median} ({spread} in {len(ratios)} pairs)"


def load_average() -> float | None:
    """The machine's 1-minute load average, or None where the system does not tell (Windows)."""
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):  # pragma: no cover - not on POSIX
        return None


def cores() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def busy_warning(load: float | None, n_cores: int | None = None) -> str | None:
    """A warning line when the load average is above ``cores − 0.5`` (another process holds a core), else None.

    Examples
    --------
    >>> busy_warning(0.3, 2) is None
    True
    >>> print(busy_warning(1.8, 2))
    warning: the machine is busy (load average 1.80 on 2 cores, above 1.5): the figures are not a quiet machine's
    """
    n_cores = cores() if n_cores is None else n_cores
    if load is None or load <= n_cores - 0.5:
        return None
    return (f"warning: the machine is busy (load average {load:.2f} on {n_cores} cores, above {n_cores - 0.5:g}): "
            "the figures are not a quiet machine's")
