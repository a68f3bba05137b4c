"""The figure set of a tether run, as in the thesis's five-case figures (McKenzie 2010, ch. 4).

``write_figure_set(results, folder)`` writes, in one call:

1. ``orbit.png``: R, theta and the inclination of the centre of mass's orbit over time;
2. ``alpha.png``: alpha and alpha-dot over time;
3. ``alpha_vs_inclination.png``;
4. ``phase.png``: phase plots of psi and of alpha;
5. ``delta_v.png``: speed of the tips relative to the centre of mass;
6. ``tension_stress.png``: tension of every segment, and stress when the tether has a section.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from webmbs.plotting import plt, save_figure
from webmbs.results import Results
from webmbs.units import deg, km


def _tip_speeds(results: Results) -> tuple[np.ndarray, list[str]]:
    if "tip_delta_v" in results:
        speeds = results["tip_delta_v"].values
        return speeds, [f"payload {k + 1}" for k in range(speeds.shape[1])]
    v = results["velocity"].values
    com_v = results["com_velocity"].values
    tips = [0, v.shape[1] - 1]
    return np.linalg.norm(v[:, tips] - com_v[:, None], axis=-1), ["end A", "end B"]


def write_figure_set(results: Results, folder: str | Path, title: str = "") -> list[Path]:
    """Write the six figures of a run into ``folder``; return their paths."""
    folder = Path(folder)
    t = results.time / 3600.0
    paths = []

    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7), sharex=True)
    axes[0].plot(t, (results["R"].values - results["R"].values[0]) / km)
    axes[0].set_ylabel("R - R(0) [km]")
    axes[1].plot(t, results["theta"].values / deg)
    axes[1].set_ylabel("theta [deg]")
    axes[2].plot(t, results["inclination"].values / deg)
    axes[2].set_ylabel("inclination [deg]")
    axes[2].set_xlabel("time [h]")
    axes[0].set_title(f"{title} centre-of-mass orbit".strip())
    paths.append(save_figure(fig, folder / "orbit.png"))

    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5), sharex=True)
    axes[0].plot(t, results["alpha"].values / deg)
    axes[0].set_ylabel("alpha [deg]")
    axes[1].plot(t, results["alpha_rate"].values / deg)
    axes[1].set_ylabel("alpha-dot [deg/s]")
    axes[1].set_xlabel("time [h]")
    axes[0].set_title(f"{title} out-of-plane angle".strip())
    paths.append(save_figure(fig, folder / "alpha.png"))

    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    ax.plot(results["inclination"].values / deg, results["alpha"].values / deg, lw=0.8)
    ax.set_xlabel("inclination [deg]")
    ax.set_ylabel("alpha [deg]")
    ax.set_title(f"{title} alpha against inclination".strip())
    paths.append(save_figure(fig, folder / "alpha_vs_inclination.png"))

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    axes[0].plot(results["psi"].values / deg, results["psi_rate"].values / deg, lw=0.8)
    axes[0].set_xlabel("psi [deg]")
    axes[0].set_ylabel("psi-dot [deg/s]")
    axes[1].plot(results["alpha"].values / deg, results["alpha_rate"].values / deg, lw=0.8)
    axes[1].set_xlabel("alpha [deg]")
    axes[1].set_ylabel("alpha-dot [deg/s]")
    axes[0].set_title(f"{title} phase plots".strip())
    paths.append(save_figure(fig, folder / "phase.png"))

    speeds, labels = _tip_speeds(results)
    fig, ax = plt.subplots(figsize=(7.5, 3.5))
    for k, label in enumerate(labels):
        ax.plot(t, speeds[:, k], label=label)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("delta-V to the CoM [m/s]")
    ax.legend(fontsize=8)
    ax.set_title(f"{title} tip speed relative to the centre of mass".strip())
    paths.append(save_figure(fig, folder / "delta_v.png"))

    has_stress = "stress" in results
    fig, axes = plt.subplots(
        2 if has_stress else 1, 1, figsize=(7.5, 5 if has_stress else 3), sharex=True, squeeze=False
    )
    axes[0, 0].plot(t, results["tension"].values, lw=0.8)
    axes[0, 0].set_ylabel("tension [N]")
    if has_stress:
        axes[1, 0].plot(t, results["stress"].values / 1e6, lw=0.8)
        axes[1, 0].set_ylabel("stress [MPa]")
    axes[-1, 0].set_xlabel("time [h]")
    axes[0, 0].set_title(f"{title} tension of every segment".strip())
    paths.append(save_figure(fig, folder / "tension_stress.png"))
    return paths
