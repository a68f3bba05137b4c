"""Conserved quantities of an undamped librating dumbbell: energy, angular momentum, Jacobi.

Sources: Beletsky & Levin, *Dynamics of Space Tether Systems* (1993), ch. 2
(``../shared/reference/analytic-references.md``, "Conserved quantities"): without damping or
torque, the total energy T + V and the angular momentum about the Earth's centre are
constant in the inertial frame; on a circular reference orbit, the Jacobi integral
E - n H_z is constant in the frame rotating at n.

Each drift is the least-squares slope times one orbit period
(:func:`webmbs.results.analysis.drift_per_period`), divided by the tether's own scale: (3/2) n^2 I
for energy and Jacobi (the depth of the gravity-gradient well), I n for the angular
momentum, I = m_r L^2 the dumbbell's inertia about its centre of mass. The orbit's own
energy and angular momentum are 6e7 and 1.8e8 times these scales, so the inertial-frame
quantities are floored by the rounding of 7e6 m coordinates, not by the integrator.
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs.results.analysis import drift_per_period
from webmbs.units import deg
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import rigid_dumbbell, run_text

BELETSKY = "Beletsky & Levin 1993, ch. 2 (analytic-references.md: conserved quantities)"
EPS = float(np.finfo(float).eps)


def run(ctx: Context) -> list[CaseResult]:
    orbits = 1.0 if ctx.quick else 3.0
    system = rigid_dumbbell(wm.Attitude(psi=20 * deg))
    net = system.network()
    m1, m2 = net.masses
    length = float(np.linalg.norm(net.positions[1] - net.positions[0]))
    inertia = m1 * m2 / (m1 + m2) * length**2
    n = system.orbit.mean_motion
    scales = {"energy": 1.5 * n * n * inertia, "angular": inertia * n}

    inertial = wm.Simulation(system, frame="inertial").run(orbits=orbits)
    orbital_ga = wm.Simulation(system, frame="orbital").run(orbits=orbits)
    explicit = wm.Simulation(system, frame="inertial").solver  # the default RK44 step
    orbital_rk = wm.Simulation(system, frame="orbital", solver=explicit).run(orbits=orbits)

    steps_per_orbit = system.orbit.period / inertial.metadata["solver"]["step"]
    orbit_energy = abs(float(inertial["energy"].values[0]))
    orbit_momentum = abs(float(inertial["angular_momentum_normal"].values[0]))
    # rounding the state to eps of |r| and |v| each step moves the orbit's energy by about
    # M v^2 eps = 2 eps |E| and its angular momentum by about M R v eps = eps H, at random: a
    # random walk over one orbit's steps, relative to the tether's scale
    floor_e = 2 * EPS * orbit_energy * np.sqrt(steps_per_orbit) / scales["energy"]
    floor_h = EPS * orbit_momentum * np.sqrt(steps_per_orbit) / scales["angular"]
    common = (
        f"undamped symmetric dumbbell 2 x 500 kg, 1 km, E A = 1e7 N, psi0 = 20 deg, "
        f"{orbits:g} orbits; I = {inertia:.6g} kg m^2"
    )
    return [
        _drift_case(
            ctx,
            "energy_drift_inertial",
            inertial,
            "energy",
            scales["energy"],
            "(3/2) n^2 I",
            tolerance=4 * floor_e,
            reason=f"4x the rounding floor {floor_e:.1e}: the total energy is dominated by the "
            f"orbit's {orbit_energy:.3g} J = {orbit_energy / scales['energy']:.2g} scales, and "
            "rounding of the 7e6 m state each RK44 step moves it by ~2 eps |E| at random, a "
            f"random walk of sqrt({steps_per_orbit:.0f} steps) per orbit (measured: the drift "
            "changes sign and size at random with h, it does not fall as h^4). RK44's own "
            "truncation error at this step is below 1e-10 of the scale (the same step in the "
            "orbital frame conserves E - n H to 1e-9)",
            detail=common,
        ),
        _drift_case(
            ctx,
            "angular_momentum_drift_inertial",
            inertial,
            "angular_momentum_normal",
            scales["angular"],
            "I n",
            tolerance=4 * floor_h,
            reason=f"4x the rounding floor {floor_h:.1e}: the orbit carries "
            f"{orbit_momentum / scales['angular']:.2g} scales of angular momentum and each step "
            "rounds it by ~eps H at random (a random walk over the orbit's steps); the "
            "along-track rounding changes E and H together (dE = n dH), so the E - n H of the "
            "same run drifts far less (see detail)",
            detail=common
            + "; Jacobi E - n H of this run: "
            + _drift_text(inertial, "jacobi", scales["energy"]),
        ),
        *_jacobi_cases(ctx, orbital_ga, orbital_rk, scales["energy"], common),
    ]


def _jacobi_cases(
    ctx: Context, orbital_ga: wm.Results, orbital_rk: wm.Results, scale: float, common: str
) -> list[CaseResult]:
    """The drift of E - n H in the orbital frame, generalised-alpha and RK44, per orbit over
    ``scale`` = (3/2) n^2 I [J]."""
    return [
        _drift_case(
            ctx,
            "jacobi_drift_orbital",
            orbital_ga,
            "jacobi",
            scale,
            "(3/2) n^2 I",
            tolerance=1e-6,
            reason="1e-6: with the default generalised-alpha (h = T/10000, spectral radius 0.8) "
            "the drift is set by where modified Newton stops (absolute tolerance 1e-6): "
            "measured 3.0e-7 per orbit at atol 1e-6 and 1.1e-8 at atol 1e-9, nearly the same "
            "at h = T/20000 or with spectral radius 1; the O(h^2) truncation at h omega_lib = "
            "1.1e-3 and the numerical damping of the axial mode (elastic energy 1e-7 of the "
            "scale) are far smaller. 1e-6 is 5x the measured Newton-limited drift",
            detail=common,
        ),
        _drift_case(
            ctx,
            "jacobi_drift_orbital_rk44",
            orbital_rk,
            "jacobi",
            scale,
            "(3/2) n^2 I",
            tolerance=3e-8,
            reason="3e-8: RK44 (global error O(h^4)) at the default explicit step resolves the "
            "libration with h omega_lib = 1.5e-4 and the axial mode with h omega = 0.5, so its "
            "truncation drift is far below 1e-10; the fitted slope is limited by the sample "
            "noise of E - n H formed from 7e6 m ECI coordinates (sigma ~2e-8 of the scale), "
            "whose least-squares slope error is sigma sqrt(12/N) / (orbits) = 5e-9 per orbit "
            "over one orbit of 200 samples (1e-9 over three); 3e-8 is 6x the one-orbit level",
            detail=common,
        ),
    ]


def _drift_text(res: wm.Results, name: str, scale: float) -> str:
    y = res[name].values
    drift = drift_per_period(res.time, y, res.metadata["orbit_period_s"]) / scale
    excursion = np.max(np.abs(y - y[0])) / scale
    return f"drift {drift:.2e} per orbit, max excursion {excursion:.2e} of the scale"


def _drift_case(
    ctx: Context,
    name: str,
    res: wm.Results,
    series: str,
    scale: float,
    scale_text: str,
    tolerance: float,
    reason: str,
    detail: str,
) -> CaseResult:
    y = res[series].values
    period = res.metadata["orbit_period_s"]
    drift = drift_per_period(res.time, y, period) / scale
    excursion = np.max(np.abs(y - y[0])) / scale
    x = res.time / period
    plot = compare_plot(
        ctx.plot_path(name),
        f"{name}: ({series} - initial) / {scale_text}",
        [(x, (y - y[0]) / scale, f"{series}, {res.metadata['frame']} frame")],
        "time [orbits]",
        f"change / {scale_text}",
    )
    return CaseResult(
        name=name,
        quantity=f"drift of {series} per orbit / {scale_text}",
        measured=drift,
        reference=0.0,
        rel_error=abs(drift),
        tolerance=tolerance,
        source=BELETSKY + f"; {series} from webmbs.results.outputs (kinetic + point-mass gravity + "
        "elastic), slope by webmbs.results.analysis.drift_per_period",
        tolerance_reason=reason,
        detail=f"{run_text(res)}; {detail}; scale {scale_text} = {scale:.4g}; max excursion "
        f"{excursion:.2e} of the scale; {res.metadata['steps']} steps",
        plots=(str(plot),),
    )
