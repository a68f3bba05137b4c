"""The static shape of a web spinning about its hub, in the rotating frame.

:func:`centrifugal_equilibrium` solves, for a net spinning at ``omega`` [rad/s] about the +z
axis through the hub (the origin), the balance on every free node i

    sum over its threads of T e  +  m_i omega^2 (x_i, y_i) = 0,

with tension-only linear elastic threads, ``T = E A (L - L0) / L0`` if ``L > L0`` else 0
(``L0`` the mesh's rest lengths), the fixed nodes (by default the hub) held where they are,
and every node in the plane (z = 0; out-of-plane equilibrium is not solved). The sense of
the spin does not matter (the load goes with omega^2).

Method: the energy (thread strain energy minus the centrifugal potential's drop) is
descended from the start by scipy's trust-region Newton-Krylov method (``trust-krylov``), so
the equilibrium found is a stable one even when the path crosses slack, indefinite states;
then Newton's method on the forces polishes it to ``tol``, with sparse LU solves and steps
halved until the force residual falls. Both use the analytic tangent stiffness of each taut
thread, ``(E A / L0) e e^T + (T / L) (I - e e^T)`` (none when slack), minus ``m omega^2 I``
from the centrifugal load. Extensions are computed from the displacements as
``(2 d0 . du + du . du) / (L + L0)``, so even a very stiff net's strain keeps its digits.
The start is the rest shape stretched uniformly by the strain that balances the spin in
energy (a one-term Rayleigh-Ritz estimate, at most 0.1), so every thread starts taut.

When only nodes at the origin are fixed, turning the whole net about the hub is a neutral
direction (the equilibrium is found up to a rotation). The node farthest from the hub is then
allowed to move only radially; this loses no equation, because the thread forces and the
centrifugal loads have no net moment about the hub, so that node's tangential balance
follows from all the others'.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize
from scipy.sparse import coo_matrix, csc_matrix
from scipy.sparse.linalg import splu

from webmbs import validators as v
from webmbs.errors import InputError, SimulationError
from webmbs.web.mesh import WebMesh, frozen, node_sequence, per_node

MAX_OMEGA = 1e100  # [rad/s]: far beyond any thread's limit, and omega^2 stays finite


@dataclass(frozen=True, eq=False)
class WebEquilibrium:
    """A spinning web's equilibrium (rotating frame, web plane coordinates).

    Attributes:
        omega: spin rate [rad/s].
        positions: node positions [m], shape (n, 3), z = 0.
        tensions: thread tensions [N], shape (s,), >= 0.
        strain: thread strains (L - L0) / L0 [-], shape (s,) (negative when slack).
        slack: True for the threads without tension, shape (s,).
        residual: the largest force imbalance on a free node [N].
        masses: the node masses used (threads lumped plus ``node_masses``) [kg], shape (n,).
        fixed: the nodes held in place.
        iterations: iterations taken (energy descent and Newton).
    """

    omega: float
    positions: np.ndarray
    tensions: np.ndarray
    strain: np.ndarray
    slack: np.ndarray
    residual: float
    masses: np.ndarray
    fixed: tuple[int, ...]
    iterations: int

    def __post_init__(self) -> None:
        for name in ("positions", "tensions", "strain", "masses"):
            object.__setattr__(self, name, frozen(getattr(self, name)))
        object.__setattr__(self, "slack", frozen(self.slack, bool))

    @property
    def slack_fraction(self) -> float:
        """Fraction of the threads that are slack [-]."""
        return float(self.slack.mean())

    @property
    def max_tension(self) -> float:
        """The largest thread tension [N]."""
        return float(self.tensions.max())


class EquilibriumError(SimulationError):
    """The equilibrium solve did not converge; ``partial`` is the last iterate (a
    :class:`WebEquilibrium`)."""


class _Net:
    """The in-plane spring network of a mesh: forces and tangent stiffness."""

    def __init__(self, mesh: WebMesh, masses: np.ndarray, omega: float) -> None:
        self.rest = np.array(mesh.positions[:, :2])
        self.i, self.j = mesh.threads[:, 0], mesh.threads[:, 1]
        self.d0 = self.rest[self.j] - self.rest[self.i]
        self.L0 = mesh.rest_lengths
        self.EA = mesh.axial_stiffness
        self.load = masses * omega**2  # centrifugal stiffness m omega^2 [N/m]

    def tension(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Tension [N], strain, length [m] and unit vector of every thread."""
        du = u[self.j] - u[self.i]
        d = self.d0 + du
        L = np.maximum(np.linalg.norm(d, axis=1), 1e-300)  # a trial step may fold a thread
        strain = (2.0 * np.einsum("ij,ij->i", self.d0, du) + np.einsum("ij,ij->i", du, du)) / (
            (L + self.L0) * self.L0
        )
        return self.EA * np.maximum(strain, 0.0), strain, L, d / L[:, None]

    def forces(self, u: np.ndarray) -> np.ndarray:
        """Net force on every node [N], shape (n, 2)."""
        T, _, _, e = self.tension(u)
        f = self.load[:, None] * (self.rest + u)
        np.add.at(f, self.i, T[:, None] * e)
        np.add.at(f, self.j, -T[:, None] * e)
        return f

    def energy(self, u: np.ndarray) -> float:
        """Strain energy minus the centrifugal potential's drop, from the rest shape [J]."""
        _, strain, _, _ = self.tension(u)
        elastic = 0.5 * float((self.EA * self.L0 * np.maximum(strain, 0.0) ** 2).sum())
        spin = np.einsum("ij,ij->i", 2.0 * self.rest + u, u)
        return elastic - 0.5 * float((self.load * spin).sum())

    def jacobian(self, u: np.ndarray) -> coo_matrix:
        """d(forces)/du, shape (2n, 2n)."""
        T, strain, L, e = self.tension(u)
        taut = strain > 0.0
        ee = e[:, :, None] * e[:, None, :]
        k = (self.EA / self.L0)[:, None, None] * ee + (T / L)[:, None, None] * (np.eye(2) - ee)
        k[~taut] = 0.0
        blocks = np.stack([-k, k, -k, k])  # d f_i/d u_i, d f_i/d u_j, d f_j/d u_j, d f_j/d u_i
        a = np.stack([self.i, self.i, self.j, self.j])[:, :, None, None]
        b = np.stack([self.i, self.j, self.j, self.i])[:, :, None, None]
        p, q = np.meshgrid([0, 1], [0, 1], indexing="ij")
        n2 = 2 * len(self.rest)
        rows = np.concatenate([np.broadcast_to(2 * a + p, blocks.shape).ravel(), np.arange(n2)])
        cols = np.concatenate([np.broadcast_to(2 * b + q, blocks.shape).ravel(), np.arange(n2)])
        vals = np.concatenate([blocks.ravel(), np.repeat(self.load, 2)])
        return coo_matrix((vals, (rows, cols)), shape=(n2, n2))


def _dof_map(rest: np.ndarray, fixed: tuple[int, ...]) -> csc_matrix:
    """P with u.ravel() = P q: two columns per free node, one (radial) for the gauge node."""
    n = len(rest)
    free = [i for i in range(n) if i not in fixed]
    radii = np.linalg.norm(rest, axis=1)
    gauge = None
    if np.all(radii[list(fixed)] <= 1e-12 * max(radii.max(), 1.0)):
        gauge = max(free, key=lambda i: radii[i])
    rows, cols, vals, col = [], [], [], 0
    for i in free:
        for direction in [rest[i] / radii[i]] if i == gauge else [(1.0, 0.0), (0.0, 1.0)]:
            rows += [2 * i, 2 * i + 1]
            cols += [col, col]
            vals += [float(direction[0]), float(direction[1])]
            col += 1
    return csc_matrix((vals, (rows, cols)), shape=(2 * n, col))


def _minimise(
    net: _Net, P: csc_matrix, q: np.ndarray, gtol: float, max_iterations: int
) -> tuple[np.ndarray, int]:
    """Trust-region Newton-Krylov descent of the energy: finds a stable equilibrium even
    through slack, indefinite states."""

    def energy(q: np.ndarray) -> tuple[float, np.ndarray]:
        u = (P @ q).reshape(-1, 2)
        value = net.energy(u)
        if not np.isfinite(value):
            return math.inf, np.zeros_like(q)
        return value, -(P.T @ net.forces(u).ravel())

    def hessp(q: np.ndarray, p: np.ndarray) -> np.ndarray:
        return -(P.T @ (net.jacobian((P @ q).reshape(-1, 2)).tocsr() @ (P @ p)))

    found = minimize(
        energy,
        q,
        jac=True,
        hessp=hessp,
        method="trust-krylov",
        options={"gtol": gtol, "maxiter": 5 * max_iterations},
    )
    return found.x, int(found.nit)


def _newton(
    net: _Net, P: csc_matrix, free: np.ndarray, q: np.ndarray, goal: float, max_iterations: int
) -> tuple[np.ndarray, float, int]:
    """Newton's method on the forces, steps halved until their norm falls."""

    def forces(q: np.ndarray) -> np.ndarray:
        return net.forces((P @ q).reshape(-1, 2))

    residual, iterations = float(np.linalg.norm(forces(q)[free], axis=1).max()), 0
    while residual > goal and iterations < max_iterations:
        iterations += 1
        r = P.T @ forces(q).ravel()
        try:
            jac = csc_matrix(P.T @ net.jacobian((P @ q).reshape(-1, 2)).tocsc() @ P)
            step = splu(jac).solve(-r)
        except RuntimeError:  # exactly singular: a node without stiffness and load
            break
        for _ in range(40):
            r_trial = P.T @ forces(q + step).ravel()
            if float(r_trial @ r_trial) < float(r @ r):
                break
            step = step / 2.0
        else:
            break
        q = q + step
        residual = float(np.linalg.norm(forces(q)[free], axis=1).max())
    return q, residual, iterations


def _loads(
    mesh: WebMesh, node_masses: Any, fixed: Sequence[int | str] | None
) -> tuple[tuple[int, ...], np.ndarray]:
    """The fixed nodes and the node masses [kg], checked."""
    off_plane = np.flatnonzero(mesh.positions[:, 2] != 0.0)
    if off_plane.size:
        k = int(off_plane[0])
        raise InputError(
            f"'mesh' nodes must lie in the plane z = 0 (got node {k} at "
            f"z = {float(mesh.positions[k, 2])!r} [m])"
        )
    if fixed is None:
        if mesh.hub is None:
            raise InputError("'fixed' must name the nodes to hold, as the mesh has no hub")
        fixed = (mesh.hub,)
    fixed_nodes = tuple(sorted(set(node_sequence("fixed", fixed, mesh))))
    if not fixed_nodes:
        raise InputError("'fixed' must hold at least one node (got none)")
    masses = mesh.lumped_masses()
    if node_masses is not None:
        extra = per_node("node_masses", node_masses, mesh, "kg")
        if (extra < 0).any():
            raise InputError(f"'node_masses' must be >= 0 [kg] (got {float(extra.min())!r})")
        masses = masses + extra
    return fixed_nodes, masses


def centrifugal_equilibrium(
    mesh: WebMesh,
    omega: float,
    *,
    node_masses: Mapping[int | str, float] | Sequence[float] | None = None,
    fixed: Sequence[int | str] | None = None,
    tol: float = 1e-10,
    max_iterations: int = 100,
) -> WebEquilibrium:
    """The in-plane equilibrium of ``mesh`` spinning at ``omega`` [rad/s] about its hub.

    Args:
        mesh: the web; its nodes must lie in its plane (z = 0).
        omega: spin rate [rad/s], > 0.
        node_masses: masses added to the threads' lumped masses [kg] (corner satellites,
            robots): one per node, or a mapping {node index or name: mass}.
        fixed: nodes held at their mesh positions; default the hub.
        tol: converged when the largest force imbalance on a free node is at most ``tol``
            times the largest centrifugal node load at the rest shape [-].
        max_iterations: Newton iterations allowed (the energy descent before them may
            take five times as many).

    Raises:
        EquilibriumError: no convergence (the message gives the residual [N]).
    """
    if not isinstance(mesh, WebMesh):
        raise InputError(f"'mesh' must be a WebMesh (got {type(mesh).__name__})")
    omega = v.positive("omega", omega, "rad/s")
    if omega > MAX_OMEGA:
        raise InputError(f"'omega' must be <= {MAX_OMEGA:g} [rad/s] (got {omega!r})")
    tol = v.positive("tol", tol)
    max_iterations = v.integer_at_least("max_iterations", max_iterations, 1)
    fixed_nodes, masses = _loads(mesh, node_masses, fixed)
    result, goal, radii, free = _solve(mesh, omega, masses, fixed_nodes, tol, max_iterations)
    if _collapsed(result, radii, free):
        limit = largest_spin_rate(mesh, omega, node_masses=node_masses, fixed=fixed_nodes)
        span = float(np.linalg.norm(result.positions[free], axis=1).max())
        raise EquilibriumError(
            f"no taut equilibrium exists at omega = {omega!r} [rad/s]: the solve collapsed "
            f"the web (farthest free node {span:.3g} m from the hub, "
            f"{int(result.slack.sum())} of {mesh.n_threads} threads slack); the largest "
            f"spin rate its threads can carry is about {limit:.4g} rad/s",
            partial=result,
        )
    if result.residual > goal:
        limit = _stretch_limit(mesh, masses)
        beyond = (
            f"; omega is above {limit:.4g} rad/s, where threads stretched alike can no longer "
            "hold the spin (webmbs.web.largest_spin_rate gives the rate they carry)"
            if omega > limit
            else ""
        )
        raise EquilibriumError(
            f"the web's spin equilibrium did not converge at omega = {omega!r} [rad/s]: force "
            f"residual {result.residual:.3g} N after {result.iterations} iterations (wanted "
            f"<= {goal:.3g} N); slack threads {int(result.slack.sum())} of "
            f"{mesh.n_threads}{beyond}",
            partial=result,
        )
    return result


def _solve(
    mesh: WebMesh,
    omega: float,
    masses: np.ndarray,
    fixed_nodes: tuple[int, ...],
    tol: float,
    max_iterations: int,
) -> tuple[WebEquilibrium, float, np.ndarray, np.ndarray]:
    """The energy descent and Newton polish (module docstring): the result, the residual
    wanted [N], the nodes' rest radii [m] and the free nodes."""
    net = _Net(mesh, masses, omega)
    P = _dof_map(net.rest, fixed_nodes)
    free = np.setdiff1d(np.arange(mesh.n_nodes), fixed_nodes)
    radii = np.linalg.norm(net.rest, axis=1)
    scale = float((net.load * radii)[free].max())
    if scale == 0.0:
        raise InputError("the free nodes must have mass off the axis (no centrifugal load)")
    spin = float((net.load[free] * radii[free] ** 2).sum())
    stiff = float((net.EA * net.L0).sum())
    q = P.T @ (min(spin / max(stiff - spin, 1e-300), 0.1) * net.rest).ravel()

    # descend near the equilibrium, short of the energy's round-off; Newton then polishes
    q, iterations = _minimise(net, P, q, max(tol, 1e-6) * scale, max_iterations)
    q, residual, newton = _newton(net, P, free, q, tol * scale, max_iterations)
    u = (P @ q).reshape(-1, 2)
    T, strain, _, _ = net.tension(u)
    result = WebEquilibrium(
        omega=omega,
        positions=np.column_stack([net.rest + u, np.zeros(mesh.n_nodes)]),
        tensions=T,
        strain=strain,
        slack=strain <= 0.0,
        residual=residual,
        masses=masses,
        fixed=fixed_nodes,
        iterations=iterations + newton,
    )
    return result, tol * scale, radii, free


def _collapsed(result: WebEquilibrium, radii: np.ndarray, free: np.ndarray) -> bool:
    """True for a degenerate equilibrium: every thread slack, or the free nodes pulled to
    within 1e-6 of their rest span from the hub (the trivial, unstable state with all
    nodes on the axis, which the descent finds when no taut state holds the spin)."""
    span = float(np.linalg.norm(result.positions[free, :2], axis=1).max())
    return bool(result.slack.all()) or span < 1e-6 * float(radii[free].max())


def _holds(mesh: WebMesh, omega: float, masses: np.ndarray, fixed: tuple[int, ...]) -> bool:
    """True if ``mesh`` with node ``masses`` [kg] has a converged, taut equilibrium at
    ``omega`` [rad/s] whose threads stay below their strength (where known)."""
    result, goal, radii, free = _solve(mesh, omega, masses, fixed, 1e-10, 100)
    if result.residual > goal or _collapsed(result, radii, free):
        return False
    strength = mesh.thread_strength * mesh.thread_area
    known = np.isfinite(strength)
    return bool(np.all(result.tensions[known] <= strength[known]))


def _stretch_limit(mesh: WebMesh, masses: np.ndarray) -> float:
    """sqrt(sum E A L0 / sum m r^2) [rad/s]: the spin rate at which linear threads all
    stretched alike can no longer hold the centrifugal load (the uniform-stretch mode)."""
    radii = np.linalg.norm(mesh.positions[:, :2], axis=1)
    spin = float(masses @ radii**2)
    return math.sqrt(float((mesh.axial_stiffness * mesh.rest_lengths).sum()) / spin)


def largest_spin_rate(
    mesh: WebMesh,
    omega: float,
    *,
    node_masses: Any = None,
    fixed: Sequence[int | str] | None = None,
    iterations: int = 12,
) -> float:
    """The largest spin rate [rad/s] below ``omega`` at which ``mesh`` has a taut
    equilibrium with every thread below its strength (where known): bisection in log
    omega from the uniform-stretch estimate sqrt(sum E A L0 / sum m r^2) (the rate at
    which linear threads stretched alike can no longer hold the centrifugal load), to
    2^-``iterations`` of a decade. 0 if none holds down to 1e-6 of that estimate."""
    fixed_nodes, masses = _loads(mesh, node_masses, fixed)
    estimate = _stretch_limit(mesh, masses)
    high = min(float(omega), 2.0 * estimate)
    low = high
    while not _holds(mesh, low, masses, fixed_nodes):
        low /= 10.0
        if low < 1e-6 * estimate:
            return 0.0
    if low == high:
        return high
    for _ in range(iterations):
        mid = math.sqrt(low * high)
        low, high = (mid, high) if _holds(mesh, mid, masses, fixed_nodes) else (low, mid)
    return low


__all__ = ["EquilibriumError", "WebEquilibrium", "centrifugal_equilibrium", "largest_spin_rate"]
