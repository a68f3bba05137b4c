"""Combined in-plane and out-of-plane libration against the 3-D rigid-dumbbell equations.

Sources: Beletsky & Levin, *Dynamics of Space Tether Systems* (1993), ch. 2; McKenzie (2010)
ch. 3 for the two rotation sequences (``../shared/reference/analytic-references.md``,
"3-D libration"). In the ZY sequence (psi about z, then alpha about the new y), circular
orbit, linear gravity gradient:

    psi''   - 2 (psi' + n) alpha' tan alpha + (3/2) n^2 sin 2 psi = 0
    alpha'' + [(psi' + n)^2 + 3 n^2 cos^2 psi] sin alpha cos alpha = 0,

integrated by :func:`webmbs.analytic.integrate_libration` (derived with sympy in
``tools/derive_libration.py``). The Exudyn run is in the Hill frame, whose linearised field
is exactly the gradient these equations assume, so only the integrator and the tether's
stretch separate the two. The YZ sequence describes the same motion with different angles
(singular at psi = +-90 deg instead of alpha = +-90 deg); integrated from the converted
initial state it must give the same tether direction u(t).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.units import deg
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import rigid_dumbbell, run_text

PSI0, ALPHA0 = 20 * deg, 15 * deg
SOURCE = (
    "Beletsky & Levin 1993, ch. 2: 3-D rigid-dumbbell libration, ZY sequence "
    "(webmbs.analytic.integrate_libration, sympy-derived in tools/derive_libration.py)"
)


def run(ctx: Context) -> list[CaseResult]:
    orbits = 1.0 if ctx.quick else 2.0
    system = rigid_dumbbell(wm.Attitude(psi=PSI0, alpha=ALPHA0))
    n = system.orbit.mean_motion
    res = wm.Simulation(system, frame="hill").run(orbits=orbits)
    ref = analytic.integrate_libration(n, PSI0, ALPHA0, 0.0, 0.0, res.time, sequence="ZY")
    x = res.time / system.orbit.period
    reason = (
        "1e-4 of the amplitude: model and reference share the linear gravity gradient (Hill "
        "frame); the differences are the generalised-alpha O(h^2) phase error at h = T/10000 "
        "(1.6e-5 of the amplitude over 3 orbits in the planar case) and the tether stretch "
        "(1e-7)"
    )
    detail = f"{run_text(res)}, {orbits:g} orbits; symmetric 2 x 500 kg, 1 km, E A = 1e7 N"
    cases = []
    for angle in ("psi", "alpha"):
        sim, exp = res[angle].values, ref[angle].values
        err = np.abs(sim - exp)
        amplitude = float(np.max(np.abs(exp)))
        plot = compare_plot(
            ctx.plot_path(f"libration_3d_{angle}"),
            f"3-D libration (psi0 = 20 deg, alpha0 = 15 deg): {angle}(t)",
            [(x, sim / deg, "Exudyn (Hill frame)"), (x, exp / deg, "ZY equations (DOP853)")],
            "time [orbits]",
            f"{angle} [deg]",
            error=(x, err / deg, "|error| [deg]"),
        )
        cases.append(
            CaseResult(
                name=f"libration_3d_{angle}",
                quantity=f"max |{angle}_exudyn - {angle}_ZY| over {orbits:g} orbits / amplitude",
                measured=float(err.max() / amplitude),
                reference=0.0,
                rel_error=float(err.max() / amplitude),
                tolerance=1e-4,
                source=SOURCE,
                tolerance_reason=reason,
                detail=f"{detail}; amplitude {amplitude / deg:.4f} deg, max error "
                f"{err.max() / deg:.2e} deg",
                plots=(str(plot),),
            )
        )
    cases.append(_sequences_agree(ctx, n, system.orbit.period, orbits))
    return cases


def _sequences_agree(ctx: Context, n: float, period: float, orbits: float) -> CaseResult:
    t = np.linspace(0.0, orbits * period, int(400 * orbits) + 1)
    zy = analytic.integrate_libration(n, PSI0, ALPHA0, 0.0, 0.0, t, sequence="ZY")
    start = analytic.convert_angles(analytic.TetherAngles(PSI0, ALPHA0, 0.0, 0.0, "ZY"), "YZ")
    yz = analytic.integrate_libration(
        n,
        float(start.psi),
        float(start.alpha),
        float(start.psidot),
        float(start.alphadot),
        t,
        sequence="YZ",
    )
    du = np.linalg.norm(zy["u"].values - yz["u"].values, axis=-1)
    jacobi = np.abs(zy["jacobi"].values - yz["jacobi"].values) / abs(zy["jacobi"].values[0])
    x = t / period
    plot = compare_plot(
        ctx.plot_path("libration_3d_sequences"),
        "Tether direction from the ZY and the YZ equations",
        [
            (x, zy["u"].values[:, 2], "u_z, ZY"),
            (x, yz["u"].values[:, 2], "u_z, YZ"),
            (x, zy["u"].values[:, 1], "u_y, ZY"),
            (x, yz["u"].values[:, 1], "u_y, YZ"),
        ],
        "time [orbits]",
        "unit vector component [-]",
        error=(x, du, "|u_ZY - u_YZ|"),
    )
    return CaseResult(
        name="libration_3d_sequences",
        quantity=f"max |u_ZY - u_YZ| over {orbits:g} orbits (analytic vs analytic)",
        measured=float(du.max()),
        reference=0.0,
        rel_error=float(du.max()),
        tolerance=1e-8,
        source=SOURCE + "; YZ equations from the same Lagrangian; initial state converted "
        "with webmbs.analytic.convert_angles",
        tolerance_reason="1e-8: both are DOP853 solutions at rtol = 1e-12 of the same motion "
        "in two coordinate charts, well away from the YZ singularity (|psi_YZ| stays below "
        f"{np.max(np.abs(yz['psi'].values)) / deg:.1f} deg); a wrong term in either set of "
        "equations shows at 1e-3 or more",
        detail=f"YZ start psi = {float(start.psi) / deg:.4f} deg, alpha = "
        f"{float(start.alpha) / deg:.4f} deg; Jacobi integrals agree to {jacobi.max():.1e}",
        plots=(str(plot),),
    )
