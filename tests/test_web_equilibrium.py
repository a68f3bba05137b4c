"""Spin equilibrium of webs: a radial chain against the spinning-tether tension, the square
web's clean pretension and symmetry, and the triangular web's slack threads."""

from __future__ import annotations

import numpy as np
import pytest

from webmbs.errors import InputError, SimulationError
from webmbs.web import (
    EquilibriumError,
    WebEquilibrium,
    WebMesh,
    centrifugal_equilibrium,
    square_web,
    triangular_web,
    web_from_graph,
)

OMEGA = 0.1  # [rad/s]
CORNER_MASS = 10.0  # [kg], against about 0.1 kg of thread in each 100 m web below


def radial_chain(n: int, length: float, lam: float, EA: float) -> WebMesh:
    """n equal threads from the hub (node 0) along +x; linear density lam [kg/m]."""
    x = np.linspace(0.0, length, n + 1)
    pairs = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    area = 1e-6
    return web_from_graph(
        np.column_stack([x, 0 * x]),
        pairs,
        thread_area=area,
        thread_modulus=EA / area,
        thread_density=lam / area,
        hub=0,
    )


def corner_loaded(web: WebMesh, **kw) -> WebEquilibrium:
    return centrifugal_equilibrium(
        web, OMEGA, node_masses={c: CORNER_MASS for c in web.corners}, **kw
    )


@pytest.mark.parametrize("n", [4, 16, 64])
def test_radial_chain_matches_the_spinning_tether_tension(n: int) -> None:
    """A hub-tip chain spinning at omega carries T_k = omega^2 sum_{outer j} m_j r_j exactly
    (the free-body balance of the nodes beyond thread k, at the equilibrium radii), and the
    continuous T(r) = m_tip omega^2 L + lam omega^2 (L^2 - r^2) / 2 at the thread midpoints
    within a bound that shrinks as 1/n^2; the threads stretch by T / EA."""
    L, lam, m_tip, EA = 100.0, 0.01, 5.0, 1e7  # strain about 5.5e-7
    web = radial_chain(n, L, lam, EA)
    eq = centrifugal_equilibrium(web, OMEGA, node_masses={n: m_tip}, tol=1e-12)
    r = eq.positions[:, 0]
    outer = np.array([OMEGA**2 * (eq.masses[k + 1 :] * r[k + 1 :]).sum() for k in range(n)])
    # tol=1e-12 bounds each node's imbalance by 1e-12 of the tip load, the smallest tension,
    # so n of them summed stay below 1e-10 of every T_k.
    np.testing.assert_allclose(eq.tensions, outer, rtol=1e-10)
    # Rigid lumped masses (lam h inside, lam h / 2 + m_tip at the tip) give exactly
    # T_k = omega^2 (m_tip L + lam (L^2 - h^2 k (k - 1)) / 2), which is the continuous formula
    # at the midpoint r = (k - 1/2) h plus lam omega^2 h^2 / 8. Stretching moves every node
    # out by 0 to eps_max of its radius, adding 0 to eps_max T_k.
    h = L / n
    mid = (np.arange(n) + 0.5) * h
    continuous = m_tip * OMEGA**2 * L + lam * OMEGA**2 * (L**2 - mid**2) / 2
    excess = eq.tensions - continuous
    lumping = lam * OMEGA**2 * h**2 / 8
    eps = eq.strain.max()
    assert np.all(excess >= lumping * (1 - 1e-6))
    assert np.all(excess <= lumping * (1 + 1e-6) + eps * eq.tensions)
    # the tip radius is L plus each thread's elastic stretch h T / EA
    stretch = r[-1] - L
    assert stretch == pytest.approx((h * eq.tensions / EA).sum(), rel=1e-9)
    assert not eq.slack.any()


@pytest.mark.parametrize("n", [7, 8])
def test_square_web_pretensions_cleanly_and_symmetrically(n: int) -> None:
    """A square web (odd: hub tied to the central cell; even: hub at the centre node) with
    corner masses spins with every thread taut, and its tensions keep the four-fold
    symmetry: the net turned by 90 degrees is the same net with the same tensions.

    Why no slack: a grid without diagonals has no Poisson coupling (nu = 0), so each
    thread line carries the outward component of the loads beyond it, which is > 0."""
    web = square_web(100.0, n, material="kevlar", thread_diameter=1e-3)
    eq = corner_loaded(web, tol=1e-12)
    assert not eq.slack.any()
    load = OMEGA**2 * CORNER_MASS * web.size
    assert eq.residual <= 1e-12 * load
    # the node and thread permutations of a 90-degree turn (x, y) -> (-y, x)
    turned = web.positions[:, :2] @ np.array([[0.0, 1.0], [-1.0, 0.0]])
    nodes = np.array([np.argmin(np.linalg.norm(web.positions[:, :2] - p, axis=1)) for p in turned])
    np.testing.assert_allclose(web.positions[nodes, :2], turned, atol=1e-12)
    pairs = {tuple(sorted(t)): k for k, t in enumerate(web.threads.tolist())}
    image = [pairs[tuple(sorted(nodes[t]))] for t in web.threads]
    # A taut net's equilibrium is unique, hence symmetric; the solver's residual (1e-12 of
    # the corner load) leaves differences of that order in tensions of up to ~2 corner loads.
    np.testing.assert_allclose(eq.tensions[image], eq.tensions, rtol=0, atol=1e-10 * load)
    moved = eq.positions[:, :2] @ np.array([[0.0, 1.0], [-1.0, 0.0]])
    np.testing.assert_allclose(eq.positions[nodes, :2], moved, rtol=0, atol=1e-9 * web.size)


def test_half_square_free_body_balance() -> None:
    """The threads crossing x = 0 into the right half pull it in with the centrifugal force
    omega^2 sum m_j x_j of its nodes (Newton's third law summed over the half)."""
    web = square_web(100.0, 8, material="kevlar", thread_diameter=1e-3)
    eq = corner_loaded(web, tol=1e-12)
    right = web.positions[:, 0] > 0.0
    x = eq.positions[:, :2]
    cut = np.flatnonzero(right[web.threads[:, 0]] != right[web.threads[:, 1]])
    pull = 0.0
    for k in cut:
        inner, outer = web.threads[k] if right[web.threads[k, 1]] else web.threads[k][::-1]
        e = (x[inner] - x[outer]) / np.linalg.norm(x[inner] - x[outer])
        pull += eq.tensions[k] * e[0]
    spin = OMEGA**2 * (eq.masses[right] * x[right, 0]).sum()
    assert -pull == pytest.approx(spin, rel=1e-10)


def test_tensions_scale_with_omega_squared_in_the_stiff_limit() -> None:
    """Doubling omega quadruples the tensions, up to the change of shape: strains of order
    eps move load between paths by about eps of the largest tension, so the change is
    bounded by 10 eps_max max T (eps_max = 2.3e-4 here), and it is not zero."""
    web = square_web(100.0, 6, material="kevlar", thread_diameter=1e-3)
    masses = {c: CORNER_MASS for c in web.corners}
    slow = centrifugal_equilibrium(web, OMEGA, node_masses=masses)
    fast = centrifugal_equilibrium(web, 2 * OMEGA, node_masses=masses)
    change = np.abs(fast.tensions - 4 * slow.tensions).max()
    assert 0.0 < change <= 10 * fast.strain.max() * fast.max_tension


def _angle_to_corner_ray(web: WebMesh, k: int) -> float:
    """Angle [deg] between thread k and the line from the nearest corner to its midpoint."""
    x = web.positions[:, :2]
    i, j = web.threads[k]
    mid = (x[i] + x[j]) / 2
    corners = x[list(web.corners)]
    ray = mid - corners[np.argmin(np.linalg.norm(corners - mid, axis=1))]
    d = x[j] - x[i]
    cos = abs(ray @ d) / (np.linalg.norm(ray) * np.linalg.norm(d))
    return float(np.degrees(np.arccos(min(cos, 1.0))))


@pytest.mark.parametrize("n", [6, 9, 12])
def test_triangular_web_goes_slack_across_its_loaded_corners(n: int) -> None:
    """A triangular web with corner masses does not pretension cleanly: some threads are
    slack, among them the thread across each corner, and only threads more than 60 degrees
    off the line from the nearest corner go slack.

    Why: a corner load spreads into the net as a radial stress from the corner (the Flamant
    wedge solution). An equilateral lattice of equal threads is isotropic with Poisson's
    ratio 1/3, so under uniaxial stress a thread at angle a to it strains by
    cos^2 a - sin^2 a / 3, negative beyond 60 degrees. The square grid (test above) has
    Poisson's ratio 0 and stays taut under the same corner masses."""
    web = triangular_web(100.0, n, material="kevlar", thread_diameter=1e-3)
    eq = corner_loaded(web)
    assert eq.residual <= 1e-10 * OMEGA**2 * CORNER_MASS * web.size
    assert 0.0 < eq.slack_fraction < 0.5
    pairs = {tuple(sorted(t)): k for k, t in enumerate(web.threads.tolist())}
    for corner in web.corners:
        neighbours = [j for t in web.threads.tolist() if corner in t for j in t if j != corner]
        assert eq.slack[pairs[tuple(sorted(neighbours))]]
    slack_angles = [_angle_to_corner_ray(web, k) for k in np.flatnonzero(eq.slack)]
    assert min(slack_angles) > 60.0


def test_fixed_corners_hold_their_positions() -> None:
    """Nodes named in 'fixed' stay exactly where they are (no rotation gauge is then
    needed); the net between them still balances."""
    web = square_web(100.0, 4, material="kevlar", thread_diameter=1e-3)
    held = (web.hub, *web.corners)
    eq = centrifugal_equilibrium(web, OMEGA, fixed=held)
    np.testing.assert_array_equal(eq.positions[list(held)], web.positions[list(held)])
    assert eq.fixed == tuple(sorted(held))
    assert eq.residual <= 1e-10 * OMEGA**2 * web.lumped_masses().max() * web.size


def test_non_convergence_raises_with_the_residual() -> None:
    """Too few iterations for a slack-prone web raise EquilibriumError (a SimulationError)
    that states the residual and carries the last iterate."""
    web = triangular_web(100.0, 9, material="kevlar", thread_diameter=1e-3)
    with pytest.raises(EquilibriumError, match=r"force residual [0-9.e+-]+ N after") as info:
        corner_loaded(web, max_iterations=1)
    assert isinstance(info.value, SimulationError)
    assert isinstance(info.value.partial, WebEquilibrium)
    assert info.value.partial.residual > 1e-10 * OMEGA**2 * CORNER_MASS * web.size


def test_equilibrium_input_errors() -> None:
    """Bad spin rates, masses, fixed nodes and non-planar meshes are refused by name."""
    web = square_web(10.0, 2, material="kevlar", thread_diameter=1e-3)
    with pytest.raises(InputError, match=r"'omega' must be > 0 \[rad/s\] \(got 0.0\)"):
        centrifugal_equilibrium(web, 0.0)
    with pytest.raises(InputError, match=r"'node_masses' must be >= 0 \[kg\] \(got -1.0\)"):
        centrifugal_equilibrium(web, OMEGA, node_masses={"corner 0": -1.0})
    with pytest.raises(InputError, match=r"'node_masses' must have shape \(9,\)"):
        centrifugal_equilibrium(web, OMEGA, node_masses=[1.0, 2.0])
    with pytest.raises(InputError, match="'fixed' must be a node name"):
        centrifugal_equilibrium(web, OMEGA, fixed=("centre",))
    bent = web_from_graph(
        [[0, 0, 0], [1, 0, 0.5]], [[0, 1]], thread_area=1e-6, thread_modulus=1e9, thread_density=1e3
    )
    with pytest.raises(InputError, match="'fixed' must name the nodes to hold"):
        centrifugal_equilibrium(
            web_from_graph(
                [[0, 0], [1, 0]], [[0, 1]], thread_area=1e-6, thread_modulus=1e9, thread_density=1e3
            ),
            OMEGA,
        )
    with pytest.raises(InputError, match=r"plane z = 0 \(got node 1 at z = 0.5 \[m\]\)"):
        centrifugal_equilibrium(bent, OMEGA, fixed=(0,))
