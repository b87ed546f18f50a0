"""Figures, drawn off-screen (matplotlib's Agg backend) and written atomically as PNG."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray


def _figure():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: Path) -> None:
    """Save ``fig`` to ``path`` through a temporary file and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=120, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)


def line_figure(
    path: Path, x: NDArray[np.float64], ys: NDArray[np.float64], labels: Sequence[str],
    *, xlabel: str, ylabel: str, title: str,
) -> None:
    """One line per column of ``ys`` against ``x``."""
    plt = _figure()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    styles = ["-", "--", "-.", ":", "-", "--"]
    for k in range(ys.shape[1]):
        ax.plot(x, ys[:, k], styles[k % len(styles)], label=labels[k], linewidth=1.6)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=3, fontsize="small")
    save_figure(fig, path)
    plt.close(fig)


def correlation_figure(path: Path, gammas: NDArray[np.float64], sigma: NDArray[np.float64], unit: str,
                       *, title: str) -> None:
    """Schwab's Figures 2–3: translational (top) and rotational (bottom) r.m.s. errors against γ."""
    plt = _figure()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for k, label in enumerate(["x_D", "y_D", "z_D"]):
        top.plot(gammas, sigma[:, k], ["-", "--", "-."][k], label=f"σ {label}")
    for k, label in enumerate(["θx", "θy", "θz"]):
        bottom.plot(gammas, sigma[:, 3 + k], ["-", "--", "-."][k], label=f"σ {label}")
    top.set_ylabel(f"translational error [{unit}]")
    bottom.set_ylabel("rotational error [arcsec]")
    bottom.set_xlabel("correlation coefficient γ (y-actuators 1–3, x-actuators 4–5)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
        ax.set_ylim(bottom=0)
    top.set_title(title, fontsize="medium")
    save_figure(fig, path)
    plt.close(fig)


def stiffness_maps_figure(path: Path, table, elevation_deg: float) -> None:
    """Heat maps of the stiffness index on the planes z = −300, 0, 300 mm (the paper's Figs 9–10)."""
    plt = _figure()
    planes = sorted(table["z_mm"].unique())
    fig, axes = plt.subplots(1, len(planes), figsize=(4.2 * len(planes), 3.9), constrained_layout=True)
    low, high = table["stiffness_kN_per_mm"].min(), table["stiffness_kN_per_mm"].max()
    image = None
    for ax, z in zip(np.atleast_1d(axes), planes, strict=True):
        plane = table[table["z_mm"] == z].pivot(index="y_mm", columns="x_mm", values="stiffness_kN_per_mm")
        image = ax.pcolormesh(plane.columns, plane.index, plane.to_numpy(), shading="auto", vmin=low, vmax=high,
                              cmap="viridis")
        ax.set_title(f"z = {z:g} mm")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_aspect("equal")
    fig.colorbar(image, ax=axes, label="stiffness index [kN/mm]")
    fig.suptitle(f"Stiffness at elevation {elevation_deg:g}°: {low:.0f} … {high:.0f} kN/mm")
    save_figure(fig, path)
    plt.close(fig)


def leg_forces_comparison_figure(path: Path, elevations: NDArray[np.float64], forces: Sequence[NDArray[np.float64]],
                                 names: Sequence[str]) -> None:
    """Leg forces against elevation of several platforms side by side, on one force scale (Fig 8)."""
    plt = _figure()
    fig, axes = plt.subplots(1, len(forces), figsize=(6 * len(forces), 4.5), sharey=True)
    styles = ["-", "--", "-.", ":", "-", "--"]
    for ax, f, name in zip(np.atleast_1d(axes), forces, names, strict=True):
        for k in range(f.shape[1]):
            ax.plot(elevations, f[:, k], styles[k], label=f"leg {k + 1}")
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.set_title(f"{name}: {f.min():.1f} … {f.max():.1f} kN")
        ax.set_xlabel("elevation φ [deg]")
        ax.grid(True, alpha=0.3)
        ax.legend(ncol=3, fontsize="small")
    np.atleast_1d(axes)[0].set_ylabel("leg force [kN] (+ compression)")
    save_figure(fig, path)
    plt.close(fig)
