"""The contact record: network nodes as spheres against triangle meshes, penalty law.

The law, as Exudyn's ``GeneralContact`` applies it between a sphere of radius r and a
triangle, with penetration g = r - (distance from the sphere's centre to the triangle) > 0
and normal approach rate dg/dt: a normal force ``F_n = k g + d dg/dt`` while g > 0 (the
linear law: its damping may pull for an instant before the node leaves), and a Coulomb
friction force ``|F_t| <= mu F_n`` opposing the sliding
velocity (regularised, proportional to it below ``friction_zone``). Exudyn takes a
stiffness for each side and puts them in series (k1 k2 / (k1 + k2)) and the dampings in
parallel (d1 + d2); webmbs gives each side ``2 k`` and ``d / 2``, so that ``stiffness`` and
``damping`` here are the pair's own (measured: ``docs/design/contact.md``). A node of mass m
against a much heavier body then bounces as the damped oscillator
``m g'' + d g' + k g = 0``: contact time ``pi / sqrt(k/m - (d/2m)^2)``, restitution
``exp(-zeta pi / sqrt(1 - zeta^2))`` with ``zeta = d / (2 sqrt(k m))``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.contact.mesh import TriangleMesh
from webmbs.errors import InputError
from webmbs.model.network import PointMassNetwork
from webmbs.solver import SolverSettings

#: h * omega_c above which RK44 is unstable for the contact oscillator (2.83 undamped)
CONTACT_STABILITY = 2.5
#: h * omega_c of the default step (a run warns above twice it): pi / 0.2 = 16 steps per
#: contact, for which RK44's undamped contact time and restitution are within 1e-3; with
#: damping the force jumps by d v at entry and exit, and the restitution errs by up to
#: 4 zeta h omega_c (measured: 0.5-1.8 % at zeta = 0.1, docs/design/contact.md)
CONTACT_STEP_FACTOR = 0.2


def _shapes(value: Any) -> tuple[tuple[str, TriangleMesh], ...]:
    if isinstance(value, Mapping):
        value = tuple(value.items())
    try:
        pairs = tuple((name, mesh) for name, mesh in value)
    except (TypeError, ValueError) as exc:
        raise InputError(
            f"'shapes' must map body names to TriangleMesh (got {v.short_value(value)})"
        ) from exc
    for name, mesh in pairs:
        if not isinstance(name, str) or not isinstance(mesh, TriangleMesh):
            raise InputError(
                f"'shapes' must map body names to TriangleMesh (got {name!r}: "
                f"{type(mesh).__name__})"
            )
    return pairs


@dataclass(frozen=True)
class Contact:
    """Penalty contact of network nodes, as spheres, with rigid bodies' triangle meshes.

    Goes to ``Simulation(model, contact=...)``; needs the orbital or Hill frame and RK44
    (Exudyn's contact Jacobian is numerical: an implicit step cost 15 times an explicit
    one, ``docs/design/contact.md``).

    Args:
        shapes: the triangle mesh of every rigid body that nodes touch, by body name, in
            its body axes [m] (about the centre of mass, along the principal axes).
        radius: the contact radius of every node's sphere [m] (a thread node: about half
            the mesh cell, so that the net does not slip through a face's edge).
        stiffness: the normal stiffness of one sphere against a face [N/m].
        damping: the normal damping of one sphere against a face [N s/m].
        friction: the Coulomb friction coefficient [-].
        fixed: meshes fixed in the simulation frame's coordinates [m] (a test rig's floor,
            or a station far heavier than the net).
        nodes: the nodes that touch (indices); None: every node.
        friction_zone: friction is proportional to the sliding speed below it [m/s] (the
            regularisation of Coulomb's law that an explicit step needs).
    """

    shapes: tuple[tuple[str, TriangleMesh], ...] = ()
    radius: float = 0.05
    stiffness: float = 1000.0
    damping: float = 0.0
    friction: float = 0.0
    fixed: tuple[TriangleMesh, ...] = ()
    nodes: tuple[int, ...] | None = None
    friction_zone: float = 1e-3

    def __post_init__(self) -> None:
        object.__setattr__(self, "shapes", _shapes(self.shapes))
        names = [name for name, _ in self.shapes]
        if len(set(names)) != len(names):
            raise InputError(f"'shapes' names a body twice (got {names})")
        fixed = v.records("fixed", self.fixed, "TriangleMesh")
        if not all(isinstance(m, TriangleMesh) for m in fixed):
            raise InputError(f"'fixed' must be TriangleMesh records (got {v.short_value(fixed)})")
        object.__setattr__(self, "fixed", fixed)
        if not self.shapes and not fixed:
            raise InputError("a Contact needs at least one mesh in 'shapes' or 'fixed' (got none)")
        object.__setattr__(self, "radius", v.positive("radius", self.radius, "m"))
        object.__setattr__(self, "stiffness", v.positive("stiffness", self.stiffness, "N/m"))
        object.__setattr__(self, "damping", v.non_negative("damping", self.damping, "N s/m"))
        object.__setattr__(self, "friction", v.non_negative("friction", self.friction))
        zone = v.positive("friction_zone", self.friction_zone, "m/s")
        object.__setattr__(self, "friction_zone", zone)
        if self.nodes is not None:
            object.__setattr__(self, "nodes", v.node_indices("nodes", self.nodes, 1))

    @property
    def dissipative(self) -> bool:
        """True if contact takes energy out (damping or friction)."""
        return self.damping > 0.0 or self.friction > 0.0

    def shape_of(self, body: str) -> TriangleMesh | None:
        """The mesh of ``body``, or None if it has none."""
        return dict(self.shapes).get(body)

    def contact_nodes(self, network: PointMassNetwork) -> np.ndarray:
        """The indices of the touching nodes of ``network``, checked against it.

        Raises:
            InputError: a node index out of range, or a shape naming no body.
        """
        bodies = [b.name for b in network.bodies]
        for name, _ in self.shapes:
            if name not in bodies:
                raise InputError(
                    f"'shapes' names body {name!r}, which the model does not have (got one "
                    f"of {bodies})"
                )
        if self.nodes is None:
            return np.arange(network.n_nodes)
        nodes = np.array(self.nodes, dtype=np.int64)
        if nodes.max() >= network.n_nodes:
            raise InputError(
                f"'nodes' must index the model's {network.n_nodes} nodes (got {int(nodes.max())})"
            )
        return nodes

    def frequency(self, network: PointMassNetwork) -> float:
        """The highest contact frequency sqrt(k / m) [rad/s]: the lightest touching node
        against the lightest body with a mesh (reduced mass), or a fixed mesh."""
        m = float(np.min(network.masses[self.contact_nodes(network)]))
        masses = [b.mass for b in network.bodies if self.shape_of(b.name) is not None]
        if masses:
            lightest = min(masses)
            m = m * lightest / (m + lightest)
        return math.sqrt(self.stiffness / m)


def bounce(stiffness: float, damping: float, mass: float) -> tuple[float, float]:
    """The closed form of one bounce of ``mass`` [kg] against a rigid face under the law
    (``stiffness`` [N/m], ``damping`` [N s/m]): (contact time [s], restitution [-]).

    Raises:
        InputError: the damping is critical or more (the node never leaves the face).
    """
    k = v.positive("stiffness", stiffness, "N/m")
    d = v.non_negative("damping", damping, "N s/m")
    m = v.positive("mass", mass, "kg")
    zeta = d / (2.0 * math.sqrt(k * m))
    if zeta >= 1.0:
        raise InputError(f"'damping' must be below critical, 2 sqrt(k m) (got zeta {zeta:.3g})")
    omega_d = math.sqrt(k / m - (d / (2.0 * m)) ** 2)
    return math.pi / omega_d, math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta * zeta))


def contact_solver(solver: SolverSettings, omega: float) -> SolverSettings:
    """``solver`` made fit for contact at frequency ``omega`` [rad/s]: RK44, its step at
    most ``CONTACT_STEP_FACTOR / omega``, the output interval a whole number of steps."""
    step = min(solver.step, CONTACT_STEP_FACTOR / omega)
    interval = max(1, round(solver.output_interval / step)) * step
    return replace(solver, method="RK44", step=step, output_interval=interval)


def check_contact_step(solver: SolverSettings, omega: float) -> list[str]:
    """Refuse a solver that cannot run contact at frequency ``omega`` [rad/s] and return
    the warning of a step too coarse to resolve one bounce.

    Raises:
        InputError: an implicit method, or a step past RK44's stability for the contact.
    """
    if solver.method != "RK44":
        raise InputError(
            f"contact needs solver.method 'RK44' (got {solver.method!r}): Exudyn's contact "
            "Jacobian is numerical, and an implicit step cost 15 explicit ones"
        )
    ratio = solver.step * omega
    if ratio > CONTACT_STABILITY:
        raise InputError(
            f"'solver.step' {solver.step!r} s is past RK44's stability for the contact "
            f"frequency {omega:.6g} rad/s (h omega = {ratio:.3g} > {CONTACT_STABILITY}); use "
            f"a step <= {CONTACT_STEP_FACTOR / omega:.3g} s"
        )
    if ratio > 2.0 * CONTACT_STEP_FACTOR:
        return [
            f"the step {solver.step:.3g} s takes {math.pi / ratio:.3g} steps per contact "
            f"(frequency {omega:.6g} rad/s): fewer than {math.pi / (2 * CONTACT_STEP_FACTOR):.3g}, "
            "so the bounces' timing and restitution are not resolved"
        ]
    return []
