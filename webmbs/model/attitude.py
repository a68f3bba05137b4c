"""Tether direction angles and the rigid-line kinematics used for initial states.

Convention (shared with :mod:`webmbs.analytic`): in the LVLH frame of the centre of mass
(x radial outward, y along-track, z orbit normal) the unit vector from end A to end B is,
in the ZY sequence (psi about z, then alpha toward the orbit normal),

    u = (cos alpha cos psi, cos alpha sin psi, sin alpha),

so psi is the in-plane angle from the local vertical, positive toward the direction of
motion, and alpha is the elevation above the orbit plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError as v_error


@dataclass(frozen=True)
class Attitude:
    """Initial attitude of a tether relative to the local vertical (LVLH) frame.

    Args:
        psi: in-plane angle from the local vertical [rad].
        alpha: out-of-plane angle (elevation toward the orbit normal) [rad], |alpha| < pi/2.
        psi_rate: d psi / dt relative to the rotating LVLH frame [rad/s].
        alpha_rate: d alpha / dt [rad/s].
        prestretch: start every segment at the stretch of the quasi-static tension of the
            rigid motion (centrifugal + gravity gradient), so a taut tether starts without an
            axial transient; if False all segments start at their rest length.
    """

    psi: float = 0.0
    alpha: float = 0.0
    psi_rate: float = 0.0
    alpha_rate: float = 0.0
    prestretch: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "psi", v.real("psi", self.psi, "rad"))
        object.__setattr__(
            self,
            "alpha",
            v.in_range(
                "alpha", self.alpha, -np.pi / 2, np.pi / 2, "rad", low_open=True, high_open=True
            ),
        )
        object.__setattr__(self, "psi_rate", v.real("psi_rate", self.psi_rate, "rad/s"))
        object.__setattr__(self, "alpha_rate", v.real("alpha_rate", self.alpha_rate, "rad/s"))
        if not isinstance(self.prestretch, bool):
            raise v.InputError(f"'prestretch' must be True or False (got {self.prestretch!r})")

    def direction(self) -> np.ndarray:
        """Unit vector u from end A to end B in LVLH components."""
        return tether_direction(self.psi, self.alpha)

    def partials(self) -> tuple[np.ndarray, np.ndarray]:
        """(du/dpsi, du/dalpha) in LVLH components."""
        ca, sa = np.cos(self.alpha), np.sin(self.alpha)
        cp, sp = np.cos(self.psi), np.sin(self.psi)
        return np.array([-ca * sp, ca * cp, 0.0]), np.array([-sa * cp, -sa * sp, ca])

    def direction_rate(self, frame_rate: float) -> np.ndarray:
        """Inertial rate of u in LVLH components [1/s], with the frame turning at
        ``frame_rate`` [rad/s] about the orbit normal (the orbit's d theta / dt)."""
        du_dpsi, du_dalpha = self.partials()
        return du_dpsi * (frame_rate + self.psi_rate) + du_dalpha * self.alpha_rate


def tether_direction(psi: np.ndarray | float, alpha: np.ndarray | float) -> np.ndarray:
    """u(psi, alpha) of the ZY sequence, shape (..., 3)."""
    psi = np.asarray(psi, dtype=float)
    alpha = np.asarray(alpha, dtype=float)
    return np.stack(
        [np.cos(alpha) * np.cos(psi), np.cos(alpha) * np.sin(psi), np.sin(alpha)], axis=-1
    )


def angles_from_direction(u_lvlh: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(psi, alpha) [rad] of unit vectors in LVLH components (psi in (-pi, pi])."""
    u = np.asarray(u_lvlh, dtype=float)
    psi = np.arctan2(u[..., 1], u[..., 0])
    alpha = np.arcsin(np.clip(u[..., 2], -1.0, 1.0))
    return psi, alpha


def line_offsets(
    masses: np.ndarray,
    rest_lengths: np.ndarray,
    stiffness: np.ndarray,
    axial_rate_sq: float,
    iterations: int = 6,
) -> tuple[np.ndarray, np.ndarray]:
    """Offsets s_i [m] of chain nodes along the line from their centre of mass, and the
    segment tensions [N] of the quasi-static rigid motion.

    A node at s on a line turning with effective rate squared ``axial_rate_sq`` (centripetal
    plus gravity gradient, [1/s^2]) pulls outward with m s Omega^2; the tension of the cut
    after node j carries the pull of every node beyond it, sum_{i>j} m_i s_i Omega^2, and
    stretches the segment by T / k. Lengths and offsets are iterated to consistency. With
    ``axial_rate_sq <= 0`` the line would be compressed, so it starts at rest length.
    """
    lengths = np.array(rest_lengths, dtype=float)
    tension = np.zeros_like(lengths)
    for _ in range(iterations if axial_rate_sq > 0 else 1):
        x = np.concatenate([[0.0], np.cumsum(lengths)])
        s = x - np.dot(masses, x) / masses.sum()
        if axial_rate_sq <= 0:
            break
        pull = masses * s * axial_rate_sq
        tension = np.maximum(np.cumsum(pull[::-1])[::-1][1:], 0.0)
        lengths = rest_lengths + tension / stiffness
    x = np.concatenate([[0.0], np.cumsum(lengths)])
    return x - np.dot(masses, x) / masses.sum(), tension


@dataclass(frozen=True)
class LineStart:
    """Initial kinematics of a straight tether line whose centre of mass is on an orbit.

    Attributes:
        com_position: inertial position of the centre of mass [m].
        com_velocity: inertial velocity of the centre of mass [m/s].
        basis: LVLH basis at t = 0 (columns x, y, z, inertial axes).
        direction: u in LVLH components [-].
        direction_rate: u's inertial rate in LVLH components [1/s].
        axial_rate_sq: centripetal plus gravity-gradient pull per unit length and mass
            along the line, |du/dt|^2 + (mu / R^3)(3 u_x^2 - 1) [1/s^2] (0 without
            prestretch).
    """

    com_position: np.ndarray
    com_velocity: np.ndarray
    basis: np.ndarray
    direction: np.ndarray
    direction_rate: np.ndarray
    axial_rate_sq: float

    @classmethod
    def of(cls, orbit, attitude: Attitude) -> LineStart:
        """The line of ``attitude`` on ``orbit``'s state at t = 0."""
        from webmbs.orbits.frames import lvlh_basis

        r_c, v_c = orbit.state()
        radius = float(np.linalg.norm(r_c))
        frame_rate = float(np.linalg.norm(np.cross(r_c, v_c))) / radius**2
        u = attitude.direction()
        du = attitude.direction_rate(frame_rate)
        pull = 0.0
        if attitude.prestretch:
            pull = float(du @ du) + orbit.mu / radius**3 * (3.0 * u[0] ** 2 - 1.0)
        return cls(np.asarray(r_c), np.asarray(v_c), lvlh_basis(r_c, v_c), u, du, pull)


#: Largest strain a prestretched tether may start at [-]: no tether fibre stretches by half
#: and stays linear (the run's own blow-up test stops at the same strain).
MAX_START_STRAIN = 0.5

#: Upper end of the search for the largest rate a line can carry [1/s^2].
MAX_RATE_SQ = 1e300


def start_strain(masses: np.ndarray, rest: np.ndarray, k: np.ndarray, rate_sq: float) -> float:
    """Largest segment strain [-] of the quasi-static start of :func:`line_offsets` (inf if
    the line has no equilibrium at that rate)."""
    with np.errstate(over="ignore", invalid="ignore"):
        _, tension = line_offsets(masses, rest, k, rate_sq)
        strain = float(np.max(tension / (k * rest))) if len(rest) else 0.0
    return strain if np.isfinite(strain) else math.inf


def check_start_strain(
    attitude: Attitude,
    line: LineStart,
    masses: np.ndarray,
    rest: np.ndarray,
    k: np.ndarray,
    length: float,
    mu: float,
) -> None:
    """Refuse a start the line cannot hold (strain beyond :data:`MAX_START_STRAIN`): naming
    ``length`` if it cannot even hang at rest in LVLH (the gravity gradient and the frame's
    own turn stretch it so), else ``psi_rate`` with the range of rates it can carry from
    this attitude."""
    if start_strain(masses, rest, k, line.axial_rate_sq) <= MAX_START_STRAIN:
        return
    radius = float(np.linalg.norm(line.com_position))
    gradient = mu / radius**3 * (3.0 * float(line.direction[0]) ** 2 - 1.0)
    r, vel = line.com_position, line.com_velocity
    frame_rate = float(np.linalg.norm(np.cross(r, vel))) / float(r @ r)
    # at rest in LVLH the line still turns with it: |du/dt|^2 = frame_rate^2 (1 - u_z^2)
    hanging = gradient + frame_rate**2 * (1.0 - float(line.direction[2]) ** 2)
    if start_strain(masses, rest, k, max(hanging, 0.0)) > MAX_START_STRAIN:
        raise v_error(
            f"'length' {length!r} m is too long for this tether to hang in the gravity "
            f"gradient: the quasi-static tension would stretch it by more than "
            f"{MAX_START_STRAIN:.0%} at t = 0 (shorten it, or give a stiffer tether)"
        )
    highest = min(line.axial_rate_sq, MAX_RATE_SQ)
    top = math.sqrt(max(_largest_rate_sq(masses, rest, k, highest) - gradient, 0.0))
    top = math.sqrt(max(top * top - attitude.alpha_rate * attitude.alpha_rate, 0.0))
    top /= math.cos(attitude.alpha)
    raise v_error(
        f"'psi_rate' {attitude.psi_rate!r} rad/s (alpha_rate {attitude.alpha_rate!r} rad/s) "
        f"spins the tether too fast to start: its quasi-static tension would stretch it by "
        f"more than {MAX_START_STRAIN:.0%} (or has no equilibrium); from this attitude it "
        f"can carry 'psi_rate' from about {-top - frame_rate:.4g} to {top - frame_rate:.4g} "
        "rad/s (or give prestretch=False and let the run check its strain)"
    )


def _largest_rate_sq(masses: np.ndarray, rest: np.ndarray, k: np.ndarray, high: float) -> float:
    """The largest axial rate squared in [0, high] the line starts at within the strain
    limit [1/s^2] (bisection)."""
    low = 0.0
    for _ in range(60):
        mid = 0.5 * (low + high)
        if start_strain(masses, rest, k, mid) <= MAX_START_STRAIN:
            low = mid
        else:
            high = mid
    return low


def check_start_velocities(attitude: Attitude, velocities: np.ndarray) -> None:
    """Refuse rates whose rigid motion gives the nodes non-finite velocities."""
    if not np.all(np.isfinite(velocities)):
        raise v_error(
            f"'psi_rate' {attitude.psi_rate!r} and 'alpha_rate' {attitude.alpha_rate!r} rad/s "
            "give the tether's nodes non-finite velocities at t = 0"
        )


def check_above_surface(line: LineStart, offsets: np.ndarray, length: float, body: Any) -> None:
    """Refuse a straight line from ``offsets[0]`` to ``offsets[-1]`` along the tether that
    passes inside the body (a node below the surface, or the line through the body)."""
    r = line.com_position
    u = line.basis @ line.direction
    if not np.all(np.isfinite(offsets)):
        raise v_error(f"'length' {length!r} m is too long to place the tether's nodes")
    closest = float(np.clip(-(r @ u), offsets.min(), offsets.max()))
    depth = float(np.linalg.norm(r + closest * u))
    if depth <= body.radius:
        raise v_error(
            f"'length' {length!r} m puts the tether below the surface of {body.name} at t = 0: "
            f"its line passes {depth!r} m from the centre, the surface is at "
            f"{body.radius!r} m (shorten the tether's 'length' or raise the orbit)"
        )
