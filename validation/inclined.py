"""The MMET on an inclined orbit against the 5-degree-of-freedom Lagrangian reference.

Source: webmbs.analytic.integrate_inclined, the thesis's 5-DOF model (R, theta, inclination,
psi, alpha; McKenzie 2010, ch. 4) derived with sympy (tools/derive_inclined.py) for a rigid
line of point masses with exact gravity and a spin torque about the orbit normal. Exudyn
runs the elastic MMET (rigid facility, tension-only tethers, motor against a stator).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.units import deg, km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import run_text

INCLINATION = 51.6 * deg
THETA0 = 30 * deg  # start away from the node line, where the 5-DOF coordinates are singular


def _mmet(attitude: wm.Attitude, drive: wm.MotorDrive | None) -> wm.MMET:
    """A stiff, massless-tether MMET: two 100 kg payloads on 1 km arms, a small facility on
    20 m booms (the rotor passes its torque to the cables through root tension x boom)."""
    return wm.MMET(
        orbit=wm.Orbit.circular(
            altitude=500 * km, inclination=INCLINATION, raan=0.0, arg_latitude=THETA0
        ),
        facility=wm.RigidBody.disc(200.0, 1.0),
        tether=wm.Tether(
            length=1 * km, axial_stiffness=1e7, mass_per_length=0.0, damping_ratio=0.2
        ),
        payload_a=wm.PointMass(100.0, "A"),
        payload_b=wm.PointMass(100.0, "B"),
        hub_radius=20.0,
        drive=drive,
        attitude=attitude,
    )


def _reference(system: wm.MMET, t: np.ndarray, torque: float) -> wm.Results:
    """The rigid line with the MMET's point masses at their initial offsets."""
    net = system.network()
    body_state = net.bodies[0]
    points = [net.positions[0], body_state.position, net.positions[-1]]
    masses = (net.masses[0], body_state.mass, net.masses[-1])
    line = analytic.RigidLineBody.through_points(masses, points, net.mu)
    a = system.attitude
    y0 = analytic.inclined_initial_state(
        line,
        system.orbit.semi_major_axis,
        INCLINATION,
        THETA0,
        a.psi,
        a.alpha,
        a.psi_rate,
        a.alpha_rate,
    )
    spin = (lambda tt, y: torque) if torque else None
    return analytic.integrate_inclined(line, y0, t, torque=spin)


def _direction_error(res: wm.Results, ref: wm.Results) -> np.ndarray:
    """Angle [rad] between the simulated and the reference tether directions (ECI)."""
    p = res["position"].values
    u = p[:, -1] - p[:, 0]
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    cos = np.clip(np.einsum("tk,tk->t", u, ref["u"].values), -1.0, 1.0)
    return np.arccos(cos)


def run(ctx: Context) -> list[CaseResult]:
    return [_steady_spin(ctx), _spin_up(ctx)]


def _steady_spin(ctx: Context) -> CaseResult:
    n = wm.Orbit.circular(altitude=500 * km).mean_motion
    system = _mmet(wm.Attitude(alpha=10 * deg, psi_rate=8 * n), None)
    res = wm.Simulation(system, frame="inertial").run(orbits=0.1 if ctx.quick else 0.3)
    ref = _reference(system, res.time, 0.0)
    err = _direction_error(res, ref)
    x = res.time / system.orbit.period
    plot = compare_plot(
        ctx.plot_path("inclined_steady_spin"),
        "Spinning MMET on a 51.6 deg orbit: Exudyn vs 5-DOF Lagrangian",
        [
            (x, res["alpha"].values / deg, "alpha, Exudyn"),
            (x, ref["alpha"].values / deg, "alpha, 5-DOF"),
        ],
        "time [orbits]",
        "alpha [deg]",
        error=(x, err / deg, "direction error [deg]"),
    )
    return CaseResult(
        name="inclined_steady_spin_vs_5dof",
        quantity="max angle between the Exudyn and the 5-DOF tether directions",
        measured=float(err.max()),
        reference=0.0,
        rel_error=float(err.max()),
        unit="rad",
        tolerance=1e-4,
        source="webmbs.analytic.integrate_inclined (5-DOF Lagrangian, exact gravity, sympy)",
        tolerance_reason="1e-4 rad: the simulated tether stretches under its spin tension "
        "(strain 1e-6 at E A = 1e7 N) and the facility adds its own spin inertia (5e-7 of "
        "the line's), both absent from the rigid point-mass line; each shifts the spin phase "
        "by its relative size per radian of spin, about 1e-5 rad over the 15 rad of the run",
        detail=f"{run_text(res)}; spin 8 n, alpha0 = 10 deg; final inclination change "
        f"{(res['inclination'].values[-1] - INCLINATION) / deg:.2e} deg (Exudyn), "
        f"{(ref['iota'].values[-1] - INCLINATION) / deg:.2e} deg (5-DOF)",
        plots=(str(plot),),
    )


def _spin_up(ctx: Context) -> CaseResult:
    tau = 0.2  # [N m], well below root tension x boom (8 N m) of the hanging MMET
    drive = wm.MotorDrive(wm.ConstantTorque(tau), counter_inertia=1e3, update_interval=0.0)
    system = _mmet(wm.Attitude(), drive)
    res = wm.Simulation(system, frame="inertial").run(orbits=0.3)  # quick too: the
    # torque's effect grows as t^2 and the coupling lag as t, so a short run is not a check
    ref = _reference(system, res.time, tau)
    free = _reference(system, res.time, 0.0)
    # compare the torque's effect: psi with the motor minus psi of the free hanging tether
    effect = ref["psi"].values - free["psi"].values
    err = np.abs(res["psi"].values - ref["psi"].values)
    x = res.time / system.orbit.period
    plot = compare_plot(
        ctx.plot_path("inclined_spin_up"),
        "MMET spin-up from rest on a 51.6 deg orbit, tau = 0.2 N m",
        [
            (x, res["psi"].values / deg, "psi, Exudyn"),
            (x, ref["psi"].values / deg, "psi, 5-DOF with torque"),
            (x, free["psi"].values / deg, "psi, 5-DOF without torque"),
        ],
        "time [orbits]",
        "psi [deg]",
        error=(x, err / deg, "|error| [deg]"),
    )
    rel = float(err.max() / np.abs(effect).max())
    return CaseResult(
        name="inclined_spin_up_vs_5dof",
        quantity="max |psi_exudyn - psi_5dof| / max torque effect on psi",
        measured=rel,
        reference=0.0,
        rel_error=rel,
        tolerance=2e-2,
        source="webmbs.analytic.integrate_inclined with a spin torque about the orbit normal",
        tolerance_reason="2 %: the motor drives the rotor, which passes the torque to the "
        "cables through their root tension on the booms, a soft torsional coupling that the "
        "rigid line of the reference does not have; the difference falls with the coupling "
        "stiffness (measured 2.6 % on 5 m booms, 0.6 % on these 20 m booms)",
        detail=f"{run_text(res)}; torque effect on psi {np.abs(effect).max() / deg:.3e} deg",
        plots=(str(plot),),
    )
