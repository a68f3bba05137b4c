"""Simulation: a model, a frame and solver settings, run in Exudyn, returning Results.

    sim = Simulation(system, frame="orbital")
    res = sim.run(orbits=3)
    res["psi"].values, res["tension"].values

The model only describes physics; the frame and the integrator have defaults
(:func:`webmbs.solver.default_solver`) that any argument overrides.
"""

from __future__ import annotations

import math
import warnings as _warnings
from collections.abc import Callable
from dataclasses import asdict
from typing import Any, Protocol

import numpy as np

from webmbs import engine
from webmbs import validators as v
from webmbs.accuracy import (
    Drift,
    TimeScales,
    check_robot_speeds,
    check_step,
    drift,
    energy_scale,
)
from webmbs.contact.model import Contact, check_contact_step, contact_solver
from webmbs.contact.series import contact_outputs
from webmbs.engine.callbacks import CallbackError
from webmbs.engine.checks import CHECK_STEPS, CHECK_STEPS_MOVING_MASS, Breaker, Monitor
from webmbs.environment.forces import environment_forces
from webmbs.environment.model import Environment
from webmbs.environment.series import environment_outputs
from webmbs.errors import AccuracyWarning, DivergenceError, InputError, SimulationError
from webmbs.exports.topology import network_topology
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import (
    FRAME_NAMES,
    CoRotatingFrame,
    InertialFrame,
    OrbitalFrame,
    lvlh_basis,
)
from webmbs.orbits.orbit import Orbit
from webmbs.results.files import jsonable, software_versions
from webmbs.results.outputs import (
    SegmentLaw,
    anchor_states,
    build_outputs,
    cut_segments,
    describe_network,
    segment_state,
)
from webmbs.results.series import Results
from webmbs.solver import NEAR_CIRCULAR, SolverSettings, default_solver


class Model(Protocol):
    """What a simulation needs of a model: an orbit and a point-mass network."""

    orbit: Orbit

    def network(self) -> PointMassNetwork: ...


class Simulation:
    """Run a model in Exudyn.

    Args:
        model: a model description (e.g. :class:`webmbs.TetherSystem`).
        frame: ``"orbital"`` (exact gravity in a frame rotating with the reference orbit,
            the default), ``"inertial"`` (Earth-centred inertial), or ``"hill"``
            (linearised Hill/Clohessy-Wiltshire field; near-circular orbits only).
        solver: integrator settings; default from :func:`webmbs.solver.default_solver`.
        samples_per_orbit: stored samples per reference orbit period, when ``solver`` is
            not given.
        break_overloaded: a segment whose tension passes its breaking force (material
            strength times area) at a sample breaks there and carries no load afterwards;
            the break times are in ``results.metadata["cut_times_s"]``. Checked at every
            sample, so the break time is known to one output interval.
        environment: perturbations beyond the point-mass Earth
            (:class:`webmbs.environment.Environment`: zonal gravity, drag, an
            electrodynamic tether, solar pressure), held over every step; their forces are
            in the results (``zonal_force_total``, ``environment_force``, ...). None (the
            default) or an empty environment: the run of the point-mass Earth, bit for bit.
        contact: nodes as spheres against rigid bodies' triangle meshes
            (:class:`webmbs.contact.Contact`; frames ``"orbital"`` and ``"hill"``, RK44, the
            default step made to resolve a bounce); its forces are in the results
            (``contact_force``, ``contact_count``, ...). None (the default): no contact.
    """

    def __init__(
        self,
        model: Model,
        frame: str = "orbital",
        solver: SolverSettings | None = None,
        samples_per_orbit: int = 200,
        break_overloaded: bool = True,
        environment: Environment | None = None,
        contact: Contact | None = None,
    ) -> None:
        self.break_overloaded = v.flag("break_overloaded", break_overloaded)
        v.one_of("frame", frame, FRAME_NAMES)
        if not hasattr(model, "network") or not isinstance(getattr(model, "orbit", None), Orbit):
            raise InputError(
                f"'model' must describe a model with an orbit and a network() method "
                f"(got {type(model).__name__})"
            )
        if solver is not None and not isinstance(solver, SolverSettings):
            raise InputError(
                f"'solver' must be a SolverSettings or None (got {type(solver).__name__})"
            )
        v.integer_at_least("samples_per_orbit", samples_per_orbit, 4)
        if frame == "hill" and model.orbit.eccentricity > 0.01:
            raise InputError(
                "frame 'hill' linearises gravity about a circular reference orbit and needs "
                f"eccentricity <= 0.01 (got {model.orbit.eccentricity!r}); use 'orbital'"
            )
        self.model = model
        self.network = model.network()
        r_c, v_c = self._frame_state()
        if frame == "inertial":
            self.frame: InertialFrame | OrbitalFrame = InertialFrame(mu=self.network.mu)
        else:
            self.frame = OrbitalFrame.for_state(r_c, v_c, self.network.mu, linear=frame == "hill")
        self.time_scales = TimeScales.of(
            self.network, model.orbit.mean_motion, model.orbit.eccentricity
        )
        self.solver = solver or default_solver(
            self.network.highest_axial_frequency(),
            model.orbit.period,
            frame,
            samples_per_orbit,
            model.orbit.eccentricity,
            coupling_frequency=self.network.reel_frequency(),
        )
        if self.solver.co_rotation_rate is not None and frame != "orbital":
            raise InputError(
                f"co-rotation ('co_rotation_rate') needs frame 'orbital' (got {frame!r})"
            )
        self.environment = environment
        self.environment_forces = environment_forces(environment, self.network, model, frame)
        self.contact = self._check_contact(contact, frame, solver is None)

    def _check_contact(self, contact: Any, frame: str, default_solver: bool) -> Contact | None:
        """``contact`` checked against the model and frame; the default solver made fit
        for it (:func:`webmbs.contact.model.contact_solver`); sets ``contact_frequency``,
        the highest contact frequency [rad/s] (None without contact)."""
        self.contact_frequency: float | None = None
        if contact is None:
            return None
        if not isinstance(contact, Contact):
            raise InputError(f"'contact' must be a Contact or None (got {type(contact).__name__})")
        if frame == "inertial":
            raise InputError(
                "contact needs coordinates near the bodies: frame 'orbital' or 'hill' (got "
                "'inertial', whose coordinates are the orbit's radius)"
            )
        self.contact_frequency = contact.frequency(self.network)
        if default_solver:
            self.solver = contact_solver(self.solver, self.contact_frequency)
        check_contact_step(self.solver, self.contact_frequency)
        return contact

    @property
    def acceleration(self) -> np.ndarray | None:
        """The environment's uniform acceleration field [m/s^2], or None."""
        field = None if self.environment is None else self.environment.acceleration
        return None if field is None else np.array(field.vector)

    @property
    def engine_frame(self) -> InertialFrame | OrbitalFrame | CoRotatingFrame:
        """The coordinates Exudyn integrates in: the simulation's frame, or the co-rotating
        coordinates of ``solver.co_rotation_rate`` (the engine reports its samples in the
        simulation's frame either way)."""
        rate = self.solver.co_rotation_rate
        if rate is None:
            return self.frame
        return CoRotatingFrame.about(self.frame, np.array(self.solver.co_rotation_axis), rate)

    def _frame_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The inertial state whose orbital frame the run uses: the model's
        ``frame_state()`` if it has one (a :class:`~webmbs.contact.scene.Scene`: its
        orbit's point), else the centre of mass's."""
        state = getattr(self.model, "frame_state", None)
        return self._com_state() if state is None else state()

    def _com_state(self) -> tuple[np.ndarray, np.ndarray]:
        net = self.network
        total = net.total_mass
        r = net.masses @ net.positions + sum(b.mass * b.position for b in net.bodies)
        v = net.masses @ net.velocities + sum(b.mass * b.velocity for b in net.bodies)
        # a robot starts on the first node of its path, moving with it
        r = r + sum(rb.mass * net.positions[rb.path[0]] for rb in net.robots)
        v = v + sum(rb.mass * net.velocities[rb.path[0]] for rb in net.robots)
        return r / total, v / total

    @property
    def orbit_period(self) -> float:
        """Period of the centre of mass's initial osculating orbit [s]."""
        return self.model.orbit.period

    def run(
        self,
        duration: float | None = None,
        *,
        orbits: float | None = None,
        raise_on_failure: bool = True,
        progress: Callable[[float, float], None] | None = None,
        stop_when: Callable[[float, np.ndarray], str | None] | None = None,
    ) -> Results:
        """Integrate for ``duration`` [s] or a number of ``orbits``.

        A run that diverges, over-stretches a segment or reaches the central body's surface
        stops there; with ``raise_on_failure`` it raises
        :class:`~webmbs.errors.SimulationError` (:class:`~webmbs.errors.DivergenceError` for a
        blow-up) whose ``partial`` holds the results so far,
        otherwise it returns them with ``status`` saying why it stopped.

        ``progress(t, duration)`` [s], if given, is called after every stored sample (the
        command line's progress bar).

        ``stop_when(t, positions)``, if given, is called with the time [s] and the node
        positions [m], shape (n, 3), in the simulation's frame at every check of the state
        (every sample, and between samples far apart); a sentence it returns ends the run
        there, with that state stored and ``status`` "stopped at t = ... s: <sentence>"
        (not complete, never raised: a criterion met, e.g. a stability verdict reached;
        :class:`webmbs.web.OffsetWatch`).
        """
        if (duration is None) == (orbits is None):
            raise InputError(
                f"give exactly one of 'duration' [s] or 'orbits' (got duration={duration!r}, "
                f"orbits={orbits!r})"
            )
        if orbits is not None:
            duration = v.positive("orbits", orbits) * self.orbit_period
        duration = v.positive("duration", duration, "s")
        if stop_when is not None and not callable(stop_when):
            raise InputError(f"'stop_when' must be a function or None (got {stop_when!r})")
        warnings = self._preflight(duration)
        built = engine.build(
            self.network,
            self.engine_frame,
            thread_law=self.solver.engine_thread_law,
            environment=self.environment_forces,
            contact=self.contact,
            acceleration=self.acceleration,
        )
        monitor = self._monitor(built, warnings)
        user_stop = None if stop_when is None else _UserStop(monitor, stop_when)
        monitor = _with_progress(user_stop or monitor, progress, duration)
        try:
            traj = engine.integrate(
                built,
                self.solver,
                duration,
                monitor,
                self.network.cuts,
                self._breaker(built),
                watch=self._needs_watch(warnings),
            )
        finally:
            built.release()  # the next run in this process gets a clean heap
        results = self._results(traj, warnings)
        if traj.failure is not None:  # a user law failed: always an error, with its cause
            raise SimulationError(f"simulation {results.status}", partial=results) from (
                traj.failure.__cause__ or traj.failure
            )
        stopped_by_user = user_stop is not None and user_stop.fired
        if not results.complete and raise_on_failure and not stopped_by_user:
            error = DivergenceError if results.metadata["diverged"] else SimulationError
            raise error(f"simulation {results.status}", partial=results)
        return results

    def _preflight(self, duration: float) -> list[str]:
        """Refuse a step that cannot resolve the model (:func:`webmbs.accuracy.check_step`)
        and collect the warnings of a marginal one, and of events past the run's end."""
        found = check_step(self.solver, self.time_scales)
        found += check_robot_speeds(self.solver, self.network)
        if self.contact is not None:
            found += check_contact_step(self.solver, self.contact_frequency)
        for cut in self.network.cuts:
            if cut.time is not None and cut.time > duration:
                found.append(
                    f"{cut.name} at t = {cut.time:.6g} s is after the run's end "
                    f"({duration:.6g} s): it will not happen in this run"
                )
        for text in found:
            _warnings.warn(text, AccuracyWarning, stacklevel=3)
        return found

    def _needs_watch(self, warnings: list[str]) -> int:
        """Steps between an RK44 run's checks between samples (0: none): every
        ``CHECK_STEPS`` when its step may be past RK44's stability, every
        ``CHECK_STEPS_MOVING_MASS`` when its masses move (drives, robots), the ways a run
        can go unstable after a stable start; constant springs and masses keep the start's
        stability."""
        if any("RK44's stability" in w for w in warnings):
            return CHECK_STEPS
        net = self.network
        return CHECK_STEPS_MOVING_MASS if net.drives or net.robots else 0

    def _conservation(self, traj: engine.Trajectory, entries: dict) -> Drift | None:
        """The Jacobi integral's (circular reference orbit) or the energy's drift per orbit
        over a complete, unforced run (no motors, drives, robots, cuts or environment; not in
        the Hill frame, whose linearised field conserves another integral), else None."""
        net = self.network
        if self.frame.name == "hill" or net.torques or net.drives or net.robots:
            return None
        if self.environment_forces is not None or self.acceleration is not None:
            return None  # forced: drag, EDT, SRP and a uniform field do work
        if self.contact is not None:  # the contact springs' energy is not in the sum
            return None
        if traj.cut_times or len(traj.time) < 3 or traj.status != "complete":
            return None
        circular = self.model.orbit.eccentricity <= NEAR_CIRCULAR
        quantity = "jacobi" if circular else "energy"
        n = self.model.orbit.mean_motion
        scale = energy_scale(net, self.time_scales, n)
        return drift(
            traj.time, entries[quantity][0], quantity, scale, self.orbit_period, traj.steps
        )

    def _live_law(self, built: Any) -> Any:
        """The segments' law now (rest lengths follow the length drives)."""
        if not self.network.drives:
            return SegmentLaw.of(self.network)
        nodes, bodies = engine.current_masses(built, self.network)
        lengths = {rt.drive.name: np.array([rt.length]) for rt in built.drives}
        rates = {rt.drive.name: np.array([rt.rate]) for rt in built.drives}
        return SegmentLaw.of(self.network, lengths, rates, nodes[None], bodies[None])

    def _monitor(self, built: Any, warnings: list[str]) -> Monitor:
        """The run's checks at its samples and between them: over-stretch (a blow-up), the
        central body's surface, and the breaking-strain warning (appended to ``warnings``)."""
        net = self.network
        note_breaking_strain = self._breaking_strain_note(warnings)
        frame = self.frame
        limit = 1.0 + self.solver.max_strain
        body_radius = self.model.orbit.body.radius
        i, j = net.segments[:, 0], net.segments[:, 1]

        def monitor(
            t: float, q: np.ndarray, qd: np.ndarray, bodies: dict, cut_times: dict
        ) -> engine.Stop | None:
            if net.n_segments:
                anchors, _ = anchor_states(net, q[None], qd[None], bodies)
                rest = np.broadcast_to(self._live_law(built).rest_lengths, (1, net.n_segments))
                ratio = np.linalg.norm(anchors[0, j] - anchors[0, i], axis=-1) / rest[0]
                for segments, _ in cut_segments(net, cut_times):
                    ratio[segments] = 0.0  # a released or broken segment may part freely
                worst = int(np.argmax(ratio))
                note_breaking_strain(t, ratio)
                if ratio[worst] > limit:
                    return engine.Stop(
                        f"segment {worst} stretched to {ratio[worst]:.3g} times its rest "
                        f"length (limit 1 + max_strain = {limit:.3g}): the run diverged",
                        diverged=True,
                    )
            r, _ = frame.to_inertial(np.array([t]), q[None], qd[None])
            lowest = float(np.min(np.linalg.norm(r[0], axis=-1)))
            if lowest < body_radius:
                return engine.Stop(
                    f"a node reached the central body's surface (radius {lowest:.6g} m)"
                )
            return None

        return monitor

    def _breaking_strain_note(self, warnings: list[str]) -> Callable[[float, np.ndarray], None]:
        """Without ``break_overloaded``: a function of (t [s], segment stretch ratios) that
        warns, once a run, when a segment of known strength passes its breaking strain
        (strength times area over E A), appending to ``warnings``: the unbreakable linear
        thread is no longer the material. With it, a function that does nothing."""
        net = self.network
        breaking = net.strengths * net.areas / (net.stiffness * net.rest_lengths)
        known = np.isfinite(breaking)
        noted: list[bool] = []

        def note(t: float, ratio: np.ndarray) -> None:
            if self.break_overloaded or noted or not known.any():
                return
            over = known & (ratio > 1.0 + breaking)
            if over.any():
                k = int(np.flatnonzero(over)[0])
                text = (
                    f"segment {k} passed its breaking strain {breaking[k]:.3g} at t = {t:.6g} "
                    f"s (strain {ratio[k] - 1.0:.3g}) with break_overloaded=False: beyond it "
                    "the linear thread is not the material"
                )
                _warnings.warn(text, AccuracyWarning, stacklevel=2)
                warnings.append(text)
                noted.append(True)

        return note

    def _breaker(self, built: Any) -> Breaker | None:
        """Segments whose tension passed their breaking force (material strength times
        area) at a sample break there: they carry no load afterwards. None if no segment
        has a known strength."""
        net = self.network
        breaking = net.strengths * net.areas
        if not self.break_overloaded or not np.any(np.isfinite(breaking)):
            return None

        def breaker(
            t: float, q: np.ndarray, qd: np.ndarray, bodies: dict, cut_times: dict
        ) -> list[int]:
            anchors, anchors_v = anchor_states(net, q[None], qd[None], bodies)
            _, _, tension = segment_state(net, anchors, anchors_v, self._live_law(built))
            over = np.isfinite(breaking) & (tension[0] > breaking)
            for segments, _ in cut_segments(net, cut_times):
                over[segments] = False
            return [int(k) for k in np.nonzero(over)[0]]

        return breaker

    def _com_offset(self, time: np.ndarray, entries: dict) -> tuple:
        """The centre of mass's offset from the reference orbit (the two-body orbit of its
        initial state) in that orbit's LVLH axes (radial, along-track, normal) [m]."""
        ref_r, ref_v = self.model.orbit.state_at(time)
        ref_r, ref_v = np.atleast_2d(ref_r), np.atleast_2d(ref_v)
        basis = lvlh_basis(ref_r, ref_v)
        offset = np.einsum("tki,tk->ti", basis, entries["com_position"][0] - ref_r)
        return (
            offset,
            "m",
            "centre of mass minus the two-body reference orbit of its initial state, in the "
            "reference's LVLH axes (radial, along-track, normal)",
            ("time", "xyz"),
        )

    def _results(self, traj: engine.Trajectory, warnings: list[str]) -> Results:
        """The labelled results of ``traj``, with the run's metadata and ``warnings`` (and
        the drift warning of an unforced run whose conserved quantity drifts)."""
        entries = self._entries(traj)
        metadata = self._metadata(traj)
        warnings = list(warnings)
        conservation = self._conservation(traj, entries)
        metadata["conservation"] = None if conservation is None else asdict(conservation)
        if conservation is not None and abs(conservation.per_orbit) > conservation.bound:
            gain = conservation.per_orbit > 0.0
            if gain or not np.any(self.network.damping > 0.0):
                text = (
                    f"the {conservation.quantity} of this unforced run drifts by "
                    f"{conservation.per_orbit:.3g} of its scale ({conservation.scale:.3g} J) "
                    f"per orbit, above the bound {conservation.bound:.3g}: the step may be "
                    "too large for the motion"
                )
                _warnings.warn(text, AccuracyWarning, stacklevel=3)
                warnings.append(text)
        metadata["warnings"] = warnings
        metadata["interrupted"] = traj.interrupted
        return Results.from_arrays(traj.time, entries, metadata, traj.status)

    def _entries(self, traj: engine.Trajectory) -> dict:
        """The output series of ``traj`` (:func:`webmbs.results.outputs.build_outputs`), the
        centre of mass's offset and the model's extra outputs."""
        r, vel = self.frame.to_inertial(traj.time, traj.positions, traj.velocities)
        orbit = self.model.orbit
        reference_rate = (
            self.frame.mean_motion if isinstance(self.frame, OrbitalFrame) else orbit.mean_motion
        )
        r_c, v_c = self._com_state()
        entries = build_outputs(
            self.network,
            traj.time,
            r,
            vel,
            traj.positions,
            traj.velocities,
            self.frame,
            reference_rate=reference_rate,
            plane_basis=lvlh_basis(r_c, v_c),
            theta0=orbit.arg_perigee + orbit.true_anomaly,
            bodies=traj.bodies,
            torques=traj.torques,
            cut_times=traj.cut_times,
            drives=traj.drives,
            masses=traj.masses,
            body_masses=traj.body_masses,
        )
        entries = {**entries, "com_offset": self._com_offset(traj.time, entries)}
        if traj.contact_forces is not None:
            entries = {**entries, **contact_outputs(traj, self.network)}
        if self.environment_forces is not None:
            bodies = self.frame.bodies_to_inertial(traj.time, traj.bodies)
            entries = {
                **entries,
                **environment_outputs(
                    self.environment_forces, self.frame, traj.time, r, vel, bodies
                ),
            }
        extra = getattr(self.model, "extra_outputs", None)
        if extra is not None:
            entries = {**entries, **extra(self.network, traj.time, entries)}
        return entries

    def _metadata(self, traj: engine.Trajectory) -> dict[str, Any]:
        """What the results record of the model, the solver and the run."""
        metadata: dict[str, Any] = {
            "model": type(self.model).__name__,
            "model_description": repr(self.model),
            "parameters": jsonable(self.model),
            "units": "SI: m, kg, s, N, rad (parameters and series)",
            "versions": software_versions(),
            "frame": self.frame.name,
            "solver": asdict(self.solver),
            "steps": traj.steps,
            "newton_iterations": traj.newton_iterations,
            "wall_time_s": traj.wall_time,
            "orbit_period_s": self.orbit_period,
            "network": describe_network(self.network),
            "topology": network_topology(self.network),
            "cut_times_s": dict(traj.cut_times),
            "diverged": traj.diverged,
            "environment": None if self.environment is None else jsonable(self.environment),
            "contact": None if self.contact is None else _contact_summary(self.contact),
        }
        if not math.isfinite(traj.wall_time):
            metadata["wall_time_s"] = None
        return metadata


def _contact_summary(contact: Contact) -> dict[str, Any]:
    """What the metadata record of a contact: its law, its meshes' sizes (``shapes``: faces
    by body name, ``fixed``: faces of each fixed mesh) and the meshes themselves, so that
    the exports draw them from a results file alone: ``meshes`` by body name and
    ``fixed_meshes`` in order, each ``{"name", "vertices" [m] (v, 3), "faces" (f, 3)}``
    (body axes about the centre of mass; for a fixed mesh the simulation frame's
    coordinates)."""

    def geometry(mesh: Any) -> dict[str, Any]:
        return {"name": mesh.name, "vertices": mesh.vertices.tolist(), "faces": mesh.faces.tolist()}

    return {
        "radius_m": contact.radius,
        "stiffness_n_per_m": contact.stiffness,
        "damping_n_s_per_m": contact.damping,
        "friction": contact.friction,
        "friction_zone_m_per_s": contact.friction_zone,
        "nodes": None if contact.nodes is None else list(contact.nodes),
        "shapes": {name: len(mesh.faces) for name, mesh in contact.shapes},
        "fixed": [len(mesh.faces) for mesh in contact.fixed],
        "meshes": {name: geometry(mesh) for name, mesh in contact.shapes},
        "fixed_meshes": [geometry(mesh) for mesh in contact.fixed],
    }


class _UserStop:
    """A run's monitor, then ``stop_when(t, positions)``: a sentence ends the run with the
    state kept (``engine.Stop(keep=True)``) and sets ``fired``; a failing callback raises
    :class:`~webmbs.engine.callbacks.CallbackError`."""

    def __init__(self, monitor: Monitor, stop_when: Callable[[float, np.ndarray], Any]) -> None:
        self.monitor, self.stop_when, self.fired = monitor, stop_when, False

    def __call__(self, t: float, q: np.ndarray, *state: Any) -> engine.Stop | None:
        stop = self.monitor(t, q, *state)
        if stop is not None:
            return stop
        try:
            reason = self.stop_when(t, q)
        except Exception as exc:
            raise CallbackError("the stop_when callback", t, exc) from exc
        if reason is None:
            return None
        self.fired = True
        return engine.Stop(str(reason), keep=True)


def _with_progress(
    monitor: Monitor, progress: Callable[[float, float], None] | None, duration: float
) -> Monitor:
    """``monitor``, calling ``progress(t, duration)`` [s] first at every check (a failing
    progress callback raises :class:`~webmbs.engine.callbacks.CallbackError`)."""
    if progress is None:
        return monitor

    def with_progress(t: float, *state: Any) -> engine.Stop | None:
        try:
            progress(t, duration)
        except Exception as exc:
            raise CallbackError("the progress callback", t, exc) from exc
        return monitor(t, *state)

    return with_progress
