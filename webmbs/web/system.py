"""A spinning web on an orbit: the model record that turns a :class:`WebMesh` into a network.

``WebSystem(orbit, mesh, spin_rate, ...)`` describes a cable net spinning about its normal
with its centre of mass on ``orbit``, daughter satellites on its corners and a hub at its
centre; :meth:`WebSystem.network` discretises it into the point masses and tension-only
segments the engine builds (:class:`~webmbs.model.network.PointMassNetwork`): one node per
mesh node, one segment per thread (stiffness ``E A / L0``, damping
:func:`~webmbs.model.network.segment_damping`).

- **Spin.** ``spin_rate`` is relative to the LVLH frame, as a tether's ``psi_rate``; the
  web starts as a rigid body turning at ``omega = spin_rate + n_orb (n . z)`` about its
  normal ``n`` only (:attr:`WebSystem.inertial_spin_rate`), so a tilted web's normal starts
  fixed in inertial space.
- **Start.** At the centrifugal equilibrium (``pretension=True``, hub held at the spin
  centre, gravity gradient left out) or at the rest shape, with the centre of mass exactly
  on the orbit and the velocities of the rigid spin.
- **Hub.** A point mass ``hub_mass``, or a :class:`~webmbs.RigidBody` ``hub``: on the hub
  node (``hub_radius = 0``) or a rigid body with the hub threads on its rim and optional
  booms and motor (:mod:`webmbs.web.hub`).

Why each choice, and what was measured: the design note "Webs" (``docs/design/webs.md``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import MotorDrive
from webmbs.model.network import PointMassNetwork, segment_damping
from webmbs.orbits.frames import lvlh_basis
from webmbs.orbits.orbit import Orbit
from webmbs.solver import SolverSettings
from webmbs.web import inputs
from webmbs.web.equilibrium import WebEquilibrium, centrifugal_equilibrium
from webmbs.web.hub import equivalent_mesh, hub_network, network_path
from webmbs.web.mesh import WebMesh
from webmbs.web.plane import web_plane_basis
from webmbs.web.solvers import web_solver


@dataclass(frozen=True)
class WebSystem:
    """A web spinning about its normal, with its centre of mass on ``orbit``.

    Args:
        orbit: the osculating orbit of the centre of mass at t = 0.
        mesh: the net (:class:`~webmbs.web.WebMesh`); it needs a hub node (the spin centre).
        spin_rate: rate about the web's normal relative to the LVLH frame [rad/s], either
            sign (positive: counter-clockwise seen from +normal); the inertial spin adds the
            LVLH frame's rate along the normal (see the module notes).
        corner_masses: point masses on the mesh's corner nodes (daughter satellites) [kg],
            >= 0: one number for every corner, or one per corner in ``mesh.corners`` order.
        hub_mass: a point mass on the hub node [kg], >= 0 (only without ``hub``).
        hub: a rigid hub (the central facility), see ``hub_radius``. None: ``hub_mass`` only.
        hub_radius: radius of the rigid hub's rim, where the hub threads are anchored [m],
            >= 0; 0: the hub's mass sits on the hub node and its inertia is not modelled.
        motor: the hub's motor (needs a rigid hub with ``hub_radius > 0``), or None.
        boom_length: length of the rigid hub's booms, from its centre to the tips where the
            corner ties are anchored [m]; 0: no booms (the ties start on the rim). Needs a
            rigid hub and hub-to-corner threads; ``hub_radius < boom_length <`` every tie.
        normal: the web's normal (its +z) in LVLH components [-]; default the orbit normal.
        damping_ratio: axial damping ratio of every thread, >= 0 [-].
        pretension: start at the centrifugal equilibrium (True) or the rest shape (False).
    """

    orbit: Orbit
    mesh: WebMesh
    spin_rate: float
    corner_masses: float | tuple[float, ...] = 0.0
    hub_mass: float = 0.0
    hub: RigidBody | None = None
    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)
    damping_ratio: float = 0.0
    pretension: bool = True
    hub_radius: float = 0.0
    motor: MotorDrive | None = None
    boom_length: float = 0.0

    def __post_init__(self) -> None:
        inputs.check_orbit_and_mesh(self.orbit, self.mesh)
        self._keep("spin_rate", inputs.spin_rate(self.spin_rate))
        self._keep(
            "corner_masses", inputs.corner_masses(self.corner_masses, len(self.mesh.corners))
        )
        self._keep("hub_mass", inputs.hub_mass(self.hub_mass, self.hub))
        radius, boom = inputs.hub_geometry(self.mesh, self.hub, self.hub_radius, self.boom_length)
        self._keep("hub_radius", radius)
        self._keep("boom_length", boom)
        inputs.check_motor(self.motor, self.hub_radius)
        self._keep("normal", tuple(float(x) for x in web_plane_basis(self.normal)[:, 2]))
        self._keep("damping_ratio", v.non_negative("damping_ratio", self.damping_ratio))
        inputs.check_start(self.pretension, self.spin_rate)
        inputs.check_node_masses(self.mesh, self.node_masses())

    def _keep(self, name: str, value: Any) -> None:
        """Store a checked value on the frozen record."""
        object.__setattr__(self, name, value)

    # -- derived quantities ------------------------------------------------------------------

    def added_masses(self) -> np.ndarray:
        """Corner and hub masses on every node [kg], shape (n,) (the threads' excluded)."""
        mesh = self.mesh
        added = np.zeros(mesh.n_nodes)
        added[list(mesh.corners)] += np.broadcast_to(self.corner_masses, (len(mesh.corners),))
        added[mesh.hub] += self.hub_mass if self.hub is None else self.hub.mass
        return added

    def node_masses(self) -> np.ndarray:
        """Node masses: the threads lumped half-and-half, plus corner and hub masses [kg]."""
        return self.mesh.lumped_masses() + self.added_masses()

    @property
    def rigid_hub(self) -> bool:
        """True if the hub is a rigid body with its threads on its rim."""
        return self.hub_radius > 0.0

    def robot_nodes(self, path: tuple[int, ...]) -> tuple[int, ...]:
        """A robot path in mesh node indices as the network's (which, with a rigid hub,
        has no hub node); :func:`~webmbs.model.robots.with_robots` calls it."""
        return network_path(self.mesh, path) if self.rigid_hub else tuple(path)

    @property
    def total_mass(self) -> float:
        """Threads, corner masses and hub [kg]."""
        return float(self.node_masses().sum())

    @property
    def orbital_rate(self) -> float:
        """The LVLH frame's rate about the orbit normal at t = 0, |r x v| / r^2 [rad/s]."""
        r, vel = self.orbit.state()
        return float(np.linalg.norm(np.cross(r, vel)) / np.dot(r, r))

    @property
    def inertial_spin_rate(self) -> float:
        """The web's inertial spin about its normal, spin_rate + n_orb (n . z) [rad/s]."""
        return self.spin_rate + self.orbital_rate * self.normal[2]

    def spin_inertia(self) -> float:
        """Moment of inertia about the normal through the centre of mass at the rest shape
        [kg m^2]: the node masses (threads, corners, the hub's mass on the hub node) and a
        rigid hub's own Izz. A web spun up from rest turns at impulse / this once it moves
        as one body."""
        masses = self.node_masses()
        local = np.array(self.mesh.positions)
        local = local - masses @ local / masses.sum()
        own = self.hub.inertia[2] if self.rigid_hub else 0.0
        return float(masses @ (local[:, :2] ** 2).sum(axis=1)) + own

    def motor_momentum(self, results: Any) -> tuple[np.ndarray, float]:
        """From a run with a hub motor: the angular momentum about the web's normal of hub,
        net and robots plus the motor's stator, I_s w_s, at every sample [kg m^2/s]
        (constant: the motor's torque is internal), and the impulse the motor has given,
        I_s |w_s| at the end [N m s]."""
        if self.motor is None:
            raise InputError("'motor_momentum' needs a web with a hub 'motor' (got motor=None)")
        stator = self.motor.counter_inertia * results["stator_rate"].values[:, 0]
        normal = self.plane_basis()[:, 2]
        return results["spin_angular_momentum"].values @ normal + stator, float(abs(stator[-1]))

    def plane_offsets(self, results: Any) -> np.ndarray:
        """Every network node's position relative to the centre of mass in the web's x and
        y axes at t = 0 (:meth:`plane_basis`) [m], shape (time, node, 2)."""
        rel = results["position"].values - results["com_position"].values[:, None, :]
        return rel @ self.plane_basis()[:, :2]

    def spin_angles(self, results: Any, nodes: Any = None) -> np.ndarray:
        """Unwrapped angle of network ``nodes`` (default: the corners) about the centre of
        mass in the web's plane [rad], shape (time, node): their slope is the rate they
        turn at."""
        if nodes is None:
            nodes = self.robot_nodes(tuple(self.mesh.corners))
        plane = self.plane_offsets(results)[:, list(nodes)]
        return np.unwrap(np.arctan2(plane[..., 1], plane[..., 0]), axis=0)

    def plane_basis(self) -> np.ndarray:
        """Columns: the web's x, y, z axes in inertial components at t = 0 [-]."""
        r, vel = self.orbit.state()
        return lvlh_basis(np.asarray(r), np.asarray(vel)) @ web_plane_basis(self.normal)

    def equilibrium(self) -> WebEquilibrium:
        """The centrifugal equilibrium at the inertial spin rate, hub held (web axes)."""
        omega = abs(self.inertial_spin_rate)
        if omega == 0.0:
            raise InputError(
                "'spin_rate' must give a non-zero inertial spin for an equilibrium (got "
                f"spin_rate={self.spin_rate!r} rad/s, cancelling the orbital rate along the "
                "normal)"
            )
        mesh = (
            equivalent_mesh(self.mesh, self.hub_radius, self.boom_length)
            if self.rigid_hub
            else self.mesh
        )
        return centrifugal_equilibrium(mesh, omega, node_masses=self.added_masses())

    def start_positions(self) -> np.ndarray:
        """Node positions at t = 0 in the web's axes [m], (n, 3): the equilibrium, or the
        rest shape (without pretension, or without spin: nothing pulls the net taut)."""
        if self.pretension and self.inertial_spin_rate != 0.0:
            return np.array(self.equilibrium().positions)
        return np.array(self.mesh.positions)

    @property
    def spin_period(self) -> float:
        """Period of the inertial spin, 2 pi / |omega| [s]."""
        return 2.0 * np.pi / abs(self.inertial_spin_rate)

    def solver(
        self,
        frame: str = "orbital",
        steps_per_spin: int | None = None,
        *,
        slack: bool = False,
        explicit: bool = False,
        step_factor: float = 3.0,
        samples_per_spin: int = 100,
        spin_rate: float | None = None,
        co_rotating: bool | None = None,
    ) -> SolverSettings:
        """Integrator settings that suit this spinning web (:func:`webmbs.web.solvers.web_solver`).

        In the orbital or Hill frame, generalised-alpha with the threads' active set; in the
        inertial frame or with ``explicit``, RK44 (an implicit scheme would leak the error of
        7e6 m coordinates into the motion). Measurements: the design note "Webs".

        Args:
            frame: ``"orbital"``, ``"hill"`` or ``"inertial"``.
            steps_per_spin: generalised-alpha steps per spin period, >= 20; default 400
                (taut) or 800 (``slack``).
            slack: threads may go slack (robots, asymmetry, a start from rest): spectral
                radius 0 instead of 0.8, or with RK44 ``step_factor`` times the axial step.
            explicit: RK44 in any frame (for snap loads: it does not damp axial modes).
            step_factor: RK44's step over the axial step ``0.5 / omega_max`` with ``slack``,
                in (0, 5.6] (default 3: h omega_max = 1.5; RK4 is stable to 2.83).
            samples_per_spin: stored samples per spin period, >= 4.
            spin_rate: size steps and samples by this rate's period [rad/s] instead of the
                web's own (needed for a web spun up from rest).
            co_rotating: integrate in coordinates turning with the web (None: whenever it
                can, in the orbital frame with no rigid hub and the web's own rate).

        Raises:
            InputError: a bad argument, named.
        """
        return web_solver(
            self,
            frame,
            steps_per_spin,
            slack=slack,
            explicit=explicit,
            step_factor=step_factor,
            samples_per_spin=samples_per_spin,
            spin_rate=spin_rate,
            co_rotating=co_rotating,
        )

    # -- discretisation ----------------------------------------------------------------------

    def network(self) -> PointMassNetwork:
        """The point-mass network with the centre of mass on the orbit's initial state.

        Raises:
            EquilibriumError: with ``pretension``, the equilibrium did not converge.
        """
        mesh = self.mesh
        masses = self.node_masses()
        local = self.start_positions()
        local = local - masses @ local / masses.sum()
        r_c, v_c = (np.asarray(x, dtype=float) for x in self.orbit.state())
        axes = self.plane_basis()
        offsets = local @ axes.T  # inertial components
        spin = self.inertial_spin_rate * axes[:, 2]
        positions = r_c + offsets
        velocities = v_c + np.cross(spin, offsets)
        lowest = float(np.min(np.linalg.norm(positions, axis=1)))
        if lowest <= self.orbit.body.radius:
            raise InputError(
                f"the web reaches below the surface of {self.orbit.body.name} at t = 0: its "
                f"lowest node is at radius {lowest!r} m, the surface at "
                f"{self.orbit.body.radius!r} m"
            )
        if self.rigid_hub:
            return hub_network(self, masses, positions, velocities, axes)
        rest = mesh.rest_lengths
        k = mesh.axial_stiffness / rest
        i, j = mesh.threads[:, 0], mesh.threads[:, 1]
        return PointMassNetwork(
            masses=masses,
            positions=positions,
            velocities=velocities,
            segments=mesh.threads,
            rest_lengths=rest,
            stiffness=k,
            damping=segment_damping(k, masses[i], masses[j], self.damping_ratio),
            areas=mesh.thread_area,
            strengths=mesh.thread_strength,
            mu=self.orbit.mu,
            chains={},
            node_names=mesh.node_names,
        )

    def extra_outputs(self, network: PointMassNetwork, time: np.ndarray, entries: dict) -> dict:
        """The spin angular momentum about the centre of mass of everything: nodes, robots
        and a rigid hub (its spin I w included), sum m (r - r_cm) x (v - v_cm) (the total
        minus M r_cm x v_cm, without differencing two 1e10 numbers)."""
        r_cm, v_cm = entries["com_position"][0], entries["com_velocity"][0]

        def about_cm(m: np.ndarray, r: np.ndarray, vel: np.ndarray) -> np.ndarray:
            rel, rel_v = r - r_cm[:, None], vel - v_cm[:, None]
            return np.einsum("n,tnk->tk", m, np.cross(rel, rel_v))

        h = about_cm(network.masses, entries["position"][0], entries["velocity"][0])
        for robot in network.robots:
            h = h + about_cm(
                np.array([robot.mass]),
                entries[f"robot_position_{robot.name}"][0][:, None],
                entries[f"robot_velocity_{robot.name}"][0][:, None],
            )
        if network.bodies:
            masses = np.array([b.mass for b in network.bodies])
            h = h + about_cm(masses, entries["body_position"][0], entries["body_velocity"][0])
            h = h + entries["body_spin_momentum"][0].sum(axis=1)
        return {
            "spin_angular_momentum": (
                h,
                "kg m^2/s",
                "angular momentum about the centre of mass (nodes, robots, hub), inertial axes",
                ("time", "xyz"),
            ),
        }


__all__ = ["WebSystem", "web_plane_basis"]
