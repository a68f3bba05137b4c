"""Crawling robots (issue 5): records, the consistent-mass formulation's conservation laws,
the commanded motion and the rotating frames' terms.

The weak central body (1e-8 of the Earth's mu, as validation/deployment.py's torque-free
orbit) makes gravity negligible against the crawl, so the web plus robot is a free system.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import webmbs as wm
from webmbs.errors import InputError
from webmbs.model.robots import CrawlProfile, Robot, with_robots
from webmbs.orbits.constants import CentralBody

WEAK = CentralBody("weak", mu=wm.MU_EARTH * 1e-8, radius=1000.0)
ORBIT = wm.Orbit(
    semi_major_axis=7e6,
    eccentricity=0.0,
    inclination=0.0,
    raan=0.0,
    arg_perigee=0.0,
    true_anomaly=0.0,
    body=WEAK,
)


def _chain(omega: float = 0.0) -> wm.TetherSystem:
    """A straight 20 m chain of two segments (nodes 0, 1, 2), 10 kg at either end."""
    return wm.TetherSystem(
        ORBIT,
        wm.Tether(20.0, 1e5, 0.5, n_segments=2, damping_ratio=0.1),
        wm.PointMass(10.0),
        wm.PointMass(10.0),
        attitude=wm.Attitude(psi_rate=omega - ORBIT.mean_motion) if omega else wm.Attitude(),
    )


# (1) records and network checks ------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mass": 0.0}, "'mass' must be > 0"),
        ({"speed": -1.0}, "reverse the path"),
        ({"path": (3,)}, "at least two nodes"),
        ({"path": (0, 1, 1, 2)}, "repeats node 1"),
        ({"path": (0, 1.5)}, "integer node indices"),
        ({"start_time": 5.0, "stop_time": 5.0}, "'stop_time' must be > start_time"),
        ({"acceleration": 0.0}, "'acceleration' must be > 0"),
        ({"name": "my robot"}, "letters, digits and underscores"),
    ],
)
def test_robot_record_rejects_bad_arguments(kwargs, message):
    """Every field is checked, and the error names it and what it got."""
    args = {"name": "r", "mass": 1.0, "path": (0, 1), "speed": 0.1, **kwargs}
    with pytest.raises(InputError, match=message):
        Robot(**args)


def test_network_checks_robot_paths():
    """Path nodes must exist and consecutive ones must share a segment (the pair is named);
    names are unique; robots stay off reeled chains."""
    net = _chain().network()
    with pytest.raises(InputError, match=r"path node 7 must be a node index 0\.\.2"):
        replace(net, robots=(Robot("r", 1.0, (1, 7), 0.1),))
    with pytest.raises(InputError, match="path nodes 0 and 2 are not joined by a segment"):
        replace(net, robots=(Robot("r", 1.0, (0, 2), 0.1),))
    with pytest.raises(InputError, match="unique"):
        replace(net, robots=(Robot("r", 1.0, (0, 1), 0.1), Robot("r", 1.0, (1, 2), 0.1)))
    reeled = replace(_chain(), reel=wm.Reel(10.0, profile=wm.QuinticLength(10.0, 15.0, 0.0, 10.0)))
    with pytest.raises(InputError, match="belongs to a length drive"):
        replace(reeled.network(), robots=(Robot("r", 1.0, (0, 1), 0.1),))
    with pytest.raises(InputError, match="Robot records"):
        with_robots(_chain(), ["not a robot"])
    ok = with_robots(_chain(), [Robot("r", 2.0, (0, 1, 2), 0.1)])
    assert ok.orbit is ORBIT and ok.network().total_mass == pytest.approx(32.0)


def test_crawl_profile_trapezoid_and_path_end():
    """The finite-acceleration profile ramps up, cruises and brakes to stop exactly at the
    path's end; with infinite acceleration it halts at the stop time."""
    prof = CrawlProfile(speed=1.0, acceleration=0.5, start=1.0, stop=math.inf, total=10.0)
    assert prof.state(3.5) == pytest.approx((1.5, 1.0, 0.0))  # ramp over 2 s and 1 m
    assert prof.halt_time == pytest.approx(1.0 + 2.0 + 8.0 + 2.0)
    assert prof.state(prof.halt_time + 1.0) == pytest.approx((10.0, 0.0, 0.0))
    short = CrawlProfile(speed=10.0, acceleration=1.0, start=0.0, stop=math.inf, total=4.0)
    assert short.state(2.0)[:2] == pytest.approx((2.0, 2.0))  # a triangle, top at mid-path
    assert short.state(10.0)[0] == pytest.approx(4.0)
    step = CrawlProfile(speed=0.5, acceleration=math.inf, start=2.0, stop=6.0, total=10.0)
    assert step.jumps == ((2.0, 0.5), (6.0, -0.5))
    assert step.state(100.0)[0] == pytest.approx(2.0)


# (2) linear momentum and centre of mass ----------------------------------------------------
def test_crawl_conserves_momentum_and_the_centre_of_mass():
    """A 5 kg robot crawls the whole length of a free 30 kg chain, crossing its middle node,
    starting and stopping at once (impulses). The crawl is internal: the total momentum
    changes only by gravity's (tolerance 1e-7 of the robot's m V), the system's centre of
    mass stays on its orbit and the chain's own centre of mass moves the other way, by
    m_robot / M_chain of the robot's displacement. Each jump's impulse is spread over one
    step, which shifts the centre of mass by about m V h / (2 M) = 7e-5 m (measured 7.1e-5 m
    for the start and stop together; tolerance 2 m V h / M)."""
    mr, speed = 5.0, 0.5
    robot = Robot("r", mr, (0, 1, 2), speed=speed, start_time=1.0)
    solver = wm.SolverSettings(method="RK44", step=2e-3, output_interval=0.5)
    sim = wm.Simulation(with_robots(_chain(), [robot]), frame="inertial", solver=solver)
    res = sim.run(duration=45.0)
    m = sim.network.masses
    chain_mass, total = m.sum(), m.sum() + mr
    ref_r, ref_v = ORBIT.state_at(res.time)
    momentum = np.einsum("n,tnk->tk", m, res["velocity"].values)
    momentum += mr * res["robot_velocity_r"].values
    residual = momentum - momentum[0] - total * (ref_v - ref_v[0])
    assert np.max(np.abs(residual)) < 1e-7 * mr * speed
    offset = res["com_offset"].values
    tol = 2.0 * mr * speed * solver.step / total
    assert np.max(np.abs(offset - offset[0])) < tol
    robot_shift = res["robot_position_r"].values - ref_r
    chain_shift = np.einsum("n,tnk->tk", m, res["position"].values) / chain_mass - ref_r
    lhs = chain_mass * (chain_shift - chain_shift[0])
    np.testing.assert_allclose(lhs, -mr * (robot_shift - robot_shift[0]), atol=total * tol)
    assert np.max(np.abs(robot_shift - robot_shift[0])) > 10.0  # it did crawl, in metres
    segment = res["robot_segment_r"].values
    assert segment[0] == 0.0 and segment[-1] == 1.0
    assert res["robot_arc_length_r"].values[-1] == pytest.approx(20.0)


# (3) angular momentum and I omega = const ---------------------------------------------------
@pytest.mark.parametrize(("method", "step", "h_tol"), [("RK44", 2e-3, 1e-9), ("GA", 1e-2, 1e-4)])
def test_radial_crawl_spins_down_as_i_omega_const(method, step, h_tol):
    """A 1 kg robot crawls from the centre node of a chain spinning at 0.5 rad/s to its tip
    (10 m, ramping at 0.05 m/s^2): the spin angular momentum is conserved (measured 4e-11 with
    RK44, 1.2e-5 with generalized-alpha's damping at h = 10 ms) and the line's spin rate
    follows H0 / I(t), I with the robot where it is; it falls by 3.7 %, and the rate departs
    from H0 / I by 2.4e-5 (RK44 at 1 and 2 ms alike: the chain's own bending under the
    robot's Coriolis load, not the integrator), tolerance 1e-4."""
    mr, omega0 = 1.0, 0.5
    robot = Robot("r", mr, (1, 2), speed=0.2, start_time=2.0, acceleration=0.05)
    solver = wm.SolverSettings(
        method="RK44" if method == "RK44" else "GeneralizedAlpha", step=step, output_interval=0.5
    )
    sim = wm.Simulation(with_robots(_chain(omega0), [robot]), frame="inertial", solver=solver)
    res = sim.run(duration=60.0)
    m = sim.network.masses
    c, cv = res["com_position"].values, res["com_velocity"].values
    rel, rel_v = res["position"].values - c[:, None], res["velocity"].values - cv[:, None]
    rr, vr = res["robot_position_r"].values - c, res["robot_velocity_r"].values - cv
    spin = np.einsum("n,tnk->tk", m, np.cross(rel, rel_v))[:, 2] + mr * np.cross(rr, vr)[:, 2]
    inertia = np.einsum("n,tn->t", m, np.sum(rel[..., :2] ** 2, -1))
    inertia += mr * np.sum(rr[:, :2] ** 2, -1)
    assert np.max(np.abs(spin / spin[0] - 1.0)) < h_tol
    d, dd = rel[:, 2] - rel[:, 0], rel_v[:, 2] - rel_v[:, 0]
    rate = (d[:, 0] * dd[:, 1] - d[:, 1] * dd[:, 0]) / (d[:, 0] ** 2 + d[:, 1] ** 2)
    assert rate[-1] / rate[0] < 0.965  # a real spin-down
    np.testing.assert_allclose(rate, spin[0] / inertia, rtol=1e-4)


# (4) commanded motion and stop time ----------------------------------------------------------
def test_robot_follows_the_commanded_arc_length_and_stops():
    """On a taut spinning chain the robot sits at its commanded arc length from the centre
    node (the strain, T / EA ~ 3e-4, is the only difference: measured 6e-4 m on 2 m,
    tolerance 1e-2 m) and stops at its stop time."""
    robot = Robot("r", 0.2, (1, 2), speed=0.4, start_time=1.0, stop_time=6.0)
    solver = wm.SolverSettings(method="RK44", step=2e-3, output_interval=0.25)
    sim = wm.Simulation(with_robots(_chain(0.5), [robot]), frame="inertial", solver=solver)
    res = sim.run(duration=10.0)
    t = res.time
    s = res["robot_arc_length_r"].values
    np.testing.assert_allclose(s, 0.4 * np.clip(t - 1.0, 0.0, 5.0), atol=1e-12)
    centre = res["position"].values[:, 1]
    distance = np.linalg.norm(res["robot_position_r"].values - centre, axis=-1)
    np.testing.assert_allclose(distance, s, atol=1e-2)
    after = t > 6.0 + 1e-9
    assert np.all(s[after] == pytest.approx(2.0))
    assert np.all(res["robot_segment_r"].values == 1.0)


# rotating frames --------------------------------------------------------------------------
def test_orbital_frame_terms_match_the_inertial_frame():
    """A 10 kg robot crawling down a 2 km hanging tether in a 400 km orbit moves the tether's
    nodes by up to ~100 m; the orbital frame (gravity, centrifugal and Coriolis on the robot,
    held over the step) and the inertial frame agree on node and robot positions to 1e-4 m
    (measured 6.6e-6 m, 7e-8 of the robot's effect) at the same step."""
    system = wm.TetherSystem(
        wm.Orbit.circular(altitude=400e3),
        wm.Tether(2000.0, 1e5, 0.01, n_segments=4, damping_ratio=0.1),
        wm.PointMass(100.0),
        wm.PointMass(20.0),
    )
    robot = Robot("r", 10.0, (4, 3, 2, 1), speed=2.0, start_time=10.0, acceleration=0.1)
    solver = wm.SolverSettings(method="RK44", step=0.01, output_interval=10.0)
    out = {
        frame: wm.Simulation(with_robots(system, [robot]), frame=frame, solver=solver).run(
            duration=300.0
        )
        for frame in ("inertial", "orbital")
    }
    plain = wm.Simulation(system, frame="orbital", solver=solver).run(duration=300.0)
    rel = {f: r["relative_position"].values for f, r in out.items()}
    assert np.max(np.abs(rel["orbital"] - plain["relative_position"].values)) > 10.0
    np.testing.assert_allclose(rel["orbital"], rel["inertial"], atol=1e-4)
    robot_rel = {f: r["robot_position_r"].values - r["com_position"].values for f, r in out.items()}
    np.testing.assert_allclose(robot_rel["orbital"], robot_rel["inertial"], atol=1e-4)
