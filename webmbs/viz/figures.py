"""The standard figure sets of a run, one per model family.

``write_standard_figures(results, folder)`` picks the family from the results' metadata
(:func:`model_family`: ``"tether"``, ``"mmet"`` or ``"web"``) and writes its set:

- tethers and MMETs: :func:`write_figure_set` (below); MMETs add ``spin.png``
  (:func:`write_mmet_figures`: facility spin rate, motor torque, stator rate);
- webs: :func:`write_web_figure_set` (the :func:`webmbs.web.stability.web_stability`
  metrics: CoM offset in plane and along the normal, flatness, slack fraction, spin rate,
  peak tension and stress).

The tether set, as in the thesis's five-case figures (McKenzie 2010, ch. 4):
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

from webmbs.errors import InputError
from webmbs.exports.marks import web_record
from webmbs.results.series import Results
from webmbs.units import deg, km
from webmbs.viz.plotting import plt, save_figure

FAMILIES = ("tether", "mmet", "web")


def _tip_speeds(results: Results) -> tuple[np.ndarray, list[str]]:
    if "tip_delta_v" in results:
        speeds = results["tip_delta_v"].values
        return speeds, [f"payload {k + 1}" for k in range(speeds.shape[1])]
    v = results["velocity"].values
    com_v = results["com_velocity"].values
    tips = [0, v.shape[1] - 1]
    return np.linalg.norm(v[:, tips] - com_v[:, None], axis=-1), ["end A", "end B"]


def write_figure_set(results: Results, folder: str | Path, title: str = "") -> list[Path]:
    """Write the six figures of a tether or MMET run (module notes) into ``folder``.

    Args:
        results: the run (needs ``R``, ``theta``, ``inclination``, ``psi``, ``alpha``, their
            rates and ``tension``).
        folder: where the PNG files go.
        title: prefix of every figure's title.

    Returns:
        The paths of the figures written.
    """
    folder = Path(folder)
    t = results.time / 3600.0
    return [
        _orbit_figure(results, t, title, folder / "orbit.png"),
        _alpha_figure(results, t, title, folder / "alpha.png"),
        _alpha_vs_inclination_figure(results, title, folder / "alpha_vs_inclination.png"),
        _phase_figure(results, title, folder / "phase.png"),
        _delta_v_figure(results, t, title, folder / "delta_v.png"),
        _tension_figure(results, t, title, folder / "tension_stress.png"),
    ]


def _orbit_figure(results: Results, t: np.ndarray, title: str, path: Path) -> Path:
    """R - R(0), theta and the inclination of the centre of mass against time [h]."""
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7), sharex=True)
    axes[0].plot(t, (results["R"].values - results["R"].values[0]) / km)
    axes[0].set_ylabel("R - R(0) [km]")
    axes[1].plot(t, results["theta"].values / deg)
    axes[1].set_ylabel("theta [deg]")
    axes[2].plot(t, results["inclination"].values / deg)
    axes[2].set_ylabel("inclination [deg]")
    axes[2].set_xlabel("time [h]")
    axes[0].set_title(f"{title} centre-of-mass orbit".strip())
    return save_figure(fig, path)


def _alpha_figure(results: Results, t: np.ndarray, title: str, path: Path) -> Path:
    """alpha and alpha-dot against time [h]."""
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5), sharex=True)
    axes[0].plot(t, results["alpha"].values / deg)
    axes[0].set_ylabel("alpha [deg]")
    axes[1].plot(t, results["alpha_rate"].values / deg)
    axes[1].set_ylabel("alpha-dot [deg/s]")
    axes[1].set_xlabel("time [h]")
    axes[0].set_title(f"{title} out-of-plane angle".strip())
    return save_figure(fig, path)


def _alpha_vs_inclination_figure(results: Results, title: str, path: Path) -> Path:
    """alpha against the inclination."""
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    ax.plot(results["inclination"].values / deg, results["alpha"].values / deg, lw=0.8)
    ax.set_xlabel("inclination [deg]")
    ax.set_ylabel("alpha [deg]")
    ax.set_title(f"{title} alpha against inclination".strip())
    return save_figure(fig, path)


def _phase_figure(results: Results, title: str, path: Path) -> Path:
    """Phase plots of psi and of alpha."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    axes[0].plot(results["psi"].values / deg, results["psi_rate"].values / deg, lw=0.8)
    axes[0].set_xlabel("psi [deg]")
    axes[0].set_ylabel("psi-dot [deg/s]")
    axes[1].plot(results["alpha"].values / deg, results["alpha_rate"].values / deg, lw=0.8)
    axes[1].set_xlabel("alpha [deg]")
    axes[1].set_ylabel("alpha-dot [deg/s]")
    axes[0].set_title(f"{title} phase plots".strip())
    return save_figure(fig, path)


def _delta_v_figure(results: Results, t: np.ndarray, title: str, path: Path) -> Path:
    """Speed of the tips (or payloads) relative to the centre of mass against time [h]."""
    speeds, labels = _tip_speeds(results)
    fig, ax = plt.subplots(figsize=(7.5, 3.5))
    for k, label in enumerate(labels):
        ax.plot(t, speeds[:, k], label=label)
    ax.set_xlabel("time [h]")
    ax.set_ylabel("delta-V to the CoM [m/s]")
    ax.legend(fontsize=8)
    ax.set_title(f"{title} tip speed relative to the centre of mass".strip())
    return save_figure(fig, path)


def _tension_figure(results: Results, t: np.ndarray, title: str, path: Path) -> Path:
    """Tension of every segment, and stress when the tether has a section, against time."""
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
    return save_figure(fig, path)


def model_family(results: Results) -> str:
    """Which figure set fits the run.

    From ``metadata["model"]`` (``WebSystem``, ``MMET``, ``TetherSystem``) and the model's
    parameter dump; failing those, from the series (a rigid body with a motor: MMET;
    ``psi``: tether).

    Args:
        results: the run.

    Returns:
        ``"web"``, ``"mmet"`` or ``"tether"``.

    Raises:
        InputError: the run is of none of these families.
    """
    meta = results.metadata
    name = str(meta.get("model", ""))
    if name == "WebSystem" or web_record(meta.get("parameters")) is not None:
        return "web"
    if name == "MMET" or ("body_spin_rate" in results and "psi" in results):
        return "mmet"
    if name == "TetherSystem" or "psi" in results:
        return "tether"
    raise InputError(
        f"'results' are of no known model family {list(FAMILIES)} (model {name!r}; "
        f"series {sorted(results)[:8]}...)"
    )


def write_mmet_figures(results: Results, folder: str | Path, title: str = "") -> list[Path]:
    """Write ``spin.png``: facility spin rate, motor torque and stator rate over time.

    Args:
        results: an MMET run.
        folder: where the PNG file goes.
        title: prefix of the figure's title.

    Returns:
        The path written, or nothing if the run has none of these series.
    """
    panels = [
        (name, label, scale)
        for name, label, scale in [
            ("body_spin_rate", "facility spin [rad/s]", 1.0),
            ("motor_torque", "motor torque [N m]", 1.0),
            ("stator_rate", "stator rate [rad/s]", 1.0),
        ]
        if name in results
    ]
    if not panels:
        return []
    title = f"{title} facility spin and motor".strip()
    path = Path(folder) / "spin.png"
    return [_stacked(results, results.time / 3600.0, panels, "time [h]", title, path)]


def _stacked(
    series: Results,
    t: np.ndarray,
    rows: list[tuple[str, str, float]],
    xlabel: str,
    title: str,
    path: Path,
) -> Path:
    """One panel per ``(name, label, scale)`` row of ``series`` against ``t``, stacked."""
    fig, axes = plt.subplots(
        len(rows), 1, figsize=(7.5, 2.4 * len(rows)), sharex=True, squeeze=False
    )
    for ax, (name, label, scale) in zip(axes[:, 0], rows, strict=True):
        ax.plot(t, series[name].values * scale, lw=0.9)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(xlabel)
    axes[0, 0].set_title(title)
    return save_figure(fig, path)


def web_metrics(results: Results) -> Results:
    """The :func:`~webmbs.web.stability.web_stability` metrics of a web run, as series.

    Args:
        results: a web run; the hub, node masses and thread areas are read from its
            metadata.

    Returns:
        The metrics' series.

    Raises:
        InputError: the metadata lack the web model's parameters or topology.
    """
    from webmbs.web.stability import web_stability

    meta = results.metadata
    record = web_record(meta.get("parameters"))
    topo = meta.get("topology")
    if record is None or not isinstance(topo, dict):
        raise InputError(
            "'results' must carry the web model's parameters and topology in their metadata "
            "(written by webmbs.Simulation)"
        )
    rigid = isinstance(record.get("hub"), dict) and float(record.get("hub_radius") or 0) > 0
    hub = record["hub"]["name"] if rigid else int(record["mesh"]["hub"])
    areas = topo.get("areas_m2")
    areas = None if not areas or any(a is None for a in areas) else np.array(areas)
    return web_stability(results, np.array(topo["node_masses_kg"]), hub, areas=areas).as_results()


def write_web_figure_set(results: Results, folder: str | Path, title: str = "") -> list[Path]:
    """Write the web set into ``folder``.

    1. ``com_offset.png``: web centre of mass minus hub, in plane and along the normal [m];
    2. ``flatness_slack.png``: RMS distance from the best-fit plane [m] and slack fraction;
    3. ``spin_rate.png``: mean spin rate about the normal [rad/s];
    4. ``tension_stress.png``: peak thread tension [N] and, with areas, peak stress [MPa].

    Args:
        results: a web run (see :func:`web_metrics`).
        folder: where the PNG files go.
        title: prefix of every figure's title.

    Returns:
        The paths of the figures written.
    """
    folder = Path(folder)
    metrics = web_metrics(results)
    t = metrics.time
    paths = []

    def panels(file: str, names: list[tuple[str, str, float]], what: str) -> None:
        rows = [(n, lab, sc) for n, lab, sc in names if n in metrics]
        paths.append(
            _stacked(metrics, t, rows, "time [s]", f"{title} {what}".strip(), folder / file)
        )

    panels(
        "com_offset.png",
        [("com_offset_in_plane", "in plane [m]", 1.0), ("com_offset_normal", "normal [m]", 1.0)],
        "web centre of mass minus hub",
    )
    panels(
        "flatness_slack.png",
        [("flatness", "flatness [m]", 1.0), ("slack_fraction", "slack fraction [-]", 1.0)],
        "flatness and slack threads",
    )
    panels("spin_rate.png", [("spin_rate", "spin rate [rad/s]", 1.0)], "mean spin rate")
    panels(
        "tension_stress.png",
        [("peak_tension", "peak tension [N]", 1.0), ("peak_stress", "peak stress [MPa]", 1e-6)],
        "peak thread tension and stress",
    )
    return paths


def write_standard_figures(
    results: Results, folder: str | Path, title: str = "", family: str | None = None
) -> list[Path]:
    """Write the figure set of the run's family into ``folder``.

    Args:
        results: the run.
        folder: where the PNG files go.
        title: prefix of every figure's title.
        family: ``"tether"``, ``"mmet"`` or ``"web"``; default :func:`model_family`.

    Returns:
        The paths of the figures written.

    Raises:
        InputError: ``family`` is none of :data:`FAMILIES`, or (default) the run is of no
            known family.
    """
    if family is None:
        family = model_family(results)
    elif family not in FAMILIES:
        raise InputError(f"'family' must be one of {list(FAMILIES)} (got {family!r})")
    if family == "web":
        return write_web_figure_set(results, folder, title)
    paths = write_figure_set(results, folder, title)
    if family == "mmet":
        paths += write_mmet_figures(results, folder, title)
    return paths
