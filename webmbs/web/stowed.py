"""A web launched stowed and opened by spin: corner tethers paid out from a spinning hub.

``StowedWeb(orbit, mesh, spin_rate, stow_radius, payout, ...)`` is the deployment of the
flown webs (Furoshiki 2006, Suaineadh 2012): at t = 0 the net is a compact bundle at the hub,
every node at ``stow_radius / L`` of its open position (``L`` the hub-to-corner distance of
the open web), so every thread is slack; the whole spins as a rigid body at ``spin_rate``
about the web's normal. The mesh's "ties" (the threads from the hub node to the corners,
``square_web(..., corner_tethers=True)``) are the corner tethers: each is a
:class:`~webmbs.model.network.LengthDrive` of one segment from the hub (the reel) to its
corner satellite, starting at ``stow_radius`` and paid out to ``L``, the tie's rest length
in the open web (nothing extra), by ``payout``:

- a commanded length, any profile of :mod:`webmbs.model.profiles` that starts at
  ``stow_radius`` and ends at ``L`` (:meth:`StowedWeb.quintic_payout` builds the smooth
  one), or
- a reel with inertia: a :class:`~webmbs.model.deployment.ReelDrum` (a brake
  :class:`~webmbs.model.deployment.ViscousBrake` or a
  :class:`~webmbs.model.deployment.TensionCommand`) that the centrifugal pull pays out. The
  engine stops a run whose reel passes its stored length, so the drum is wrapped in a
  :class:`ReelEndStop`: within ``stop_length`` of ``L`` it brakes the drum uniformly to
  rest at ``L`` and then locks it there.

Masses are those of :class:`~webmbs.web.WebSystem` (threads lumped half-and-half, corner
satellites, the hub's point mass on the hub node), with the part of every tie still on the
reel riding on the hub; the drives move it out as the ties pay out, so the total is constant.
With the tie forces central on the hub, the corners' angular momentum is conserved and the
spin falls as ``H0 / I(t)``: :attr:`StowedWeb.open_spin_rate` is the rate of the open web.

Left out: threads pass through each other and through the hub (no self-contact, no
folding pattern: the bundle is the open net scaled down), the hub is a point (no inertia of
its own, so all the angular momentum starts in the bundle), and every node stays in the
web's plane unless gravity moves it out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.deployment import ReelDrum
from webmbs.model.network import LengthDrive, PointMassNetwork, segment_damping
from webmbs.model.profiles import QuinticLength
from webmbs.orbits.orbit import Orbit
from webmbs.solver import REEL_STEP_FACTOR, SolverSettings
from webmbs.web import inputs
from webmbs.web.equilibrium import WebEquilibrium
from webmbs.web.hub import corner_ties
from webmbs.web.mesh import WebMesh
from webmbs.web.solvers import implicit_settings
from webmbs.web.system import WebSystem

OPEN_FRACTION = 0.999  # a tie counts as paid out at this fraction of its full length [-]


@dataclass(frozen=True)
class ReelEndStop:
    """A reel drum whose payout ends at ``final_length``: the drum's own law (a brake or
    a tension command) until ``stop_length`` before the end, then a uniform deceleration to
    rest at ``final_length``, then locked there (a critically damped hold about it).

    In the stop zone, while paying out, the force is the larger of the drum law's and
    ``T + m v^2 / (2 gap)`` (``m`` the drum's effective mass, ``v`` the payout rate,
    ``gap`` what is left), which stops the drum where the tie is full; once within
    ``1e-6 final_length`` of it the force is ``T + m (2 v / tau + (l - final_length) /
    tau^2)``, ``tau = lock_time``. The engine couples a drum once per step, so the step has
    to be well below ``lock_time`` (:meth:`StowedWeb.solver` keeps it under a quarter).

    Args:
        drum: the reel drum and its law.
        final_length: free length where the payout ends [m], > 0.
        stop_length: length of the stop zone before it [m], > 0.
        lock_time: time constant of the hold [s], > 0.
    """

    drum: ReelDrum
    final_length: float
    stop_length: float
    lock_time: float = 0.05

    def __post_init__(self) -> None:
        if not isinstance(self.drum, ReelDrum):
            raise InputError(f"'drum' must be a ReelDrum (got {type(self.drum).__name__})")
        v.positive("final_length", self.final_length, "m")
        v.positive("stop_length", self.stop_length, "m")
        v.positive("lock_time", self.lock_time, "s")

    @property
    def effective_mass(self) -> float:
        """The drum's inertia over its radius squared [kg]."""
        return self.drum.effective_mass

    def force(self, t: float, length: float, rate: float, tension: float) -> float:
        """The reel's force on the tie [N] at free length ``length`` [m], payout rate
        ``rate`` [m/s] and exit tension ``tension`` [N]."""
        gap = self.final_length - length
        mass = self.effective_mass
        if gap <= 1e-6 * self.final_length:
            tau = self.lock_time
            return tension + mass * (2.0 * rate / tau - gap / tau**2)
        own = self.drum.force(t, length, rate, tension)
        if gap >= self.stop_length or rate <= 0.0:
            return own
        return max(own, tension + mass * rate * rate / (2.0 * gap))


@dataclass(frozen=True)
class StowedWeb:
    """A web stowed at its hub and opened by paying out its corner tethers while it spins.

    Args:
        orbit: the osculating orbit of the centre of mass at t = 0.
        mesh: the open net (:class:`~webmbs.web.WebMesh`) with a hub node and one tie (a
            thread from the hub node to the corner) per corner, all of one length ``L``
            (``square_web(..., corner_tethers=True)``); the ties are the corner tethers.
        spin_rate: initial rate of the stowed bundle about the web's normal relative to the
            LVLH frame [rad/s], non-zero, either sign (as :class:`WebSystem`'s).
        stow_radius: the corners' distance from the hub at t = 0, the ties' initial free
            length [m], 0 < stow_radius < L; every node starts at ``stow_radius / L`` of its
            open position.
        payout: how the ties pay out: a length profile (``length(t)``, ``rate(t)``,
            ``acceleration(t)``) from ``stow_radius`` to ``L`` (one that pays out past ``L``
            stops the run there, as a reel does past its stored length), a
            :class:`~webmbs.model.deployment.ReelDrum` (wrapped in a :class:`ReelEndStop`
            at ``L``) or a :class:`ReelEndStop` ending at ``L``.
        corner_masses: corner satellites [kg], >= 0: one number or one per corner.
        hub_mass: the hub's point mass on the hub node [kg], >= 0.
        normal: the web's normal in LVLH components [-]; default the orbit normal.
        damping_ratio: axial damping ratio of every thread and tie, >= 0 [-].
        initial_rate: a reel's payout rate at t = 0 [m/s], >= 0 (the bundle then expands
            uniformly at that rate at the corners); 0 with a profile (it sets its own).
        stop_length: a drum's stop zone before ``L`` [m], > 0; default ``L / 10``.
        lock_time: a drum's hold time constant at ``L`` [s], > 0.
    """

    orbit: Orbit
    mesh: WebMesh
    spin_rate: float
    stow_radius: float
    payout: Any
    corner_masses: float | tuple[float, ...] = 0.0
    hub_mass: float = 0.0
    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)
    damping_ratio: float = 0.0
    initial_rate: float = 0.0
    stop_length: float | None = None
    lock_time: float = 0.05

    OPEN_FRACTION: ClassVar[float] = OPEN_FRACTION

    def __post_init__(self) -> None:
        inputs.check_orbit_and_mesh(self.orbit, self.mesh)
        self._keep("spin_rate", inputs.spin_rate(self.spin_rate))
        if self.spin_rate == 0.0:
            raise InputError(
                "'spin_rate' must be non-zero [rad/s]: the spin is what opens the web (got 0.0)"
            )
        length = tie_length(self.mesh)
        radius = v.positive("stow_radius", self.stow_radius, "m")
        if radius >= length:
            raise InputError(
                f"'stow_radius' must be < the ties' full length {length!r} [m] (got {radius!r})"
            )
        self._keep("stow_radius", radius)
        web = self.open_web()  # checks corner_masses, hub_mass, normal and damping_ratio
        for name in ("corner_masses", "hub_mass", "normal", "damping_ratio"):
            self._keep(name, getattr(web, name))
        self._keep("initial_rate", v.non_negative("initial_rate", self.initial_rate, "m/s"))
        stop = 0.1 * length if self.stop_length is None else self.stop_length
        self._keep("stop_length", v.positive("stop_length", stop, "m"))
        self._keep("lock_time", v.positive("lock_time", self.lock_time, "s"))
        self._keep("payout", self._checked_payout(self.payout))

    def _keep(self, name: str, value: Any) -> None:
        """Store a checked value on the frozen record."""
        object.__setattr__(self, name, value)

    def _checked_payout(self, payout: Any) -> Any:
        """The payout law: a profile from stow_radius to L, or a reel ending at L."""
        length = self.full_length
        if isinstance(payout, ReelDrum):
            payout = ReelEndStop(payout, length, self.stop_length, self.lock_time)
        if isinstance(payout, ReelEndStop):
            if not math.isclose(payout.final_length, length, rel_tol=1e-9):
                raise InputError(
                    f"'payout' must end at the ties' full length {length!r} [m] (got a "
                    f"ReelEndStop with final_length={payout.final_length!r})"
                )
            return payout
        if not all(callable(getattr(payout, m, None)) for m in ("length", "rate", "acceleration")):
            raise InputError(
                "'payout' must be a length profile (length(t), rate(t), acceleration(t)), a "
                f"ReelDrum or a ReelEndStop (got {type(payout).__name__})"
            )
        if self.initial_rate != 0.0:
            raise InputError(
                "'initial_rate' applies to a reel; a profile sets its own rate (got "
                f"initial_rate={self.initial_rate!r} m/s)"
            )
        start = v.callback_value("the payout's length(0)", payout.length, 0.0, unit="m")
        if not math.isclose(start, self.stow_radius, rel_tol=1e-9):
            raise InputError(
                f"'payout' must start at stow_radius = {self.stow_radius!r} [m] (got "
                f"length(0) = {start!r})"
            )
        end = getattr(payout, "length_end", None)
        if end is not None and not math.isclose(end, length, rel_tol=1e-9):
            raise InputError(
                f"'payout' must end at the ties' full length {length!r} [m] (got "
                f"length_end = {end!r})"
            )
        return payout

    # -- derived quantities ------------------------------------------------------------------

    @staticmethod
    def tie_length(mesh: WebMesh) -> float:
        """The ties' full length of ``mesh``, its hub-to-corner distance [m]
        (:func:`tie_length`): where a deploying profile ends."""
        return tie_length(mesh)

    @property
    def full_length(self) -> float:
        """The ties' length in the open web, the hub-to-corner distance [m]."""
        return tie_length(self.mesh)

    @property
    def ties(self) -> np.ndarray:
        """Thread indices of the corner tethers, in ``mesh.corners`` order."""
        return _ties_by_corner(self.mesh)

    @property
    def web_threads(self) -> np.ndarray:
        """Thread indices of the net proper (every thread but the ties)."""
        return np.setdiff1d(np.arange(self.mesh.n_threads), self.ties)

    @property
    def uses_reel(self) -> bool:
        """True if the ties pay out from a reel with inertia (not a profile)."""
        return isinstance(self.payout, ReelEndStop)

    def open_web(self, spin_rate: float | None = None) -> WebSystem:
        """The open web as a :class:`WebSystem` (same masses, orbit and normal) spinning at
        ``spin_rate`` relative to LVLH [rad/s]; default this record's initial rate."""
        return WebSystem(
            self.orbit,
            self.mesh,
            self.spin_rate if spin_rate is None else spin_rate,
            corner_masses=self.corner_masses,
            hub_mass=self.hub_mass,
            normal=self.normal,
            damping_ratio=self.damping_ratio,
        )

    @property
    def inertial_spin_rate(self) -> float:
        """The bundle's inertial spin at t = 0, spin_rate + n_orb (n . z) [rad/s]."""
        return self.open_web().inertial_spin_rate

    def stowed_masses(self) -> np.ndarray:
        """Node masses at t = 0 [kg]: the open web's, with each tie's stowed part
        ``lambda (L - stow_radius)`` on the hub instead of half its mass on the corner."""
        masses = self.open_web().node_masses()
        lam = self.mesh.thread_mass[self.ties] / self.full_length
        moved = 0.5 * lam * (self.full_length - self.stow_radius)
        masses[list(self.mesh.corners)] -= moved
        masses[self.mesh.hub] += moved.sum()
        return masses

    def stowed_positions(self) -> np.ndarray:
        """Node positions at t = 0 in the web's axes about the centre of mass [m], (n, 3)."""
        local = np.array(self.mesh.positions) * (self.stow_radius / self.full_length)
        masses = self.stowed_masses()
        return local - masses @ local / masses.sum()

    def stowed_inertia(self) -> float:
        """Moment of inertia of the bundle about the normal through the centre of mass at
        t = 0 [kg m^2]."""
        local = self.stowed_positions()
        return float(self.stowed_masses() @ (local[:, :2] ** 2).sum(axis=1))

    @property
    def angular_momentum(self) -> float:
        """The spin angular momentum about the normal, I_0 omega_0 [kg m^2/s]."""
        return self.stowed_inertia() * self.inertial_spin_rate

    @property
    def open_spin_rate(self) -> float:
        """The inertial spin of the open web at its rest shape, H0 / I_open [rad/s]
        (angular momentum conserved; gravity gradient left out)."""
        return self.angular_momentum / self.open_web().spin_inertia()

    def open_equilibrium(self, omega: float | None = None) -> WebEquilibrium:
        """The centrifugal equilibrium of the open web at inertial rate ``omega`` [rad/s]
        (default :attr:`open_spin_rate`), hub held (:meth:`WebSystem.equilibrium`)."""
        rate = self.open_spin_rate if omega is None else omega
        orbital = self.open_web().orbital_rate * self.normal[2]
        return self.open_web(rate - orbital).equilibrium()

    def quintic_payout(self, duration: float, t_start: float = 0.0) -> QuinticLength:
        """A smooth commanded payout from ``stow_radius`` to the full length over
        ``duration`` [s] from ``t_start`` [s] (zero rate and acceleration at both ends)."""
        v.positive("duration", duration, "s")
        start = v.non_negative("t_start", t_start, "s")
        return QuinticLength(self.stow_radius, self.full_length, start, start + duration)

    # -- discretisation ----------------------------------------------------------------------

    def network(self) -> PointMassNetwork:
        """The stowed bundle as a point-mass network, centre of mass on the orbit."""
        mesh = self.mesh
        masses = self.stowed_masses()
        local = self.stowed_positions()
        web = self.open_web()
        axes = web.plane_basis()
        r_c, v_c = (np.asarray(x, dtype=float) for x in self.orbit.state())
        offsets = local @ axes.T
        expansion = self._start_rate() / self.stow_radius * offsets
        rel_v = np.cross(self.inertial_spin_rate * axes[:, 2], offsets) + expansion
        rel_v -= masses @ rel_v / masses.sum()
        rest = np.array(mesh.rest_lengths, dtype=float)
        rest[self.ties] = self.stow_radius
        k = mesh.axial_stiffness / rest
        i, j = mesh.threads[:, 0], mesh.threads[:, 1]
        return PointMassNetwork(
            masses=masses,
            positions=r_c + offsets,
            velocities=v_c + rel_v,
            segments=mesh.threads,
            rest_lengths=rest,
            stiffness=k,
            damping=segment_damping(k, masses[i], masses[j], self.damping_ratio),
            areas=mesh.thread_area,
            strengths=mesh.thread_strength,
            mu=self.orbit.mu,
            chains={},
            node_names=mesh.node_names,
            drives=self._drives(),
        )

    def _start_rate(self) -> float:
        """The ties' payout rate at t = 0 [m/s]."""
        if self.uses_reel:
            return self.initial_rate
        return v.callback_value("the payout's rate(0)", self.payout.rate, 0.0, unit="m/s")

    def _drives(self) -> tuple[LengthDrive, ...]:
        """One length drive per tie, from the hub node (the reel) to its corner."""
        mesh, full = self.mesh, self.full_length
        reel = self.payout if self.uses_reel else None
        # a reel may overshoot its stop by far less than this before it locks
        stored = full * (1.0 + 1e-4) if reel is not None else full
        drives = []
        for number, (corner, tie) in enumerate(zip(mesh.corners, self.ties, strict=True)):
            drives.append(
                LengthDrive(
                    name=f"tie{number}",
                    anchors=(mesh.hub, int(corner)),
                    segments=(int(tie),),
                    gaps=(0.0,),
                    mass_per_length=float(mesh.thread_mass[tie] / full),
                    axial_stiffness=float(mesh.axial_stiffness[tie]),
                    damping_ratio=self.damping_ratio,
                    stored_length=stored,
                    initial_length=self.stow_radius,
                    initial_rate=self._start_rate(),
                    min_length=self.stow_radius * (0.9 if reel is not None else 1.0),
                    profile=None if reel is not None else self.payout,
                    reel=reel,
                )
            )
        return tuple(drives)

    def solver(
        self, steps_per_spin: int = 400, samples_per_spin: int = 20, sample_interval: float = 0.0
    ) -> SolverSettings:
        """Generalised-alpha with the threads' active set in the orbital frame (the slack
        web's settings of :meth:`WebSystem.solver`, spectral radius 0), the step a
        ``steps_per_spin``-th of the bundle's (fastest) spin period, shortened for a reel
        to its coupling limit and a quarter of ``lock_time``; samples every
        ``sample_interval`` [s], or ``samples_per_spin`` per initial period."""
        steps = v.integer_at_least("steps_per_spin", steps_per_spin, 20)
        samples = v.integer_at_least("samples_per_spin", samples_per_spin, 1)
        v.non_negative("sample_interval", sample_interval, "s")
        period = 2.0 * np.pi / abs(self.inertial_spin_rate)
        step = period / steps
        if self.uses_reel:
            coupling = self.network().reel_frequency()
            step = min(step, REEL_STEP_FACTOR / coupling, 0.25 * self.lock_time)
        interval = sample_interval or period / samples
        interval = max(1, round(interval / step)) * step
        return implicit_settings(self.open_web(), step, interval, True, False)

    # -- results -----------------------------------------------------------------------------

    def extra_outputs(self, network: PointMassNetwork, time: np.ndarray, entries: dict) -> dict:
        """:meth:`WebSystem.extra_outputs` (the spin angular momentum about the centre of
        mass) plus the spin measures of the deployment (:func:`spin_series`)."""
        out = self.open_web().extra_outputs(network, time, entries)
        axis = self.open_web().plane_basis()[:, 2]
        h = out["spin_angular_momentum"][0] @ axis
        rel = entries["position"][0] - entries["com_position"][0][:, None, :]
        masses = entries["node_mass"][0] if "node_mass" in entries else network.masses
        tension = entries["tension"][0]
        series = spin_series(time, rel, masses, axis, h, self.mesh.corners)
        out.update(
            {
                "spin_inertia": (
                    series["inertia"],
                    "kg m^2",
                    "I(t), sum m r_perp^2 about the normal through the centre of mass",
                    ("time",),
                ),
                "momentum_spin_rate": (
                    series["momentum_rate"],
                    "rad/s",
                    "H0 / I(t), the spin of a rigid body with the start's momentum",
                    ("time",),
                ),
                "corner_spin_rate": (
                    series["corner_rate"],
                    "rad/s",
                    "the corners' mean rate about the centre of mass (inertial)",
                    ("time",),
                ),
                "web_slack_fraction": (
                    (tension[:, self.web_threads] <= 0.0).mean(axis=1),
                    "-",
                    "fraction of the net's threads (ties excluded) without tension",
                    ("time",),
                ),
            }
        )
        return out


def spin_series(
    time: np.ndarray,
    rel: np.ndarray,
    masses: np.ndarray,
    axis: np.ndarray,
    momentum: np.ndarray,
    corners: tuple[int, ...],
) -> dict[str, np.ndarray]:
    """The spin of a sampled run about ``axis`` through the centre of mass.

    Args:
        time: sample times [s], (t,).
        rel: node positions relative to the centre of mass [m], (t, n, 3).
        masses: node masses [kg], (n,) or (t, n).
        axis: the spin axis, a unit vector [-].
        momentum: angular momentum about ``axis`` at every sample [kg m^2/s], (t,).
        corners: the corner nodes, whose mean angle gives the measured rate.

    Returns:
        ``inertia`` I(t) [kg m^2], ``momentum_rate`` H0 / I(t) [rad/s] and ``corner_rate``
        the corners' unwrapped mean angular rate [rad/s] (NaN with fewer than 2 samples).
    """
    along = rel @ axis
    r_perp2 = np.einsum("tnk,tnk->tn", rel, rel) - along**2
    inertia = (np.broadcast_to(masses, r_perp2.shape) * r_perp2).sum(axis=1)
    ref = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    ex = ref - (ref @ axis) * axis
    ex /= np.linalg.norm(ex)
    ey = np.cross(axis, ex)
    c = rel[:, list(corners)]
    angle = np.unwrap(np.arctan2(c @ ey, c @ ex), axis=0).mean(axis=1)
    rate = np.gradient(angle, time) if len(time) > 1 else np.full(len(time), np.nan)
    return {"inertia": inertia, "momentum_rate": momentum[0] / inertia, "corner_rate": rate}


def _ties_by_corner(mesh: WebMesh) -> np.ndarray:
    """The tie of every corner, in ``mesh.corners`` order; InputError if one is missing."""
    ties = corner_ties(mesh)
    ends = mesh.threads[ties]
    other = np.where(ends[:, 0] == mesh.hub, ends[:, 1], ends[:, 0])
    found = []
    for corner in mesh.corners:
        match = ties[other == corner]
        if len(match) != 1:
            raise InputError(
                "'mesh' must have exactly one tie (a thread from the hub node) to every "
                f"corner, the corner tethers, e.g. square_web(..., corner_tethers=True) (got "
                f"{len(match)} to corner {mesh.node_names[corner]!r})"
            )
        found.append(int(match[0]))
    return np.array(found, dtype=np.int64)


def tie_length(mesh: WebMesh) -> float:
    """The ties' common rest length, the hub-to-corner distance of the open ``mesh`` [m]
    (a deploying profile's end); InputError without corners or ties, or if they differ."""
    if not mesh.corners:
        raise InputError("'mesh' must have corners, the corner satellites (got none)")
    lengths = mesh.rest_lengths[_ties_by_corner(mesh)]
    if not np.allclose(lengths, lengths[0], rtol=1e-9, atol=0.0):
        raise InputError(
            "'mesh' must have ties of one length (one payout law drives them all) (got "
            f"{float(lengths.min())!r} to {float(lengths.max())!r} m)"
        )
    return float(lengths[0])


__all__ = ["OPEN_FRACTION", "ReelEndStop", "StowedWeb", "spin_series", "tie_length"]
