"""The closed forms of ``validation/contact.py`` against scipy integrations of their ODEs:
the Clohessy-Wiltshire state transition, the penalty bounce under a field, and the exact
relative motion's limit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from webmbs.contact import bounce
from webmbs.validate import load_case_module

CASES = load_case_module("contact")
N = CASES.N


def _cw_rhs(_t, y, n=N):
    x, _, z, vx, vy, vz = y
    return [vx, vy, vz, 3 * n * n * x + 2 * n * vy, -2 * n * vx, -n * n * z]


@pytest.mark.parametrize("t", [30.0, 0.25 * 2 * math.pi / N, 1.3 * 2 * math.pi / N])
def test_cw_transition_against_the_linear_ode(t):
    """Phi(t) y0 is the linear CW ODE's solution (DOP853 at rtol 1e-12), for every state
    component at once: the columns of Phi are the solutions from unit states."""
    state = np.array([12.0, -30.0, 5.0, 0.4, -0.2, 0.1])
    sol = solve_ivp(_cw_rhs, (0.0, t), state, method="DOP853", rtol=1e-12, atol=1e-12)
    expected = sol.y[:, -1]
    scale = np.abs(expected).max()
    assert CASES.cw_transition(N, t) @ state == pytest.approx(expected, abs=1e-9 * scale)


def test_cw_transition_is_a_flow():
    """Phi(0) = I and Phi(t1 + t2) = Phi(t2) Phi(t1)."""
    assert CASES.cw_transition(N, 0.0) == pytest.approx(np.eye(6), abs=1e-15)
    t1, t2 = 400.0, 1234.0
    composed = CASES.cw_transition(N, t2) @ CASES.cw_transition(N, t1)
    direct = CASES.cw_transition(N, t1 + t2)
    assert composed == pytest.approx(direct, rel=1e-10, abs=1e-12 * np.abs(direct).max())


def test_exact_relative_motion_tends_to_cw():
    """A metre from the origin the exact field is CW's to (r / R) ~ 1e-7."""
    state = np.array([1.0, -2.0, 0.5, 1e-3, 2e-3, -1e-3])
    radius = CASES.ORBIT.semi_major_axis
    exact = CASES.exact_relative(N, radius, state, 600.0)
    cw = CASES.cw_transition(N, 600.0) @ state
    assert np.linalg.norm(exact[:3] - cw[:3]) < 1e-6 * np.linalg.norm(cw[:3])


@pytest.mark.parametrize("g", [0.0, 9.81])
def test_penalty_bounce_against_the_oscillator(g):
    """Contact time, exit speed and largest penetration of m p'' + d p' + k p = m g from
    p = 0, p' = v against an integration that stops at p = 0; at g = 0 ``bounce``."""
    k, d, m, v = 1e4, 20.0, 1.0, 0.6
    ref = CASES.PenaltyBounce(k, d, m, v, g)

    def rhs(_t, y):
        return [y[1], g - (k * y[0] + d * y[1]) / m]

    def leaves(_t, y):
        return y[0]

    leaves.terminal, leaves.direction = True, -1
    sol = solve_ivp(
        rhs, (0.0, 1.0), [0.0, v], method="DOP853", rtol=1e-12, atol=1e-14, events=leaves,
        dense_output=True, first_step=1e-6,
    )  # fmt: skip
    t_c = sol.t_events[0][0]
    assert ref.duration() == pytest.approx(t_c, rel=1e-9)
    assert ref.restitution() == pytest.approx(-sol.y_events[0][0][1] / v, rel=1e-8)
    grid = np.linspace(0.0, t_c, 20001)
    assert ref.max_penetration() == pytest.approx(sol.sol(grid)[0].max(), rel=1e-7)
    if g == 0.0:
        assert (ref.duration(), ref.restitution()) == pytest.approx(bounce(k, d, m), rel=1e-12)
