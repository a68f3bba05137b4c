"""Length drives in Exudyn: chains whose free length changes (deployment and retrieval).

A drive's N segments share the free length ``l(t)`` (rest-length scaling). Inside every
time step the length is linear in time, ``l = l_s + b (t - t_s)``, held in symbolic
variables that the segments' force law reads in C++ at every Runge-Kutta stage or Newton
iteration: the rest length ``l/N + gap``, the stiffness ``(E A N / l)(1 + gap N / l)`` and
the damper's relative rate ``dL/dt - b/N`` follow the length without a Python call per
stage. Once per step (the pre-step hook) the drive

* sets ``l_s`` and ``b``: a profile's secant over the step (the rest length is then the
  profile's piecewise-linear interpolant, error <= l'' h^2 / 8), or the reel's length and
  rate read from its drum coordinate (an ``ObjectGenericODE2`` of one coordinate, mass
  ``J / r^2``, loaded by ``T - F``: exit tension minus the reel law's force);
* moves tether mass between the reel and the chain (``ObjectMassPoint.mass``, the gravity
  connectors' ``mass1``, the orbital frame's mass-dependent matrices, the reel body's mass),
  keeping the total exactly;
* applies the momentum the moving mass carries, as a load on every chain anchor. The nodes
  sit at fixed fractions ``s_i = i/N`` of the free length, so tether material streams past
  them at ``(1 - s) l'`` along the tether; with ``w`` the material velocity, a cell's
  momentum balance ``m_i dw_i/dt = F_i + Phi_in (w_in - w_i) - Phi_out (w_out - w_i)``
  (``Phi = lambda l' (1 - s_b)`` the mass flow across a cell boundary) gives the node load
  ``Phi_in (w_in - w_i) - Phi_out (w_out - w_i) - m_i (1 - s_i)(l'' u_i + l' du_i/dt)``.
  The fluxes telescope, so the momentum of the material (reel at its own velocity) is
  conserved; a straight tether spinning about its reel conserves its angular momentum to
  O(1/N^2) (``webmbs validate``). With a massless tether every term vanishes and the drive
  is the thesis's variable-length dumbbell.

The mass and momentum updates are held over the step (first order in h; they are
O(lambda l'^2) corrections); the length itself is second order.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.engine._exudyn import CreateSymbolicUserFunction, esym, exu, items
from webmbs.engine.callbacks import call_real
from webmbs.model.network import LengthDrive, PointMassNetwork, segment_damping

_names = itertools.count()  # symbolic variables are named; keep the names unique
_OUT = exu.OutputVariableType


@dataclass
class DriveSample:
    """A drive's state at a sample: ``length`` [m], ``rate`` [m/s], ``acceleration``
    [m/s^2], ``exit_tension`` (first segment) [N] and ``reel_force`` [N]."""

    length: float
    rate: float
    acceleration: float
    exit_tension: float
    reel_force: float


@dataclass
class DriveRuntime:
    """The Exudyn items and live state of one length drive."""

    built: Any
    network: PointMassNetwork
    drive: LengthDrive
    variables: dict[str, Any] = field(default_factory=dict)
    damping: list[Any] = field(default_factory=list)
    flux_loads: list[int] = field(default_factory=list)
    reel_node: int | None = None
    reel_load: int | None = None
    length: float = 0.0
    rate: float = 0.0
    acceleration: float = 0.0

    def __post_init__(self) -> None:
        d = self.drive
        uid = next(_names)
        self.variables = {
            "length": esym.Real(f"webmbs_drive{uid}_l", d.initial_length),
            "rate": esym.Real(f"webmbs_drive{uid}_b", d.initial_rate),
            "t0": esym.Real(f"webmbs_drive{uid}_t0", 0.0),
        }
        masses = self.chain_masses(d.initial_length)
        self.damping = [
            esym.Real(f"webmbs_drive{uid}_d{k}", float(c))
            for k, c in enumerate(self._damping(d.initial_length, masses))
        ]
        self.length, self.rate = d.initial_length, d.initial_rate

    # geometry and masses -------------------------------------------------------------------
    def base_masses(self) -> np.ndarray:
        """Masses behind the chain's anchors at t = 0 [kg] (a body's whole mass)."""
        return self.network.anchor_masses()[list(self.drive.anchors)]

    def chain_masses(self, length: float) -> np.ndarray:
        """Masses behind the chain's anchors at free length ``length`` [kg]."""
        d = self.drive
        return self.base_masses() + d.mass_slope() * (length - d.initial_length)

    def _damping(self, length: float, masses: np.ndarray) -> np.ndarray:
        k = self.drive.stiffness(length)
        return segment_damping(k, masses[:-1], masses[1:], self.drive.damping_ratio)

    # Exudyn items ----------------------------------------------------------------------------
    def add_items(self) -> None:
        """The flux loads on every chain anchor and, for a reel, the drum coordinate."""
        mbs, d = self.built.mbs, self.drive
        self.flux_loads = [
            mbs.AddLoad(
                items.LoadForceVector(markerNumber=self.built.markers[a], loadVector=[0.0] * 3)
            )
            for a in d.anchors
        ]
        if d.reel is None:
            return
        from webmbs.engine.frame_terms import sparse_matrix

        self.reel_node = mbs.AddNode(
            items.NodeGenericODE2(
                referenceCoordinates=[d.initial_length],
                initialCoordinates=[0.0],
                initialCoordinates_t=[d.initial_rate],
                numberOfODE2Coordinates=1,
            )
        )
        mbs.AddObject(
            items.ObjectGenericODE2(
                nodeNumbers=[self.reel_node],
                massMatrix=sparse_matrix([[0, 0, float(d.reel.effective_mass)]], 1),
                visualization=items.VObjectGenericODE2(show=False),
            )
        )
        marker = mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=self.reel_node, coordinate=0))
        self.reel_load = mbs.AddLoad(items.LoadCoordinate(markerNumber=marker, load=0.0))

    def install_laws(self) -> list[Any]:
        """Symbolic force laws of the chain's segments (after the first Assemble)."""
        mbs, d = self.built.mbs, self.drive
        keep: list[Any] = []
        inv_n = 1.0 / d.n_segments
        var = self.variables
        for k, seg_index in enumerate(d.segments):
            spring = self.built.springs[seg_index]
            mbs.SetObjectParameter(spring, "referenceLength", 0.0)  # deltaL is then L

            law = _segment_law(
                var, inv_n, float(d.gaps[k]), float(d.axial_stiffness), self.damping[k]
            )
            fn = CreateSymbolicUserFunction(mbs, law, "springForceUserFunction", spring)
            keep.append(fn)
            mbs.SetObjectParameter(spring, "springForceUserFunction", fn)
        return [*keep, *var.values(), *self.damping]

    # per step ------------------------------------------------------------------------------
    def kinematics(self, t: float, h: float) -> tuple[float, float, float, float]:
        """(length at t, its secant rate over [t, t + h], rate, acceleration) from the
        profile, or from the drum coordinate (rate held over the step)."""
        d = self.drive
        if d.profile is not None:
            length, rate, acc = self.profile_state(t)
            secant = (self._profile("length", t + h) - length) / h
            return length, secant, rate, acc
        mbs = self.built.mbs
        q = float(np.ravel(mbs.GetNodeOutput(self.reel_node, _OUT.Coordinates))[0])
        qd = float(np.ravel(mbs.GetNodeOutput(self.reel_node, _OUT.Coordinates_t))[0])
        return d.initial_length + q, qd, qd, self.acceleration

    def exit_tension(self, length: float, rate: float, r: np.ndarray, v: np.ndarray) -> float:
        """Tension of the segment leaving the reel [N] (the engine's law)."""
        d = self.drive
        delta, delta_v = r[1] - r[0], v[1] - v[0]
        span = float(np.linalg.norm(delta))
        span_rate = float(delta @ delta_v) / span
        stretch = span - float(d.rest_lengths(length)[0])
        k = float(d.stiffness(length)[0])
        pull = k * stretch + float(self.damping[0].Evaluate()) * (span_rate - rate / d.n_segments)
        return max(pull, 0.0) if stretch > 0.0 else 0.0

    def reel_force(self, t: float, length: float, rate: float, tension: float) -> float:
        """The reel law's force [N], or the exit tension a profile's reel must hold."""
        if self.drive.reel is None:
            return tension
        name = f"drive {self.drive.name!r} reel law"
        return call_real(name, self.drive.reel.force, t, t, length, rate, tension)

    def _profile(self, what: str, t: float) -> float:
        """The profile's ``what`` (length [m], rate [m/s] or acceleration [m/s^2]) at ``t``
        [s], through :func:`~webmbs.engine.callbacks.call_real`."""
        fn = getattr(self.drive.profile, what)
        return call_real(f"drive {self.drive.name!r} length profile ({what})", fn, t, t)

    def profile_state(self, t: float) -> tuple[float, float, float]:
        """(length [m], rate [m/s], acceleration [m/s^2]) of the profile at ``t`` [s]."""
        return tuple(self._profile(w, t) for w in ("length", "rate", "acceleration"))

    def step(self, t: float, h: float, r: np.ndarray, v: np.ndarray) -> str | None:
        """Update the drive at the start of the step [t, t + h] with the chain anchors'
        positions ``r`` [m] and velocities ``v`` [m/s] (N + 1, 3); a sentence if the run
        must stop."""
        d = self.drive
        length, secant, rate, acc = self.kinematics(t, h)
        reason = self._check_length(t, length, length + secant * h)
        if reason:
            return reason
        tension = self.exit_tension(length, rate, r, v)
        if d.reel is not None:
            acc = (tension - self.reel_force(t, length, rate, tension)) / d.reel.effective_mass
            self.built.mbs.SetLoadParameter(self.reel_load, "load", acc * d.reel.effective_mass)
        self.length, self.rate, self.acceleration = length, rate, acc
        self.variables["length"].SetValue(length)
        self.variables["rate"].SetValue(secant)
        self.variables["t0"].SetValue(t)
        masses = self.chain_masses(length)
        for var, c in zip(self.damping, self._damping(length, masses), strict=True):
            var.SetValue(float(c))
        flux = self.flux_forces(r, v, masses, rate, acc)
        for load, f in zip(self.flux_loads, flux, strict=True):
            self.built.mbs.SetLoadParameter(load, "loadVector", f.tolist())
        return None

    def _check_length(self, t: float, length: float, next_length: float) -> str | None:
        d = self.drive
        low = min(length, next_length)
        # a profile that ends at min_length may round just below it
        if low < d.min_length * (1.0 - 1e-12):
            what = "zero length" if low <= 0.0 else f"{low:.6g} m"
            return (
                f"drive {d.name!r}: the free length would fall to {what} in the step from "
                f"t = {t:.6g} s, below min_length = {d.min_length:.6g} m (the reel's "
                "'min_length'; the time step was chosen for the stiffest state at that length)"
            )
        if max(length, next_length) > d.stored_length * (1.0 + 1e-12):
            return (
                f"drive {d.name!r}: deployment past the stored tether length "
                f"{d.stored_length:.6g} m in the step from t = {t:.6g} s (the free length "
                f"would reach {max(length, next_length):.6g} m)"
            )
        return None

    def flux_forces(
        self, r: np.ndarray, v: np.ndarray, masses: np.ndarray, rate: float, acc: float
    ) -> np.ndarray:
        """Loads [N] of the streaming tether material on the chain anchors (module docstring)."""
        d = self.drive
        lam = d.mass_per_length
        out = np.zeros_like(r)
        if lam == 0.0 or (rate == 0.0 and acc == 0.0):
            return out
        n = d.n_segments
        s = np.arange(n + 1) / n
        s_b = (np.arange(n) + 0.5) / n
        e, u = d.tangents(r)
        # du/dt: the transverse part of the velocity difference across each node
        lo = np.concatenate([[0], np.arange(n)])
        hi = np.concatenate([np.arange(1, n + 1), [n]])
        dv = v[hi] - v[lo]
        dr = np.linalg.norm(r[hi] - r[lo], axis=1, keepdims=True)
        du = (dv - np.sum(dv * u, axis=1, keepdims=True) * u) / dr
        w = v + d.material_offset(r, rate, u)  # the stored cable moves with the reel
        w_b = 0.5 * (v[:-1] + v[1:]) + ((1.0 - s_b) * rate)[:, None] * e
        phi = (lam * rate * (1.0 - s_b))[:, None]
        out[1:] += phi * (w_b - w[1:])
        out[:-1] -= phi * (w_b - w[:-1])
        out[1:] -= (masses[1:] * (1.0 - s[1:]))[:, None] * (acc * u[1:] + rate * du[1:])
        return out

    def sample(self, t: float, r: np.ndarray, v: np.ndarray) -> DriveSample:
        """The drive's state at a sample time ``t`` [s]."""
        d = self.drive
        if d.profile is not None:
            length, rate, acc = self.profile_state(t)
        else:
            length, _, rate, _ = self.kinematics(t, 1.0)
            acc = self.acceleration
        tension = self.exit_tension(length, rate, r, v)
        return DriveSample(length, rate, acc, tension, self.reel_force(t, length, rate, tension))


def _segment_law(var: dict[str, Any], inv_n: float, gap: float, ea: float, damping: Any):
    """The symbolic force law of one chain segment (Exudyn's spring user-function form)."""

    def law(mbs, t, itemNumber, deltaL, deltaL_t, stiffness, damping_, force):
        seg = (var["length"] + var["rate"] * (t - var["t0"])) * inv_n
        stretch = deltaL - (seg + gap)
        k_now = ea / seg * (1.0 + gap / seg)
        relative_rate = deltaL_t - var["rate"] * inv_n
        pull = esym.max(k_now * stretch + damping * relative_rate, esym.Real(0.0))
        return esym.IfThenElse(stretch > 0, pull, esym.Real(0.0))

    return law


def add_drive(built: Any, network: PointMassNetwork, drive: LengthDrive) -> DriveRuntime:
    """Create a drive's Exudyn items (before Assemble); its laws go in after."""
    runtime = DriveRuntime(built, network, drive)
    runtime.add_items()
    return runtime


def anchor_kinematics(built: Any, network: PointMassNetwork) -> tuple[np.ndarray, np.ndarray]:
    """Current positions [m] and velocities [m/s] of every anchor (n_anchors, 3), in the
    simulation frame's coordinates."""
    mbs = built.mbs
    q = np.asarray(mbs.systemData.GetODE2Coordinates())
    qd = np.asarray(mbs.systemData.GetODE2Coordinates_t())
    r, v = built.reference + q[built.ode2_index], qd[built.ode2_index]
    if len(network.attachment_body):
        extra_r, extra_v = [], []
        for b, local in zip(network.attachment_body, network.attachments, strict=True):
            node = built.body_nodes[b]
            rot = np.reshape(mbs.GetNodeOutput(node, _OUT.RotationMatrix), (3, 3))
            arm = rot @ local
            omega = np.asarray(mbs.GetNodeOutput(node, _OUT.AngularVelocity))
            extra_r.append(np.asarray(mbs.GetNodeOutput(node, _OUT.Position)) + arm)
            extra_v.append(
                np.asarray(mbs.GetNodeOutput(node, _OUT.Velocity)) + np.cross(omega, arm)
            )
        r = np.concatenate([r, extra_r])
        v = np.concatenate([v, extra_v])
    return r, v


def current_masses(built: Any, network: PointMassNetwork) -> tuple[np.ndarray, np.ndarray]:
    """Node and body masses [kg] as the drives have set them (at their last step)."""
    nodes = network.masses.copy()
    bodies = np.array([b.mass for b in network.bodies])
    n = network.n_nodes
    for rt in built.drives:
        delta = rt.drive.mass_slope() * (rt.length - rt.drive.initial_length)
        for a, dm in zip(rt.drive.anchors, delta, strict=True):
            if a < n:
                nodes[a] += dm
            else:
                bodies[network.attachment_body[a - n]] += dm
    return nodes, bodies


def engine_masses(built: Any) -> tuple[np.ndarray, np.ndarray]:
    """Node and body masses [kg] read back from the Exudyn objects."""
    mbs = built.mbs
    nodes = np.array([mbs.GetObjectParameter(o, "mass") for o in built.mass_objects])
    bodies = np.array([mbs.GetObjectParameter(o, "mass") for o in built.body_objects])
    return nodes, bodies


def drive_hook(built: Any, network: PointMassNetwork):
    """The pre-step hook of all drives: lengths, masses and momentum loads."""
    mbs = built.mbs
    touched_nodes = sorted(
        {a for rt in built.drives for a in rt.drive.anchors if a < network.n_nodes}
    )
    touched_bodies = sorted(
        {
            int(network.attachment_body[a - network.n_nodes])
            for rt in built.drives
            for a in rt.drive.anchors
            if a >= network.n_nodes
        }
    )
    # reference coordinates of the touched bodies' nodes (their frame terms' loads use them)
    body_reference = {
        b: mbs.GetNodeParameter(built.body_nodes[b], "referenceCoordinates")[:3]
        for b in touched_bodies
        if built.body_frame_objects
    }

    held: list[np.ndarray] = []  # the masses last written (a held length moves none)

    def hook(t: float) -> str | None:
        r, v = anchor_kinematics(built, network)
        for rt in built.drives:
            reason = rt.step(
                t, built.step_size, r[list(rt.drive.anchors)], v[list(rt.drive.anchors)]
            )
            if reason:
                return reason
        nodes, bodies = current_masses(built, network)
        masses = np.concatenate([nodes, bodies])
        if held and np.array_equal(masses, held[0]):
            return None  # the same values again: nothing to write
        held[:] = [masses]
        _set_masses(built, nodes, bodies, touched_nodes, touched_bodies)
        if built.frame_objects:
            _set_node_frame_terms(built, nodes, touched_nodes)
        if built.body_frame_objects:
            _set_body_frame_terms(built, bodies, touched_bodies, body_reference)
        return None

    return hook


def _set_masses(
    built: Any,
    nodes: np.ndarray,
    bodies: np.ndarray,
    touched_nodes: list[int],
    touched_bodies: list[int],
) -> None:
    """The drives' node and body masses [kg] into the mass points, rigid bodies and their
    gravity connectors."""
    mbs, n_nodes = built.mbs, built.network.n_nodes
    for i in touched_nodes:
        mbs.SetObjectParameter(built.mass_objects[i], "mass", float(nodes[i]))
        if built.gravity_objects:
            mbs.SetObjectParameter(built.gravity_objects[i], "mass1", float(nodes[i]))
    for b in touched_bodies:
        mbs.SetObjectParameter(built.body_objects[b], "mass", float(bodies[b]))
        if built.gravity_objects:
            gravity = built.gravity_objects[n_nodes + b]
            mbs.SetObjectParameter(gravity, "mass1", float(bodies[b]))


def _set_matrices(mbs: Any, obj: int, stiffness: Any, damping: Any, load: list[float]) -> None:
    """A frame-term object's stiffness, damping and load."""
    mbs.SetObjectParameter(obj, "stiffnessMatrix", stiffness)
    mbs.SetObjectParameter(obj, "dampingMatrix", damping)
    mbs.SetObjectParameter(obj, "forceVector", load)


def _set_node_frame_terms(built: Any, nodes: np.ndarray, touched_nodes: list[int]) -> None:
    """The frame terms of the nodes whose masses [kg] the drives changed."""
    from webmbs.engine.frame_terms import frame_matrices

    for i in touched_nodes:
        stiffness, damping, load = frame_matrices(
            nodes[i : i + 1], built.reference[i : i + 1], built.frame
        )
        _set_matrices(built.mbs, built.frame_objects[i], stiffness, damping, load)


def _set_body_frame_terms(
    built: Any, bodies: np.ndarray, touched_bodies: list[int], body_reference: dict
) -> None:
    """The frame terms of the bodies whose masses [kg] the drives changed, about their
    nodes' reference coordinates ``body_reference`` [m]."""
    from webmbs.engine.frame_terms import body_frame_matrices

    for b in touched_bodies:
        stiffness, damping, load = body_frame_matrices(
            float(bodies[b]), body_reference[b], built.frame
        )
        _set_matrices(built.mbs, built.body_frame_objects[b], stiffness, damping, load)
