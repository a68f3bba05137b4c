"""Libration of a rigid dumbbell: periods and the full psi(t) against the analytic references.

Sources: Beletsky & Levin, *Dynamics of Space Tether Systems* (1993), ch. 2; Cosmo &
Lorenzini, *Tethers in Space Handbook* (1997), ch. 1 (``../shared/reference/
analytic-references.md``): pitch omega = sqrt(3) n, large-amplitude period
4 K(sin psi0) / (sqrt(3) n), out-of-plane omega = 2 n; the planar Lagrangian with exact
point-mass gravity is :mod:`webmbs.analytic.planar`.
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.results.analysis import mean_period
from webmbs.units import deg
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import rigid_dumbbell, rigid_line_of

BELETSKY = "Beletsky & Levin 1993, ch. 2 (analytic-references.md: rigid dumbbell)"


def _period_case(
    ctx: Context,
    name: str,
    attitude: wm.Attitude,
    signal: str,
    orbits: float,
    reference: float,
    quantity: str,
    reason: str,
    source: str,
) -> CaseResult:
    system = rigid_dumbbell(attitude)
    res = wm.Simulation(system, frame="orbital").run(orbits=orbits)
    measured = mean_period(res.time, res[signal].values, offset=0.0)
    n = system.orbit.mean_motion
    plot = compare_plot(
        ctx.plot_path(name),
        f"{name}: {signal}(t), measured period {measured:.2f} s",
        [(res.time * n / (2 * np.pi), res[signal].values / deg, f"Exudyn {signal}")],
        "time [orbits]",
        f"{signal} [deg]",
    )
    return CaseResult(
        name=name,
        quantity=quantity,
        measured=measured,
        reference=reference,
        unit="s",
        tolerance=1e-3,
        source=source,
        tolerance_reason=reason,
        detail=f"{res.metadata['frame']} frame, {res.metadata['solver']['method']} "
        f"h = {res.metadata['solver']['step']:.3g} s, {orbits} orbits",
        plots=(str(plot),),
    )


def run(ctx: Context) -> list[CaseResult]:
    orbit = wm.Orbit.circular(altitude=400e3)
    n = orbit.mean_motion
    orbits = 2.0 if ctx.quick else 3.0
    cases = [
        _period_case(
            ctx,
            "libration_small_period",
            wm.Attitude(psi=1 * deg),
            "psi",
            orbits,
            analytic.small_libration_period(n),
            "in-plane libration period, psi0 = 1 deg",
            "0.1 %: the amplitude correction of the pendulum period at 1 deg is k^2/4 = 7.6e-5, "
            "exact gravity differs from the linear gradient by O((L/R)^2) = 2e-8 for a "
            "symmetric 1 km dumbbell, and the tether stretch is 1e-7",
            BELETSKY + ": omega = sqrt(3) n",
        ),
        _period_case(
            ctx,
            "libration_60deg_period",
            wm.Attitude(psi=60 * deg),
            "psi",
            orbits + 1,
            analytic.large_libration_period(n, 60 * deg),
            "in-plane libration period, psi0 = 60 deg",
            "0.1 %: the elliptic-integral period is exact for the rigid "
            "dumbbell in the linear gradient; exact gravity and stretch differ by < 1e-6",
            BELETSKY + ": T = 4 K(sin psi0) / (sqrt(3) n)",
        ),
        _period_case(
            ctx,
            "libration_out_of_plane_period",
            wm.Attitude(alpha=1 * deg),
            "alpha",
            orbits,
            analytic.out_of_plane_period(n),
            "out-of-plane libration period, alpha0 = 1 deg",
            "0.1 %: small-amplitude correction O(alpha0^2) = 3e-4 at 1 deg, coupling to psi "
            "is second order",
            BELETSKY + ": omega = 2 n",
        ),
    ]
    cases.append(_psi_against_planar(ctx, orbits))
    return cases


def _psi_against_planar(ctx: Context, orbits: float) -> CaseResult:
    system = rigid_dumbbell(wm.Attitude(psi=10 * deg))
    res = wm.Simulation(system, frame="orbital").run(orbits=orbits)
    body = rigid_line_of(system)
    radius = system.orbit.semi_major_axis
    y0 = analytic.circular_orbit_state(body, radius, psi0=10 * deg, psidot0=0.0)
    ref = analytic.integrate_planar(body, y0, res.time)
    err = np.abs(res["psi"].values - ref["psi"].values)
    amplitude = np.max(np.abs(ref["psi"].values))
    n = system.orbit.mean_motion
    plot = compare_plot(
        ctx.plot_path("libration_psi_vs_lagrangian"),
        "psi(t): Exudyn vs planar Lagrangian (exact gravity)",
        [
            (res.time * n / (2 * np.pi), res["psi"].values / deg, "Exudyn (orbital frame)"),
            (res.time * n / (2 * np.pi), ref["psi"].values / deg, "Lagrangian, scipy DOP853"),
        ],
        "time [orbits]",
        "psi [deg]",
        error=(res.time * n / (2 * np.pi), err / deg, "|error| [deg]"),
    )
    return CaseResult(
        name="libration_psi_vs_lagrangian",
        quantity=f"max |psi_exudyn - psi_lagrange| over {orbits:g} orbits / amplitude",
        measured=float(err.max() / amplitude),
        reference=0.0,
        rel_error=float(err.max() / amplitude),
        tolerance=1e-3,
        source="webmbs.analytic.planar: planar Lagrangian (R, theta, psi) with exact point-mass "
        "gravity, hand-derived and checked against sympy (tools/derive_planar.py)",
        tolerance_reason="0.1 % of the 10 deg amplitude: both models are exact in gravity; the "
        "differences are the tether stretch (1e-7) and the generalised-alpha "
        "step error O(h^2) with h = T/10000",
        detail=f"max error {err.max() / deg:.3e} deg, amplitude {amplitude / deg:.3f} deg",
        plots=(str(plot),),
    )
