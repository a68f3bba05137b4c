"""Deployment and retrieval (thesis ch. 5): reeled tethers against the variable-length
Lagrangian reference and the conservation laws.

Sources:

- the dumbbell with its length as a coordinate (:mod:`webmbs.analytic.deployment`, derived
  with sympy in ``tools/derive_deployment.py``): ``psi'' = -2 (l'/l)(psi' + n)
  - (3/2) n^2 sin 2 psi`` in the plane. With ``l' = c n l`` its steady angle is
  ``sin 2 psi = -4c/3`` (Cosmo & Lorenzini, *Tethers in Space Handbook*, 1997, ch. 3;
  Beletsky & Levin 1993, ch. 4), with no steady state for ``c > 3/4``; linearised about the
  steady angle the Coriolis term damps libration as ``exp(-c n t)`` while paying out and
  amplifies it while reeling in;
- angular momentum: a spinning tether paid out or reeled in without torque keeps
  ``I(l) Omega``; for the massless dumbbell ``Omega = Omega0 (l0 / l)^2``
  (:func:`webmbs.analytic.spin_rate_with_length`);
- mass: the reel's stored cable plus the chain plus the end bodies is constant.

The comparisons with the Lagrangian reference run in the Hill frame, the linear gravity
gradient the reference assumes; the exact-gravity frames differ from it by O(l / R) (measured
2e-3 of the steady angle at 10 km), which the frame cases (``validation/frames.py``) cover.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.units import deg, km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import ALTITUDE, run_text, torque_free_orbit

SOURCE = (
    "variable-length dumbbell Lagrangian, webmbs.analytic.integrate_deployment "
    "(sympy-derived; Cosmo & Lorenzini 1997 ch. 3: sin 2psi = -4c/3 for l' = c n l)"
)

MASSES = (200.0, 20.0)  # mother (with the reel) and daughter [kg]


def _dumbbell(
    reel: wm.Reel,
    *,
    orbit: wm.Orbit | None = None,
    psi: float = 0.0,
    psi_rate: float = 0.0,
    axial_stiffness: float = 1e6,
) -> wm.TetherSystem:
    """A massless tether (the reference's model) on a reel in the mother, 30 km stored."""
    tether = wm.Tether(
        length=30 * km, axial_stiffness=axial_stiffness, mass_per_length=0.0, n_segments=1
    )
    return wm.TetherSystem(
        orbit or wm.Orbit.circular(altitude=ALTITUDE),
        tether,
        wm.PointMass(MASSES[0], "mother"),
        wm.PointMass(MASSES[1], "daughter"),
        wm.Attitude(psi=psi, psi_rate=psi_rate),
        reel=reel,
    )


def _path_result(
    name: str, quantity: str, relative: float, reason: str, detail: str, plot: Path
) -> CaseResult:
    """A psi(t) path check against the Lagrangian reference: max error over a scale."""
    return CaseResult(
        name=name,
        quantity=quantity,
        measured=relative,
        reference=0.0,
        rel_error=relative,
        tolerance=1e-3,
        source=SOURCE,
        tolerance_reason=reason,
        detail=detail,
        plots=(str(plot),),
    )


def _exponential(ctx: Context, c: float, orbits: float) -> list[CaseResult]:
    """Deployment l' = c n l from 100 m and psi = 0: the path against the reference, and
    the angle it settles at against sin 2psi = -4c/3."""
    orbit = wm.Orbit.circular(altitude=ALTITUDE)
    n = orbit.mean_motion
    profile = wm.ExponentialLength(length0=100.0, c=c, n=n)
    res = wm.Simulation(_dumbbell(wm.Reel(100.0, profile=profile)), frame="hill").run(orbits=orbits)
    ref = analytic.integrate_deployment(n, 0.0, 0.0, res.time, length=profile)
    psi, psi_ref = res["psi"].values, ref["psi"].values
    steady = analytic.exponential_deployment_angle(c)
    err = float(np.max(np.abs(psi - psi_ref)))
    envelope = float(np.exp(-c * n * res.time[-1]))  # residual libration / initial offset
    tag = f"c{c:g}".replace(".", "")
    x = res.time * n / (2 * np.pi)
    plot = compare_plot(
        ctx.plot_path(f"deployment_angle_{tag}"),
        f"Exponential deployment l' = {c:g} n l: in-plane angle",
        [
            (x, psi / deg, "Exudyn (Hill frame), reeled tether"),
            (x, psi_ref / deg, "variable-length Lagrangian (DOP853)"),
            (x, np.full_like(x, steady / deg), "steady angle asin(-4c/3)/2"),
        ],
        "time [orbits]",
        "psi [deg]",
        error=(x, np.abs(psi - psi_ref) / deg, "|error| [deg]"),
    )
    ratio = res["free_length"].values[-1] / res["free_length"].values[0]
    detail = (
        f"{run_text(res)}, {orbits:g} orbits, free length 100 m -> "
        f"{res['free_length'].values[-1] / km:.2f} km (x{ratio:.0f}); {MASSES[0]:g} + "
        f"{MASSES[1]:g} kg, massless tether, E A = 1e6 N"
    )
    return [
        _path_result(
            f"deployment_angle_{tag}_path",
            f"max |psi - psi_ref| / |psi_steady|, l' = {c:g} n l from psi = 0",
            err / abs(steady),
            "1e-3: generalised-alpha at h = T/10000 (second order, numerical damping 0.8 on "
            "the axial mode only) and the tether's axial compliance, strain T/EA < 1e-7; the "
            "rest length follows the profile's piecewise-linear interpolant (error l'' h^2/8 "
            "= 1e-9 of l). Measured 7.4e-7 at c = 0.25, 5.5e-7 at c = 0.5 (5e-5 and 1e-5 before "
            "the solver refreshed its Jacobian at every step while the masses change)",
            f"{detail}; max error {err / deg:.2e} deg",
            plot,
        ),
        CaseResult(
            name=f"deployment_angle_{tag}_steady",
            quantity=f"psi at the end of the run vs asin(-4c/3)/2, c = {c:g}",
            measured=float(psi[-1]),
            reference=steady,
            unit="rad",
            tolerance=2.0 * envelope,
            source="Cosmo & Lorenzini 1997, ch. 3: steady deployment angle sin 2psi = -4c/3",
            tolerance_reason=f"2 exp(-c n t_end) = {2 * envelope:.3g}: started at psi = 0, "
            "the libration about the steady angle decays as exp(-c n t) (the Coriolis term "
            "-2 c n psi' of the linearised equation), so the angle is within that envelope "
            "of its steady value; the factor 2 covers the nonlinear start",
            detail=f"{detail}; psi_end = {psi[-1] / deg:.4f} deg, steady {steady / deg:.4f} deg",
        ),
    ]


def _no_steady_state(ctx: Context) -> list[CaseResult]:
    """l' = n l (c = 1 > 3/4): the tether swings past every steady angle."""
    orbit = wm.Orbit.circular(altitude=ALTITUDE)
    n = orbit.mean_motion
    profile = wm.ExponentialLength(length0=100.0, c=1.0, n=n)
    res = wm.Simulation(_dumbbell(wm.Reel(100.0, profile=profile)), frame="hill").run(orbits=0.5)
    ref = analytic.integrate_deployment(n, 0.0, 0.0, res.time, length=profile)
    # the rigid reference may need a compressive "tension"; a real tether goes slack there,
    # so compare while the reference's tension is positive
    taut = np.cumprod(ref["tension"].values > 0.0).astype(bool)
    err = float(np.max(np.abs(res["psi"].values - ref["psi"].values)[taut]))
    lowest = float(np.min(res["psi"].values))
    limit = -45 * deg  # the largest steady angle, reached at c = 3/4
    x = res.time * n / (2 * np.pi)
    plot = compare_plot(
        ctx.plot_path("deployment_no_steady_state"),
        "l' = n l (c = 1 > 3/4): no steady angle",
        [
            (x, res["psi"].values / deg, "Exudyn (Hill frame)"),
            (x, ref["psi"].values / deg, "variable-length Lagrangian"),
            (x, np.full_like(x, -45.0), "largest steady angle (c = 3/4)"),
        ],
        "time [orbits]",
        "psi [deg]",
    )
    detail = (
        f"{run_text(res)}, 0.5 orbit, 100 m -> {res['free_length'].values[-1] / km:.2f} km; "
        f"the reference's tension turns negative at t = {res.time[taut][-1]:.0f} s"
    )
    return [
        _path_result(
            "deployment_c1_path_while_taut",
            "max |psi - psi_ref| / 45 deg while the reference tension > 0, c = 1",
            err / (45 * deg),
            "1e-3, as deployment_angle_c025_path (same integrator and tether); after the "
            "reference's tension turns negative the tension-only tether goes slack and the "
            "rigid reference no longer applies",
            f"{detail}; max error {err / deg:.2e} deg",
            plot,
        ),
        CaseResult(
            name="deployment_c1_no_steady_state",
            quantity="lowest psi beyond the largest steady angle -45 deg (c = 1 > 3/4)",
            measured=lowest,
            reference=limit,
            unit="rad",
            rel_error=max(0.0, (lowest - limit) / abs(limit)),
            tolerance=0.0,
            source="sin 2psi = -4c/3 has no solution for c > 3/4 (Cosmo & Lorenzini 1997)",
            tolerance_reason="one-sided: passes only if the tether swings beyond -45 deg, "
            "the steady angle of the largest deployment rate that has one",
            detail=f"{detail}; lowest psi {lowest / deg:.2f} deg",
        ),
    ]


def _spin(ctx: Context, l0: float, l1: float, omega0: float) -> CaseResult:
    """A spinning dumbbell paid out (or reeled in) without torque: Omega l^2 constant."""
    orbit = torque_free_orbit()
    n = orbit.mean_motion
    duration = 3 * 2 * np.pi / 0.03  # about three turns at the mean spin rate
    profile = wm.QuinticLength(l0, l1, 0.0, duration)
    system = _dumbbell(
        wm.Reel(l0, profile=profile), orbit=orbit, psi_rate=omega0 - n, axial_stiffness=1e7
    )
    solver = wm.SolverSettings(method="GeneralizedAlpha", step=0.05, output_interval=1.0)
    res = wm.Simulation(system, frame="inertial", solver=solver).run(duration=duration)
    rate = res["psi_rate"].values + n
    expected = analytic.spin_rate_with_length(l0, omega0, res["free_length"].values)
    name = "spin_down_payout" if l1 > l0 else "spin_up_retrieval"
    plot = compare_plot(
        ctx.plot_path(name),
        f"{name}: spin rate while the length goes {l0 / km:g} -> {l1 / km:g} km",
        [
            (res.time, rate, "Exudyn (inertial frame)"),
            (res.time, expected, "Omega0 (l0/l)^2"),
        ],
        "time [s]",
        "spin rate [rad/s]",
        error=(res.time, np.abs(rate / expected - 1.0), "relative error"),
    )
    return CaseResult(
        name=name,
        quantity=f"spin rate at the end / Omega0 (l0/l)^2, {l0 / km:g} -> {l1 / km:g} km",
        measured=float(rate[-1]),
        reference=float(expected[-1]),
        unit="rad/s",
        tolerance=2e-4,
        source="I(l) Omega = const without torque; for the massless dumbbell I = m l^2, "
        "Omega = Omega0 (l0/l)^2 (webmbs.analytic.spin_rate_with_length)",
        tolerance_reason="2e-4: the central body is 1e-8 of the Earth's mu, so the "
        "gravity-gradient torque, (n/Omega)^2 < 1e-9, is negligible; the elastic stretch "
        "T/EA (< 3e-5 at E A = 1e7 N) lengthens the arm and slows the spin by twice that; "
        "generalised-alpha at h = 0.05 s (about 500 steps per turn) conserves the angular "
        "momentum to 6e-6 here. Measured 1.1e-5 paying out, 8.9e-5 reeling in (the "
        "spin-up raises the tension 27-fold)",
        detail=f"{run_text(res)}; {duration:.0f} s; Omega0 = {omega0:g} rad/s; end rate "
        f"{rate[-1]:.6g} rad/s (x{rate[-1] / omega0:.4f})",
        plots=(str(plot),),
    )


def _mass_cycle(ctx: Context) -> CaseResult:
    """Deploy 1 -> 5 km and recover to 1 km: reel + chain + bodies keep their mass."""
    orbit = wm.Orbit.circular(altitude=ALTITUDE)
    period = orbit.period
    out = wm.QuinticLength(1 * km, 5 * km, 0.0, 0.5 * period)
    back = wm.QuinticLength(5 * km, 1 * km, 0.5 * period, period)

    def pick(method: str):
        def value(t):
            t = np.asarray(t, dtype=float)
            first = getattr(out, method)(t)
            return np.where(t < 0.5 * period, first, getattr(back, method)(t))

        return value

    profile = wm.LengthFunction(pick("length"), pick("rate"), pick("acceleration"))
    tether = wm.Tether.from_material(
        wm.material("dyneema"), 10 * km, diameter=0.5e-3, n_segments=5, damping_ratio=0.1
    )
    system = wm.TetherSystem(
        orbit,
        tether,
        wm.PointMass(MASSES[0], "mother"),
        wm.PointMass(MASSES[1], "daughter"),
        reel=wm.Reel(1 * km, profile=profile),
    )
    res = wm.Simulation(system, frame="orbital").run(orbits=1.0)
    mass = res["total_mass"].values
    drift = float(np.max(np.abs(mass - mass[0])) / mass[0])
    free = res["free_length"].values
    return CaseResult(
        name="mass_conservation_deploy_recover",
        quantity="max |M(t) - M(0)| / M(0), reel + 5-node chain + end bodies, 1 -> 5 -> 1 km",
        measured=drift,
        reference=0.0,
        rel_error=drift,
        tolerance=1e-13,
        source="conservation of mass: the reel's stored cable, the free chain and the end "
        "bodies, read back from the Exudyn objects at every sample",
        tolerance_reason="1e-13: the masses are linear in the free length with slopes that "
        "sum to zero, so only round-off of a sum of six numbers near 220 kg remains "
        "(2e-16 each)",
        detail=f"{run_text(res)}; Dyneema 0.5 mm, {tether.mass_per_length * 1e3:.3f} g/m; "
        f"cable mass {tether.mass:.3f} kg; free length {free[0] / km:.2f} -> "
        f"{free.max() / km:.2f} -> {free[-1] / km:.2f} km; M = {mass[0]:.6f} kg",
    )


def _retrieval(ctx: Context, orbits: float) -> list[CaseResult]:
    """Retrieval 10 km -> 2 km with a 2 deg libration: the swing grows, as the reference."""
    orbit = wm.Orbit.circular(altitude=ALTITUDE)
    n, period = orbit.mean_motion, orbit.period
    profile = wm.QuinticLength(10 * km, 2 * km, 0.0, orbits * period)
    psi0 = 2 * deg
    res = wm.Simulation(_dumbbell(wm.Reel(10 * km, profile=profile), psi=psi0), frame="hill").run(
        orbits=orbits
    )
    ref = analytic.integrate_deployment(n, psi0, 0.0, res.time, length=profile)
    psi, psi_ref = res["psi"].values, ref["psi"].values
    err = float(np.max(np.abs(psi - psi_ref)))
    last = res.time >= res.time[-1] - 0.5 * period
    growth = float(np.ptp(psi[last]) / (2 * psi0))
    growth_ref = float(np.ptp(psi_ref[last]) / (2 * psi0))
    x = res.time / period
    plot = compare_plot(
        ctx.plot_path("retrieval_libration"),
        "Retrieval 10 -> 2 km: the libration grows",
        [
            (x, psi / deg, "Exudyn (Hill frame)"),
            (x, psi_ref / deg, "variable-length Lagrangian"),
        ],
        "time [orbits]",
        "psi [deg]",
        error=(x, np.abs(psi - psi_ref) / deg, "|error| [deg]"),
    )
    detail = f"{run_text(res)}, {orbits:g} orbits, quintic 10 -> 2 km, psi0 = 2 deg"
    return [
        _path_result(
            "retrieval_libration_path",
            "max |psi - psi_ref| / max |psi_ref|, retrieval 10 -> 2 km",
            err / float(np.max(np.abs(psi_ref))),
            "1e-3, as deployment_angle_c025_path (same integrator; the swing is larger, so "
            "the integrator's phase error grows with it)",
            f"{detail}; max error {err / deg:.2e} deg",
            plot,
        ),
        CaseResult(
            name="retrieval_libration_growth",
            quantity="peak-to-peak swing in the last half orbit / initial (4 deg), vs reference",
            measured=growth,
            reference=growth_ref,
            tolerance=1e-3,
            source=SOURCE + "; retrieval amplifies libration (the Coriolis term -2 (l'/l) "
            "psi' pumps energy in while l' < 0)",
            tolerance_reason="1e-3, as the path check; the growth itself (x"
            f"{growth_ref:.1f}) is the physics shown",
            detail=f"{detail}; swing grows x{growth:.2f} (reference x{growth_ref:.2f})",
        ),
    ]


def _mmet_payout(ctx: Context) -> CaseResult:
    """An MMET paying both arms out from its spinning facility: spin angular momentum."""
    orbit = torque_free_orbit()
    profile = wm.QuinticLength(100.0, 300.0, 0.0, 120.0)
    mmet = wm.MMET(
        orbit=orbit,
        facility=wm.RigidBody.disc(1000.0, 2.0),
        tether=wm.Tether(
            length=300.0, axial_stiffness=1e5, mass_per_length=1e-3, n_segments=1, damping_ratio=0.1
        ),
        payload_a=wm.PointMass(100.0, "payload A"),
        payload_b=wm.PointMass(100.0, "payload B"),
        hub_radius=2.0,
        attitude=wm.Attitude(psi_rate=0.2),
        reel=wm.Reel(100.0, profile=profile),
    )
    sim = wm.Simulation(mmet, frame="inertial")
    # the weak body's orbit takes 670 days: sample every second of the 150 s run instead
    sim.solver = dataclasses.replace(sim.solver, output_interval=1.0)
    res = sim.run(duration=150.0)
    total = res["total_mass"].values[:, None]
    spin = res["angular_momentum"].values - total * np.cross(
        res["com_position"].values, res["com_velocity"].values
    )
    h = spin[:, 2]
    drift = float(np.max(np.abs(h - h[0])) / abs(h[0]))
    rate = res["body_spin_rate"].values[:, 0]
    return CaseResult(
        name="mmet_payout_spin_angular_momentum",
        quantity="max |H_spin(t) - H_spin(0)| / H_spin(0), MMET arms paid out 100 -> 300 m",
        measured=drift,
        reference=0.0,
        rel_error=drift,
        tolerance=1.5e-3,
        source="conservation of angular momentum about the centre of mass (no external "
        "torque: a central body of 1e-8 of the Earth's mu); facility, both arms' material "
        "and payloads",
        tolerance_reason="1.5e-3: the cable's momentum transfer between the Eulerian nodes "
        "errs by O(lambda / N^2) (measured on this MMET: 5e-3 at 10 g/m and N = 1, 1.3e-3 "
        "at N = 2, 3.4e-4 at N = 4, linear in lambda), so 1 g/m at N = 1 gives about 5e-4 "
        "(one segment per arm keeps the case fast: no light interior node sets the step); "
        "RK44 at the default step conserves it to 1e-6",
        detail=f"{run_text(res)}; facility 1000 kg disc, 2 x 100 kg payloads, 1 g/m cable, "
        f"1 segment, quintic 100 -> 300 m in 120 s; facility spin {rate[0]:.4f} -> "
        f"{rate[-1]:.4f} rad/s",
    )


def run(ctx: Context) -> list[CaseResult]:
    scale = 0.5 if ctx.quick else 1.0
    return [
        *_exponential(ctx, 0.25, 3.0 * scale),
        *_exponential(ctx, 0.5, 1.5 * scale),
        *_no_steady_state(ctx),
        _spin(ctx, 1 * km, 3 * km, 0.09),
        _spin(ctx, 3 * km, 1 * km, 0.01),
        _mass_cycle(ctx),
        *_retrieval(ctx, 2.0 * scale),
        _mmet_payout(ctx),
    ]
