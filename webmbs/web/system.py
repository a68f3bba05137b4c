"""A spinning web on an orbit: the model record that turns a :class:`WebMesh` into a network.

``WebSystem(orbit, mesh, spin_rate, ...)`` describes a cable net spinning about its normal
with its centre of mass on ``orbit``, daughter satellites on its corners and a hub at its
centre; :meth:`WebSystem.network` discretises it into the point masses and tension-only
segments the engine builds (:class:`~webmbs.model.network.PointMassNetwork`): one node per
mesh node, one segment per thread.

Choices made here:

- **Spin.** ``spin_rate`` is the web's rate about its normal relative to the LVLH frame, as
  ``Attitude.psi_rate`` is a tether's. The web starts as a rigid body spinning about its
  normal only: its inertial angular velocity is ``omega n`` with
  ``omega = spin_rate + n_orb (n . z)``, n_orb = |r x v| / r^2 the LVLH frame's rate about
  the orbit normal z at t = 0 (:attr:`WebSystem.inertial_spin_rate`). The frame's rate
  across the normal is not given to the web, so a tilted web's normal starts fixed in
  inertial space (the gyroscopic behaviour of a spinning net) rather than turning with the
  LVLH frame. For the default normal (the orbit normal) this is exactly a tether's
  ``psi_rate`` rule: the inertial spin is ``spin_rate + n_orb``.
- **Plane.** ``normal`` is the web's +z in LVLH components; the web's +x is the local
  vertical (LVLH x) projected on the web plane, or the along-track direction (LVLH y)
  projected when the normal is radial, and +y = normal x (+x). The default web lies in the
  orbit plane with its x axis radial at t = 0.
- **Pretension.** With ``pretension=True`` the nodes start at the web's centrifugal
  equilibrium (:func:`~webmbs.web.centrifugal_equilibrium`) at ``|omega|`` with the hub held
  at the spin centre, so every taut thread starts at its equilibrium stretch and the net
  does not snap; gravity gradient (n_orb^2 against omega^2) is left out of that balance.
  With ``pretension=False`` the nodes start at the mesh's rest shape (every thread at its
  rest length, no tension).
- **Start.** Node velocities are the rigid spin ``omega n x (r - r_cm)`` plus the orbit's
  velocity, positions are shifted so that the mass-weighted mean is the orbit's state:
  the centre of mass is exactly on the orbit at t = 0 and moves with it. For a web whose
  masses are not balanced about the hub the equilibrium (about the hub) and the spin (about
  the centre of mass) differ, and the net starts with a transient; a plain square grid
  (no diagonals, radials or corner tethers: no shear stiffness) with unequal corners has
  no equilibrium the solver finds (:class:`~webmbs.web.EquilibriumError`, measured for
  corners unequal by 1 %), so such a web needs ``pretension=False`` or bracing.
- **Hub.** A point mass ``hub_mass`` on the hub node; or a :class:`~webmbs.RigidBody`
  ``hub``: with ``hub_radius = 0`` its mass is put on the hub node (its inertia not
  modelled), with ``hub_radius > 0`` it is a rigid body with the hub threads anchored on its
  rim (:mod:`webmbs.web.hub`), and ``motor`` (a :class:`~webmbs.model.mmet.MotorDrive`)
  drives it about the web's normal against its counter-inertia, spinning a turning,
  pretensioned web up through its rim threads. From exact rest (``spin_rate=0,
  pretension=False``) the rim only pulls the slack net inward and the hub runs away from
  it; ``boom_length`` gives the hub rigid booms that hold the corner ties near the corners,
  and through them the motor spins the net up from rest. Its body axes are the web's axes.
- **Threads.** Segment stiffness ``E A / L0`` and damping
  :func:`~webmbs.model.network.segment_damping` with the thread's end masses; the engine's
  springs carry tension only. A web has no tether chains, so the results hold no attitude
  angles (psi, alpha); the net's state is in the node, segment and momentum series.
"""

from __future__ import annotations

import math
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
from webmbs.solver import AXIAL_STEP_FACTOR, SolverSettings
from webmbs.web.equilibrium import MAX_OMEGA, WebEquilibrium, centrifugal_equilibrium
from webmbs.web.hub import check_hub_radius, equivalent_mesh, hub_network, network_path
from webmbs.web.mesh import WebMesh


def web_plane_basis(normal: Any) -> np.ndarray:
    """Columns: the web's x, y and z (the unit ``normal``) axes in LVLH components [-].

    x is the LVLH x axis projected on the web plane, or LVLH y projected when ``normal`` is
    within 1e-6 rad of radial; y = z cross x.
    """
    z = v.vector3("normal", normal)
    if not np.linalg.norm(z) > 0.0:
        raise InputError(f"'normal' must be a non-zero 3-vector [-] (got {z.tolist()})")
    z = z / np.linalg.norm(z)
    for axis in np.eye(3)[:2]:
        x = axis - (axis @ z) * z
        if np.linalg.norm(x) > 1e-6:
            break
    x = x / np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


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
        for name, kind, phrase in [("orbit", Orbit, "an Orbit"), ("mesh", WebMesh, "a WebMesh")]:
            if not isinstance(getattr(self, name), kind):
                raise InputError(
                    f"'{name}' must be {phrase} (got {type(getattr(self, name)).__name__})"
                )
        mesh = self.mesh
        if mesh.hub is None:
            raise InputError(
                "'mesh' must have a hub node (the spin centre, at its origin) (got hub=None)"
            )
        object.__setattr__(self, "spin_rate", v.real("spin_rate", self.spin_rate, "rad/s"))
        if abs(self.spin_rate) > MAX_OMEGA:
            raise InputError(
                f"'spin_rate' must be within +-{MAX_OMEGA:g} [rad/s] (got {self.spin_rate!r})"
            )
        n_corners = len(mesh.corners)
        given = v.numeric_array("corner_masses", self.corner_masses, "a real number", "kg")
        if given.ndim == 0:
            each = v.non_negative("corner_masses", self.corner_masses, "kg")
            if each > 0.0 and n_corners == 0:
                raise InputError(
                    f"'corner_masses' must be 0 [kg]: the mesh has no corners (got {each!r})"
                )
            corners: float | tuple[float, ...] = each
        else:
            arr = v.real_array("corner_masses", self.corner_masses, "kg")
            if arr.shape != (n_corners,):
                raise InputError(
                    f"'corner_masses' must be one number or {n_corners} values [kg], one per "
                    f"corner of the mesh (got shape {arr.shape})"
                )
            if (arr < 0).any():
                raise InputError(f"'corner_masses' must be >= 0 [kg] (got {float(arr.min())!r})")
            corners = tuple(float(x) for x in arr)
        object.__setattr__(self, "corner_masses", corners)
        object.__setattr__(self, "hub_mass", v.non_negative("hub_mass", self.hub_mass, "kg"))
        if self.hub is not None:
            if not isinstance(self.hub, RigidBody):
                raise InputError(
                    f"'hub' must be a RigidBody or None (got {type(self.hub).__name__})"
                )
            if self.hub_mass != 0.0:
                raise InputError(
                    "give either 'hub' (a RigidBody, its mass on the hub node) or 'hub_mass' "
                    f"[kg], not both (got hub_mass={self.hub_mass!r} with hub {self.hub.name!r})"
                )
        object.__setattr__(self, "hub_radius", v.non_negative("hub_radius", self.hub_radius, "m"))
        if self.hub_radius > 0.0 and self.hub is None:
            raise InputError(
                "'hub_radius' > 0 needs a rigid 'hub' (a RigidBody) to anchor the threads "
                f"on (got hub=None, hub_radius={self.hub_radius!r} m)"
            )
        object.__setattr__(
            self, "boom_length", v.non_negative("boom_length", self.boom_length, "m")
        )
        if self.boom_length > 0.0 and self.hub_radius == 0.0:
            raise InputError(
                "'boom_length' > 0 needs a rigid 'hub' with 'hub_radius' > 0 [m] to carry the "
                f"booms (got hub_radius={self.hub_radius!r}, boom_length={self.boom_length!r})"
            )
        if self.hub_radius > 0.0:
            check_hub_radius(mesh, self.hub_radius, self.boom_length)
        if self.motor is not None:
            if not isinstance(self.motor, MotorDrive):
                raise InputError(
                    f"'motor' must be a MotorDrive or None (got {type(self.motor).__name__})"
                )
            if self.hub_radius == 0.0:
                raise InputError(
                    "'motor' drives a rigid hub: give 'hub' (a RigidBody) and 'hub_radius' > 0 "
                    f"[m] (got hub_radius={self.hub_radius!r})"
                )
        normal = web_plane_basis(self.normal)[:, 2]
        object.__setattr__(self, "normal", tuple(float(x) for x in normal))
        object.__setattr__(
            self, "damping_ratio", v.non_negative("damping_ratio", self.damping_ratio)
        )
        if not isinstance(self.pretension, bool):
            raise InputError(f"'pretension' must be True or False (got {self.pretension!r})")
        if self.pretension and self.spin_rate == 0.0:
            raise InputError(
                "a web at rest (spin_rate=0) has no centrifugal pretension to start from: give "
                "pretension=False to start at the mesh's rest shape (got pretension=True)"
            )
        masses = self.node_masses()
        if not np.all(masses > 0.0):
            k = int(np.argmin(masses))
            raise InputError(
                f"'mesh' node {k} ({mesh.node_names[k]!r}) has no mass (threads of zero density "
                "and no corner or hub mass on it): every node needs mass > 0 [kg]"
            )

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
        """Integrator settings that suit a spinning web, ``samples_per_spin`` samples per spin.

        - **Co-rotation** (``co_rotating``; default: on for generalised-alpha in the
          orbital frame, for a web without a rigid hub spinning at its own rate): Exudyn
          integrates in coordinates turning with the web at its inertial spin rate about
          its normal (:class:`webmbs.orbits.frames.CoRotatingFrame`; results stay in the orbital
          frame), where the taut web is at rest, so modified Newton keeps one Jacobian for
          the run. Measured (issue 7), one spin of the 401-node web at 400 steps per spin:
          1.18 -> 0.34 s, and over a quarter spin the end positions err by 6e-7 m against
          3.6e-4 m in the orbital frame (RK4 reference at a quarter of its stability
          step); 10 x 10 web with four robots, half a spin at 800 steps per spin: 0.67 ->
          0.45 s, 1.2e-4 against 1.7e-3 m from RK44 at the threads' step.

        - A taut web (``slack=False``) in the orbital or Hill frame: generalised-alpha
          (spectral radius 0.8) with ``steps_per_spin`` (default 400) steps per spin
          period. Measured on
          the 20 m, 8 x 8 Dyneema web of ``models/square_web_spin.py``: at 400 steps per
          spin its spin rate and peak tension match RK44 at the axial step (5.7e-5 s, 44
          times the cost) to 1e-5 over half a spin.
        - A web whose threads go slack (robots, asymmetry, a start from the rest shape),
          ``slack=True``: generalised-alpha with spectral radius 0 and the threads' active
          set (:mod:`webmbs.engine.slack`), ``steps_per_spin`` (default 800) steps per
          spin. Measured on the 6 x 6 reference web with four 0.5 kg robots over one spin
          against RK44 at 1.5 / omega_max (55 000 steps): the CoM offset 0.11988 /
          0.12009 / 0.12018 / 0.12022 m at 400 / 800 / 1600 / 3200 steps per spin against
          0.12027 m (first order, from the switching), peak tension within 1e-5. The
          spin rate carries the scheme's start-up error, O(h^2): 1.1e-4 at 400 steps
          per spin, 3e-5 at 800. On the 401-node web with four robots over one spin
          (7.3 s against 438 s) slack fraction, peak tension and CoM offset agree sample
          by sample until the robots break the symmetry at t = 10 s; after it RK44's
          axial modes ring (46 % of the threads momentarily slack, +1.4 % peak tension)
          where this solver damps them (8-9 %): for snap loads use ``explicit=True``.
          Spectral radius 0.5 and 0.8 made the 400-node web
          collapse (0.8 also the 6 x 6 one at 1600 steps per spin); 0 stayed stable from
          200 to 3200.
        - ``explicit=True``, and always in the inertial frame: RK44. With ``slack`` at
          ``step_factor`` times the axial step ``0.5 / omega_max`` (default
          h omega_max = 1.5; RK4 is stable to 2.83); without, the axial step
          (as :func:`webmbs.solver.default_solver`). Generalised-alpha would leak the inertial
          frame's 7e6 m coordinates' error into the motion.

        ``spin_rate`` [rad/s] sizes the steps and samples by that rate's period instead of
        the web's own: a web spun up from rest (``spin_rate=0``) has no period of its own,
        so give the rate it is spun up to.
        """
        v.one_of("frame", frame, ("orbital", "hill", "inertial"))
        if steps_per_spin is None:
            steps_per_spin = 800 if slack else 400
        steps = v.integer_at_least("steps_per_spin", steps_per_spin, 20)
        samples = v.integer_at_least("samples_per_spin", samples_per_spin, 4)
        factor = v.in_range("step_factor", step_factor, 0.0, 2.8 / AXIAL_STEP_FACTOR, low_open=True)
        for name, flag in (("slack", slack), ("explicit", explicit)):
            if not isinstance(flag, bool):
                raise InputError(f"'{name}' must be True or False (got {flag!r})")
        if spin_rate is None:
            if self.spin_rate == 0.0:
                raise InputError(
                    "a web that starts at rest (spin_rate=0) has no spin period to size the "
                    "steps by: give 'spin_rate', the rate [rad/s] it is spun up to"
                )
            period = self.spin_period
        else:
            period = 2.0 * np.pi / v.positive("spin_rate", abs(spin_rate), "rad/s")
        interval = period / samples
        if frame == "inertial" or explicit:
            omega_max = self.network().highest_axial_frequency()
            # the axial step 0.5 / omega_max of default_solver, times step_factor if slack
            scale = (factor if slack else 1.0) * AXIAL_STEP_FACTOR
            step = scale / omega_max if omega_max > 0 else interval
            step = interval / max(1, math.ceil(interval / min(step, interval) - 1e-9))
            return SolverSettings(method="RK44", step=step, output_interval=interval)
        step = period / steps
        eligible = frame == "orbital" and self.hub is None and spin_rate is None
        if co_rotating is None:
            co_rotating = eligible
        elif not isinstance(co_rotating, bool):
            raise InputError(f"'co_rotating' must be True, False or None (got {co_rotating!r})")
        elif co_rotating and not eligible:
            raise InputError(
                "'co_rotating' needs frame 'orbital', no rigid hub and the web's own spin "
                f"rate (got frame={frame!r}, hub={getattr(self.hub, 'name', None)!r}, "
                f"spin_rate={spin_rate!r})"
            )
        return SolverSettings(
            method="GeneralizedAlpha",
            step=step,
            output_interval=max(step, interval),
            spectral_radius=0.0 if slack else 0.8,
            thread_law="active_set",
            # in the orbital frame the web turns under its stiff threads: a Jacobian one
            # step old makes modified Newton diverge (issue 7;
            # SolverSettings.jacobian_every_step); co-rotating, it stands still
            jacobian_every_step=not co_rotating,
            co_rotation_rate=self.inertial_spin_rate if co_rotating else None,
            co_rotation_axis=tuple(float(c) for c in web_plane_basis(self.normal)[:, 2]),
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
