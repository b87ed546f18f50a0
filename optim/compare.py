"""Comparing Pareto fronts: one normalisation, one reference point, the same indicators every time.

Fronts come from run directories (``pareto.csv`` with ``run.json`` for the objectives' senses), from
CSV files (senses from ``--minimize``/``--maximize`` or a ``run.json`` beside the file), or from a
directory of run directories (a *group*, e.g. the seeds of one setting). All fronts are put in
minimisation form and normalised by the ideal and nadir of the union's non-dominated points; the
hypervolume reference point is 1.1 in every normalised objective (10 % beyond the union's nadir)
unless one is given. IGD+ and the additive ε-indicator are measured to the union's non-dominated
set; coverage C(A, B) between every pair. For groups: median and interquartile range per group and
a two-sided Mann–Whitney rank-sum test of the hypervolumes between groups.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from optim import indicators
from optim.errors import InputError, key_text, names_text, shown
from optim.pareto import non_dominated_mask, sense_signs
from optim.results import PARETO_CSV, UNREADABLE, read_run_info
from optim.tables import numeric_columns, read_csv_table

#: normalised hypervolume reference point: 10 % beyond the union's nadir
REFERENCE_MARGIN = 1.1
#: the largest allowed drop of a regression gate [%]: a hypervolume cannot fall by more
MAX_PERCENT = 100.0


@dataclass
class Front:
    """One front: its label, group, objective values (natural sense) and their senses."""

    label: str
    group: str
    source: Path
    objectives: list[str]
    senses: list[str]
    F: NDArray[np.float64]


@dataclass
class Comparison:
    """Indicators of several fronts against one normalisation."""

    fronts: list[Front]
    reference_point: NDArray[np.float64]  # natural units
    ideal: NDArray[np.float64]
    nadir: NDArray[np.float64]
    rows: list[dict[str, object]] = field(default_factory=list)
    coverage: dict[str, dict[str, float]] = field(default_factory=dict)
    groups: list[dict[str, object]] = field(default_factory=list)
    tests: list[dict[str, object]] = field(default_factory=list)

    def as_dict(self) -> dict[str, object]:
        return {
            "objectives": self.fronts[0].objectives, "senses": self.fronts[0].senses,
            "reference_point": self.reference_point.tolist(), "ideal": self.ideal.tolist(),
            "nadir": self.nadir.tolist(), "normalisation": "union ideal → 0, union nadir → 1; reference at 1.1",
            "fronts": self.rows, "coverage": self.coverage, "groups": self.groups, "rank_sum_tests": self.tests,
        }


def _senses_from_run(run_dir: Path) -> dict[str, str] | None:
    info = read_run_info(run_dir)
    if info is None or info is UNREADABLE:
        return None
    return {o["name"]: o["sense"] for o in info.get("objectives", [])}


def _senses_from_config(config_yaml: Path) -> dict[str, str]:
    """Senses of a run's objectives from its resolved config (a killed run has no run.json)."""
    if not config_yaml.is_file():
        return {}
    from optim.assembly import assemble

    try:
        problem = assemble(config_yaml).problem
    except InputError:
        return {}
    return {o.name: o.sense for o in problem.objectives}


def _run_status(run_dir: Path) -> str:
    info = read_run_info(run_dir)
    if info is None:
        return "incomplete (no run.json: the run was killed or is still running)"
    if info is UNREADABLE:
        return "of unknown state (its run.json is unreadable)"
    status = info.get("status", "unknown")
    return "ok" if status == "completed" else status


def load_front(path: Path, group: str, senses: dict[str, str], allow_partial: bool = False) -> Front:
    """A front from a run directory or a CSV file."""
    path = Path(path)
    if path.is_dir():
        csv = path / PARETO_CSV
        if not csv.is_file():
            raise InputError(f"{path}: no {PARETO_CSV}; expected a run directory, a CSV or a directory of runs")
        status = _run_status(path)
        if status != "ok" and not allow_partial:
            raise InputError(f"{path}: run is {status}; its front may be partial (use --allow-partial to compare it)")
        run_senses = _senses_from_run(path) or _senses_from_config(path / "config.yaml")
        label = path.name
    else:
        csv = path
        run_senses = _senses_from_run(path.parent) or {}
        label = path.stem if path.name != PARETO_CSV else path.parent.name
    frame = read_csv_table(csv, str(csv))
    known = {**run_senses, **senses}
    objectives = [c for c in frame.columns if c in known]
    if not objectives:
        raise InputError(f"{csv}: no objective columns known; give their senses with --minimize/--maximize NAME "
                         f"(columns: {names_text(frame.columns)})")
    F = numeric_columns(frame, objectives, str(csv), "objectives")
    return Front(label=label, group=group, source=csv, objectives=objectives,
                 senses=[known[o] for o in objectives], F=F)


def load_fronts(paths: list[Path], senses: dict[str, str], allow_partial: bool = False,
                group_by: str | None = None) -> list[Front]:
    """Every path as a front, or — a directory of run directories — as a group of fronts.

    ``group_by`` splits a directory of sweep cases (named ``key=value-…-seed=N``) into one group
    per value of that key.
    """
    fronts: list[Front] = []
    for path in paths:
        path = Path(path)
        if not path.exists():
            raise InputError(f"{path}: no such run directory or CSV file")
        if path.is_dir() and not (path / PARETO_CSV).exists():
            members = sorted(p for p in path.iterdir() if (p / PARETO_CSV).is_file())
            if not members:
                raise InputError(f"{path}: holds no run directories with a {PARETO_CSV}")
            for member in members:
                group = path.name
                if group_by is not None:
                    values = dict(part.split("=", 1) for part in member.name.split("-") if "=" in part)
                    if group_by not in values:
                        raise InputError(f"--group-by {key_text(group_by)}: case '{key_text(member.name)}' has no "
                                         f"'{key_text(group_by)}=' part (parts: {names_text(values)})")
                    group = f"{path.name}:{group_by}={values[group_by]}"
                front = load_front(member, group, senses, allow_partial)
                front.label = f"{path.name}/{member.name}"
                fronts.append(front)
        else:
            front = load_front(path, "", senses, allow_partial)
            front.group = front.label
            fronts.append(front)
    columns = {o for f in fronts for o in f.objectives}
    for name in senses:
        if name not in columns:
            raise InputError(f"--minimize/--maximize {key_text(name)}: no such objective column in the fronts "
                             f"(objectives: {names_text(sorted(columns))})")
    labels = [f.label for f in fronts]
    for label in labels:
        if labels.count(label) > 1:
            raise InputError(f"compare: two fronts are both labelled '{key_text(label)}'; give distinct paths")
    first = fronts[0]
    for front in fronts[1:]:
        if sorted(front.objectives) != sorted(first.objectives):
            raise InputError(f"{front.source}: objectives {shown(front.objectives)} differ from {first.source}'s "
                             f"{shown(first.objectives)}; expected the same objectives in every front")
        order = [front.objectives.index(o) for o in first.objectives]
        front.F, front.objectives = front.F[:, order], list(first.objectives)
        front.senses = [front.senses[k] for k in order]
        if front.senses != first.senses:
            raise InputError(f"{front.source}: objective senses {front.senses} differ from {first.senses}")
    return fronts


def compare(fronts: list[Front], reference: NDArray[np.float64] | None = None) -> Comparison:
    """Indicators of every front, groups and pairwise tests (see the module docstring)."""
    signs = sense_signs(fronts[0].senses)
    minimised = [f.F * signs for f in fronts]
    ideal, nadir = indicators.normalisation(minimised)
    normalised = [indicators.normalise(m, ideal, nadir) for m in minimised]
    if reference is None:
        ref_normalised = np.full(len(signs), REFERENCE_MARGIN)
    else:
        reference = np.asarray(reference, float)
        if reference.shape != (len(signs),) or not np.all(np.isfinite(reference)):
            raise InputError(f"reference point: got {shown(reference.tolist())}, expected {len(signs)} finite numbers "
                             f"({names_text(fronts[0].objectives)})")
        ref_normalised = indicators.normalise(reference * signs, ideal, nadir)
    union = np.vstack(normalised)
    union = union[non_dominated_mask(union)]
    result = Comparison(fronts=fronts, reference_point=(ideal + ref_normalised * (nadir - ideal)) * signs,
                        ideal=ideal * signs, nadir=nadir * signs)
    for front, points in zip(fronts, normalised, strict=True):
        result.rows.append({
            "label": front.label, "group": front.group, "source": str(front.source), "points": int(len(points)),
            "hypervolume": indicators.hypervolume(points, ref_normalised),
            "igd_plus": indicators.igd_plus(points, union),
            "epsilon_additive": indicators.epsilon_additive(points, union),
        })
    for a, pa in zip(fronts, normalised, strict=True):
        result.coverage[a.label] = {b.label: indicators.coverage(pa, pb)
                                    for b, pb in zip(fronts, normalised, strict=True) if b is not a}
    _group_statistics(result)
    return result


def _group_statistics(result: Comparison) -> None:
    from scipy.stats import mannwhitneyu

    groups: dict[str, list[dict[str, object]]] = {}
    for row in result.rows:
        groups.setdefault(str(row["group"]), []).append(row)
    if all(len(rows) == 1 for rows in groups.values()):
        return
    for name, rows in groups.items():
        entry: dict[str, object] = {"group": name, "runs": len(rows)}
        for key in ("hypervolume", "igd_plus", "epsilon_additive"):
            values = np.array([r[key] for r in rows], dtype=float)
            q1, median, q3 = np.percentile(values, [25, 50, 75])
            entry[f"{key}_median"], entry[f"{key}_iqr"] = float(median), float(q3 - q1)
        result.groups.append(entry)
    names = list(groups)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            ha = [float(r["hypervolume"]) for r in groups[a]]
            hb = [float(r["hypervolume"]) for r in groups[b]]
            if len(ha) > 1 and len(hb) > 1:
                test = mannwhitneyu(ha, hb, alternative="two-sided")
                result.tests.append({"a": a, "b": b, "statistic": float(test.statistic), "p_value": float(test.pvalue)})


def hypervolume_of(result: Comparison, label: str) -> float:
    """A front's hypervolume, or a group's median hypervolume."""
    rows = [r for r in result.rows if r["label"] == label] or [r for r in result.rows if r["group"] == label]
    if not rows:
        known = sorted({str(r["label"]) for r in result.rows} | {str(r["group"]) for r in result.rows})
        raise InputError(f"--baseline {key_text(label)}: no such front or group; expected one of {names_text(known)}")
    return float(np.median([float(r["hypervolume"]) for r in rows]))


def regressions(result: Comparison, baseline: str, percent: float) -> list[str]:
    """Fronts or groups whose hypervolume is worse than the baseline's by more than ``percent`` % (0 to 100)."""
    if not 0.0 <= percent <= MAX_PERCENT:  # NaN too: a gate that compares with NaN never fails
        raise InputError(f"allowed drop: got {shown(percent)} %, expected a percentage from 0 to {MAX_PERCENT:g}")
    reference = hypervolume_of(result, baseline)
    base_rows = {str(r["label"]) for r in result.rows if r["label"] == baseline or r["group"] == baseline}
    messages = []
    for unit in dict.fromkeys(str(r["group"]) or str(r["label"]) for r in result.rows if r["label"] not in base_rows):
        value = hypervolume_of(result, unit)
        if value < reference * (1.0 - percent / 100.0):
            drop = 100.0 * (1.0 - value / reference) if reference else float("inf")
            messages.append(f"{unit}: hypervolume {value:.6f} is {drop:.2f} % below the baseline {baseline}'s "
                            f"{reference:.6f} (allowed {percent:g} %)")
    return messages


def format_table(result: Comparison) -> str:
    """The terminal table."""
    names = result.fronts[0].objectives
    lines = ["objectives: " + ", ".join(f"{n} ({s})" for n, s in zip(names, result.fronts[0].senses, strict=True)),
             "reference point: " + ", ".join(f"{n}={v:.6g}" for n, v in zip(names, result.reference_point,
                                                                             strict=True)),
             ""]
    width = max(12, *(len(str(r["label"])) for r in result.rows))
    lines.append(f"{'front':<{width}}  {'points':>6}  {'hypervolume':>11}  {'IGD+':>9}  {'eps+':>9}")
    for row in result.rows:
        lines.append(f"{row['label']:<{width}}  {row['points']:>6}  {row['hypervolume']:>11.6f}  "
                     f"{row['igd_plus']:>9.5f}  {row['epsilon_additive']:>9.5f}")
    lines.append("")
    lines.append("coverage C(row, column): fraction of column's points weakly dominated by row's")
    labels = [str(r["label"]) for r in result.rows]
    lines.append(f"{'':<{width}}  " + "  ".join(f"{label[-10:]:>10}" for label in labels))
    for a in labels:
        cells = "  ".join(f"{'—':>10}" if a == b else f"{result.coverage[a][b]:>10.3f}" for b in labels)
        lines.append(f"{a:<{width}}  {cells}")
    if result.groups:
        lines.append("")
        lines.append(f"{'group':<{width}}  {'runs':>4}  {'HV median':>10}  {'HV IQR':>8}  {'IGD+ med':>9}")
        for g in result.groups:
            lines.append(f"{g['group']:<{width}}  {g['runs']:>4}  {g['hypervolume_median']:>10.6f}  "
                         f"{g['hypervolume_iqr']:>8.5f}  {g['igd_plus_median']:>9.5f}")
        for t in result.tests:
            lines.append(f"rank-sum {t['a']} vs {t['b']}: U = {t['statistic']:g}, p = {t['p_value']:.3g}")
    return "\n".join(lines)
