"""A web spun up from rest by its hub's motor, through rigid booms (thesis ch. 6's hub).

A square net (10 m, 4 x 4 cells, 1 mm Dyneema, 1 kg corner satellites) starts at rest, its
threads at rest length. A rigid hub (a 20 kg disc of 0.5 m with four 1 kg booms out to
6.5 m) holds the four corner ties at its boom tips; its motor drives it with a constant
torque against a 200 kg m^2 stator for ``t_on``, then stops; the web coasts.

Sources:

- the motor's torque is internal (rotor against stator): hub + web + stator keep their
  angular momentum (any text on rigid-body dynamics);
- once the net has come up to speed with the hub and stopped sloshing against it, the whole
  turns as one body: its rate is the impulse the motor gave, I_s |w_s| (read off the
  stator), over the inertia of hub + net at the rest shape, sum m r^2 + I_hub;
- the net is deployed: spinning keeps it at its rest size (its threads taut at strains of
  1e-5), where a net tied to a small hub's rim is pulled onto the hub instead
  (docs/guide/webs.md, "Spin-up from rest needs booms": a thread from radius r gives a
  corner at R a moment arm of at most r, so the tension that turns it pulls it inward
  R / r times harder).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import ConstantTorque, MotorDrive
from webmbs.validate.case import CaseResult, Context
from webmbs.web import WebSystem, square_web

from ._common import run_text, torque_free_orbit

STATOR = 200.0  # [kg m^2]
BOOM = 6.5  # [m], the corners are at 5 sqrt(2) = 7.07 m


def boom_web(torque: float, t_on: float, boom_length: float = BOOM) -> WebSystem:
    """The web of the module notes at rest; ``boom_length`` 0: ties on the rim instead."""
    mesh = square_web(10.0, 4, material="dyneema", thread_diameter=1e-3, corner_tethers=True)
    drive = MotorDrive(
        ConstantTorque(torque), counter_inertia=STATOR, off_time=t_on, update_interval=0.01
    )
    return WebSystem(
        torque_free_orbit(),
        mesh,
        spin_rate=0.0,
        corner_masses=1.0,
        hub=RigidBody.disc_with_booms(20.0, 0.5, 1.0, BOOM),
        hub_radius=0.5,
        boom_length=boom_length,
        damping_ratio=0.2,
        motor=drive,
        pretension=False,
    )


def run(ctx: Context) -> list[CaseResult]:
    # quick: a harder, shorter spin-up (8 N m for 20 s); full: 4 N m for 40 s. Both give
    # the same impulse, 160 N m s, about 0.61 rad/s
    torque, t_on, t_end = (8.0, 20.0, 30.0) if ctx.quick else (4.0, 40.0, 70.0)
    web = boom_web(torque, t_on)
    net = web.network()
    # RK44 at the threads' axial step in the inertial frame: round-off on the momentum
    solver = web.solver("inertial", spin_rate=0.6, samples_per_spin=50)
    sim = wm.Simulation(web, frame="inertial", solver=solver)
    res = sim.run(duration=t_end)
    t = res.time
    h, impulse = web.motor_momentum(res)
    h_err = float(np.abs(h - h[0]).max() / impulse)

    inertia = web.spin_inertia()  # hub + net about the normal at the rest shape
    rigid_rate = impulse / inertia
    # the corners' mean rate over the last 10 s (about one spin)
    window = t >= t_end - 10.0
    rel = web.plane_offsets(res)
    angle = web.spin_angles(res)
    i0 = int(np.argmax(window))
    rates = (angle[-1] - angle[i0]) / (t[-1] - t[i0])
    rate = float(rates.mean())

    # the net's size: its radius of gyration (nodes, hub excluded) against the rest shape's
    m = net.masses
    offsets = net.positions - m @ net.positions / m.sum()  # web axes = inertial x, y here
    gyration = np.sqrt((m * (rel**2).sum(axis=2)).sum(axis=1) / m.sum())
    rest_gyration = float(np.sqrt(m @ (offsets[:, :2] ** 2).sum(axis=1) / m.sum()))
    smallest = float(gyration[window].min())
    slack = (res["tension"].values[window] <= 0.0).mean()
    common = (
        f"{run_text(res)}; 10 m 4 x 4 net at rest, 1 kg corners, hub disc 20 kg r 0.5 m + "
        f"four 1 kg booms to {BOOM} m, {torque:g} N m for {t_on:g} s against a "
        f"{STATOR:g} kg m^2 stator, coast to {t_end:g} s"
    )
    return [
        CaseResult(
            name="boom_hub_spin_up_from_rest_angular_momentum",
            quantity="max |H_spin + I_s w_s - H0| / (I_s w_s at the end), spin-up from rest",
            measured=float(h[-1]),
            reference=float(h[0]),
            rel_error=h_err,
            tolerance=1e-6,
            source="the motor's torque is internal (rotor against its stator): hub + web + "
            "stator keep their angular momentum",
            tolerance_reason="RK44 at the axial step and round-off: measured 5e-11 of the "
            "impulse; 1e-6 bounds RK44's O(h^4) error on the thread forces that carry it",
            detail=f"{common}; impulse {impulse:.4f} N m s",
        ),
        CaseResult(
            name="boom_hub_spin_up_from_rest_spin_rate",
            quantity="mean rate of the four corners over the last 10 s vs impulse / "
            "(sum m r^2 + I_hub)",
            measured=rate,
            reference=rigid_rate,
            rel_error=abs(rate - rigid_rate) / rigid_rate,
            tolerance=2e-3,
            source="spun up and coasting, hub and net turn as one body with the motor's "
            "impulse I_s |w_s|; inertia at the rest shape",
            tolerance_reason="2e-3: the net still sloshes against the hub after the motor "
            "stops (the hub's rate swings by about +-1.5 %, a 10 s mean leaves < 1e-3 of it; "
            "measured 2.5e-4 after 4 N m for 40 s, 5.7e-4 after the quick run's 8 N m for "
            "20 s), and the spin's stretch adds 2 eps ~ 1e-4 to the inertia",
            detail=f"{common}; corner rates [rad/s] "
            + ", ".join(f"{x:.6f}" for x in rates)
            + f"; I = {inertia:.4f} kg m^2",
        ),
        _deployed_case(smallest, rest_gyration, slack, res, common),
    ]


def _deployed_case(
    smallest: float, rest_gyration: float, slack: float, res: wm.Results, common: str
) -> CaseResult:
    """The net's smallest radius of gyration [m] after the spin-up against its rest shape's."""
    return CaseResult(
        name="boom_hub_spin_up_from_rest_deployed",
        quantity="smallest radius of gyration of the net over the last 10 s vs its rest shape's",
        measured=smallest,
        reference=rest_gyration,
        rel_error=abs(smallest - rest_gyration) / rest_gyration,
        tolerance=2e-2,
        source="spinning keeps the net at its rest size, threads taut at strains ~1e-5; "
        "tied to the rim instead of booms the same net is pulled onto the hub (docs/guide/webs.md)",
        tolerance_reason="2e-2: the corners (99 % of the net's mass) hang on 0.57 m ties "
        "from the boom tips and swing on them as the net sloshes; a tie 30 deg off "
        "radial brings its corner in by 1 % (measured 7e-5, quick 4.5e-4; the rim-tied "
        "net of tests/test_web_hub.py collapses to a fraction of its size)",
        detail=f"{common}; slack threads over the last 10 s {slack:.1%} of samples "
        f"(the sloshing: axial damping does not reach the net's in-plane swing); peak "
        f"tension {float(res['tension'].values.max()):.3f} N",
    )
