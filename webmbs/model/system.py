"""A tether between two end bodies on an orbit: the foundation model.

``TetherSystem(orbit, tether, end_a, end_b, attitude)`` describes the dumbbell, the hanging
tether and the spinning tether; :meth:`TetherSystem.network` discretises it into point
masses and segments in inertial coordinates with its centre of mass exactly on the orbit's
initial state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.attitude import (
    Attitude,
    LineStart,
    check_above_surface,
    check_start_strain,
    check_start_velocities,
    line_offsets,
)
from webmbs.model.bodies import PointMass
from webmbs.model.deployment import Reel
from webmbs.model.events import Release, release_cut
from webmbs.model.kinds import check_kinds
from webmbs.model.network import (
    LengthDrive,
    PointMassNetwork,
    lumped_chain_masses,
    segment_damping,
)
from webmbs.model.tether import Tether
from webmbs.orbits.orbit import Orbit


@dataclass(frozen=True)
class TetherSystem:
    """Two end bodies joined by a tether, with its centre of mass on ``orbit``.

    Args:
        orbit: the osculating orbit of the centre of mass at t = 0.
        tether: the tether (length, E A, mass per length, segments, damping).
        end_a: the body at the tether's start (the lower one when psi = 0).
        end_b: the body at its end.
        attitude: initial direction (psi, alpha) from end A to end B and its rates.
        releases: payload releases during the run (``Release("end_b", time=...)``).
        reel: a reel on end A that pays the tether out or reels it in
            (:class:`~webmbs.model.deployment.Reel`); the tether's ``length`` is then the
            whole cable and ``reel.initial_length`` the free part at t = 0, the rest being
            stored on end A.
    """

    orbit: Orbit
    tether: Tether
    end_a: PointMass
    end_b: PointMass
    attitude: Attitude = field(default_factory=Attitude)
    releases: tuple[Release, ...] = ()
    reel: Reel | None = None

    def __post_init__(self) -> None:
        if self.reel is not None:
            if not isinstance(self.reel, Reel):
                raise InputError(f"'reel' must be a Reel or None (got {type(self.reel).__name__})")
            self.reel.check_against(self.tether.length)
        object.__setattr__(
            self, "releases", v.records("releases", self.releases, "Release records")
        )
        for r in self.releases:
            if not isinstance(r, Release) or r.end not in ("end_a", "end_b"):
                raise InputError(
                    f"'releases' must be Release('end_a' or 'end_b', ...) records (got {r!r})"
                )
        check_kinds(
            self,
            [
                ("orbit", Orbit),
                ("tether", Tether),
                ("end_a", PointMass),
                ("end_b", PointMass),
                ("attitude", Attitude),
            ],
        )

    @property
    def total_mass(self) -> float:
        """End masses plus tether mass [kg]."""
        return self.end_a.mass + self.end_b.mass + self.tether.mass

    @property
    def free_length(self) -> float:
        """Free (deployed) tether length at t = 0 [m]."""
        return self.tether.length if self.reel is None else self.reel.initial_length

    def node_masses(self) -> np.ndarray:
        """Lumped node masses from end A to end B at t = 0 [kg] (the cable stored on a reel
        rides on end A)."""
        t = self.tether
        stored = t.mass_per_length * (t.length - self.free_length)
        return lumped_chain_masses(
            t.n_segments,
            t.mass_per_length * self.free_length / t.n_segments,
            self.end_a.mass + stored,
            self.end_b.mass,
        )

    def network(self) -> PointMassNetwork:
        """The point-mass network with the centre of mass on the orbit's initial state."""
        t = self.tether
        masses = self.node_masses()
        n_seg = t.n_segments
        free = self.free_length
        rest = np.full(n_seg, free / n_seg)
        k = np.full(n_seg, t.axial_stiffness * n_seg / free)
        line = LineStart.of(self.orbit, self.attitude)
        check_start_strain(self.attitude, line, masses, rest, k, t.length, self.orbit.mu)
        s, _ = line_offsets(masses, rest, k, line.axial_rate_sq)
        check_above_surface(line, s, t.length, self.orbit.body)
        u = line.basis @ line.direction
        positions = line.com_position + np.outer(s, u)
        velocities = line.com_velocity + np.outer(s, line.basis @ line.direction_rate)
        check_start_velocities(self.attitude, velocities)
        drives = ()
        if self.reel is not None:
            velocities += np.outer(self._payout_velocity(masses), u)
            drives = (self._drive(),)
        segments = np.column_stack([np.arange(n_seg), np.arange(1, n_seg + 1)])
        damping = segment_damping(k, masses[:-1], masses[1:], t.damping_ratio)
        area = np.nan if t.area is None else t.area
        strength = np.nan if t.material is None else t.material.ultimate_strength
        names = (self.end_a.name, *[f"tether{i}" for i in range(1, n_seg)], self.end_b.name)
        return PointMassNetwork(
            masses=masses,
            positions=positions,
            velocities=velocities,
            segments=segments,
            rest_lengths=rest,
            stiffness=k,
            damping=damping,
            areas=np.full(n_seg, area),
            strengths=np.full(n_seg, strength),
            mu=self.orbit.mu,
            chains={"tether": np.arange(n_seg + 1)},
            node_names=names,
            cuts=tuple(
                release_cut(r, 0 if r.end == "end_a" else n_seg - 1, 0, n_seg)
                for r in self.releases
            ),
            drives=drives,
        )

    def _payout_velocity(self, masses: np.ndarray) -> np.ndarray:
        """Along-line node speeds [m/s] of a tether paying out at the reel's rate.

        Node i sits at the fraction i/N of the free length, so it moves at (i/N) l' from
        end A; the cable streaming past it moves at l' (see webmbs.engine.drives). End A
        recoils so that the material's momentum is zero relative to the centre of mass:
        every node gets l' (i/N - (M - m_A)/M)."""
        rate = self.reel.start_rate
        n = self.tether.n_segments
        return rate * (np.arange(n + 1) / n - (masses.sum() - masses[0]) / masses.sum())

    def _drive(self) -> LengthDrive:
        t, reel = self.tether, self.reel
        n = t.n_segments
        return LengthDrive(
            name="tether",
            anchors=tuple(range(n + 1)),
            segments=tuple(range(n)),
            gaps=(0.0,) * n,
            mass_per_length=t.mass_per_length,
            axial_stiffness=t.axial_stiffness,
            damping_ratio=t.damping_ratio,
            stored_length=t.length,
            initial_length=reel.initial_length,
            initial_rate=reel.start_rate,
            min_length=reel.shortest_length,
            profile=reel.profile,
            reel=reel.drum,
        )
