"""Where a FAST cable layout holds the cabin and where it fails: summaries and the figures of ``optim analyze``.

Zheng Y., Zhu W., Liu X. (2007), "Mechanism design of a wire-driven parallel suspension system for
the feed cabin of FAST", Journal of Huaqiao University (Natural Science) 28(3):345–349 — §3.3 and Fig 5:
cable lengths and tensions against Az on the rings Za = 20°, 40°, 60° with the orientation held at zero.
The paper's statements, qualitative (it prints no values): cables 1–3 carry less than cables 4–6, and the
tensions grow with Za. §2.2: a cable cannot push.

Model
-----
A pose is feasible when every tension lies in [t_min, t_max]. Per cable and bound (:func:`failure_regions`)
a failure is where on the cap the tension is negative (*slack*: the cable would have to push; below
−:data:`NEGATIVE_TOLERANCE_KN`, so that a zero computed as −1e-15 is not one), below t_min or above t_max:
its pose count, its Za range, whether it includes the cap centre, its azimuth ranges (counter-clockwise,
possibly through 0°) and its worst tension. :func:`describe_failures` says it in one line per orientation
mode, :func:`summarise` gives the ranges and regions of one design in one mode, and :func:`write_analysis`
writes ``tensions.csv``, ``tensions_fig5.png`` (:func:`fig5_figure`, the paper's Fig 5 in any mode),
``cap_map.png`` (:func:`cap_map_figure`, the tension margin over the cap per mode) and ``summary.json``.
Nothing here evaluates the model: the tensions come from ``FASTCableProblem.tensions_along``.

``feasible`` is the configured distribution's answer (the closed form; for m > 6 it can miss poses that
another distribution holds). Beside it, for every m, ``any_distribution_feasible`` and ``lp_margin_kN``
(the last two columns of tensions.csv, so that readers of the earlier columns are unaffected) say whether
*any* distribution within [t_min, t_max] holds the pose and the largest margin one can have (the LP of
:mod:`.feasibility`, computed by ``FASTCableProblem.analyze``); for m = 6 they repeat the unique solution's.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

#: a tension below −this [kN] counts as negative (a cable that would have to push); zero is rounding
NEGATIVE_TOLERANCE_KN = 1e-6


def _azimuth_ranges(az_deg: NDArray[np.float64], grid_deg: NDArray[np.float64]) -> list[list[float]]:
    """Failing azimuths as [start, end] ranges on the circular grid (wrapping through 0°)."""
    if len(grid_deg) == 0 or len(az_deg) == 0:
        return []
    grid = np.sort(np.unique(np.round(grid_deg, 9)))
    hit = np.isin(grid, np.round(az_deg, 9))
    if hit.all():
        return [[0.0, 360.0]]
    start = int(np.argmin(hit))  # begin at a non-failing azimuth so that no range wraps in the scan
    ranges, current = [], None
    for k in range(1, len(grid) + 1):
        index = (start + k) % len(grid)
        if hit[index]:
            current = [float(grid[index]), float(grid[index])] if current is None else [current[0], float(grid[index])]
        elif current is not None:
            ranges.append(current)
            current = None
    if current is not None:
        ranges.append(current)
    return ranges


def failure_regions(za_deg, az_deg, tensions_kN, t_min_kN: float, t_max_kN: float) -> list[dict[str, object]]:
    """Per cable and bound, where on the cap the tension leaves [t_min, t_max] (and where it is negative)."""
    rings = np.unique(az_deg[za_deg > 1e-12]) if np.any(za_deg > 1e-12) else np.array([0.0])
    regions = []
    for i in range(tensions_kN.shape[1]):
        t = tensions_kN[:, i]
        for kind, bad in (("slack (negative)", t < -NEGATIVE_TOLERANCE_KN), ("below t_min", t < t_min_kN),
                          ("above t_max", t > t_max_kN)):
            if not np.any(bad):
                continue
            za = za_deg[bad]
            regions.append({
                "cable": i + 1, "kind": kind, "poses": int(bad.sum()),
                "at_centre": bool(np.any(bad & (za_deg < 1e-12))),
                "zenith_deg": [float(za.min()), float(za.max())],
                "azimuth_ranges_deg": _azimuth_ranges(az_deg[bad & (za_deg > 1e-12)], rings),
                "worst_kN": float(tensions_kN[bad, i].max() if kind == "above t_max" else tensions_kN[bad, i].min()),
            })
    return regions


def describe_failures(mode: str, feasible: NDArray[np.bool_], regions: list[dict[str, object]]) -> str:
    """One line per mode: where the layout keeps or loses its cables.

    Cables failing the same way (same bound, pose count, Za range) are named together, with the azimuth
    ranges of the first of them (ranges run counter-clockwise and may pass through 0°).
    """
    if not regions:
        return f"{mode}: every cable within its limits at all {len(feasible)} poses"
    groups: dict[tuple, list[dict[str, object]]] = {}
    for r in regions:
        key = (r["kind"], r["poses"], tuple(r["zenith_deg"]), r["at_centre"])
        groups.setdefault(key, []).append(r)
    parts = []
    for (kind, poses, (za_lo, za_hi), centre), members in groups.items():
        first = members[0]
        cables = ", ".join(str(m["cable"]) for m in members)
        za = f"Za {za_lo:g}°" if za_lo == za_hi else f"Za {za_lo:g}–{za_hi:g}°"
        ranges = first["azimuth_ranges_deg"]
        if ranges == [[0.0, 360.0]]:
            az = "every Az"
        else:
            az = "Az " + ", ".join(f"{lo:g}–{hi:g}°" if lo != hi else f"{lo:g}°" for lo, hi in ranges)
            az += f" (cable {first['cable']})" if len(members) > 1 else ""
        worst = min(m["worst_kN"] for m in members) if kind != "above t_max" else max(m["worst_kN"] for m in members)
        parts.append(f"cable{'s' if len(members) > 1 else ''} {cables} {kind} at {poses} poses"
                     f"{' each' if len(members) > 1 else ''} ({za}{', incl. the centre' if centre else ''}; "
                     f"{az}; worst {worst:.1f} kN)")
    return f"{mode}: fails at {int((~feasible).sum())} of {len(feasible)} poses: " + "; ".join(parts)


def largest_feasible_cap(za_deg, feasible) -> float | None:
    """The largest Za such that every pose with Za' ≤ Za is feasible (None: not even the centre)."""
    best = None
    for z in np.unique(za_deg):
        if not np.all(feasible[za_deg <= z + 1e-12]):
            break
        best = float(z)
    return best


def summarise(result, limits_kN: tuple[float, float]) -> dict[str, object]:
    """Ranges and failing regions of one design in one mode (from ``FASTCableProblem.tensions_along``)."""
    t_min, t_max = limits_kN
    T = result["tensions_kN"]
    za, az = result["Za_deg"], result["Az_deg"]
    feasible = np.all((T >= t_min) & (T <= t_max), axis=1)
    low, high = np.unravel_index(np.argmin(T), T.shape), np.unravel_index(np.argmax(T), T.shape)
    regions = failure_regions(za, az, T, t_min, t_max)
    return {
        "poses": int(len(za)), "feasible_poses": int(feasible.sum()),
        "min_tension_kN": float(T.min()), "max_tension_kN": float(T.max()),
        "min_at": {"cable": int(low[1]) + 1, "Za_deg": float(za[low[0]]), "Az_deg": float(az[low[0]])},
        "max_at": {"cable": int(high[1]) + 1, "Za_deg": float(za[high[0]]), "Az_deg": float(az[high[0]])},
        "largest_feasible_cap_Za_deg": largest_feasible_cap(za, feasible),
        "failures": regions,
        **_any_distribution_summary(result),
    }


def _any_distribution_summary(result) -> dict[str, object]:
    """Poses some distribution holds and the least largest margin over them (where the LP was solved)."""
    if "any_distribution_feasible" not in result:
        return {}
    margin = result["lp_margin_kN"]
    return {"any_distribution_feasible_poses": int(np.sum(result["any_distribution_feasible"])),
            "least_lp_margin_kN": float(np.min(margin)) if np.all(np.isfinite(margin)) else None}


def write_analysis(out_dir: Path, design: Mapping[str, float], results, mode: str,
                   limits_kN: tuple[float, float], upper: int) -> dict[str, str]:
    """tensions.csv along the trajectory, a Fig 5-like figure, a cap map and summary.json; {path: description}.

    ``results`` maps each orientation mode to one design's ``tensions_along`` result with the LP's
    ``lp_margin_kN`` and ``any_distribution_feasible`` added, ``mode`` (the configured one) first;
    ``tensions.csv`` and the Fig 5 figure are of ``mode``. ``upper`` is the size of the upper cable group
    (the middle panel of Fig 5).
    """
    import pandas as pd

    from optim.atomic import atomic_write_json, atomic_write_text

    modes = list(results)
    summary: dict[str, object] = {"design": dict(design), "tension_limits_kN": list(limits_kN),
                                  "configured_mode": mode, "modes": {}}
    descriptions = {}
    for m, result in results.items():
        s = summarise(result, limits_kN)
        feasible = np.all((result["tensions_kN"] >= limits_kN[0])
                          & (result["tensions_kN"] <= limits_kN[1]), axis=1)
        s["description"] = (describe_failures(m, feasible, s["failures"]) + "; some distribution holds "
                            f"{s['any_distribution_feasible_poses']} of {s['poses']} poses")
        if m == "optimised":
            tilt = np.degrees(np.arcsin(np.minimum(np.linalg.norm(result["axes"], axis=1), 1.0)))
            s["largest_tilt_deg"] = float(tilt.max())
            s["ipopt_statuses"] = {k: result["tilt_status"].count(k) for k in sorted(set(result["tilt_status"]))}
        summary["modes"][m] = s
        descriptions[m] = s["description"]

    result = results[mode]
    T = result["tensions_kN"]
    t_min, t_max = limits_kN
    axes = result["axes"]
    tilt = np.degrees(np.arcsin(np.minimum(np.linalg.norm(axes, axis=1), 1.0)))
    frame = pd.DataFrame({
        "Za_deg": result["Za_deg"], "Az_deg": result["Az_deg"],
        **{f"T{i + 1}_kN": T[:, i] for i in range(T.shape[1])},
        "min_tension_kN": T.min(axis=1), "max_tension_kN": T.max(axis=1),
        "feasible": np.all((T >= t_min) & (T <= t_max), axis=1),
        "tilt_deg": tilt, "tilt_azimuth_deg": np.mod(np.degrees(np.arctan2(axes[:, 1], axes[:, 0])), 360.0),
        **{f"L{i + 1}_m": result["lengths_m"][:, i] for i in range(T.shape[1])},
        "any_distribution_feasible": result["any_distribution_feasible"], "lp_margin_kN": result["lp_margin_kN"],
    })
    csv, fig5, cap, summary_path = (out_dir / "tensions.csv", out_dir / "tensions_fig5.png",
                                    out_dir / "cap_map.png", out_dir / "summary.json")
    atomic_write_text(csv, frame.to_csv(index=False))
    fig5_figure(fig5, result, upper, (t_min, t_max), mode)
    cap_map_figure(cap, results, (t_min, t_max))
    atomic_write_json(summary_path, summary)
    here = summary["modes"][mode]
    return {
        str(csv): (f"Za_deg, Az_deg, T1_kN … T{T.shape[1]}_kN, min_tension_kN, feasible … any_distribution_feasible, "
                   f"lp_margin_kN in the '{mode}' mode ({len(frame)} poses; tensions {here['min_tension_kN']:.1f} … "
                   f"{here['max_tension_kN']:.1f} kN); closed form holds {here['feasible_poses']} of {len(frame)} "
                   f"poses; some distribution holds {here['any_distribution_feasible_poses']} of {len(frame)}"),
        str(fig5): "cable lengths and tensions against Az at Za = 20°, 40°, 60° (compare the paper's Fig 5)",
        str(cap): f"tension margin over the cap in each mode ({', '.join(modes)}); red = failing",
        str(summary_path): "ranges and failing regions per orientation mode: " + " | ".join(descriptions.values()),
    }


def fig5_figure(path: Path, result, upper: int, limits: tuple[float, float], mode: str) -> None:
    """The paper's Fig 5: lengths (left), tensions of the upper group (middle) and the rest (right) vs Az."""
    from optim.plotting import pyplot, save_figure

    plt = pyplot()
    za, az, T, L = result["Za_deg"], result["Az_deg"], result["tensions_kN"], result["lengths_m"]
    rings = [z for z in (20.0, 40.0, 60.0) if np.any(np.isclose(za, z))]
    fig, axes = plt.subplots(len(rings), 3, figsize=(14, 3.2 * len(rings)), squeeze=False, sharex=True)
    styles = ["-", "--", "-.", ":"]
    colours = plt.get_cmap("tab10").colors
    for row, z in zip(axes, rings, strict=True):
        on = np.isclose(za, z)
        order = np.argsort(az[on])
        a = az[on][order]
        for i in range(T.shape[1]):
            style = {"linestyle": styles[i % 4], "color": colours[i % 10]}
            row[0].plot(a, L[on][order, i], label=f"L{i + 1}", **style)
            panel = row[1] if i < upper else row[2]
            panel.plot(a, T[on][order, i], label=f"T{i + 1}", **style)
        row[0].set_ylabel(f"Za = {z:g}°\nlength [m]")
        for panel, group in ((row[1], T[on][:, :upper]), (row[2], T[on][:, upper:])):
            panel.axhline(limits[0], color="tab:red", linewidth=0.8, linestyle="--")
            if group.max() > 0.8 * limits[1]:
                panel.axhline(limits[1], color="tab:red", linewidth=0.8, linestyle="--")
            panel.axhline(0.0, color="0.5", linewidth=0.6)
            panel.set_ylabel("tension [kN]")
        for panel in row:
            panel.grid(True, alpha=0.3)
            panel.legend(fontsize="x-small", ncol=3)
    axes[0][0].set_title("cable lengths")
    axes[0][1].set_title(f"cables 1–{upper} (upper anchors)")
    axes[0][2].set_title(f"cables {upper + 1}–{T.shape[1]} (lower anchors)")
    for panel in axes[-1]:
        panel.set_xlabel("Az [deg]")
        panel.set_xticks(np.arange(0, 361, 60))
    fig.suptitle(f"Orientation '{mode}': tensions {T.min():.1f} … {T.max():.1f} kN; t_min = {limits[0]:g} kN "
                 f"(dashed red), t_max = {limits[1]:g} kN")
    fig.tight_layout()
    save_figure(fig, path)


def cap_map_figure(path: Path, results, limits: tuple[float, float]) -> None:
    """Polar maps (radius Za, angle Az) of the tension margin min(t − t_min, t_max − t), one per mode.

    Red cells fail (a cable below t_min or above t_max), blue ones hold; a panel where every pose holds
    (or every one fails) is coloured over its own range, with its colour bar.
    """
    from matplotlib.colors import Normalize, TwoSlopeNorm
    from matplotlib.ticker import ScalarFormatter

    from optim.plotting import pyplot, save_figure

    plt = pyplot()
    modes = list(results)
    fig, axes = plt.subplots(1, len(modes), figsize=(4.8 * len(modes), 4.6), squeeze=False,
                             subplot_kw={"projection": "polar"})
    for ax, mode in zip(axes[0], modes, strict=True):
        result = results[mode]
        za, az, T = result["Za_deg"], result["Az_deg"], result["tensions_kN"]
        margin = np.minimum(T - limits[0], limits[1] - T).min(axis=1)
        zen = np.unique(za)
        azi = np.unique(az[za > 1e-12]) if np.any(za > 1e-12) else np.array([0.0])
        grid = np.empty((len(zen), len(azi)))
        for k, z in enumerate(zen):
            on = np.isclose(za, z)
            grid[k] = margin[on][0] if on.sum() == 1 else np.interp(azi, az[on], margin[on], period=360.0)
        z_edges = np.r_[zen[0], 0.5 * (zen[1:] + zen[:-1]), zen[-1]] if len(zen) > 1 else np.r_[0.0, zen[0] + 1]
        step = azi[1] - azi[0] if len(azi) > 1 else 360.0
        a_edges = np.deg2rad(np.r_[azi - step / 2, azi[-1] + step / 2])
        low, high = float(margin.min()), float(margin.max())
        # red fails, blue holds; a panel of one kind spans its own range, so that a mode whose margins are
        # all positive but close together (the optimised tilt evens them out) still shows where they vary
        if low < 0.0 < high:
            norm, cmap = TwoSlopeNorm(vcenter=0.0, vmin=low, vmax=high), "RdBu"
        else:
            spread = max(high - low, 1e-6 * max(abs(high), 1.0))
            norm, cmap = Normalize(vmin=low, vmax=low + spread), "Blues" if low >= 0.0 else "Reds_r"
        image = ax.pcolormesh(a_edges, z_edges, grid, cmap=cmap, norm=norm, shading="flat")
        failing = int(np.sum(margin < 0))
        ax.set_title(f"{mode}: {failing} of {len(za)} poses fail\nmargin {low:.1f} … {high:.1f} kN", fontsize="small")
        ax.set_rticks([20, 40, 60])
        ax.set_rlim(0, max(60.0, float(za.max())))
        ax.set_xlabel("angle: Az; radius: Za [deg]", fontsize="x-small")
        bar = fig.colorbar(image, ax=ax, shrink=0.7, pad=0.12, label="min(t − t_min, t_max − t) [kN]")
        bar.formatter = ScalarFormatter(useOffset=False)  # the values themselves, not "−1e1 + 0.003"
        bar.update_ticks()
    fig.suptitle(f"Tension margin over the feed cap (t_min = {limits[0]:g}, t_max = {limits[1]:g} kN; red fails)")
    save_figure(fig, path)
