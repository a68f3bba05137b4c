"""Net capture: a square net shot from a chaser by four corner bullets onto a tumbling target.

The scene is in the chaser's orbital (or Hill) frame: x radial, y along-track, z orbit
normal, the chaser's centre at the origin. The net (``divisions`` cells a side, threads of
a catalogue material) starts folded in a canister in front of the chaser's +y face: its
nodes squeezed into a square of side ``canister`` across the flight axis, every thread
slack. The four corners are the bullets, shot at ``launch_speed`` at ``launch_angle`` off
the flight axis (+y), out along the net's diagonals; the chaser recoils so that the total
momentum is that of the chaser before the shot. The target, a rigid body with a triangle
mesh, floats ``distance`` ahead on the same orbit, tumbling at ``tumble`` (frame axes).

The point-mass net leaves out: contact between threads and between nodes (threads pass
through each other, and through a face between two nodes: the node spheres must be about
half a cell, ``contact_radius``), the bullets' and canister's ejection dynamics, and
bending (a thread is a tension-only spring between two nodes).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from webmbs import validators as v
from webmbs.accuracy import TimeScales
from webmbs.catalogue.materials import Material, material
from webmbs.contact.mesh import TriangleMesh
from webmbs.contact.model import Contact, contact_solver
from webmbs.contact.scene import PlacedBody, Scene
from webmbs.errors import InputError
from webmbs.model.network import LengthDrive, PointMassNetwork, segment_damping
from webmbs.model.profiles import QuinticLength
from webmbs.orbits.orbit import Orbit
from webmbs.solver import AXIAL_STEP_FACTOR, SolverSettings

AXIS = np.array([0.0, 1.0, 0.0])  # the flight axis: along-track, from the chaser


def _box() -> TriangleMesh:
    return TriangleMesh.box((1.0, 1.0, 1.5), name="target")


def _chaser() -> TriangleMesh:
    return TriangleMesh.box((1.2, 1.2, 1.2), name="chaser")


@dataclass(frozen=True, eq=False)
class NetCapture:
    """A net shot by four corner bullets from a chaser at a tumbling target.

    Args:
        orbit: the chaser's (circular) orbit.
        side: the open net's side [m].
        divisions: cells along a side (``divisions + 1`` nodes a side), >= 2.
        net_material: thread material (a :class:`~webmbs.catalogue.materials.Material`
            or a catalogue name).
        thread_diameter: thread diameter [m].
        damping_ratio: axial damping ratio of every thread [-].
        bullet_mass: mass of each corner bullet [kg].
        launch_speed: the bullets' speed relative to the chaser [m/s].
        launch_angle: the bullets' angle off the flight axis, out along the diagonals [rad].
        canister: side of the square the folded net fills across the axis [m].
        target_mesh: the target's mesh in body axes, centred on its centre of mass along
            its principal axes [m] (:meth:`TriangleMesh.principal`).
        target_mass: [kg].
        distance: the target's centre ahead of the chaser's, along +y [m].
        tumble: the target's angular velocity relative to the frame, frame axes [rad/s].
        chaser_mesh: the chaser's mesh (a body the net can touch), or None for no chaser
            body (the net and bullets start free, the momentum theirs alone).
        chaser_mass: [kg].
        contact_radius: the node spheres' radius [m]; None: half a cell.
        contact_stiffness: node-face stiffness [N/m].
        contact_damping: node-face damping [N s/m].
        friction: Coulomb coefficient between net and bodies [-].
        drawstring_time: when a winch on the first corner bullet starts to reel in a
            drawstring threaded round the net's edge [s]; None: no drawstring.
        drawstring_duration: how long the winch takes to reel it in [s] (a quintic
            length, :class:`~webmbs.model.profiles.QuinticLength`).
        drawstring_fraction: the drawstring's final length over its start [-], in (0, 1).
        drawstring_diameter: its diameter [m]; None: half the threads'.
    """

    orbit: Orbit
    side: float = 5.0
    divisions: int = 12
    net_material: Material | str = "dyneema"
    thread_diameter: float = 1.0e-3
    damping_ratio: float = 0.05
    bullet_mass: float = 0.25
    launch_speed: float = 4.0
    launch_angle: float = np.radians(20.0)
    canister: float = 0.3
    target_mesh: TriangleMesh = field(default_factory=_box)
    target_mass: float = 200.0
    distance: float = 8.0
    tumble: tuple[float, float, float] = (0.0, 0.0, 0.1)
    chaser_mesh: TriangleMesh | None = field(default_factory=_chaser)
    chaser_mass: float = 500.0
    contact_radius: float | None = None
    contact_stiffness: float = 200.0
    contact_damping: float = 0.5
    friction: float = 0.3
    drawstring_time: float | None = None
    drawstring_duration: float = 1.0
    drawstring_fraction: float = 0.25
    drawstring_diameter: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.orbit, Orbit):
            raise InputError(f"'orbit' must be an Orbit (got {type(self.orbit).__name__})")
        for name, unit in (
            ("side", "m"),
            ("thread_diameter", "m"),
            ("bullet_mass", "kg"),
            ("launch_speed", "m/s"),
            ("canister", "m"),
            ("target_mass", "kg"),
            ("distance", "m"),
            ("chaser_mass", "kg"),
            ("contact_stiffness", "N/m"),
        ):
            object.__setattr__(self, name, v.positive(name, getattr(self, name), unit))
        object.__setattr__(self, "divisions", v.integer_at_least("divisions", self.divisions, 2))
        angle = v.in_range("launch_angle", self.launch_angle, 0.0, np.pi / 2, high_open=True)
        object.__setattr__(self, "launch_angle", angle)
        for name in ("damping_ratio", "contact_damping", "friction"):
            object.__setattr__(self, name, v.non_negative(name, getattr(self, name)))
        object.__setattr__(self, "tumble", tuple(v.vector3("tumble", self.tumble, "rad/s")))
        if isinstance(self.net_material, str):
            object.__setattr__(self, "net_material", material(self.net_material))
        if not isinstance(self.target_mesh, TriangleMesh):
            raise InputError(f"'target_mesh' must be a TriangleMesh (got {self.target_mesh!r})")
        if self.chaser_mesh is not None and not isinstance(self.chaser_mesh, TriangleMesh):
            raise InputError(
                f"'chaser_mesh' must be a TriangleMesh or None (got {self.chaser_mesh!r})"
            )
        if self.contact_radius is not None:
            v.positive("contact_radius", self.contact_radius, "m")
        self._check_drawstring()
        self._check_geometry()

    def _check_drawstring(self) -> None:
        if self.drawstring_time is not None:
            v.non_negative("drawstring_time", self.drawstring_time, "s")
        v.positive("drawstring_duration", self.drawstring_duration, "s")
        v.in_range(
            "drawstring_fraction",
            self.drawstring_fraction,
            0.0,
            1.0,
            low_open=True,
            high_open=True,
        )
        if self.drawstring_diameter is not None:
            v.positive("drawstring_diameter", self.drawstring_diameter, "m")

    def _check_geometry(self) -> None:
        """The folded net's spheres must start clear of the target, whatever its turn."""
        reach = self._canister_centre + 0.5 * self.canister + self.radius
        near = self.distance - 0.5 * self.target_mesh.size
        if near <= reach:
            raise InputError(
                f"'distance' {self.distance!r} m puts the target (its near side at about "
                f"{near:.3g} m) within reach of the folded net's spheres (out to {reach:.3g} m)"
            )

    @property
    def cell(self) -> float:
        """The open net's cell [m]."""
        return self.side / self.divisions

    @property
    def radius(self) -> float:
        """The node spheres' contact radius [m]."""
        return self.contact_radius if self.contact_radius is not None else 0.5 * self.cell

    @property
    def _canister_centre(self) -> float:
        """The folded net's centre on the axis [m]: clear of the chaser's face."""
        front = 0.0 if self.chaser_mesh is None else float(self.chaser_mesh.vertices[:, 1].max())
        return front + self.radius + 0.5 * self.canister

    @property
    def n_side(self) -> int:
        """Nodes along a side."""
        return self.divisions + 1

    @property
    def corners(self) -> tuple[int, int, int, int]:
        """The corner bullets' node indices, in order round the net."""
        n = self.n_side
        return (0, n - 1, n * n - 1, n * (n - 1))

    @cached_property
    def _grid(self) -> tuple[np.ndarray, np.ndarray]:
        """The open net's node positions (x, z across the axis) [m] and threads."""
        n = self.n_side
        u = np.linspace(-0.5, 0.5, n)
        xx, zz = np.meshgrid(u, u, indexing="ij")
        index = np.arange(n * n).reshape(n, n)
        threads = [(index[i, j], index[i + 1, j]) for i in range(n - 1) for j in range(n)]
        threads += [(index[i, j], index[i, j + 1]) for i in range(n) for j in range(n - 1)]
        return np.column_stack([xx.ravel(), zz.ravel()]) * self.side, np.array(threads)

    def node_masses(self) -> np.ndarray:
        """Every node's mass: half of each of its threads', the corners plus a bullet [kg]."""
        mat = self.net_material
        threads = self._grid[1]
        masses = np.zeros(self.n_side**2)
        np.add.at(masses, threads.ravel(), 0.5 * mat.density * self._thread_area * self.cell)
        masses[list(self.corners)] += self.bullet_mass
        if self.drawstring_time is not None:  # a uniform chain's lumped masses
            chain = list(self.perimeter)
            share = self._drawstring_density * self.cell
            masses[chain] += share
            masses[[chain[0], chain[-1]]] -= 0.5 * share
        return masses

    @property
    def perimeter(self) -> tuple[int, ...]:
        """The drawstring's nodes from the winch (corner 0) round the edge, ending next to
        it (the net's own edge thread closes the loop)."""
        n = self.n_side
        side0 = [j for j in range(n)]  # (0, j)
        side1 = [i * n + n - 1 for i in range(1, n)]  # (i, n - 1)
        side2 = [(n - 1) * n + j for j in range(n - 2, -1, -1)]  # (n - 1, j)
        side3 = [i * n for i in range(n - 2, 0, -1)]  # (i, 0)
        return tuple(side0 + side1 + side2 + side3)

    @property
    def _thread_area(self) -> float:
        """A thread's cross-section [m^2]."""
        return np.pi * self.thread_diameter**2 / 4.0

    @property
    def _drawstring_area(self) -> float:
        diameter = self.drawstring_diameter or 0.5 * self.thread_diameter
        return np.pi * diameter**2 / 4.0

    @property
    def _drawstring_density(self) -> float:
        """The drawstring's mass per length [kg/m]."""
        return self.net_material.density * self._drawstring_area

    def _drawstring(self, first_segment: int) -> tuple[LengthDrive, np.ndarray]:
        """The drawstring's length drive (its segments numbered from ``first_segment``)
        and its node pairs."""
        chain = self.perimeter
        pairs = np.column_stack([chain[:-1], chain[1:]])
        n = len(pairs)
        start = n * self.cell
        t0 = float(self.drawstring_time)
        drive = LengthDrive(
            name="drawstring",
            anchors=chain,
            segments=tuple(range(first_segment, first_segment + n)),
            gaps=(0.0,) * n,
            mass_per_length=self._drawstring_density,
            axial_stiffness=self.net_material.youngs_modulus * self._drawstring_area,
            damping_ratio=self.damping_ratio,
            stored_length=start,
            initial_length=start,
            initial_rate=0.0,
            min_length=self.drawstring_fraction * start,
            profile=QuinticLength(
                start, self.drawstring_fraction * start, t0, t0 + self.drawstring_duration
            ),
        )
        return drive, pairs

    def _launch(self) -> tuple[np.ndarray, np.ndarray]:
        """The folded net's node positions [m] and velocities [m/s] in the frame."""
        across = self._grid[0] * (self.canister / self.side)
        y = self._canister_centre
        positions = np.column_stack([across[:, 0], np.full(len(across), y), across[:, 1]])
        velocities = np.zeros_like(positions)
        for c in self.corners:
            out = np.array([across[c, 0], 0.0, across[c, 1]])
            out /= np.linalg.norm(out)
            direction = np.cos(self.launch_angle) * AXIS + np.sin(self.launch_angle) * out
            velocities[c] = self.launch_speed * direction
        return positions, velocities

    def scene(self) -> Scene:
        """The scene at the shot: net, bullets, target, and the recoiling chaser (built
        once: the network, the frame and the outputs all read it)."""
        return self._scene

    @cached_property
    def _scene(self) -> Scene:
        mat = self.net_material
        positions, velocities = self._launch()
        masses = self.node_masses()
        threads = self._grid[1]
        area = self._thread_area
        k = np.full(len(threads), mat.youngs_modulus * area / self.cell)
        target = PlacedBody(
            self.target_mesh.body(self.target_mass, "target"),
            position=tuple(self.distance * AXIS),
            angular_velocity=self.tumble,
        )
        rest = np.full(len(threads), self.cell)
        areas = np.full(len(threads), area)
        drives: tuple[LengthDrive, ...] = ()
        if self.drawstring_time is not None:
            drive, pairs = self._drawstring(len(threads))
            kd = drive.stiffness(drive.initial_length)
            threads = np.vstack([threads, pairs])
            k = np.concatenate([k, kd])
            rest = np.concatenate([rest, drive.rest_lengths(drive.initial_length)])
            areas = np.concatenate([areas, np.full(len(pairs), self._drawstring_area)])
            drives = (drive,)
        bodies = [target]
        if self.chaser_mesh is not None:
            recoil = -(masses @ velocities) / self.chaser_mass
            bodies.append(
                PlacedBody(self.chaser_mesh.body(self.chaser_mass, "chaser"), velocity=recoil)
            )
        return Scene(
            self.orbit,
            masses=masses,
            positions=positions,
            velocities=velocities,
            segments=threads,
            rest_lengths=rest,
            stiffness=k,
            damping=segment_damping(
                k, masses[threads[:, 0]], masses[threads[:, 1]], self.damping_ratio
            ),
            bodies=tuple(bodies),
            areas=areas,
            strengths=np.full(len(threads), mat.ultimate_strength),
            drives=drives,
        )

    def frame_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The chaser's orbit's point at t = 0, the frame's origin (:class:`Scene`)."""
        return self.scene().frame_state()

    def network(self) -> PointMassNetwork:
        """The network in inertial coordinates."""
        return self.scene().network()

    def contact(self) -> Contact:
        """The net against the target (and the chaser)."""
        shapes = {"target": self.target_mesh}
        if self.chaser_mesh is not None:
            shapes["chaser"] = self.chaser_mesh
        return Contact(
            shapes=shapes,
            radius=self.radius,
            stiffness=self.contact_stiffness,
            damping=self.contact_damping,
            friction=self.friction,
        )

    def solver(self, duration: float, samples: int = 200) -> SolverSettings:
        """RK44 at the threads' default step (``AXIAL_STEP_FACTOR`` over the highest axial
        frequency) or the contact's if smaller, at least ``samples`` samples over
        ``duration`` [s]."""
        duration = v.positive("duration", duration, "s")
        samples = v.integer_at_least("samples", samples, 2)
        net = self.network()
        step = AXIAL_STEP_FACTOR / net.highest_axial_frequency()
        # four samples a turn of the fastest thread at the shot (a bullet's, about its
        # folded neighbour): the run's output check asks for at least two
        turn = TimeScales.of(net, self.orbit.mean_motion, 0.0).slow_period
        interval = max(step, min(duration / samples, turn / 4.0))
        base = SolverSettings(method="RK44", step=step, output_interval=interval)
        return contact_solver(base, self.contact().frequency(net))

    def extra_outputs(self, network: PointMassNetwork, time: np.ndarray, entries: dict) -> dict:
        """The scene's frame coordinates and the capture's measures (:mod:`.metrics`)."""
        from webmbs.contact.metrics import capture_outputs

        out = self.scene().extra_outputs(network, time, entries)
        return {**out, **capture_outputs(self, time, {**entries, **out})}
