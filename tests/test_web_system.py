"""A web spinning on an orbit (WebSystem): the network's mass book and initial state, a
pretensioned square web that keeps its equilibrium tensions and spin momentum for a spin
period in Exudyn, the same web started slack snapping to twice its tensions, and bad input
refused by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.errors import InputError
from webmbs.model.network import segment_damping
from webmbs.units import km
from webmbs.web import WebMesh, WebSystem, square_web, web_from_graph, web_plane_basis

EPS = np.finfo(float).eps
SPIN = 1.0  # [rad/s] relative to LVLH; the gravity gradient is 3 n^2 / omega^2 = 3.6e-6 of it
CORNER = 1.0  # [kg] per corner satellite
HUB = 2.0  # [kg]
ZETA = 0.05  # thread damping ratio (why: see test_pretensioned_web_holds_its_equilibrium)


@pytest.fixture(scope="module")
def leo() -> wm.Orbit:
    return wm.Orbit.circular(altitude=500 * km, inclination=0.3)


@pytest.fixture(scope="module")
def mesh() -> WebMesh:
    """20 m square, 4 x 4 cells of 5 m Dyneema threads 0.5 mm thick (E A = 2.3e4 N, about
    1 g per thread): 25 nodes, 40 threads, hub at the centre node."""
    return square_web(20.0, 4, material="dyneema", thread_diameter=0.5e-3)


def web(orbit: wm.Orbit, mesh: WebMesh, **kw) -> WebSystem:
    args = dict(spin_rate=SPIN, corner_masses=CORNER, hub_mass=HUB, damping_ratio=ZETA)
    return WebSystem(orbit, mesh, **{**args, **kw})


def edge_threads(mesh: WebMesh) -> np.ndarray:
    """The threads of the square's boundary (they carry the corner loads)."""
    half = mesh.size / math.sqrt(2.0)
    on_edge = np.abs(mesh.positions[:, :2]).max(axis=1) > half * (1 - 1e-9)
    return on_edge[mesh.threads].all(axis=1)


def spin_momentum(net: wm.PointMassNetwork) -> np.ndarray:
    """sum m (r - r_cm) x (v - v_cm) of a network's initial state [kg m^2/s]."""
    m = net.masses
    rel = net.positions - m @ net.positions / m.sum()
    rel_v = net.velocities - m @ net.velocities / m.sum()
    return np.einsum("n,nk->k", m, np.cross(rel, rel_v))


def test_network_books_every_mass_and_puts_the_centre_of_mass_on_the_orbit(leo, mesh):
    """Node masses are the threads' lumped halves plus the corner satellites (in corner order)
    and the hub; the segments are the threads (k = E A / L0, damping from their end masses,
    areas, strengths, names); no tether chains. The centre of mass starts exactly on the
    orbit's state (here off the hub: unequal corners), the web rigidly spinning about its
    normal at spin_rate + n_orb (n . z) about the centre of mass.

    (Unequal corners without pretension: the plain grid has no shear stiffness, and
    centrifugal_equilibrium finds no equilibrium for corners unequal even by 1 %.)"""
    corners = (1.0, 2.0, 3.0, 4.0)
    system = web(leo, mesh, corner_masses=corners, pretension=False)
    net = system.network()
    expected = mesh.lumped_masses()
    expected[list(mesh.corners)] += corners
    expected[mesh.hub] += HUB
    np.testing.assert_allclose(net.masses, expected, rtol=1e-15)
    assert net.total_mass == pytest.approx(mesh.total_mass + sum(corners) + HUB, rel=1e-14)
    assert system.total_mass == pytest.approx(net.total_mass, rel=1e-15)
    np.testing.assert_array_equal(net.segments, mesh.threads)
    np.testing.assert_array_equal(net.rest_lengths, mesh.rest_lengths)
    np.testing.assert_allclose(net.stiffness, mesh.axial_stiffness / mesh.rest_lengths, rtol=1e-15)
    i, j = mesh.threads.T
    np.testing.assert_allclose(
        net.damping, segment_damping(net.stiffness, expected[i], expected[j], ZETA), rtol=1e-15
    )
    np.testing.assert_array_equal(net.areas, mesh.thread_area)
    np.testing.assert_array_equal(net.strengths, mesh.thread_strength)
    assert net.node_names == mesh.node_names and dict(net.chains) == {}

    r_c, v_c = leo.state()
    m = net.masses
    # 7e6 m and 7.6e3 m/s coordinates: a few rounding units of each
    np.testing.assert_allclose(m @ net.positions / m.sum(), r_c, rtol=0, atol=1e-8)
    np.testing.assert_allclose(m @ net.velocities / m.sum(), v_c, rtol=0, atol=1e-11)
    # the rest shape, shifted by the centre of mass's offset from the hub
    offset = m @ mesh.positions / m.sum()
    assert np.linalg.norm(offset) > 1.0
    rel = net.positions - r_c
    np.testing.assert_allclose(rel @ system.plane_basis(), mesh.positions - offset, atol=1e-8)
    # rigid spin about the normal (here the orbit normal, so omega = spin_rate + n_orb)
    omega = SPIN + leo.mean_motion
    assert system.inertial_spin_rate == pytest.approx(omega, rel=1e-12)
    normal = system.plane_basis()[:, 2]
    np.testing.assert_allclose(normal, np.cross(r_c, v_c) / np.linalg.norm(np.cross(r_c, v_c)))
    moment = float(m @ np.einsum("nk,nk->n", rel, rel))
    np.testing.assert_allclose(
        spin_momentum(net), omega * moment * normal, rtol=0, atol=1e-12 * omega * moment
    )


def test_pretension_starts_at_the_equilibrium_radii(leo, mesh):
    """With pretension (equal corners: the hub is the centre of mass) the nodes sit at the
    equilibrium radii about the hub, stretched beyond the rest shape, in the web plane."""
    system = web(leo, mesh)
    net = system.network()
    eq = system.equilibrium()
    rel = net.positions - np.asarray(leo.state()[0])
    np.testing.assert_allclose(
        np.linalg.norm(rel, axis=1), np.linalg.norm(eq.positions, axis=1), rtol=0, atol=1e-8
    )
    assert np.linalg.norm(rel[mesh.corners[0]]) > mesh.size * (1 + 1e-4)
    assert np.abs(rel @ system.plane_basis()[:, 2]).max() < 1e-8


def test_rigid_hub_mass_and_a_tilted_plane(leo, mesh):
    """A RigidBody hub puts its mass on the hub node; a web normal along-track lies in the
    radial-normal plane, its x axis radial, and spins at spin_rate alone (the orbit's rate
    has no component along that normal)."""
    system = web(
        leo, mesh, hub=wm.RigidBody.disc(50.0, radius=1.0), hub_mass=0.0, normal=(0.0, 2.0, 0.0)
    )
    net = system.network()
    assert net.masses[mesh.hub] == pytest.approx(mesh.lumped_masses()[mesh.hub] + 50.0)
    assert net.bodies == ()
    assert system.normal == (0.0, 1.0, 0.0)
    assert system.inertial_spin_rate == SPIN
    np.testing.assert_allclose(
        web_plane_basis((0, 1, 0)), [[1, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-15
    )
    basis = system.plane_basis()
    np.testing.assert_allclose(basis.T @ basis, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(basis[:, 2], leo.lvlh_basis()[:, 1], atol=1e-15)
    rel = net.positions - net.masses @ net.positions / net.total_mass
    assert np.abs(rel @ basis[:, 2]).max() < 1e-8
    # a radial normal takes its x axis from the along-track direction
    np.testing.assert_allclose(web_plane_basis((-1, 0, 0))[:, 0], [0, 1, 0], atol=1e-15)


@pytest.fixture(scope="module")
def runs(leo, mesh):
    """The web pretensioned and started at its rest shape, one spin period each in the
    inertial frame (about 3 s each). RK44 at the default step h = 0.5 / omega_max (1.1e-4 s,
    the threads' axial modes; 55 000 steps), sampled 2000 times: the default sampling is per
    *orbit* (every 28 s) and would give only the first and last states."""
    out = {}
    for pretension in (True, False):
        system = web(leo, mesh, pretension=pretension)
        default = wm.Simulation(system, frame="inertial").solver
        assert default.method == "RK44"
        h = default.step
        period = 2 * math.pi / system.inertial_spin_rate
        solver = wm.SolverSettings(step=h, output_interval=round(period / 2000 / h) * h)
        res = wm.Simulation(system, frame="inertial", solver=solver).run(duration=period)
        out[pretension] = (system, res)
    return out


def test_pretensioned_web_holds_its_equilibrium(runs, mesh):
    """Started at its centrifugal equilibrium, the web stays there for a spin period: no
    thread goes slack; the boundary threads (10 N) keep their equilibrium tension to 1e-4
    and every thread to that plus ten rounding units of the inertial coordinates; the spin
    angular momentum about the centre of mass is conserved to rounding.

    Measured: boundary threads within 7.7e-6 of their tension. Not numerics: the orbital
    frame gives 7.3e-6 and half the step 7.6e-6. It is of the order of the gravity gradient
    left out of the equilibrium, 3 n^2 / omega^2 = 3.6e-6 of the centrifugal load, rotating
    at twice the spin (up to sqrt(2) more on an edge thread, which takes a corner's tidal
    pull along it alone). The interior threads carry only their own threads' spin (0.014 to
    0.033 N) and deviate by up to 7.3e-6 N (0.5 % of 0.014 N): one unit of the tension
    that the rounding of 7e6 m coordinates resolves, E A eps R / L0 = 7.0e-6 N (the
    orbital frame: 1.6e-6 N). That is with ZETA = 0.05: undamped, the rounding kicks of
    the stiff axial modes add up as a random walk (docs/design/history.md) to 7.2e-5 N, ten
    units, in one period."""
    system, res = runs[True]
    eq = system.equilibrium()
    period = 2 * math.pi / system.inertial_spin_rate
    assert res.time[-1] == pytest.approx(period, abs=res.metadata["solver"]["step"])
    tension = res["tension"].values
    assert tension.min() > 0.0
    edge = edge_threads(mesh)
    assert edge.sum() == 16 and eq.tensions[edge].min() > 10.0
    deviation = np.abs(tension - eq.tensions)
    assert np.max(deviation[:, edge] / eq.tensions[edge]) < 1e-4
    radius = np.linalg.norm(system.orbit.state()[0])
    rounding = mesh.axial_stiffness * EPS * radius / mesh.rest_lengths  # [N]
    assert np.all(deviation <= 1e-4 * eq.tensions + 10 * rounding)

    # spin angular momentum: the model's output sums m (r - r_cm) x (v - v_cm) (measured
    # drift 3.9e-11); the total minus M r_cm x v_cm differences 3e11 kg m^2/s numbers to an
    # 805 kg m^2/s result, so rounding (eps M |r x v| = 8.7e-8 of it) limits it: measured
    # 3.9e-7, 4.5 such units
    h = res["spin_angular_momentum"].values
    h0 = float(np.linalg.norm(h[0]))
    assert np.abs(h - h[0]).max() < 1e-9 * h0
    mass = system.network().total_mass
    r_cm, v_cm = res["com_position"].values, res["com_velocity"].values
    h_total = res["angular_momentum"].values - mass * np.cross(r_cm, v_cm)
    orbital = mass * np.linalg.norm(np.cross(r_cm[0], v_cm[0]))
    assert np.abs(h_total - h[0]).max() < 50 * EPS * orbital


def test_web_started_slack_snaps_to_twice_its_tensions(runs, mesh):
    """Started at the rest shape with the same spin, every thread is at its rest length (no
    tension), so the centrifugal load comes on as a step: a lightly damped mode overshoots
    to twice its static deflection, 1 - cos(w t), and the boundary tensions swing between
    nearly 0 and nearly 2 T_eq (measured 0.009 to 1.992 T_eq); the interior threads,
    carrying 1/300 of that at equilibrium, are shaken slack (up to 60 % of all threads at
    once, measured). The spin momentum is still conserved (snapping is internal)."""
    system, res = runs[False]
    eq = system.equilibrium()
    tension = res["tension"].values
    assert np.all(tension[0] == 0.0)
    edge = edge_threads(mesh)
    ratio = tension[:, edge] / eq.tensions[edge]
    assert 1.9 < ratio.max() < 2.05
    assert ratio[1:].min() < 0.05
    # against 1e-4 with pretension: four orders of magnitude more
    assert np.abs(ratio[1:] - 1.0).max() > 0.9
    slack = (tension <= 0.0).mean(axis=1)
    assert slack[1:].max() > 0.4
    h = res["spin_angular_momentum"].values
    assert np.abs(h - h[0]).max() < 1e-9 * np.linalg.norm(h[0])
    # it starts closer in than the pretensioned web: less spin momentum at the same rate
    pre = runs[True][1]["spin_angular_momentum"].values[0]
    assert np.linalg.norm(h[0]) < np.linalg.norm(pre)


def test_spin_sense_and_zero_spin(leo, mesh):
    """Either sense of spin is allowed (the equilibrium goes with omega^2, the velocities
    with omega); a spin that cancels the orbital rate leaves nothing to pretension, so the
    net starts at rest shape and equilibrium() refuses by name."""
    ahead, behind = web(leo, mesh), web(leo, mesh, spin_rate=-SPIN)
    assert behind.inertial_spin_rate == pytest.approx(-SPIN + leo.mean_motion, rel=1e-12)
    h_ahead, h_behind = spin_momentum(ahead.network()), spin_momentum(behind.network())
    assert h_behind[2] * h_ahead[2] < 0.0
    still = web(leo, mesh, spin_rate=-leo.mean_motion)
    assert abs(still.inertial_spin_rate) < 1e-18
    with pytest.raises(InputError, match="'spin_rate' must give a non-zero inertial spin"):
        still.equilibrium()


def test_bad_input_is_refused_by_name(leo, mesh):
    """Wrong types, lengths, signs and combinations name the argument."""
    cases = [
        (dict(mesh="web"), r"'mesh' must be a WebMesh \(got str\)"),
        (dict(orbit=None), r"'orbit' must be an Orbit \(got NoneType\)"),
        (dict(spin_rate="fast"), r"'spin_rate' must be a real number \[rad/s\]"),
        (dict(corner_masses=(1.0, 2.0)), r"'corner_masses' must be one number or 4 values"),
        (dict(corner_masses=-1.0), r"'corner_masses' must be >= 0 \[kg\] \(got -1.0\)"),
        (dict(corner_masses="heavy"), r"'corner_masses' must be a real number \[kg\]"),
        (dict(corner_masses=(1.0, 1.0, -2.0, 1.0)), r"'corner_masses' must be >= 0 \[kg\]"),
        (dict(hub_mass=-3.0), r"'hub_mass' must be >= 0 \[kg\] \(got -3.0\)"),
        (dict(hub=wm.PointMass(5.0)), r"'hub' must be a RigidBody or None \(got PointMass\)"),
        (dict(hub=wm.RigidBody.disc(5.0, 1.0)), "give either 'hub'"),
        (dict(normal=(0, 0, 0)), "'normal' must be a non-zero 3-vector"),
        (dict(normal=(0, 1)), r"'normal' must be a 3-vector \(got shape \(2,\)\)"),
        (dict(damping_ratio=-0.1), r"'damping_ratio' must be >= 0 \(got -0.1\)"),
        (dict(pretension="yes"), r"'pretension' must be True or False"),
    ]
    for change, message in cases:
        args = dict(orbit=leo, mesh=mesh, spin_rate=SPIN, hub_mass=HUB)
        with pytest.raises(InputError, match=message):
            WebSystem(**{**args, **change})
    hubless = web_from_graph(
        [[0, 0], [1, 0]], [[0, 1]], thread_area=1e-6, thread_modulus=1e9, thread_density=1e3
    )
    with pytest.raises(InputError, match="'mesh' must have a hub node"):
        WebSystem(leo, hubless, SPIN)
    weightless = web_from_graph(
        [[0, 0], [1, 0]], [[0, 1]], thread_area=1e-6, thread_modulus=1e9, thread_density=0.0, hub=0
    )
    with pytest.raises(InputError, match=r"'mesh' node 1 \('n1'\) has no mass"):
        WebSystem(leo, weightless, SPIN, hub_mass=1.0)
    with pytest.raises(InputError, match="'corner_masses' must be 0 \\[kg\\]: the mesh has no"):
        WebSystem(leo, weightless, SPIN, corner_masses=1.0)


def test_solver_suits_the_spin(leo, mesh):
    """WebSystem.solver: generalised-alpha at 400 steps per spin period in the rotating
    frames, RK44 at the threads' axial step in the inertial frame, 100 samples per spin."""
    system = web(leo, mesh)
    period = system.spin_period
    assert period == pytest.approx(2 * math.pi / system.inertial_spin_rate)
    implicit = system.solver("orbital")
    assert implicit.method == "GeneralizedAlpha"
    assert implicit.step == pytest.approx(period / 400)
    explicit = system.solver("inertial")
    assert explicit.method == "RK44" and explicit.step < implicit.step
    assert explicit.output_interval == pytest.approx(period / 100)
    with pytest.raises(InputError, match="'frame'"):
        system.solver("rotating")


def test_the_public_path_serves_the_model_scripts_and_stays_light():
    """``webmbs.web`` exports the reference builders, the stability verdict and sweep, and
    is the same WebSystem as ``wm.WebSystem``; importing it does not load trimesh (its
    exports load it on first use)."""
    import subprocess
    import sys

    import webmbs.web as web

    for name in ("reference_web", "reference_mesh", "edge_route", "square_web_system"):
        assert callable(getattr(web, name))
    assert web.REFERENCE_PARAMETERS["side"][:2] == (20.0, "m")
    assert web.web_stability.__module__ == "webmbs.web.stability"
    assert web.stability_sweep.__module__ == "webmbs.web.study"
    assert wm.WebSystem is web.WebSystem
    code = (
        "import sys, webmbs.web as w; assert 'trimesh' not in sys.modules; "
        "w.to_trimesh; assert 'trimesh' in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
