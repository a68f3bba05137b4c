"""Crawling robots in Exudyn: a point mass moving along a segment with prescribed xi(t).

Derivation. A robot of mass m on the segment from node a to node b (positions r_a, r_b,
velocities v_a, v_b; c = r_b - r_a) sits at the fraction xi(t) its drive prescribes
(:class:`~webmbs.model.robots.CrawlProfile`):

    r = (1 - xi) r_a + xi r_b = w_a r_a + w_b r_b,
    v = w_a v_a + w_b v_b + xi' c,
    a = w_a a_a + w_b a_b + 2 xi' (v_b - v_a) + xi'' c.

Its kinetic energy T = m |v|^2 / 2 adds to the web's Lagrangian with the node coordinates as
the only generalised coordinates (xi is a rheonomic constraint). With dv/dv_k = w_k I,
dv/dr_a = -xi' I, dv/dr_b = +xi' I and dw_a/dt = -xi', dw_b/dt = +xi':

    d/dt (dT/dv_a) - dT/dr_a = m (w_a a - xi' v) - m (-xi' v) = m w_a a,
    d/dt (dT/dv_b) - dT/dr_b = m (w_b a + xi' v) - m (xi' v)  = m w_b a:

the xi' terms of d/dt cancel those of dT/dr, and node k (k = a, b) carries the robot's
inertial force weighted by w_k. The robot's weight F (gravity, and in a rotating frame its
fictitious forces, at the robot's position) does the virtual work F . dr = sum_k w_k F . dr_k,
so it enters node k as w_k F. Inserting a, node k's equation gets the terms

    m w_k (w_a a_a + w_b a_b)                               consistent mass m [w w^T] x I3
    = w_k [ F - m (2 xi' (v_b - v_a) + xi'' c) ]            drive reaction + weight,

i.e. ``M = m [[w_a^2, w_a w_b], [w_a w_b, w_b^2]] x I3`` and the generalised force
``w x (F - m (2 xi' (v_b - v_a) + xi'' c))``. The bracket is m a minus the part of m a
carried by the nodes' accelerations: the transport (Coriolis-like) term ``2 xi' (v_b - v_a)``
and the drive's acceleration ``xi'' c``, both with the minus sign of an inertial reaction.
Summing the two node equations over the web, ``sum m_k a_k + m a = sum of external forces``
(w_a + w_b = 1): the crawl is internal and conserves momentum, and since r = w_a r_a + w_b r_b
the moments ``r_k x w_k m a`` add up to ``r x m a``, so it conserves angular momentum too.

Rotating frames (coordinates relative to the reference point, Earth's centre at (-R0, 0, 0)):
the robot's fictitious forces are the nodes', at its position and with its velocity:
centrifugal ``m n^2 (x + R0, y, 0)`` and Coriolis ``-2 m n e_z x v`` (Hill: ``m (3 n^2 x,
0, -n^2 z)`` and the same Coriolis, no gravity connector), and gravity
``-mu m R / |R|^3`` at R = r + (R0, 0, 0) (inertial frame: R = r).

Exudyn. Every robot has one ``ObjectGenericODE2`` per step of its path, over that segment's
two nodes (created with zero matrices). Once per time step [t, t + h] (the pre-step hook)
the robot's active object gets, evaluated at the step's midpoint t + h/2 (w held at its
midpoint value makes the momentum error of holding it, m (w(t) - w_mid) . (a_b - a_a),
integrate to O(h^3) per step):

* ``massMatrix`` ``m w w^T x I3``;
* ``dampingMatrix`` ``m [w (-1, 1)] x 2 xi' I3`` (the transport term, exact within the
  step) plus the frame's Coriolis ``m w w^T x G``;
* ``stiffnessMatrix`` ``m [w (-1, 1)] x (xi'' I3 + xi' G)`` (the drive's acceleration and
  the Coriolis of the crawl velocity xi' c) plus the frame's linear field ``m w w^T x C``;
* ``forceVector`` ``w x (gravity + the centrifugal load of the offset origin)`` minus the
  stiffness times the reference coordinates (the object's q are displacements);

and the object it left is zeroed. Gravity is held over the step, evaluated at the robot's
position predicted for the midpoint, ``w . (r + v h / 2)`` (second order: at the start of
the step, the 77 m an orbit moves in 10 ms turned the field enough to put a 1 % error on
the robot's gravity-gradient load in the inertial frame); the rest is exact for the state
inside the step.

Jumps. Where the crawl velocity ``u = s' c / L`` jumps (the speed at the start and stop with
infinite acceleration, or the direction and length of c where the path passes a node), the
robot's momentum jumps by ``m du`` and the web must take ``-m du``: that impulse is spread
over the step containing the jump as the force ``-m du / h`` on the robot's nodes (weights
at its position then), so momentum and angular momentum balance at the step's end.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu, items
from webmbs.model.network import PointMassNetwork
from webmbs.model.robots import RobotPath
from webmbs.orbits.frames import CoRotatingFrame, OrbitalFrame

_I3 = np.eye(3)
_C = np.array([-1.0, 1.0])


def _kron(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Kronecker product of a 2 x 2 and a 3 x 3 matrix (np.kron is 20x slower here)."""
    return (a[:, None, :, None] * b[None, :, None, :]).reshape(6, 6)


def _dense(matrix: np.ndarray | None, size: int = 6) -> Any:
    mat = exu.MatrixContainer()
    if matrix is None:
        mat.SetWithSparseMatrix([], size, size, useDenseMatrix=False)
    else:
        mat.SetWithDenseMatrix(matrix, useDenseMatrix=False)
    return mat


@dataclass
class RobotRuntime:
    """The Exudyn objects and per-step state of one robot."""

    built: Any
    path: RobotPath
    objects: list[int] = field(default_factory=list)  # one ObjectGenericODE2 per path step
    node_index: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))
    node_reference: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    touched: dict[int, tuple] = field(default_factory=dict)  # object step -> matrix key
    stiffness: np.ndarray | None = None  # the active object's stiffness matrix

    @property
    def robot(self) -> Any:
        return self.path.robot

    def add_items(self) -> None:
        """The zero ``ObjectGenericODE2`` of every path step (before Assemble)."""
        mbs, nodes = self.built.mbs, self.built.nodes
        for a, b in itertools.pairwise(self.path.nodes):
            self.objects.append(
                mbs.AddObject(
                    items.ObjectGenericODE2(
                        nodeNumbers=[nodes[a], nodes[b]],
                        massMatrix=_dense(None),
                        stiffnessMatrix=_dense(None),
                        dampingMatrix=_dense(None),
                        forceVector=[0.0] * 6,
                        visualization=items.VObjectGenericODE2(show=False),
                    )
                )
            )

    def after_assemble(self) -> None:
        path_nodes = list(self.path.nodes)
        self.node_index = self.built.ode2_index[path_nodes]
        self.node_reference = self.built.reference[path_nodes]

    # per step --------------------------------------------------------------------------
    def step(self, t: float, h: float, q: np.ndarray, qd: np.ndarray) -> None:
        """Set the robot's objects for the step [t, t + h] from the state ``q``, ``qd``
        (all ODE2 coordinates at t)."""
        path, prof, m = self.path, self.path.profile, self.robot.mass
        frame = self.built.frame
        x = self.node_reference + q[self.node_index]  # path nodes (P, 3), frame coordinates
        s, sd, sdd = prof.state(t + 0.5 * h)
        p, xi = path.locate(s)
        length = path.rest_lengths[p]
        xd, xdd = sd / length, sdd / length
        w = np.array([1.0 - xi, xi])
        vel = qd[self.node_index[p : p + 2]]
        # gravity at the robot's predicted midpoint position (held over the step)
        position = w[0] * x[p] + w[1] * x[p + 1] + 0.5 * h * (w[0] * vel[0] + w[1] * vel[1])
        force = self._weight(position, frame, t + 0.5 * h)
        forces = {p: np.concatenate([w[0] * force, w[1] * force])}
        for step, impulse in self._impulses(t, h, x):
            forces[step] = forces.get(step, np.zeros(6)) + impulse
        key = (p, xi, xd, xdd)
        mbs = self.built.mbs
        for step in list(self.touched):
            if step not in forces:  # the segment the robot left
                obj = self.objects[step]
                for name in ("massMatrix", "dampingMatrix", "stiffnessMatrix"):
                    mbs.SetObjectParameter(obj, name, _dense(None))
                mbs.SetObjectParameter(obj, "forceVector", [0.0] * 6)
                del self.touched[step]
        if self.touched.get(p) != key:
            mass_m, damping, stiffness = self._matrices(w, xd, xdd, frame, m)
            obj = self.objects[p]
            mbs.SetObjectParameter(obj, "massMatrix", _dense(mass_m))
            mbs.SetObjectParameter(obj, "dampingMatrix", _dense(damping))
            mbs.SetObjectParameter(obj, "stiffnessMatrix", _dense(stiffness))
            self.touched[p] = key
            self.stiffness = stiffness
        if self.stiffness is not None:
            reference = np.concatenate([self.node_reference[p], self.node_reference[p + 1]])
            forces[p] = forces[p] - self.stiffness @ reference
        for step, f in forces.items():
            if step != p:
                self.touched.setdefault(step, ("force only",))
            mbs.SetObjectParameter(self.objects[step], "forceVector", f.tolist())

    def _weight(self, position: np.ndarray, frame: Any, t: float) -> np.ndarray:
        """Gravity and the frame's position-independent load on the robot at ``position``
        at time ``t`` [N] (co-rotating coordinates: the Earth's centre E(t) moves, and the
        origin's free fall adds -m mu E / R0^3)."""
        m, mu = self.robot.mass, self.built.network.mu
        if isinstance(frame, CoRotatingFrame):
            earth = frame.earth_position(t)
            big = position - earth
            return -mu * m * big / np.linalg.norm(big) ** 3 - mu * m * earth / frame.radius**3
        if isinstance(frame, OrbitalFrame):
            if frame.linear:
                return np.zeros(3)
            n2r = frame.mean_motion**2 * frame.radius
            big = position + np.array([frame.radius, 0.0, 0.0])
            return -mu * m * big / np.linalg.norm(big) ** 3 + np.array([m * n2r, 0.0, 0.0])
        return -mu * m * position / np.linalg.norm(position) ** 3

    def _matrices(self, w: np.ndarray, xd: float, xdd: float, frame: Any, m: float) -> tuple:
        """Mass, damping and stiffness (6 x 6) of the robot on its segment (module notes);
        None for a zero matrix."""
        ww, wc = m * np.outer(w, w), m * np.outer(w, _C)
        mass_m = _kron(ww, _I3)
        damping = _kron(wc, 2.0 * xd * _I3) if xd else None
        stiffness = _kron(wc, xdd * _I3) if xdd else None
        if isinstance(frame, OrbitalFrame | CoRotatingFrame):
            n = frame.axes_rate
            gyro = np.array([[0.0, -2.0 * n, 0.0], [2.0 * n, 0.0, 0.0], [0.0, 0.0, 0.0]])
            field_ = (
                np.diag([-3.0 * n * n, 0.0, n * n])
                if frame.linear
                else np.diag([-n * n, -n * n, 0.0])
            )
            damping = _kron(ww, gyro) + (0.0 if damping is None else damping)
            stiffness = (
                _kron(ww, field_) + _kron(wc, xd * gyro) + (0.0 if stiffness is None else stiffness)
            )
        return mass_m, damping, stiffness

    def _impulses(self, t: float, h: float, x: np.ndarray) -> list[tuple[int, np.ndarray]]:
        """(path step, 6-force) spreading over [t, t + h] the impulse of every jump of the
        crawl velocity in it (module notes)."""
        path, prof = self.path, self.path.profile
        if not prof.moves:
            return []
        eps = 1e-9 * h
        # (time, node k the robot passes or None): a passing knows its two path steps; they
        # are not re-derived from s(te), which the bisection may put 1e-15 m past the node
        events: list[tuple[float, int | None]] = [
            (tj, None) for tj, _ in prof.jumps if t - eps <= tj < t + h - eps
        ]
        s0, s1 = prof.state(t)[0], prof.state(t + h)[0]
        cum = path.cumulative
        for k in range(1, len(cum) - 1):
            if s0 < cum[k] <= s1:  # the step that passes the node owns the event
                events.append((min(max(_time_at(prof, cum[k], t, t + h), t), t + h), k))
        out: list[tuple[float, int, np.ndarray]] = []
        rest = path.rest_lengths
        # a passing before a speed jump at the same time: it takes both changes
        for te, k in sorted(events, key=lambda e: (e[0], e[1] is None)):
            if out and abs(te - out[-1][0]) <= eps:
                continue
            if k is None:
                s = prof.state(te)[0]
                before, _ = path.locate(s, before=True)
                after, xi = path.locate(s)
            else:
                before, after, xi = k - 1, k, 0.0
            u_before = prof.speed_before(te) * (x[before + 1] - x[before]) / rest[before]
            u_after = _speed_after(prof, te) * (x[after + 1] - x[after]) / rest[after]
            du = u_after - u_before
            force = -self.robot.mass * du / h
            out.append((te, after, np.concatenate([(1.0 - xi) * force, xi * force])))
        return [(step, f) for _, step, f in out]


def _speed_after(prof: Any, t: float) -> float:
    """The speed just after ``t`` (the right limit across a jump) [m/s]."""
    if math.isinf(prof.acceleration):
        return prof.speed if prof.start <= t < prof.halt_time else 0.0
    return prof.state(t)[1]


def _time_at(prof: Any, s: float, lo: float, hi: float) -> float:
    """When the commanded arc length reaches ``s`` [m] in [lo, hi] (bisection)."""
    if math.isinf(prof.acceleration):
        return prof.start + s / prof.speed
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if prof.state(mid)[0] < s:
            lo = mid
        else:
            hi = mid
    return hi


def add_robots(built: Any, network: PointMassNetwork) -> list[RobotRuntime]:
    """Create every robot's objects (before Assemble)."""
    runtimes = []
    for robot in network.robots:
        rt = RobotRuntime(built, RobotPath.of(robot, network))
        rt.add_items()
        runtimes.append(rt)
    return runtimes


def robot_hook(built: Any):
    """The pre-step hook of all robots (one state read per step)."""
    mbs = built.mbs
    for rt in built.robots:
        rt.after_assemble()

    def hook(t: float) -> None:
        q = np.asarray(mbs.systemData.GetODE2Coordinates())
        qd = np.asarray(mbs.systemData.GetODE2Coordinates_t())
        for rt in built.robots:
            rt.step(t, built.step_size, q, qd)

    return hook
