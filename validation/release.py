"""Payload release inside the simulation: the free payload keeps the Kepler orbit of its
release state, and a hanging tether throws it about 7 L above the centre of mass.

Sources: two-body (Kepler) motion of the released payload; the hanging-release result of
analytic-references.md ("apogee about 7 L above", measured from the centre of mass's orbit
radius: 6 L above the release point), exact form in webmbs.throw.release.hanging_release.
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs.model.events import Release
from webmbs.throw.release import hanging_release
from webmbs.units import km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import run_text

ARM = 10 * km  # length of the hanging tether [m]


def run(ctx: Context) -> list[CaseResult]:
    orbit = wm.Orbit.circular(altitude=400 * km)
    # a heavy station and a light payload: the CoM sits near the station, the arm to the
    # payload is L m1/(m1 + m2)
    system = wm.TetherSystem(
        orbit,
        wm.Tether(ARM, 1e7, 0.0, damping_ratio=0.1),
        wm.PointMass(10000.0, "station"),
        wm.PointMass(10.0, "payload"),
    )
    probe = wm.Simulation(system, frame="inertial")
    interval = probe.solver.output_interval
    t_release = 20 * interval  # on a sample, so the release state is stored
    released = wm.TetherSystem(
        orbit,
        system.tether,
        system.end_a,
        system.end_b,
        releases=(Release("end_b", time=t_release),),
    )
    duration = orbit.period * (0.3 if ctx.quick else 0.7)
    res = wm.Simulation(released, frame="inertial").run(duration=duration)
    k = int(np.argmin(np.abs(res.time - t_release)))
    r, v = res["position"].values[:, -1], res["velocity"].values[:, -1]
    at_release = wm.elements_from_state(r[k], v[k])
    final = wm.elements_from_state(r[-1], v[-1])
    apogee_track = np.array(
        [wm.elements_from_state(r[j], v[j]).apogee_radius for j in range(k, len(r))]
    )
    com_radius = float(np.linalg.norm(res["com_position"].values[k]))
    arm = float(np.linalg.norm(r[k] - res["com_position"].values[k]))
    theory = hanging_release(arm, com_radius, orbit.mu, side="upper")
    x = res.time[k:] / orbit.period
    plot = compare_plot(
        ctx.plot_path("release_kepler"),
        "Released payload: osculating apogee during free flight",
        [
            (x, (apogee_track - com_radius) / arm, "Exudyn (free flight)"),
            (x, np.full_like(x, theory.rise / arm), "rigid hanging tether, exact"),
        ],
        "time [orbits]",
        "apogee above the CoM orbit / arm [-]",
    )
    detail = (
        f"{run_text(res)}; released at t = {res.metadata['cut_times_s']['release end_b']:.3f}"
        f" s, arm {arm:.2f} m, CoM radius {com_radius:.1f} m"
    )
    return [
        CaseResult(
            name="release_apogee_kepler",
            quantity="apogee radius of the free payload at the end of the run",
            measured=final.apogee_radius,
            reference=at_release.apogee_radius,
            unit="m",
            tolerance=1e-8,
            source="two-body motion: the osculating elements of a free body are constant; "
            "reference = Kepler elements of the stored release state",
            tolerance_reason="1e-8 of the radius (7 cm): after the release only gravity acts on "
            "the payload, and RK44's truncation at the tether's step is below 1 mm per orbit",
            detail=detail,
            plots=(str(plot),),
        ),
        CaseResult(
            name="release_apogee_hanging_tether",
            quantity="apogee rise above the CoM orbit radius, per arm length",
            measured=(final.apogee_radius - com_radius) / arm,
            reference=theory.rise / arm,
            tolerance=2e-3,
            source="rigid hanging tether on a circular orbit, tip speed n (R + L): rise "
            "7 L + 30 L^2/R + ... (webmbs.throw.release.hanging_release, exact vis-viva)",
            tolerance_reason="2e-3: the simulated tether hangs from a CoM that is not exactly "
            "on a Kepler circle (the exact-gravity orbit rate of an extended body differs by "
            "O((L/R)^2)) and librates slightly under the same effect; the rise is 7 L, so 2e-3 "
            "is 14 m of 70 km",
            detail=f"{detail}; first-order 7 L, exact {theory.rise / arm:.5f} L",
            plots=(),
        ),
    ]
