"""Reproduce the measurements behind the integrator defaults (webmbs/solver.py,
docs/guide/tethers.md).

    python tools/integrator_study.py        # about 6 minutes (the implicit ECI runs are slow)

1. Tension and libration error of RK44 against h * omega_axial (10 km dumbbell, 20 min),
   inertial and orbital frames, against a run at h * omega = 0.03.
2. psi error over an orbit of generalised-alpha in the inertial frame and in the orbital
   frame, against RK44 in the inertial frame (the reason the inertial frame uses RK44 only).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs.bench.runner import dumbbell
from webmbs.units import deg, km


def step_study() -> None:
    system = dumbbell()
    omega = system.network().highest_axial_frequency()
    print(f"1. RK44 step vs accuracy, omega_axial = {omega:.3f} rad/s, 20 minutes")
    for frame in ("inertial", "orbital"):
        ref = None
        for h_omega in (0.03, 0.32, 0.5, 0.63, 1.26, 1.9):
            per_sample = max(1, round(6.0 * omega / h_omega))  # 6 s samples, whole steps
            h = 6.0 / per_sample
            sim = wm.Simulation(
                system, frame=frame, solver=wm.SolverSettings(step=h, output_interval=6.0)
            )
            res = sim.run(duration=1200.0)
            tension, psi = res["tension"].values[:, 0], res["psi"].values
            if ref is None:
                ref = (tension, psi)
                continue
            print(
                f"   {frame:9s} h*omega = {h * omega:4.2f}: tension error "
                f"{np.abs(tension - ref[0]).max() / ref[0].max():.1e}, psi error "
                f"{np.abs(psi - ref[1]).max():.1e} rad"
            )


def implicit_study() -> None:
    print("2. generalised-alpha vs RK44 over 1 orbit (1 km, 20-node chain, psi0 = 10 deg)")
    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether(
            length=1 * km,
            axial_stiffness=1e5,
            mass_per_length=1e-2,
            n_segments=19,
            damping_ratio=0.05,
        ),
        end_a=wm.PointMass(20.0),
        end_b=wm.PointMass(20.0),
        attitude=wm.Attitude(psi=10 * deg),
    )
    period = system.orbit.period
    reference = wm.Simulation(system, frame="inertial").run(orbits=1)
    grid = reference.time
    for frame, h in (("inertial", 0.1), ("inertial", 1.0), ("orbital", 1.0), ("orbital", 0.555)):
        solver = wm.SolverSettings(method="GeneralizedAlpha", step=h, output_interval=period / 200)
        res = wm.Simulation(system, frame=frame, solver=solver).run(orbits=1)
        err = np.abs(res["psi"](grid) - reference["psi"].values).max()
        print(
            f"   GA {frame:9s} h = {h:5.3f} s: max psi error {err / deg:.2e} deg "
            f"({res.metadata['wall_time_s']:.1f} s wall)"
        )


if __name__ == "__main__":
    step_study()
    implicit_study()
