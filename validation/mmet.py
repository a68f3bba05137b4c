"""The motorised momentum-exchange tether: spin-up, eclipse switching, spinning tension.

Sources: angular momentum balance dH/dt = tau (analytic-references.md, conserved
quantities); the cylindrical shadow (analytic-references.md, Eclipse) and
webmbs.orbits.eclipse.shadow_intervals; the spinning massive tether
T(s) = Omega^2 [m L + rho A (L^2 - s^2)/2] (analytic-references.md, Tension).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import MMET, ConstantTorque, MotorDrive
from webmbs.orbits.eclipse import Eclipse, shadow_intervals
from webmbs.units import km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import run_text

TAU = 20.0  # motor torque [N m]
STATOR = 1e3  # counter-inertia [kg m^2]


def _mmet(tether: wm.Tether, drive: MotorDrive | None, spin: float, payload: float = 100.0):
    return MMET(
        orbit=wm.Orbit.circular(altitude=400 * km),
        facility=RigidBody.disc(1000.0, 2.0),
        tether=tether,
        payload_a=wm.PointMass(payload, "A"),
        payload_b=wm.PointMass(payload, "B"),
        hub_radius=2.0,
        drive=drive,
        attitude=wm.Attitude(psi_rate=spin),
    )


def run(ctx: Context) -> list[CaseResult]:
    return [_spin_up(ctx), _eclipse(ctx), _spinning_tension(ctx)]


def _spin_up(ctx: Context) -> CaseResult:
    """Constant motor torque: the rotor + tethers + payloads gain tau t of angular momentum
    about the spin axis; the stator takes -tau t."""
    tether = wm.Tether(
        length=1 * km, axial_stiffness=2e5, mass_per_length=2e-3, n_segments=2, damping_ratio=0.1
    )
    # spinning at 0.02 rad/s the root tension (50 N) on the 2 m hub can pass 100 N m: the
    # tethers follow the rotor instead of winding round it
    system = _mmet(tether, MotorDrive(ConstantTorque(TAU), counter_inertia=STATOR), spin=0.02)
    duration = 150.0 if ctx.quick else 600.0
    res = wm.Simulation(system, frame="inertial").run(duration=duration)
    h_total = res["angular_momentum"].values[:, 2]
    h_stator = STATOR * res["stator_rate"].values[:, 0]
    gained = (h_total - h_stator) - (h_total[0] - h_stator[0])
    t = res.time
    plot = compare_plot(
        ctx.plot_path("mmet_spinup_angular_momentum"),
        "MMET spin-up: angular momentum of rotor + tethers + payloads",
        [(t, gained, "Exudyn"), (t, TAU * t, "tau t")],
        "time [s]",
        "H - H0 [kg m^2/s]",
        error=(t, gained - TAU * t, "difference"),
    )
    return CaseResult(
        name="mmet_spinup_angular_momentum",
        quantity="angular momentum gained by rotor, tethers and payloads about the spin axis",
        measured=float(gained[-1]),
        reference=TAU * t[-1],
        unit="kg m^2/s",
        tolerance=1e-3,
        source="dH/dt = tau for a constant motor torque (analytic-references.md); the "
        "counter-inertia takes -tau t",
        tolerance_reason="1e-3 of tau t: the total angular momentum about the Earth's centre "
        "(7e13 kg m^2/s) is kept to the round-off of inertial coordinates, about 1 kg m^2/s "
        "over the run, against tau t = 12000 kg m^2/s",
        detail=f"{run_text(res)}; stator I w = {h_stator[-1]:.6g} vs -tau t = {-TAU * t[-1]:.6g}",
        plots=(str(plot),),
    )


def _eclipse(ctx: Context) -> CaseResult:
    """A solar-powered motor off in Earth's shadow: the time it ran, read from the stator's
    final rate (it integrates the torque), against the sunlit time of the facility's
    orbit from the cylindrical shadow model."""
    orbit = wm.Orbit.circular(altitude=400 * km)
    eclipse = Eclipse(sun_direction=(-1.0, 0.3, 0.0))  # in the orbit plane: a long eclipse
    # heavy, soft tether: the run is about the switch, not the tether's stiffness
    tether = wm.Tether(length=200.0, axial_stiffness=2e4, mass_per_length=1.0, n_segments=1)
    drive = MotorDrive(ConstantTorque(TAU), counter_inertia=STATOR, eclipse=eclipse)
    system = _mmet(tether, drive, spin=0.05, payload=50.0)
    duration = orbit.period * (0.6 if ctx.quick else 1.0)
    res = wm.Simulation(system, frame="inertial").run(duration=duration)
    t_end = res.time[-1]
    ran = -STATOR * res["stator_rate"].values[-1, 0] / TAU
    intervals = shadow_intervals(orbit, eclipse, 0.0, t_end)
    dark = float(np.sum(intervals[:, 1] - intervals[:, 0])) if len(intervals) else 0.0
    expected = t_end - dark
    step = res.metadata["solver"]["step"]
    x = res.time / orbit.period
    plot = compare_plot(
        ctx.plot_path("mmet_eclipse_switching"),
        "Solar-powered motor: on in sunlight, off in shadow",
        [
            (x, res["motor_powered"].values, "motor powered (Exudyn run)"),
            (
                x,
                -STATOR * res["stator_rate"].values[:, 0] / TAU / t_end,
                "motor run time so far / run length",
            ),
        ],
        "time [orbits]",
        "[-]",
    )
    return CaseResult(
        name="mmet_eclipse_switching",
        quantity="time the motor ran (from the stator's rate)",
        measured=float(ran),
        reference=float(expected),
        unit="s",
        tolerance=1e-4,
        source="cylindrical shadow, webmbs.orbits.eclipse.shadow_intervals on the Kepler orbit of "
        "the centre of mass (entry/exit by root finding)",
        tolerance_reason="1e-4: the drive sets its torque every 0.1 s (its control period) "
        "and holds it, so a switch costs at most one period or one "
        f"step (h = {step:.3g} s) per switch, and the facility sits metres from the centre "
        "of mass (1e-3 s of shadow timing); 2 switches in a run of thousands of seconds",
        detail=f"{run_text(res)}; shadow intervals {np.round(intervals, 2).tolist()} s; "
        f"sunlit {expected:.3f} s of {t_end:.3f} s",
        plots=(str(plot),),
    )


def _spinning_tension(ctx: Context) -> CaseResult:
    """Steady spin: the root segment's tension of each arm against the massive-tether
    formula evaluated at its midpoint, with the measured spin rate and angle."""
    tether = wm.Tether(
        length=1 * km, axial_stiffness=2e6, mass_per_length=0.05, n_segments=8, damping_ratio=0.3
    )
    system = _mmet(tether, None, spin=0.02)
    duration = 150.0 if ctx.quick else 400.0
    res = wm.Simulation(system, frame="inertial").run(duration=duration)
    n = system.orbit.mean_motion
    omega_sq = analytic.effective_spin_sq(res["psi"].values, res["psi_rate"].values, n)
    arm = 0.5 * res["span"].values  # from the facility's centre to a tip (symmetric)
    root = tether.segment_length / 2 + system.hub_radius  # root segment midpoint from centre
    lam = tether.mass_per_length
    formula = omega_sq * (system.payload_a.mass * arm + lam * (arm**2 - root**2) / 2)
    measured = res["tension"].values[:, [0 + tether.n_segments - 1, tether.n_segments]]
    rel = np.abs(measured / formula[:, None] - 1)
    settled = res.time > 0.25 * duration  # the damped axial transient of the start
    plot = compare_plot(
        ctx.plot_path("mmet_spinning_root_tension"),
        "Spinning MMET: root tension of both arms vs the massive-tether formula",
        [
            (res.time, measured[:, 0], "arm A root (Exudyn)"),
            (res.time, measured[:, 1], "arm B root (Exudyn)"),
            (res.time, formula, "formula"),
        ],
        "time [s]",
        "tension [N]",
    )
    return CaseResult(
        name="mmet_spinning_root_tension",
        quantity="max |T_root / T(s_root) - 1| after the start transient",
        measured=float(rel[settled].max()),
        reference=0.0,
        rel_error=float(rel[settled].max()),
        tolerance=5e-3,
        source="T(s) = Omega^2 [m L + rho A (L^2 - s^2)/2] (analytic-references.md), Omega^2 "
        "= (psidot + n)^2 + n^2 (3 cos^2 psi - 1), with the lumped tip mass",
        tolerance_reason="5e-3: the lumped chain's tension differs from the continuous "
        "formula by lambda Delta^2 / 8 (see massive_tension_profile), 4e-4 of the root "
        "tension here, and the arms' stretch and the start transient's remains add less",
        detail=f"{run_text(res)}; spin {res['psi_rate'].values.mean():.4g} rad/s",
        plots=(str(plot),),
    )
