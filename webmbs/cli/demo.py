"""The demo: build a tethered dumbbell, simulate it in Exudyn, validate it against the
analytic Lagrangian, write plots, a report, the results file and a VTK series.

Run with ``webmbs demo --out out/demo`` (``--quick`` for one orbit).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.exports import write_pvd
from webmbs.results.analysis import mean_period
from webmbs.results.files import atomic_write, make_folder
from webmbs.units import deg, km
from webmbs.viz.plotting import compare_plot, plt, save_figure, series_plot

#: the demo's tolerance: 0.5 % of the libration amplitude. The Exudyn model is an elastic
#: 10-segment chain, the reference a rigid line with the same point masses; their difference
#: is the tether's elastic stretch and sag (about 1e-4 here) plus the integrator.
PSI_TOLERANCE = 5e-3


def build_model() -> wm.TetherSystem:
    """A 10 km Dyneema tether (2 mm, 10 segments) between 1000 kg and 500 kg, psi0 = 10 deg."""
    return wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether.from_material(
            wm.material("dyneema"), 10 * km, diameter=2e-3, n_segments=10, damping_ratio=0.05
        ),
        end_a=wm.PointMass(1000.0, "mother"),
        end_b=wm.PointMass(500.0, "daughter"),
        attitude=wm.Attitude(psi=10 * deg),
    )


@dataclass(frozen=True)
class DemoCheck:
    """The demo's comparison of the chain's libration with the rigid line's.

    Attributes:
        reference: The rigid line's results at the run's sample times.
        error: ``|psi - psi_ref|`` at every sample [rad].
        rel: The largest error over the reference's amplitude [-].
        period: The chain's mean libration period [s] (NaN in a quick run).
        passed: Whether ``rel <= PSI_TOLERANCE``.
    """

    reference: Any
    error: np.ndarray
    rel: float
    period: float
    passed: bool


def main(out: Path, quick: bool = False) -> int:
    """Run the demo into ``out``: one orbit with ``quick``, else three.

    Returns:
        The exit status: 0 if the libration matches the reference within tolerance, else 1.
    """
    out = make_folder(out, "'--out'")
    system = build_model()
    orbits = 1.0 if quick else 3.0
    sim = wm.Simulation(system, frame="orbital")
    res = sim.run(orbits=orbits)
    print(
        f"simulated {orbits:g} orbits: {res.metadata['steps']} steps of "
        f"{sim.solver.method} in {res.metadata['wall_time_s']:.2f} s"
    )
    check = check_libration(system, sim, res, quick)
    plots = _plots(out, res, check, system.orbit.mean_motion)
    results_file = res.save(out / "dumbbell.npz")
    pvd = write_pvd(res, out / "vtk", every=5, name="dumbbell")  # topology from res.metadata
    files = [results_file, pvd, *plots]
    report = _report(system, sim, res, check, files)
    atomic_write(out / "report.md", lambda fh: fh.write("\n".join(report) + "\n"), mode="w")
    print("\n".join(report[2:8]))
    print(f"wrote {out / 'report.md'}")
    return 0 if check.passed else 1


def check_libration(
    system: wm.TetherSystem, sim: wm.Simulation, res: wm.Results, quick: bool
) -> DemoCheck:
    """Compare the run's pitch angle with the planar Lagrangian of the rigid line."""
    net = sim.network
    body = analytic.RigidLineBody.through_points(net.masses, net.positions, net.mu)
    y0 = analytic.circular_orbit_state(body, system.orbit.semi_major_axis, psi0=10 * deg)
    ref = analytic.integrate_planar(body, y0, res.time)
    err = np.abs(res["psi"].values - ref["psi"].values)
    amplitude = float(np.max(np.abs(ref["psi"].values)))
    rel = float(err.max() / amplitude)
    period = mean_period(res.time, res["psi"].values, offset=0.0) if not quick else float("nan")
    return DemoCheck(ref, err, rel, period, rel <= PSI_TOLERANCE)


def _plots(out: Path, res: wm.Results, check: DemoCheck, n: float) -> list[Path]:
    """The libration against the reference, the tensions, and the tether's shape."""
    t_orb = res.time * n / (2 * np.pi)
    ref, err = check.reference, check.error
    plots = [
        compare_plot(
            out / "psi.png",
            "In-plane libration: Exudyn chain vs Lagrangian rigid line",
            [
                (t_orb, res["psi"].values / deg, "Exudyn, 10-segment chain"),
                (t_orb, ref["psi"].values / deg, "Lagrangian (scipy DOP853)"),
            ],
            "time [orbits]",
            "psi [deg]",
            error=(t_orb, err / deg, "|error| [deg]"),
        ),
        series_plot(
            out / "tension.png",
            [res["tension"], res["length"], res["R"]],
            "Segment tensions, tether length and orbit radius",
        ),
    ]
    fig, ax = plt.subplots(figsize=(5, 6))
    rel_pos = res["relative_position"].values
    for k in np.linspace(0, len(res.time) - 1, 7).astype(int):
        ax.plot(rel_pos[k, :, 1], rel_pos[k, :, 0], ".-", lw=1, label=f"t = {t_orb[k]:.2f} orbits")
    ax.set_xlabel("along-track y [m]")
    ax.set_ylabel("radial x [m]")
    ax.set_aspect("equal")
    ax.legend(fontsize=7)
    ax.set_title("Tether shape in the LVLH frame")
    plots.append(save_figure(fig, out / "shape.png"))
    return plots


def _report(
    system: wm.TetherSystem,
    sim: wm.Simulation,
    res: wm.Results,
    check: DemoCheck,
    files: list[Path],
) -> list[str]:
    """The lines of ``report.md``; ``files``: the results file, the PVD, then the plots."""
    results_file, pvd, *plots = files
    n = system.orbit.mean_motion
    err = check.error
    return [
        "# webmbs demo: tethered dumbbell",
        "",
        f"- model: {system.tether.length / km:g} km Dyneema tether, "
        f"{system.tether.n_segments} segments, end masses {system.end_a.mass:g} kg and "
        f"{system.end_b.mass:g} kg, 400 km circular orbit, psi0 = 10 deg",
        f"- Exudyn: {res.metadata['frame']} frame, {sim.solver.method}, "
        f"h = {sim.solver.step:.3g} s, {res.metadata['steps']} steps, "
        f"{res.metadata['wall_time_s']:.2f} s wall",
        "- reference: planar Lagrangian with exact point-mass gravity (webmbs.analytic.planar)",
        f"- max |psi error| = {err.max() / deg:.3e} deg = {check.rel:.2e} of the amplitude "
        f"(tolerance {PSI_TOLERANCE:.0e}): **{'pass' if check.passed else 'FAIL'}**",
        f"- libration period {check.period:.1f} s; small-amplitude theory 2 pi/(sqrt(3) n) = "
        f"{analytic.small_libration_period(n):.1f} s, 10 deg elliptic-integral theory "
        f"{analytic.large_libration_period(n, 10 * deg):.1f} s",
        f"- peak tension {res['tension'].values.max():.3f} N, peak stress "
        f"{res['stress'].values.max() / 1e6:.3f} MPa, lowest safety factor "
        f"{res['safety_factor'].values.min():.3g}",
        "",
        f"Files: `{results_file.name}` (all series with units), `vtk/{pvd.name}` (ParaView), "
        + ", ".join(f"`{p.name}`" for p in plots),
        "",
        *[f"![{p.stem}]({p.name})" for p in plots],
    ]
