"""The helpers of ``validation/capture.py`` on synthetic states: the system's momenta about
its centre of mass, the torque-free Euler rates, the CW taut time and the field's impulse."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webmbs.validate import load_case_module

CASES = load_case_module("capture")


def _state(rng, t=3, n=4, b=2):
    m = rng.uniform(0.1, 2.0, n)
    mb = rng.uniform(10.0, 50.0, b)
    r, v = rng.normal(size=(t, n, 3)), rng.normal(size=(t, n, 3))
    rb, vb = rng.normal(size=(t, b, 3)), rng.normal(size=(t, b, 3))
    spin = rng.normal(size=(t, b, 3))
    return m, r, v, mb, rb, vb, spin


def test_momenta_of_a_rigid_rotation():
    """Two equal point masses on a rod spinning about the centre, and a body at the centre
    with a spin momentum: H = 2 m a^2 w + spin, P = 0."""
    m, a, w = np.array([2.0, 2.0]), 1.5, 0.3
    r = np.array([[[a, 0.0, 0.0], [-a, 0.0, 0.0]]])
    v = np.array([[[0.0, a * w, 0.0], [0.0, -a * w, 0.0]]])
    mb = np.array([10.0])
    spin = np.array([[[0.0, 0.0, 0.7]]])
    p, h, r_c, v_c = CASES.system_momenta(
        m, r, v, mb, np.zeros((1, 1, 3)), np.zeros((1, 1, 3)), spin
    )
    assert p[0] == pytest.approx(np.zeros(3), abs=1e-15)
    assert h[0] == pytest.approx([0.0, 0.0, 2 * 2.0 * a * a * w + 0.7], rel=1e-14)
    assert r_c[0] == pytest.approx(np.zeros(3), abs=1e-15)
    assert v_c[0] == pytest.approx(np.zeros(3), abs=1e-15)


def test_momenta_about_the_centre_of_mass_ignore_a_uniform_motion():
    """Shifting everything by R and adding a uniform velocity V leaves H about the centre
    of mass unchanged and adds M V to P."""
    rng = np.random.default_rng(3)
    m, r, v, mb, rb, vb, spin = _state(rng)
    shift, drift = np.array([1e5, -2e3, 40.0]), np.array([1e-4, 3.0, -2.0])
    p1, h1, rc1, _ = CASES.system_momenta(m, r, v, mb, rb, vb, spin)
    p2, h2, rc2, _ = CASES.system_momenta(m, r + shift, v + drift, mb, rb + shift, vb + drift, spin)
    total = m.sum() + mb.sum()
    assert p2 == pytest.approx(p1 + total * drift, rel=1e-12)
    assert h2 == pytest.approx(h1, rel=1e-8, abs=1e-8)
    assert rc2 == pytest.approx(rc1 + shift, rel=1e-12)


def test_momentum_scale_sums_the_moving_masses():
    m, mb = np.array([1.0, 2.0]), np.array([4.0])
    v = np.array([[3.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    vb = np.array([[0.0, 0.0, -1.0]])
    assert CASES.momentum_scale(m, v, mb, vb, np.zeros(3)) == pytest.approx(7.0)


def test_euler_free_axisymmetric_closed_form():
    """I1 = I2: w3 is constant and (w1, w2) turn at (I3 - I1) / I1 w3."""
    inertia = np.array([54.0, 54.0, 33.0])
    w0 = np.array([0.05, 0.02, 0.1])
    t = np.linspace(0.0, 20.0, 11)
    got = CASES.euler_free(inertia, w0, t)
    lam = (inertia[2] - inertia[0]) / inertia[0] * w0[2]
    c, s = np.cos(lam * t), np.sin(lam * t)
    expected = np.column_stack(
        [w0[0] * c - w0[1] * s, w0[0] * s + w0[1] * c, np.full_like(t, w0[2])]
    )
    assert got == pytest.approx(expected, abs=1e-12)


def test_taut_time_of_a_straight_flight():
    """With n -> 0 CW is a straight line: |d0 + v t| = l solved exactly."""
    a = np.array([0.0, 0.0, 0.0, 4.0, 0.0, 0.0])
    b = np.array([-0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert CASES.taut_time(1e-9, a, b, 1.25, 2.0) == pytest.approx(1.15 / 4.0, rel=1e-9)
    assert CASES.taut_time(1e-9, a, b, 100.0, 2.0) == math.inf


def test_field_impulse_of_masses_at_rest():
    """Fixed positions: the impulse is the constant force times the time."""
    mu, t = 2.0, np.linspace(0.0, 3.0, 7)
    r = np.tile(np.array([[10.0, 0.0, 0.0]]), (len(t), 1, 1))
    rb = np.tile(np.array([[0.0, -20.0, 0.0]]), (len(t), 1, 1))
    got = CASES.field_impulse(mu, t, np.array([3.0]), r, np.array([5.0]), rb)
    force = -mu * (3.0 * np.array([10.0, 0, 0]) / 1e3 + 5.0 * np.array([0, -20.0, 0]) / 8e3)
    assert got[-1] == pytest.approx(3.0 * force, rel=1e-12)
    assert got[0] == pytest.approx(np.zeros(3), abs=0.0)
