"""`optim bench` says faster or slower as the timings are, with a factor of at least 1 (never "0.85× slower")."""

from __future__ import annotations

import pytest

from optim import bench
from optim.bench import speed_text
from optim.problems.qtt_section import QTTSectionProblem


@pytest.mark.parametrize(("measured", "baseline", "expected"), [
    (1.0, 3.5, "3.50× faster"),
    (1.36, 1.0, "1.36× slower"),
    (0.85, 1.0, "1.18× faster"),  # what the floor row printed as "0.85× slower"
    (1.0, 0.85, "1.18× slower"),
    (2.0, 2.0, "1.00× faster"),
])
def test_the_factor_is_at_least_one_and_the_word_says_which_way(measured, baseline, expected):
    assert speed_text(measured, baseline) == expected


def test_width_and_digits_keep_the_table_aligned():
    assert speed_text(1.0, 75.04, 10, 1) == "      75.0× faster"
    assert speed_text(1.36, 1.0, 10) == "      1.36× slower"


@pytest.mark.parametrize(("measured", "baseline"), [(0.0, 1.0), (1.0, 0.0), (float("nan"), 1.0)])
def test_a_timing_that_cannot_be_compared_is_not_a_number(measured, baseline):
    assert speed_text(measured, baseline, 6) == "   n/a"


def test_the_floor_row_says_faster_when_the_batch_path_beats_the_floor(monkeypatch):
    """Timings in the order bench_problem takes them: batch 1.0 s for 4 designs, the VM loop 3.0 s for 3, the compiled
    floor 1.25 s for the 4: per design-point the loop takes 4 times as long, the floor 1.25 times."""
    rounds = {"batch": [1.0, 1.1, 0.9], "loop": [3.0, 3.0, 3.0], "floor": [1.25, 1.25, 1.25]}
    monkeypatch.setattr(bench, "paired_timings", lambda actions, **_: {name: rounds[name] for name in actions})
    lines = bench.bench_problem("qtt_section", QTTSectionProblem(), n_designs=4)
    assert "batch vs VM call per design, point" in lines[1] and lines[1].endswith(" 4.0× faster (3.6–4.4 in 3 pairs)")
    assert "batch vs compiled map (floor)" in lines[2] and " 1.25× faster (1.14–1.39 in 3 pairs)" in lines[2]
    assert "slower" not in "".join(lines)


def test_a_range_that_crosses_one_names_both_directions():
    from optim.timing import PairedRatio

    text = PairedRatio((0.95, 1.0, 1.05), (1.0, 1.0, 1.0)).text(0)
    assert text == "1.00× faster (1.05× slower to 1.05× faster in 3 pairs)"


@pytest.mark.parametrize(("load", "cores", "busy"), [(0.4, 2, False), (1.5, 2, False), (1.51, 2, True), (3.7, 4, True)])
def test_the_bench_warns_when_another_process_holds_a_core(load, cores, busy):
    from optim.timing import busy_warning

    warning = busy_warning(load, cores)
    assert (warning is not None) == busy
    if busy:
        assert warning.startswith(f"warning: the machine is busy (load average {load:.2f} on {cores} cores")


def test_a_timed_process_reports_its_wall_and_cpu_time_and_when_a_line_came():
    import sys

    from optim.bench_processes import timed_process

    code = "import time\nprint('start', flush=True)\ntime.sleep(0.3)\ns = sum(range(3_000_000))\nprint('gen    1/2')"
    timing = timed_process([sys.executable, "-c", code], line="gen    1/")
    assert 0.3 < timing.first_line <= timing.wall
    assert 0.0 < timing.cpu < timing.wall  # the sleep costs wall time, not CPU time
    assert "start" in timing.output
    with pytest.raises(RuntimeError, match="exited with 3"):
        timed_process([sys.executable, "-c", "raise SystemExit(3)"])


def test_the_bench_says_the_load_before_and_after_and_warns_when_busy(monkeypatch):
    monkeypatch.setattr(bench, "load_average", lambda: 1.8)
    monkeypatch.setattr(bench, "cores", lambda: 2)
    monkeypatch.setattr("optim.timing.cores", lambda: 2)
    line = bench.load_line("before")
    assert line.startswith("load average before: 1.80 on 2 cores\nwarning: the machine is busy")
    monkeypatch.setattr(bench, "load_average", lambda: 0.2)
    assert bench.load_line("after") == "load average after: 0.20 on 2 cores"
