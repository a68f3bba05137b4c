"""The compiled floor: a benchmark's lumped-mass model as a tight numba RK4 loop.

How far is webmbs's cost per step from the cheapest code that could integrate the same
model? The floor is that code: the point masses and tension-only spring-dampers of
a :class:`~webmbs.model.network.PointMassNetwork`, with exactly the loads Exudyn applies
(:mod:`webmbs.engine.builder`), advanced by a fixed-step classic RK4 written as a
``numba.njit`` loop over plain arrays. It is a benchmark baseline only; the models stay in
Exudyn. It has no rigid bodies, no motors, no reels or length drives, no segment cuts and
no robots: a network with any of them raises :class:`~webmbs.errors.InputError`.

The loads, per node of mass m at frame position p = q_ref + u (Exudyn integrates the
displacement u from the reference coordinates q_ref; so does the floor, so that both round
alike):

* inertial frame: gravity -mu m (p - c) / |p - c|^3 with the Earth's centre c = 0
  (``ObjectConnectorGravity``, mass0 = 1, mass1 = m);
* orbital frame (rotating at n = sqrt(mu / R0^3) about z, origin on the reference orbit):
  the same gravity with c = (-R0, 0, 0), plus the ``ObjectGenericODE2`` frame terms
  ``f - K u - D u'`` of ``frame_terms.frame_triplets``: K = -m n^2 diag(1, 1, 0),
  f = m n^2 (q_ref_x + R0, q_ref_y, 0), D[x, y] = -2 m n, D[y, x] = +2 m n, i.e. the
  centrifugal load m n^2 (x + R0, y, 0) and the Coriolis load 2 m n (y', -x', 0);
* Hill frame: no gravity connectors; K = m n^2 diag(-3, 0, 1), f = -K q_ref and the same
  D: the Clohessy-Wiltshire field m (3 n^2 x + 2 n y', -2 n x', -n^2 z);
* every segment (i, j): with d = p_j - p_i, L = |d|, e = d / L, dL = L - l0 and
  dL_t = (v_j - v_i) . e, the tension F = max(k dL + c dL_t, 0) if dL > 0 else 0 (the
  builder's symbolic law), pulling i by +F e and j by -F e.

The arithmetic follows Exudyn's own order (gravity, then frame terms, then the segments in
their order; acceleration (1/m) * force; the RK44 stages as ``u0 + (a_ij h) k_j`` and the
update as ``u0 + sum (b_i h) k_i``), so at the same step the two agree to round-off
(``tests/test_floor.py`` measures it).

numba is imported only inside the functions that compile, so ``import webmbs`` does not
need it (it is in the ``test`` extra).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs.errors import InputError
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import InertialFrame, OrbitalFrame

FRAME_KINDS = {"inertial": 0, "orbital": 1, "hill": 2}


@dataclass(frozen=True)
class FloorModel:
    """A point-mass network in one frame, as plain arrays (SI units).

    Attributes:
        masses: node masses [kg], shape (n,).
        reference: initial node positions in frame coordinates [m], shape (n, 3) (the
            builder's reference coordinates; the state is the displacement from them).
        velocities: initial node velocities relative to the frame [m/s], shape (n, 3).
        segments: node indices (i, j) of every segment, shape (s, 2).
        rest_lengths: unstretched segment lengths [m], shape (s,).
        stiffness: segment spring constants [N/m], shape (s,).
        damping: segment viscous coefficients [N s/m], shape (s,).
        mu: gravitational parameter [m^3/s^2].
        frame: ``"inertial"``, ``"orbital"`` or ``"hill"``.
        radius: reference orbit radius R0 [m] (0 in the inertial frame).
        mean_motion: frame rate n [rad/s] (0 in the inertial frame).
    """

    masses: np.ndarray
    reference: np.ndarray
    velocities: np.ndarray
    segments: np.ndarray
    rest_lengths: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    mu: float
    frame: str
    radius: float = 0.0
    mean_motion: float = 0.0

    @classmethod
    def from_network(
        cls, network: PointMassNetwork, frame: InertialFrame | OrbitalFrame
    ) -> FloorModel:
        """The floor of ``network`` in ``frame`` (initial state as the builder sets it)."""
        if not isinstance(network, PointMassNetwork):
            raise InputError(f"'network' must be a PointMassNetwork (got {type(network).__name__})")
        if not isinstance(frame, InertialFrame | OrbitalFrame):
            raise InputError(
                f"'frame' must be an InertialFrame or OrbitalFrame (got {type(frame).__name__})"
            )
        unsupported = {
            "rigid bodies": len(network.bodies),
            "motor torques": len(network.torques),
            "reels/length drives": len(network.drives),
            "robots": len(network.robots),
            "segment cuts": len(network.cuts),
        }
        found = [f"{count} {what}" for what, count in unsupported.items() if count]
        if found:
            raise InputError(
                "the compiled floor models only point masses and tension-only segments: "
                f"'network' must have no rigid bodies, motor torques, reels/length drives, "
                f"robots or segment cuts (got {', '.join(found)})"
            )
        q0, qd0 = frame.from_inertial(0.0, network.positions, network.velocities)
        orbital = isinstance(frame, OrbitalFrame)
        return cls(
            masses=np.array(network.masses, dtype=float),
            reference=np.array(q0, dtype=float),
            velocities=np.array(qd0, dtype=float),
            segments=np.array(network.segments, dtype=np.int64),
            rest_lengths=np.array(network.rest_lengths, dtype=float),
            stiffness=np.array(network.stiffness, dtype=float),
            damping=np.array(network.damping, dtype=float),
            mu=float(network.mu),
            frame=frame.name,
            radius=float(frame.radius) if orbital else 0.0,
            mean_motion=frame.mean_motion if orbital else 0.0,
        )

    @classmethod
    def from_simulation(cls, sim: Any) -> FloorModel:
        """The floor of a :class:`webmbs.Simulation`'s network in its frame."""
        return cls.from_network(sim.network, sim.frame)

    @property
    def n_nodes(self) -> int:
        return len(self.masses)

    def _frame_terms(self) -> np.ndarray:
        """Per node: K_xx, K_yy, K_zz [N/m], D_xy, D_yx [N s/m], f_x, f_y, f_z [N] of the
        frame's ObjectGenericODE2, computed as ``frame_terms.frame_triplets`` does, shape
        (n, 8) (zeros in the inertial frame)."""
        m, n, ref = self.masses, self.mean_motion, self.reference
        out = np.zeros((len(m), 8))
        if self.frame == "inertial":
            return out
        if self.frame == "hill":  # 3 n^2 x, 0, -n^2 z
            out[:, 0] = (-3.0 * n * n) * m
            out[:, 2] = (n * n) * m
            out[:, 5] = -out[:, 0] * ref[:, 0]
            out[:, 7] = -out[:, 2] * ref[:, 2]
        else:  # centrifugal n^2 (X, Y, 0) about the Earth's centre
            out[:, 0] = (-n * n) * m
            out[:, 1] = (-n * n) * m
            out[:, 5] = -out[:, 0] * ref[:, 0]
            out[:, 6] = -out[:, 1] * ref[:, 1]
            out[:, 5] += m * n * n * self.radius  # the offset origin's centrifugal load
        out[:, 3] = -2.0 * m * n  # Coriolis
        out[:, 4] = 2.0 * m * n
        return out

    def segment_forces(self, positions: np.ndarray, velocities: np.ndarray) -> np.ndarray:
        """Tension of every segment [N] at frame positions [m] and velocities [m/s] of
        shape (n, 3) (the floor's law: zero while slack), shape (s,)."""
        i, j = self.segments[:, 0], self.segments[:, 1]
        d = positions[j] - positions[i]
        length = np.sqrt(np.sum(d * d, axis=1))
        rate = np.sum((velocities[j] - velocities[i]) * d, axis=1) / length
        stretch = length - self.rest_lengths
        pull = np.maximum(self.stiffness * stretch + self.damping * rate, 0.0)
        return np.where(stretch > 0.0, pull, 0.0)


@dataclass(frozen=True)
class FloorTrajectory:
    """Samples of a floor run, frame coordinates.

    Attributes:
        time: sample times [s], shape (nt,).
        positions: node positions [m], shape (nt, n, 3).
        velocities: node velocities relative to the frame [m/s], shape (nt, n, 3).
        steps: RK4 steps taken.
        step: the step h [s].
        wall_time: wall-clock time of the compiled loop, compilation excluded [s].
    """

    time: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    steps: int
    step: float
    wall_time: float


# The kernels are plain Python here and compiled by _kernels() on first use, so that
# importing this module does not import numba. _rk4 calls the compiled _rhs through the
# module global _rhs_jit, which _kernels() binds before _rk4 is compiled.
_rhs_jit: Any = None
_rk4_jit: Any = None


def _rhs(u, v, ref, inv_m, m, ft, seg, l0, k, c, mu, kind, ex, out):
    """Accelerations [m/s^2] of displacements u [m] and velocities v [m/s] into out."""
    n = u.shape[0]
    for a in range(n):
        fx = 0.0
        fy = 0.0
        fz = 0.0
        if kind != 2:  # ObjectConnectorGravity from the Earth's centre (ex, 0, 0)
            rx = (ref[a, 0] + u[a, 0]) - ex
            ry = ref[a, 1] + u[a, 1]
            rz = ref[a, 2] + u[a, 2]
            length = np.sqrt(rx * rx + ry * ry + rz * rz)
            force = mu * (1.0 * m[a]) * (1.0 / (length * length))
            inv = 1.0 / length
            fx -= force * (inv * rx)
            fy -= force * (inv * ry)
            fz -= force * (inv * rz)
        if kind != 0:  # ObjectGenericODE2: f - K u - D u'
            lx = ft[a, 0] * u[a, 0]
            lx += ft[a, 3] * v[a, 1]
            lx -= ft[a, 5]
            ly = ft[a, 1] * u[a, 1]
            ly += ft[a, 4] * v[a, 0]
            ly -= ft[a, 6]
            lz = ft[a, 2] * u[a, 2]
            lz -= ft[a, 7]
            fx -= lx
            fy -= ly
            fz -= lz
        out[a, 0] = fx
        out[a, 1] = fy
        out[a, 2] = fz
    for s in range(seg.shape[0]):  # tension-only spring-dampers
        i = seg[s, 0]
        j = seg[s, 1]
        dx = (ref[j, 0] + u[j, 0]) - (ref[i, 0] + u[i, 0])
        dy = (ref[j, 1] + u[j, 1]) - (ref[i, 1] + u[i, 1])
        dz = (ref[j, 2] + u[j, 2]) - (ref[i, 2] + u[i, 2])
        length = np.sqrt(dx * dx + dy * dy + dz * dz)
        if length != 0.0:
            inv = 1.0 / length
            dx *= inv
            dy *= inv
            dz *= inv
        stretch = length - l0[s]
        if not stretch > 0.0:
            continue
        rate = (v[j, 0] - v[i, 0]) * dx + (v[j, 1] - v[i, 1]) * dy + (v[j, 2] - v[i, 2]) * dz
        force = k[s] * stretch + c[s] * rate
        if force <= 0.0:
            continue
        gx = force * dx
        gy = force * dy
        gz = force * dz
        out[i, 0] += gx
        out[i, 1] += gy
        out[i, 2] += gz
        out[j, 0] -= gx
        out[j, 1] -= gy
        out[j, 2] -= gz
    for a in range(n):
        out[a, 0] = inv_m[a] * out[a, 0]
        out[a, 1] = inv_m[a] * out[a, 1]
        out[a, 2] = inv_m[a] * out[a, 2]


def _rk4(u0, v0, ref, m, ft, seg, l0, k, c, mu, kind, ex, h, n_steps, every, pos_out, vel_out):
    """Classic RK4 (Exudyn's RK44 tableau and update order) for n_steps steps of h [s];
    stores ref + u and v every ``every`` steps (sample 0: the start)."""
    n = u0.shape[0]
    inv_m = 1.0 / m
    u = u0.copy()
    v = v0.copy()
    us = np.empty((n, 3))
    vs = np.empty((n, 3))
    ku = np.empty((4, n, 3))
    kv = np.empty((4, n, 3))
    half = 0.5 * h
    w1 = (1.0 / 6.0) * h
    w2 = (1.0 / 3.0) * h
    pos_out[0] = ref + u
    vel_out[0] = v
    sample = 1
    for step in range(1, n_steps + 1):
        for stage in range(4):
            if stage == 0:
                us[:] = u
                vs[:] = v
            else:
                f = h if stage == 3 else half
                for a in range(n):
                    for b in range(3):
                        us[a, b] = u[a, b] + f * ku[stage - 1, a, b]
                        vs[a, b] = v[a, b] + f * kv[stage - 1, a, b]
            ku[stage] = vs
            _rhs_jit(us, vs, ref, inv_m, m, ft, seg, l0, k, c, mu, kind, ex, kv[stage])
        for a in range(n):
            for b in range(3):
                u[a, b] = (
                    ((u[a, b] + w1 * ku[0, a, b]) + w2 * ku[1, a, b]) + w2 * ku[2, a, b]
                ) + w1 * ku[3, a, b]
                v[a, b] = (
                    ((v[a, b] + w1 * kv[0, a, b]) + w2 * kv[1, a, b]) + w2 * kv[2, a, b]
                ) + w1 * kv[3, a, b]
        if step % every == 0:
            pos_out[sample] = ref + u
            vel_out[sample] = v
            sample += 1
    return sample


def _kernels() -> Any:
    """Compile (once per process; numba caches the machine code on disk) the RK4 loop."""
    global _rhs_jit, _rk4_jit
    if _rk4_jit is None:
        try:
            from numba import njit
        except ImportError as exc:  # numba is in the test extra
            raise ImportError("webmbs.bench.numba_floor needs numba (pip install numba)") from exc
        _rhs_jit = njit(cache=True, fastmath=False)(_rhs)
        _rk4_jit = njit(cache=True, fastmath=False)(_rk4)
    return _rk4_jit


def _run(model: FloorModel, step: float, n_steps: int, sample_every: int) -> FloorTrajectory:
    rk4 = _kernels()
    n_samples = n_steps // sample_every + 1
    pos = np.empty((n_samples, model.n_nodes, 3))
    vel = np.empty((n_samples, model.n_nodes, 3))
    args = (
        np.zeros((model.n_nodes, 3)),
        np.ascontiguousarray(model.velocities, dtype=float),
        np.ascontiguousarray(model.reference, dtype=float),
        np.ascontiguousarray(model.masses, dtype=float),
        model._frame_terms(),
        np.ascontiguousarray(model.segments, dtype=np.int64).reshape(-1, 2),
        np.ascontiguousarray(model.rest_lengths, dtype=float),
        np.ascontiguousarray(model.stiffness, dtype=float),
        np.ascontiguousarray(model.damping, dtype=float),
        float(model.mu),
        FRAME_KINDS[model.frame],
        -float(model.radius),
    )
    t0 = time.perf_counter()
    rk4(*args, float(step), int(n_steps), int(sample_every), pos, vel)
    wall = time.perf_counter() - t0
    return FloorTrajectory(
        time=np.arange(n_samples) * (sample_every * float(step)),
        positions=pos,
        velocities=vel,
        steps=int(n_steps),
        step=float(step),
        wall_time=wall,
    )


def _check(step: float, n_steps: int, sample_every: int) -> None:
    if not (np.isfinite(step) and step > 0):
        raise InputError(f"'step' must be > 0 [s] (got {step!r})")
    if isinstance(n_steps, bool) or not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise InputError(f"'n_steps' must be an integer >= 1 (got {n_steps!r})")
    if (
        isinstance(sample_every, bool)
        or not isinstance(sample_every, int | np.integer)
        or sample_every < 1
    ):
        raise InputError(f"'sample_every' must be an integer >= 1 (got {sample_every!r})")


def floor_integrate(
    model: FloorModel, step: float, n_steps: int, sample_every: int | None = None
) -> FloorTrajectory:
    """Integrate ``model`` for ``n_steps`` RK4 steps of ``step`` [s], keeping the state
    every ``sample_every`` steps (default: only the start and the end).

    The loop is compiled once (a one-step warm-up run; numba caches it on disk), and
    ``wall_time`` times the loop alone."""
    sample_every = n_steps if sample_every is None else sample_every
    _check(step, n_steps, sample_every)
    _run(model, step, 1, 1)  # compile (or load from the cache) outside the timing
    return _run(model, step, n_steps, sample_every)


def floor_cost_per_step(model: FloorModel, step: float, n_steps: int = 1000) -> float:
    """Cost of one RK4 step of ``model`` [µs]: the best of 3 runs of ``n_steps`` steps of
    ``step`` [s], compilation excluded."""
    _check(step, n_steps, n_steps)
    _run(model, step, 1, 1)
    best = min(_run(model, step, n_steps, n_steps).wall_time for _ in range(3))
    return 1e6 * best / n_steps


def floor_run(sim: Any, duration: float, step: float | None = None) -> FloorTrajectory:
    """Run the floor of ``sim`` (a :class:`webmbs.Simulation`) for ``duration`` [s] at
    ``step`` [s], sampled about every ``sim.solver.output_interval`` and at the end;
    positions and velocities are in ``sim.frame``'s coordinates, as Exudyn's trajectory is.

    ``step`` defaults to ``sim.solver.step`` if that solver is RK44, else to the RK44 axial
    step ``0.5 / omega_max`` of :func:`webmbs.solver.default_solver` (at most T/2000): an
    explicit RK4 at a generalised-alpha step would blow up (the floor does not check; the
    state turns NaN). As in ``engine.integrate`` the run is ``ceil(duration / step)``
    whole steps."""
    from webmbs.solver import AXIAL_STEP_FACTOR

    if step is None:
        if sim.solver.method == "RK44":
            step = sim.solver.step
        else:
            omega = sim.network.highest_axial_frequency()
            step = sim.orbit_period / 2000.0
            if omega > 0.0:
                step = min(step, AXIAL_STEP_FACTOR / omega)
    step = float(step)
    if not (np.isfinite(duration) and duration > 0):
        raise InputError(f"'duration' must be > 0 [s] (got {duration!r})")
    if not (np.isfinite(step) and step > 0):
        raise InputError(f"'step' must be > 0 [s] (got {step!r})")
    n_steps = max(1, int(np.ceil(duration / step - 1e-9)))
    every = max(1, min(round(sim.solver.output_interval / step), n_steps))
    if n_steps % every:  # the end must be a sample: sample every divisor of n_steps
        every = max(d for d in range(1, every + 1) if n_steps % d == 0)
    return floor_integrate(FloorModel.from_simulation(sim), step, n_steps, every)


__all__ = [
    "FloorModel",
    "FloorTrajectory",
    "floor_cost_per_step",
    "floor_integrate",
    "floor_run",
]
