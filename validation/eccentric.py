"""Pitch libration on an eccentric orbit (e = 0.1) against the true-anomaly pitch equation.

Source: Beletsky & Levin, *Dynamics of Space Tether Systems* (1993), ch. 2
(``../shared/reference/analytic-references.md``, "Eccentric orbit"): with the true anomaly
nu as independent variable (' = d/dnu),

    (1 + e cos nu) psi'' - 2 e sin nu (1 + psi') + 3 sin psi cos psi = 0,

integrated by :func:`webmbs.analytic.integrate_eccentric_pitch` and read at the simulation's
sample times through Kepler's equation (:func:`webmbs.analytic.true_anomaly_at`). The
dumbbell starts at psi0 = 10 deg with zero pitch rate relative to the local vertical, so
psi'(0) = psidot / nudot = 0.

The reference drops, relative to the Exudyn model (exact point-mass gravity on an elastic
tether whose centre of mass is free to move):

- gravity beyond the linear gradient: the O(L/R) (octupole) torque is proportional to
  m1 - m2 and vanishes for the symmetric dumbbell; the next term is (L/2R)^2 = 5e-9;
- the orbit-attitude coupling: an extended body's centre of mass leaves the Keplerian
  ellipse by O((L/R)^2) = 2e-8, which shifts the true anomaly by that order;
- elasticity: the tension changes by 80 % between perigee and apogee (n^2 ~ 1/r^3), so the
  length and the inertia breathe by the strain T / E A = 7e-8; this dominates the measured
  error (4.4e-7 of the amplitude at E A = 1e7 N, 1.1e-5 at 1e6 N: it scales with 1/E A).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.units import deg, km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import rigid_dumbbell, run_text

ECCENTRICITY = 0.1
PSI0 = 10 * deg


def run(ctx: Context) -> list[CaseResult]:
    orbits = 1.0 if ctx.quick else 3.0
    perigee = wm.R_EARTH + 400 * km
    orbit = wm.Orbit(
        semi_major_axis=perigee / (1 - ECCENTRICITY),
        eccentricity=ECCENTRICITY,
        inclination=0.0,
        raan=0.0,
        arg_perigee=0.0,
        true_anomaly=0.0,
    )
    system = rigid_dumbbell(wm.Attitude(psi=PSI0), orbit=orbit)
    res = wm.Simulation(system, frame="inertial").run(orbits=orbits)
    n = orbit.mean_motion
    nu = analytic.true_anomaly_at(res.time, ECCENTRICITY, n, orbit.true_anomaly)
    ref = analytic.integrate_eccentric_pitch(ECCENTRICITY, PSI0, 0.0, orbit.true_anomaly, nu, n=n)
    psi = res["psi"].values
    psi_ref = ref["psi"].values
    err = np.abs(psi - psi_ref)
    amplitude = float(np.max(np.abs(psi_ref)))
    circular = analytic.integrate_pitch(n, PSI0, 0.0, res.time)["psi"].values
    theta_err = np.max(np.abs(res["theta"].values - nu))
    x = res.time / orbit.period
    plot = compare_plot(
        ctx.plot_path("eccentric_pitch"),
        "Pitch on an e = 0.1 orbit: Exudyn vs true-anomaly pitch equation",
        [
            (x, psi / deg, "Exudyn (inertial frame)"),
            (x, psi_ref / deg, "eccentric pitch equation (DOP853)"),
            (x, circular / deg, "circular-orbit pitch, for scale"),
        ],
        "time [orbits]",
        "psi [deg]",
        error=(x, err / deg, "|error| [deg]"),
    )
    return [
        CaseResult(
            name="eccentric_pitch",
            quantity=f"max |psi_exudyn - psi_ref| over {orbits:g} orbits / amplitude, e = 0.1",
            measured=float(err.max() / amplitude),
            reference=0.0,
            rel_error=float(err.max() / amplitude),
            tolerance=1e-5,
            source="Beletsky & Levin 1993, ch. 2: (1 + e cos nu) psi'' - 2 e sin nu (1 + psi') "
            "+ 3 sin psi cos psi = 0 (webmbs.analytic.integrate_eccentric_pitch), mapped to "
            "time by Kepler's equation (webmbs.analytic.true_anomaly_at)",
            tolerance_reason="1e-5: the terms the reference drops are (L/2R)^2 = 5e-9 of the "
            "gravity torque (the O(L/R) octupole vanishes for equal masses), O((L/R)^2) = 2e-8 "
            "in the centre of mass's orbit, and the breathing of the elastic tether, strain "
            "7e-8 (measured to dominate, 4.4e-7 here, scaling with 1/E A); RK44's truncation "
            "at h = 0.079 s is below 1e-9 and the ECI rounding of the angle below 1e-10 rad. "
            "The eccentricity forcing itself moves psi by tens of per cent of the amplitude "
            "(circular curve in the plot)",
            detail=f"{run_text(res)}, {orbits:g} orbits; a = {orbit.semi_major_axis / km:.2f} "
            f"km, perigee altitude {orbit.perigee_altitude / km:.0f} km, apogee altitude "
            f"{orbit.apogee_altitude / km:.0f} km; symmetric 2 x 500 kg, 1 km, E A = 1e7 N; "
            f"amplitude {amplitude / deg:.4f} deg, max error {err.max() / deg:.2e} deg; centre "
            f"of mass true anomaly vs Kepler: max {theta_err:.1e} rad; max |psi_ecc - "
            f"psi_circular| {np.max(np.abs(psi_ref - circular)) / deg:.2f} deg",
            plots=(str(plot),),
        ),
        _orbital_frame(system, res, orbits),
    ]


def _orbital_frame(system: wm.TetherSystem, inertial: wm.Results, orbits: float) -> CaseResult:
    """The same case in the orbital frame with its default integrator (RK44 on an eccentric
    orbit: webmbs.solver), sample by sample against the inertial run."""
    res = wm.Simulation(system, frame="orbital").run(orbits=orbits)  # default integrator
    default = res.metadata["solver"]
    amplitude = float(np.max(np.abs(inertial["psi"].values)))
    diff = float(np.max(np.abs(res["psi"].values - inertial["psi"].values)) / amplitude)
    return CaseResult(
        name="eccentric_pitch_orbital_frame",
        quantity="max |psi_orbital - psi_inertial| / amplitude, e = 0.1",
        measured=diff,
        reference=0.0,
        rel_error=diff,
        tolerance=1e-5,
        source="the two exact formulations of webmbs.engine (same physics, other coordinates)",
        tolerance_reason="1e-5, as eccentric_pitch: both runs take the same RK44 steps (the "
        "default on an eccentric orbit in either frame), whose truncation is below 1e-9; the "
        "centre of mass moving a e = 680 km from the frame's reference point costs the "
        "orbital frame its precision advantage but nothing else",
        detail=f"{run_text(res)} (the default: {default['method']}, the same step as the "
        "inertial run, so the samples coincide)",
    )
