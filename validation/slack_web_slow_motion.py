"""The slow motion of a slack web over ten spins: the implicit slack-web solver against RK44.

Source: the lumped model integrated by RK44 at three times the threads' axial step with the
symbolic tension-only law (the reference of ``validation/slack_threads.py``), over the same
ten spin periods. The implicit solver (``WebSystem.solver(slack=True)``: generalised-alpha,
spectral radius 0, 800 steps per spin, co-rotating, the threads' active set) must give the
same slow motion, spin by spin: the mean centre-of-mass offset, spin rate and slack
fraction over every spin period.

The web: the 4 x 4 reference web braced by corner tethers (``square_web(...,
corner_tethers=True)``; the plain grid has no equilibrium with a mass off its hub and folds,
``docs/guide/webs.md``). One 2 kg robot crawls from the hub to the middle of an edge at
0.2 m/s (ramps of 0.2 m/s^2, arriving after 51 s, four spins) and stays there. While it
crawls, 5-8 % of the threads are slack and the spin rate falls from 0.50 to 0.45 rad/s
(the robot takes its share of the angular momentum); parked, the web is taut again.

A robot that turns at once at the edge (the maps' return trip) gives its web an impulse
that the implicit solver's step (25 times the threads' axial period) cannot resolve: the
threads that snap taut stay taut there (an inelastic catch), where RK44 lets them rebound
(restitution 0.85 at the damping ratio 0.05). The spin rate and the CoM offset still agree
(4e-5 and 2e-4 of the limit), but up to a tenth of the threads are slack in RK44 and taut
in the implicit run for a spin after the turn; this case measures the slow motion of a
crawl without that impulse (``docs/design/slack-webs.md``).

The slack fraction compared is that of the slow motion: a thread counts as slack over a
tenth of a spin (ten samples) if its tension is zero at all of them. RK44 resolves the
threads' axial vibrations (above 1 kHz, 2000 periods in a tenth of a spin), and a taut
thread at a low tension that vibrates is slack for part of every period; the implicit
solver damps those modes (spectral radius 0). Counted sample by sample, RK44's slack
fraction is up to 0.15 higher in the spins after the robot's turn at the edge; the slow
motion does not see it.
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs.model.robots import Robot, with_robots
from webmbs.validate.case import CaseResult, Context
from webmbs.web import edge_route, square_web
from webmbs.web.reference import reference_web
from webmbs.web.stability import web_stability

ROBOT_MASS, SPEED, DIVISIONS = 2.0, 0.2, 4  # [kg] [m/s] [-]
COM_TOLERANCE = 1e-3  # of the verdict's limit
COM_REASON = (
    "the offset decides the verdict, against a tenth of the web's size: 1e-3 of that limit "
    "is 1.4 mm on this web; measured 6e-6 (8 micrometres; the spin means agree to 1.2 %)"
)
SPIN_TOLERANCE = 1e-4
SPIN_REASON = (
    "as slack_web_implicit_spin_rate: generalised-alpha's O(h^2) error on the velocities; "
    "measured 2.2e-5, in the spin of the robot's braking"
)
SLACK_TOLERANCE = 0.05
SLACK_REASON = (
    "the threads the robot crosses as it brakes snap taut; the implicit step (25 axial "
    "periods) makes each catch inelastic where RK44 lets it rebound, so for about a spin "
    "up to two of the 44 threads (0.045) are slack in RK44 only: measured 0.039 in the "
    "spin of the braking, 0 in the spins of the steady crawl and of the parked robot"
)
SOURCE = "RK44 at h omega_max = 1.5 with the symbolic tension-only law, same web and robot"


def braced_web_with_robot():
    """The braced 4 x 4 reference web and its robot's crawl out to an edge."""
    mesh = square_web(
        20.0, DIVISIONS, material="dyneema", thread_diameter=0.5e-3, corner_tethers=True
    )
    web = reference_web(DIVISIONS, mesh=mesh)
    route = edge_route(mesh, DIVISIONS)
    robot = Robot("r0", ROBOT_MASS, route, speed=SPEED, acceleration=SPEED)
    return web, with_robots(web, [robot])


WINDOW = 10  # samples (a tenth of a spin) over which a slack thread stays slack


def slow_slack(tension: np.ndarray) -> np.ndarray:
    """Fraction of threads slack over each window of ``WINDOW`` samples (zero tension at
    every one), at the window's samples, from ``tension`` [N], shape (t, threads)."""
    n = tension.shape[0] // WINDOW * WINDOW
    slack = (tension[:n] <= 0.0).reshape(-1, WINDOW, tension.shape[1]).all(axis=1)
    fraction = np.repeat(slack.mean(axis=1), WINDOW)
    return np.concatenate([fraction, np.full(tension.shape[0] - n, fraction[-1])])


def spin_means(spins: float, explicit: bool) -> tuple[np.ndarray, float, int, float]:
    """Per-spin means of (CoM offset [m], spin rate [rad/s], slow slack fraction [-]),
    shape (spins, 3), the run's wall time [s] and steps, and the web's size [m]."""
    web, model = braced_web_with_robot()
    solver = web.solver("orbital", slack=True, explicit=explicit)
    sim = wm.Simulation(model, frame="orbital", solver=solver)
    period = web.spin_period
    res = sim.run(duration=spins * period)
    st = web_stability(res, sim.network.masses, web.mesh.hub)
    slack = slow_slack(np.asarray(res["tension"].values))
    t = np.asarray(st.time)
    rows = []
    for k in range(max(1, round(spins))):
        m = (t >= k * period - 1e-9) & (t < (k + 1) * period - 1e-9)
        rows.append([np.mean(st.com_offset_in_plane[m]), np.mean(st.spin_rate[m])])
        rows[-1].append(np.mean(slack[m]))
    return np.array(rows), res.metadata["wall_time_s"], res.metadata["steps"], st.size


def run(ctx: Context) -> list[CaseResult]:
    spins = 1.0 if ctx.quick else 10.0
    imp, wall_i, steps_i, size = spin_means(spins, explicit=False)
    ref, wall_e, steps_e, _ = spin_means(spins, explicit=True)
    detail = (
        f"braced 4 x 4 web, one 2 kg robot crawling to an edge at 0.2 m/s, {spins:g} "
        f"spins; implicit {wall_i:.1f} s ({steps_i} steps) against RK44 {wall_e:.1f} s "
        f"({steps_e} steps)"
    )
    scale = 0.1 * size  # the verdict's limit (webmbs.web.stability)
    k_com = int(np.argmax(np.abs(imp[:, 0] - ref[:, 0])))
    k_spin = int(np.argmax(np.abs(imp[:, 1] / ref[:, 1] - 1.0)))
    k_slack = int(np.argmax(np.abs(imp[:, 2] - ref[:, 2])))
    return [
        CaseResult(
            name="slack_web_slow_motion_com_offset",
            quantity="per-spin mean in-plane CoM offset, worst spin [m]",
            measured=float(imp[k_com, 0]),
            reference=float(ref[k_com, 0]),
            rel_error=float(abs(imp[k_com, 0] - ref[k_com, 0]) / scale),
            tolerance=COM_TOLERANCE,
            source=SOURCE,
            tolerance_reason=COM_REASON,
            unit="m",
            detail=f"{detail}; relative to the verdict's limit, {scale:.3g} m (spin "
            f"{k_com + 1}; {abs(imp[k_com, 0] / ref[k_com, 0] - 1):.1%} of that spin's mean)",
        ),
        CaseResult(
            name="slack_web_slow_motion_spin_rate",
            quantity="per-spin mean spin rate, worst spin [rad/s]",
            measured=float(imp[k_spin, 1]),
            reference=float(ref[k_spin, 1]),
            tolerance=SPIN_TOLERANCE,
            source=SOURCE,
            tolerance_reason=SPIN_REASON,
            unit="rad/s",
            detail=f"{detail} (spin {k_spin + 1})",
        ),
        CaseResult(
            name="slack_web_slow_motion_slack_fraction",
            quantity="per-spin mean slow slack fraction, worst spin [-]",
            measured=float(imp[k_slack, 2]),
            reference=float(ref[k_slack, 2]),
            rel_error=float(abs(imp[k_slack, 2] - ref[k_slack, 2])),
            tolerance=SLACK_TOLERANCE,
            source=SOURCE,
            tolerance_reason=SLACK_REASON,
            detail=f"{detail}; the difference in fraction of threads (spin {k_slack + 1}); "
            f"per spin, implicit {np.round(imp[:, 2], 4).tolist()}, RK44 "
            f"{np.round(ref[:, 2], 4).tolist()}",
        ),
    ]
