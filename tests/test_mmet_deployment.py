"""An MMET paying its two tethers out from the spinning facility (MMET with a Reel).

The test MMET: a 1000 kg, 2 m disc facility with a 2 m hub radius, two 100 kg payloads on
300 m cables (E A = 1e5 N, one segment per arm), paid out from 100 m to 300 m along a
quintic over 120 s, spinning at 0.2 rad/s relative to LVLH (about 175 times the orbital
rate at 400 km, so the gravity-gradient torque is small), inertial frame.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import webmbs as wm
from webmbs.model import mmet_system

L_CABLE = 300.0  # [m] the whole cable of each arm
L0 = 100.0  # [m] free length of each arm at t = 0
HUB = 2.0  # [m]
M_FACILITY, M_PAYLOAD = 1000.0, 100.0  # [kg]
I_FACILITY = 0.5 * M_FACILITY * 2.0**2  # [kg m^2] the disc's spin inertia
EA = 1e5  # [N]
SPIN = 0.2  # [rad/s] initial psi rate
PROFILE = wm.QuinticLength(L0, L_CABLE, 0.0, 120.0)
DURATION = 150.0  # [s] the payout and 30 s of coasting at full length
SAMPLES = 5000  # per orbit: a sample every 1.1 s, about 28 per initial spin period


def _mmet(orbit, mass_per_length, reel=None, n_segments=1, **changes):
    tether = wm.Tether(L_CABLE, EA, mass_per_length, n_segments=n_segments, damping_ratio=0.1)
    args = {
        "orbit": orbit,
        "tether": tether,
        "attitude": wm.Attitude(psi_rate=SPIN),
        "reel": wm.Reel(L0, profile=PROFILE) if reel is None else reel,
        **changes,
    }
    facility = {"facility_mass": M_FACILITY, "hub_radius": HUB, "payload_mass": M_PAYLOAD}
    return mmet_system(facility, names=("A", "B"), **args)


def _run(model, duration=DURATION):
    return wm.Simulation(model, frame="inertial", samples_per_orbit=SAMPLES).run(duration)


@pytest.fixture(scope="module")
def circular():
    return wm.Orbit.circular(altitude=400e3)


@pytest.fixture(scope="module")
def massive(circular):
    """Cables of 3 kg each (1e-2 kg/m), a third of each free at t = 0: the mass book moves."""
    model = _mmet(circular, 1e-2)
    return model, _run(model)


def _material_momentum(net):
    """Momentum [kg m/s] of nodes and body at t = 0 with the cable's streaming velocity."""
    body = net.bodies[0]
    attach = body.position + net.attachments @ body.rotation.T
    anchors = np.concatenate([net.positions, attach])
    v = net.velocities.copy()
    for d in net.drives:
        offset = d.material_offset(anchors[list(d.anchors)], d.initial_rate)
        for a, dv in zip(d.anchors, offset, strict=True):
            if a < net.n_nodes:
                v[a] += dv
    return net.masses @ v + body.mass * body.velocity


def test_network_books_stored_cable_on_the_facility(circular):
    """Nodes plus facility carry facility + payloads + both whole cables; the facility body
    holds its own mass, both stored cables and the half segments at the rims; the centre of
    mass is on the orbit; one drive per arm, named as its chain, from the rim outward, with
    no hub gap in its segments (the segment runs from the rim attachment)."""
    lam = 1e-2
    m = _mmet(circular, lam)
    net = m.network()
    expected = M_FACILITY + 2 * M_PAYLOAD + 2 * lam * L_CABLE
    assert net.total_mass == pytest.approx(expected, rel=1e-14)
    assert m.total_mass == pytest.approx(expected, rel=1e-14)
    stored = 2 * lam * (L_CABLE - L0)
    assert net.bodies[0].mass == pytest.approx(M_FACILITY + stored + lam * L0, rel=1e-14)
    assert net.masses == pytest.approx(M_PAYLOAD + 0.5 * lam * L0, rel=1e-14)
    r, _ = circular.state()
    body = net.bodies[0]
    com = (net.masses @ net.positions + body.mass * body.position) / net.total_mass
    assert np.allclose(com, r, rtol=0, atol=1e-6)
    assert [d.name for d in net.drives] == ["arm_a", "arm_b"]
    for d in net.drives:
        assert tuple(net.chains[d.name]) == d.anchors
        assert d.gaps == (0.0,) and d.stored_length == L_CABLE and d.initial_length == L0
    # the rim attachment to the payload is the free length plus its prestretch, no hub gap
    attach = body.position + net.attachments @ body.rotation.T
    span = np.linalg.norm(net.positions[[0, 1]] - attach, axis=1)
    assert np.all(span > L0) and np.all(span < L0 * 1.01)


def test_full_length_reel_is_the_unreeled_mmet(circular):
    """A reel holding the whole cable out and never moving changes nothing at t = 0: the
    reel adds a drive, not a different start."""
    held = wm.Reel(L_CABLE, profile=wm.QuinticLength(L_CABLE, L_CABLE, 0.0, 1.0))
    a = _mmet(circular, 1e-2, reel=held).network()
    b = replace(_mmet(circular, 1e-2), reel=None).network()
    for name in ("masses", "positions", "velocities", "rest_lengths", "stiffness", "damping"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.bodies[0].mass == b.bodies[0].mass
    assert len(a.drives) == 2 and not b.drives


def test_total_mass_is_constant_through_the_payout(massive):
    """The reels move 4 kg of cable from the facility into the arms; the engine's total mass
    stays the MMET's to round-off (1e-12 relative), and the payloads end with their half
    of the whole free cable."""
    model, res = massive
    total = res["total_mass"].values
    assert np.max(np.abs(total / model.total_mass - 1.0)) < 1e-12
    lam = model.tether.mass_per_length
    end = res["node_mass"].values[-1]
    assert end == pytest.approx(M_PAYLOAD + 0.5 * lam * L_CABLE, rel=1e-12)


def test_free_length_follows_the_profile(massive):
    """Both arms' free lengths are the profile's, the stored length its complement, and the
    simulated arm (rim to payload) is the free length plus an elastic stretch within the
    strain of the largest tension: the rest length follows the reel, with no hub gap (a
    gap would start the segment slack, and it never is)."""
    _, res = massive
    t = res.time
    for arm in ("arm_a", "arm_b"):
        free = res[f"free_length_{arm}"].values
        assert free == pytest.approx(PROFILE.length(t), rel=1e-12)
        assert res[f"free_length_rate_{arm}"].values == pytest.approx(PROFILE.rate(t), abs=1e-12)
        assert res[f"stored_length_{arm}"].values == pytest.approx(L_CABLE - free, abs=1e-9)
        stretch = res[f"length_{arm}"].values - free
        max_strain = res["tension"].values.max() / EA
        assert np.all(stretch > 0.0) and np.all(stretch < 1.05 * max_strain * free)
    assert np.all(res["tension"].values > 0.0)
    assert res["free_length_arm_a"].values[-1] == pytest.approx(L_CABLE, rel=1e-12)


def test_symmetric_payout_spins_down_conserving_spin_momentum(circular):
    """Paying both arms out from 100 m to 300 m conserves the spin angular momentum about the
    centre of mass, so the facility spins down by I(l0)/I(l), I = I_facility + 2 m (a + l)^2.

    H_spin = H - M r_cm x v_cm changes only by the gravity-gradient torque, whose integral
    (computed from the sampled positions) we remove: it is 1.5e-3 of H_spin at most here,
    mostly once the spin has slowed to 20 times the orbital rate. What remains is the
    drive's discretisation of the streaming cable, linear in the cable's mass and O(1/N^2):
    the bound, 1.5e-4 of H_spin, is 3 times what these 0.03 kg cables (1e-4 kg/m, one
    segment per arm) give (the measurements: docs/design/tethers.md).

    The body's spin rate follows I(l0)/I(l) within 2 %: the facility rocks against the
    rim-hinged arms (a swing mode the payout's accelerations excite), and I leaves out the
    0.4 % stretch at t = 0 (0.8 % in I). Over the run the rate falls by a factor 8.8."""
    model = _mmet(circular, 1e-4)
    res = _run(model)
    t, mass = res.time, res["total_mass"].values
    r_cm, v_cm = res["com_position"].values, res["com_velocity"].values
    spin_h = (res["angular_momentum"].values - mass[:, None] * np.cross(r_cm, v_cm))[:, 2]
    r, node_m = res["position"].values, res["node_mass"].values
    r_body, body_m = res["body_position"].values[:, 0], mass - node_m.sum(axis=1)

    def pull(x):
        return -circular.mu * x / np.linalg.norm(x, axis=-1, keepdims=True) ** 3

    torque = np.einsum("tn,tnk->tk", node_m, np.cross(r - r_cm[:, None], pull(r)))
    torque += body_m[:, None] * np.cross(r_body - r_cm, pull(r_body))
    gravity_h = cumulative_trapezoid(torque[:, 2], t, initial=0.0)
    assert np.max(np.abs(gravity_h)) < 3e-3 * spin_h[0]  # small, as intended
    assert np.max(np.abs(spin_h - spin_h[0] - gravity_h)) < 1.5e-4 * spin_h[0]

    def inertia(length):
        return I_FACILITY + 2 * M_PAYLOAD * (HUB + length) ** 2

    rate = res["body_spin_rate"].values[:, 0]
    free = res["free_length_arm_b"].values
    expected = rate[0] * inertia(L0) / inertia(free)
    assert np.max(np.abs(rate / expected - 1.0)) < 0.02
    assert rate[0] / rate[-1] > 8.0


def _drum_reel():
    """Drums of 100 kg effective mass (25 kg m^2, 0.5 m) against a 200 N s/m brake,
    ejecting at 2 m/s; the brake's time constant m/c = 0.5 s is 14 default steps."""
    drum = wm.ReelDrum(inertia=25.0, radius=0.5, law=wm.ViscousBrake(coefficient=200.0))
    return wm.Reel(L0, drum=drum, initial_rate=2.0, min_length=L0)


def test_asymmetric_payout_recoils_the_facility(circular):
    """Unequal arms ejected at 2 m/s from drums: the facility recoils so that the material's
    momentum (cable streaming past the nodes included) is the total mass times the orbit's
    velocity, at t = 0 in the network and in the simulated centre of mass; the heavier,
    more tensioned arm B pays out faster. The single-arm MMET reels arm B only."""
    reel = _drum_reel()
    r, v = circular.state()
    heavy_b = wm.PointMass(3 * M_PAYLOAD, "B")
    cable_b = wm.Tether(
        length=L_CABLE, axial_stiffness=EA, mass_per_length=5e-2, n_segments=2, damping_ratio=0.1
    )
    models = {
        "two arms": _mmet(circular, 1e-2, reel=reel, payload_b=heavy_b, tether_b=cable_b),
        "one arm": _mmet(circular, 1e-2, reel=reel, payload_a=None),
    }
    for label, model in models.items():
        net = model.network()
        body = net.bodies[0]
        assert net.total_mass == pytest.approx(model.total_mass, rel=1e-14), label
        assert np.allclose(_material_momentum(net) / net.total_mass, v, rtol=0, atol=1e-9)
        rigid = v + np.cross(body.angular_velocity, body.position - r)
        assert np.linalg.norm(body.velocity - rigid) > 0.1, label  # the recoil, against B
        res = _run(model, duration=10.0)
        assert np.allclose(res["com_velocity"].values[0], v, rtol=0, atol=1e-9), label
        assert np.max(np.abs(res["total_mass"].values / model.total_mass - 1)) < 1e-12
        assert np.all(res["tension"].values > 0.0), label
        if label == "two arms":
            assert [d.name for d in net.drives] == ["arm_a", "arm_b"]
            a, b = res["free_length_arm_a"].values, res["free_length_arm_b"].values
            assert a[-1] > L0 + 5.0 and b[-1] > a[-1] + 5.0
        else:
            assert [d.name for d in net.drives] == ["tether"]
            assert res["free_length"].values[-1] > L0 + 5.0


def test_each_arm_has_its_own_drum(circular):
    """Two arms on one drum law: each drive integrates its own drum coordinate (the engine
    adds one per drive), so the symmetric MMET's arms pay out identically, against the
    brake (the 2 m/s ejection balances the 400 N tension at first; payout then slows to
    1.0 m/s in 20 s as the spin, and with it the tension, falls)."""
    res = _run(_mmet(circular, 1e-2, reel=_drum_reel()), duration=20.0)
    a, b = res["free_length_arm_a"].values, res["free_length_arm_b"].values
    assert b == pytest.approx(a, rel=1e-9)
    rate = res["free_length_rate_arm_a"].values
    assert np.all(np.diff(a) > 0.0) and rate[-1] < 0.6 * rate[0]
    brake = 200.0 * res["free_length_rate_arm_b"].values
    assert res["reel_force_arm_b"].values == pytest.approx(brake, rel=1e-12)


def test_reel_longer_than_the_cable_is_refused(circular):
    """A reel starting with more free length than an arm's cable names 'initial_length',
    for either arm; with the facility at end A only arm B's cable counts."""
    with pytest.raises(wm.InputError, match="'initial_length'"):
        _mmet(circular, 1e-2, reel=wm.Reel(400.0, profile=wm.QuinticLength(400, 500, 0, 10)))
    short_b = wm.Tether(length=200.0, axial_stiffness=EA, mass_per_length=1e-2)
    reel = wm.Reel(250.0, profile=wm.QuinticLength(250.0, 300.0, 0.0, 10.0))
    with pytest.raises(wm.InputError, match=r"'initial_length'.*200"):
        _mmet(circular, 1e-2, reel=reel, tether_b=short_b)
    with pytest.raises(wm.InputError, match="'reel' must be a Reel"):
        _mmet(circular, 1e-2, reel=PROFILE)
    long_b = wm.Tether(length=400.0, axial_stiffness=EA, mass_per_length=1e-2)
    solo = wm.Reel(350.0, profile=wm.QuinticLength(350.0, 400.0, 0.0, 10.0))
    short_a = wm.Tether(length=100.0, axial_stiffness=EA, mass_per_length=1e-2)
    assert _mmet(circular, 1e-2, reel=solo, payload_a=None, tether=short_a, tether_b=long_b)
