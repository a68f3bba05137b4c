"""StowedWeb: a web stowed at its hub and opened by paying out its corner ties while it spins."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs.errors import InputError
from webmbs.web import square_web
from webmbs.web.stowed import ReelEndStop, StowedWeb, spin_series, tie_length

STOW = 1.75  # [m], the corners' distance from the hub at t = 0 (a quarter of 7.07 m)


def mesh(corner_tethers: bool = True):
    return square_web(
        10.0, 2, material="dyneema", thread_diameter=1e-3, corner_tethers=corner_tethers
    )


def orbit():
    return wm.Orbit.circular(altitude=500e3)


def drum() -> wm.ReelDrum:
    return wm.ReelDrum(inertia=0.005, radius=0.05, law=wm.ViscousBrake(coefficient=2.5))


def quintic(duration: float = 10.0) -> wm.QuinticLength:
    return wm.QuinticLength(STOW, tie_length(mesh()), 0.0, duration)


def web(payout=None, **changes) -> StowedWeb:
    args = {"corner_masses": 1.0, "hub_mass": 10.0, "damping_ratio": 0.2, **changes}
    return StowedWeb(orbit(), mesh(), 4.0, STOW, quintic() if payout is None else payout, **args)


@pytest.mark.parametrize(
    ("changes", "name"),
    [
        ({"stow_radius": 7.5}, "stow_radius"),
        ({"stow_radius": -1.0}, "stow_radius"),
        ({"spin_rate": 0.0}, "spin_rate"),
        ({"mesh": mesh(corner_tethers=False)}, "mesh"),
        ({"payout": "fast"}, "payout"),
        ({"payout": wm.QuinticLength(1.0, 7.0710678118654755, 0.0, 5.0)}, "payout"),
        ({"payout": wm.QuinticLength(STOW, 6.0, 0.0, 5.0)}, "payout"),
        ({"initial_rate": 0.5}, "initial_rate"),
        ({"payout": drum(), "stop_length": 0.0}, "stop_length"),
        ({"payout": drum(), "initial_rate": -1.0}, "initial_rate"),
        ({"corner_masses": -1.0}, "corner_masses"),
        ({"damping_ratio": -0.1}, "damping_ratio"),
    ],
)
def test_bad_inputs_name_the_argument(changes, name):
    args = {
        "orbit": orbit(),
        "mesh": mesh(),
        "spin_rate": 4.0,
        "stow_radius": STOW,
        "payout": quintic(),
        **changes,
    }
    with pytest.raises(InputError, match=f"'{name}'"):
        StowedWeb(**args)


def test_end_stop_checks_its_arguments_and_its_final_length():
    with pytest.raises(InputError, match="'final_length'"):
        ReelEndStop(drum(), 0.0, 0.5)
    with pytest.raises(InputError, match="'drum'"):
        ReelEndStop(wm.ViscousBrake(1.0), 7.0, 0.5)
    with pytest.raises(InputError, match="'payout'"):
        web(ReelEndStop(drum(), 6.0, 0.5))


def test_end_stop_brakes_to_rest_at_the_full_length_and_locks():
    """Outside the zone the brake's force; inside, T + m v^2 / (2 gap) (the uniform
    deceleration that stops at the end); at the end, T plus a hold about it."""
    stop = ReelEndStop(drum(), 7.0, 0.5, lock_time=0.1)
    m = stop.effective_mass  # 2 kg
    assert stop.force(0.0, 6.0, 1.0, 3.0) == pytest.approx(2.5)  # the brake's c v
    assert stop.force(0.0, 6.8, 1.0, 3.0) == pytest.approx(3.0 + m / (2 * 0.2))
    assert stop.force(0.0, 6.8, 0.0, 3.0) == pytest.approx(0.0)  # stalled: let it pay out
    assert stop.force(0.0, 7.0, 0.0, 3.0) == pytest.approx(3.0)  # locked: holds T
    assert stop.force(0.0, 7.0, 0.1, 3.0) == pytest.approx(3.0 + m * 2 * 0.1 / 0.1)


def test_stowed_network_is_a_compact_spinning_bundle_with_four_drives():
    w = web()
    net = w.network()
    assert [d.name for d in net.drives] == ["tie0", "tie1", "tie2", "tie3"]
    for drive, corner, tie in zip(net.drives, w.mesh.corners, w.ties, strict=True):
        assert drive.anchors == (w.mesh.hub, corner)
        assert drive.segments == (tie,)
        assert drive.initial_length == STOW and drive.stored_length == w.full_length
        assert drive.profile is w.payout and drive.reel is None
    r_c, v_c = (np.asarray(x) for x in w.orbit.state())
    masses = net.masses
    # the total is the open web's (tie mass moved onto the hub, not lost), to round-off
    assert masses.sum() == pytest.approx(w.open_web().total_mass, rel=1e-13)
    com = masses @ net.positions / masses.sum()
    rel, rel_v = net.positions - com, net.velocities - masses @ net.velocities / masses.sum()
    assert np.linalg.norm(com - r_c) < 1e-6  # 1e-6 m on 7e6 m coordinates: round-off
    assert np.linalg.norm(masses @ net.velocities / masses.sum() - v_c) < 1e-9
    # compact: nothing beyond the stow radius; every net thread slack, every tie taut-free
    assert np.linalg.norm(rel, axis=1).max() <= STOW * (1 + 1e-9)
    i, j = net.segments[w.web_threads].T
    span = np.linalg.norm(net.positions[i] - net.positions[j], axis=1)
    assert (span < net.rest_lengths[w.web_threads]).all()
    # momentum: a rigid spin about the normal through the centre of mass, I_0 omega_0
    h = np.einsum("n,nk->k", masses, np.cross(rel, rel_v))
    normal = w.open_web().plane_basis()[:, 2]
    assert h @ normal == pytest.approx(w.angular_momentum, rel=1e-9)
    assert np.linalg.norm(h - (h @ normal) * normal) < 1e-9 * abs(h @ normal)
    # the open web at the rest shape spins (I_0 / I_open) times slower
    assert w.open_spin_rate == pytest.approx(
        w.stowed_inertia() * w.inertial_spin_rate / w.open_web().spin_inertia()
    )
    assert w.open_spin_rate < 0.07 * w.inertial_spin_rate  # a quarter size: ~1/16


def test_reel_payout_is_wrapped_in_an_end_stop_at_the_full_length():
    w = web(drum(), initial_rate=0.2)
    assert isinstance(w.payout, ReelEndStop) and w.payout.final_length == w.full_length
    net = w.network()
    assert all(d.reel is w.payout and d.initial_rate == 0.2 for d in net.drives)
    # the bundle expands at the corners' payout rate (uniformly)
    masses = net.masses
    rel = net.positions - masses @ net.positions / masses.sum()
    rel_v = net.velocities - masses @ net.velocities / masses.sum()
    corner = w.mesh.corners[0]
    radial = rel_v[corner] @ rel[corner] / np.linalg.norm(rel[corner])
    assert radial == pytest.approx(0.2, rel=1e-6)
    assert w.solver().step <= 0.25 * w.lock_time


def test_spin_series_of_a_rigid_ring():
    """Four unit masses on a ring of radius 2 m turning at 0.3 rad/s: I = 16 kg m^2."""
    time = np.linspace(0.0, 5.0, 51)
    angle = 0.3 * time[:, None] + np.array([0.0, 0.5, 1.0, 1.5]) * np.pi
    rel = np.stack([2 * np.cos(angle), 2 * np.sin(angle), np.zeros_like(angle)], axis=-1)
    out = spin_series(time, rel, np.ones(4), np.array([0.0, 0.0, 1.0]), np.full(51, 4.8), (0, 2))
    assert np.allclose(out["inertia"], 16.0)
    assert np.allclose(out["momentum_rate"], 0.3)
    assert np.allclose(out["corner_rate"], 0.3)


def test_short_run_pays_out_and_conserves_angular_momentum():
    """2 s of a 10 s quintic payout: the ties are partly out and the spin falls with I(t)."""
    w = web(quintic(10.0))
    res = wm.Simulation(w, frame="orbital", solver=w.solver()).run(duration=2.0)
    assert res.complete
    for name in ("spin_inertia", "momentum_spin_rate", "corner_spin_rate", "web_slack_fraction"):
        assert res[name].values.shape == res.time.shape, name
    length = res["free_length_tie0"].values
    assert length[-1] == pytest.approx(float(w.payout.length(res.time[-1])), rel=1e-9)
    assert STOW * 1.1 < length[-1] < 0.5 * w.full_length  # partly deployed
    normal = w.open_web().plane_basis()[:, 2]
    h = res["spin_angular_momentum"].values @ normal
    # one segment per tie carries its streaming material's momentum only to O(1/N^2) of
    # the ties' own angular momentum (webmbs.engine.drives); its share of the total even
    # at full length is sum(lambda L^3 / 3) / I_open ~ 1.8e-3, so that bounds the drift
    lam = w.mesh.thread_mass[w.ties] / w.full_length
    share = (lam * w.full_length**3 / 3).sum() / w.open_web().spin_inertia()
    assert np.abs(h / h[0] - 1).max() < share
    # the spin has fallen with the inertia: I(t) omega(t) = H0. The corners turn at
    # (H - H_net) / I_corners, so they differ from H0 / I(t) by at most the net's share
    # I_net / I_corners (its nodes fly ahead of the held corners), plus the drift above
    rate, rigid = res["corner_spin_rate"].values, res["momentum_spin_rate"].values
    assert rigid[-1] < 0.8 * rigid[0]
    rel = res["position"].values - res["com_position"].values[:, None, :]
    r2 = (rel**2).sum(axis=2) - (rel @ normal) ** 2
    i_node = res["node_mass"].values * r2
    held = [*w.mesh.corners, w.mesh.hub]
    net = np.setdiff1d(np.arange(w.mesh.n_nodes), held)
    bound = (i_node[:, net].sum(axis=1) / i_node[:, held].sum(axis=1)).max() + share
    assert np.abs(rate[1:-1] / rigid[1:-1] - 1).max() < bound
    assert res["web_slack_fraction"].values[0] == 1.0
