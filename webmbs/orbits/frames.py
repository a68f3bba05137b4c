"""Reference frames: the inertial frame and the orbital frame rotating with a reference orbit.

The orbital frame (Hill/LVLH) has its origin at a reference point moving on a circular
orbit of radius ``radius`` at the mean motion ``n = sqrt(mu / radius^3)``: x radial outward,
y along-track, z orbit normal. Coordinates are positions relative to that point, so
metre-scale tether motions are resolved directly instead of as small differences of 7e6 m
numbers. The frame is fixed by the centre of mass's state at t = 0: its plane is the
osculating orbit plane, its x axis points at the centre of mass, and its radius is the
osculating semi-major axis (so its rate is the orbit's mean motion; on an elliptic orbit the
centre of mass then oscillates about the reference point by about ``a e``).

Transformations here are plain numpy and vectorised over leading axes; the engine turns the
frames into Exudyn loads.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError

FRAME_NAMES = ("inertial", "orbital", "hill")


def lvlh_basis(r: np.ndarray, v_: np.ndarray) -> np.ndarray:
    """Local-vertical-local-horizontal basis of states ``r`` [m], ``v_`` [m/s].

    Returns an array of shape ``(..., 3, 3)`` whose columns are x (radial outward),
    y (along-track, z cross x) and z (orbit normal, r cross v), in the inertial frame.
    """
    r = np.asarray(r, dtype=float)
    v_ = np.asarray(v_, dtype=float)
    x = r / np.linalg.norm(r, axis=-1, keepdims=True)
    h = np.cross(r, v_)
    z = h / np.linalg.norm(h, axis=-1, keepdims=True)
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=-1)


def _rz(angle: np.ndarray) -> np.ndarray:
    """Rotations about z by ``angle`` [rad], shape (..., 3, 3)."""
    c, s = np.cos(angle), np.sin(angle)
    rz = np.zeros((*np.shape(angle), 3, 3))
    rz[..., 0, 0] = c
    rz[..., 0, 1] = -s
    rz[..., 1, 0] = s
    rz[..., 1, 1] = c
    rz[..., 2, 2] = 1.0
    return rz


@dataclass(frozen=True)
class InertialFrame:
    """Earth-centred inertial coordinates: the state is the absolute position and velocity."""

    mu: float
    name: str = "inertial"

    def to_inertial(
        self, t: np.ndarray, q: np.ndarray, qd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Identity: inertial positions [m] and velocities [m/s]."""
        return np.asarray(q, dtype=float), np.asarray(qd, dtype=float)

    def from_inertial(
        self, t: float, r: np.ndarray, v_: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(r, dtype=float), np.asarray(v_, dtype=float)

    def axes_to_inertial(self, t: float) -> np.ndarray:
        """Identity: the rotation taking these axes to inertial ones at ``t`` [s]."""
        return np.eye(3)

    def relative_to_inertial(
        self, t: np.ndarray, dq: np.ndarray, dqd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Identity: a relative position [m] and its rate [m/s] in inertial axes."""
        return np.asarray(dq, dtype=float), np.asarray(dqd, dtype=float)

    def attitude_from_inertial(
        self, t: float, rotation: np.ndarray, omega: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Identity: a body's rotation (body to inertial axes) and angular velocity [rad/s]."""
        return np.asarray(rotation, dtype=float), np.asarray(omega, dtype=float)

    def bodies_to_inertial(self, t: np.ndarray, bodies: dict) -> dict:
        """Identity: rigid-body samples are inertial already."""
        return dict(bodies)


@dataclass(frozen=True)
class OrbitalFrame:
    """A frame rotating uniformly with a circular reference orbit.

    Attributes:
        mu: gravitational parameter [m^3/s^2].
        radius: reference orbit radius R0 [m].
        basis: 3x3 matrix whose columns are the frame's x, y, z axes at t = 0 (inertial).
        linear: if True the gravity field is the linearised Hill (Clohessy-Wiltshire) one,
            3 n^2 x and -n^2 z, valid only close to the reference point; if False the exact
            inverse-square field is kept and only the frame is rotating.
    """

    mu: float
    radius: float
    basis: np.ndarray
    linear: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "mu", v.positive("mu", self.mu, "m^3/s^2"))
        object.__setattr__(self, "radius", v.positive("radius", self.radius, "m"))
        basis = np.array(self.basis, dtype=float)
        if basis.shape != (3, 3) or not np.allclose(basis.T @ basis, np.eye(3), atol=1e-12):
            raise InputError("'basis' must be a 3x3 orthonormal matrix")
        basis.setflags(write=False)
        object.__setattr__(self, "basis", basis)

    @property
    def name(self) -> str:
        return "hill" if self.linear else "orbital"

    @property
    def mean_motion(self) -> float:
        """Rotation rate n = sqrt(mu / R0^3) [rad/s]."""
        return float(np.sqrt(self.mu / self.radius**3))

    @property
    def axes_rate(self) -> float:
        """The rate of these coordinates' axes about their z [rad/s]: n (the frame terms
        and robots' Coriolis and centrifugal use it)."""
        return self.mean_motion

    @classmethod
    def for_state(
        cls, r: np.ndarray, v_: np.ndarray, mu: float, *, linear: bool = False
    ) -> OrbitalFrame:
        """The frame of the osculating orbit of state ``r`` [m], ``v_`` [m/s] at t = 0."""
        r = np.asarray(r, dtype=float)
        v_ = np.asarray(v_, dtype=float)
        energy = 0.5 * v_ @ v_ - mu / np.linalg.norm(r)
        if energy >= 0:
            raise InputError(
                f"the centre of mass must be on a bound orbit for an orbital frame "
                f"(got specific energy {energy!r} J/kg >= 0)"
            )
        return cls(mu=mu, radius=-mu / (2.0 * energy), basis=lvlh_basis(r, v_), linear=linear)

    def _rotation(self, t: np.ndarray) -> np.ndarray:
        """Inertial-from-frame rotation at times t, shape (..., 3, 3)."""
        return self.basis @ _rz(self.mean_motion * np.asarray(t, dtype=float))

    def axes_to_inertial(self, t: float) -> np.ndarray:
        """The rotation (3, 3) taking these axes to inertial ones at ``t`` [s]
        (v_inertial = R @ v_frame, for a vector such as a force)."""
        return self._rotation(float(t))

    def to_inertial(
        self, t: np.ndarray, q: np.ndarray, qd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Inertial positions [m] and velocities [m/s] from frame coordinates.

        ``q``, ``qd`` have shape (nt, n, 3) for times ``t`` of shape (nt,).
        """
        t = np.asarray(t, dtype=float)
        rot = self._rotation(t)[:, None, :, :]  # (nt, 1, 3, 3)
        x = np.asarray(q, dtype=float).copy()
        x[..., 0] += self.radius
        omega = np.array([0.0, 0.0, self.mean_motion])
        vel = np.asarray(qd, dtype=float) + np.cross(omega, x)
        return (rot @ x[..., None])[..., 0], (rot @ vel[..., None])[..., 0]

    def relative_to_inertial(
        self, t: np.ndarray, dq: np.ndarray, dqd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """A relative position ``dq`` [m] between two points, and its rate ``dqd`` [m/s]
        relative to the frame, in inertial axes (shape (nt, ..., 3) for times (nt,)).

        Unlike :meth:`to_inertial` this never forms 7e6 m coordinates, so the difference
        keeps the full precision of the frame coordinates.
        """
        t = np.asarray(t, dtype=float)
        dq = np.asarray(dq, dtype=float)
        rot = self._rotation(t).reshape((len(t),) + (1,) * (dq.ndim - 2) + (3, 3))
        omega = np.array([0.0, 0.0, self.mean_motion])
        rate = np.asarray(dqd, dtype=float) + np.cross(omega, dq)
        return (rot @ dq[..., None])[..., 0], (rot @ rate[..., None])[..., 0]

    def from_inertial(
        self, t: float, r: np.ndarray, v_: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Frame coordinates relative to the reference point, from inertial r [m], v [m/s]."""
        rot_t = self._rotation(np.asarray(t, dtype=float)).T
        x = np.asarray(r, dtype=float) @ rot_t.T
        omega = np.array([0.0, 0.0, self.mean_motion])
        xd = np.asarray(v_, dtype=float) @ rot_t.T - np.cross(omega, x)
        x[..., 0] -= self.radius
        return x, xd

    def attitude_from_inertial(
        self, t: float, rotation: np.ndarray, omega: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """A body's rotation matrix (body to frame axes) and its angular velocity relative
        to the frame [rad/s], in frame axes, from the inertial ones."""
        rot_t = self._rotation(np.asarray(t, dtype=float))
        omega_frame = np.array([0.0, 0.0, self.mean_motion])
        return rot_t.T @ np.asarray(rotation, dtype=float), rot_t.T @ np.asarray(
            omega, dtype=float
        ) - omega_frame

    def bodies_to_inertial(self, t: np.ndarray, bodies: dict) -> dict:
        """Rigid-body samples (``position``, ``velocity`` (nt, b, 3), ``rotation``
        (nt, b, 3, 3) body to frame, ``angular_velocity`` (nt, b, 3) relative to the frame,
        frame axes) in inertial coordinates and axes."""
        if not bodies:
            return {}
        t = np.asarray(t, dtype=float)
        r, vel = self.to_inertial(t, bodies["position"], bodies["velocity"])
        rot = self._rotation(t)[:, None]  # (nt, 1, 3, 3)
        omega = np.asarray(bodies["angular_velocity"], dtype=float).copy()
        omega[..., 2] += self.mean_motion
        return {
            **bodies,
            "position": r,
            "velocity": vel,
            "rotation": rot @ np.asarray(bodies["rotation"], dtype=float),
            "angular_velocity": (rot @ omega[..., None])[..., 0],
        }


def axis_basis(axis: np.ndarray) -> np.ndarray:
    """Columns x, y, z of an orthonormal basis with z along ``axis`` (x: the first
    coordinate axis projected on the plane, or the second if ``axis`` is along the first)."""
    z = np.asarray(axis, dtype=float)
    z = z / np.linalg.norm(z)
    e = np.eye(3)[0] if abs(z[0]) < 0.9 else np.eye(3)[1]
    x = e - (e @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


@dataclass(frozen=True)
class CoRotatingFrame:
    """Engine coordinates that turn with a spinning structure.

    The origin is ``base``'s reference point, on its circular orbit; the axes start as
    ``basis`` (columns x, y, z in ``base``'s axes at t = 0, z the spin axis) and turn at the
    constant inertial ``rate`` W [rad/s] about z, which stays fixed in inertial space. A web
    spinning at W is at rest here, so its stiff threads no longer turn under the implicit
    solver's Jacobian from one step to the next.

    The equations of motion in these coordinates (``basis`` is inertial at t = 0, so the
    frame's angular velocity W z is constant in its own axes) add to gravity the centrifugal
    force ``m W^2 (x, y, 0)``, the Coriolis force ``-2 m W z x v`` and, the origin being in
    free fall on the circle, ``-m a_O = -m mu E / R0^3``, where ``E(t)`` is the Earth's
    centre in these coordinates (:meth:`earth_position`), turning at ``n - W`` about z for
    the default axis. Gravity itself, ``-mu m (x - E) / |x - E|^3``, has a moving source.

    A simulation never reports these coordinates: the engine converts every sample to
    ``base``'s (:meth:`to_base`), so results, monitors and outputs see the orbital frame.
    """

    base: OrbitalFrame
    basis: np.ndarray
    rate: float

    def __post_init__(self) -> None:
        if not isinstance(self.base, OrbitalFrame) or self.base.linear:
            raise InputError(
                "co-rotating coordinates need the exact orbital frame as their base (got "
                f"{getattr(self.base, 'name', type(self.base).__name__)!r}); use "
                "frame='orbital'"
            )
        basis = np.array(self.basis, dtype=float)
        if basis.shape != (3, 3) or not np.allclose(basis.T @ basis, np.eye(3), atol=1e-12):
            raise InputError("'basis' must be a 3x3 orthonormal matrix")
        if np.linalg.det(basis) < 0:
            raise InputError("'basis' must be right-handed (determinant +1)")
        basis.setflags(write=False)
        object.__setattr__(self, "basis", basis)
        object.__setattr__(self, "rate", v.real("rate", self.rate, "rad/s"))

    @classmethod
    def about(cls, base: OrbitalFrame, axis: np.ndarray, rate: float) -> CoRotatingFrame:
        """Coordinates turning at ``rate`` [rad/s] about ``axis`` (``base``'s axes at
        t = 0, a non-zero 3-vector)."""
        axis = v.vector3("axis", axis)
        if not np.linalg.norm(axis) > 0:
            raise InputError(f"'axis' must be a non-zero 3-vector (got {axis.tolist()})")
        return cls(base, axis_basis(axis), rate)

    name = "co-rotating"
    linear = False  # exact gravity, as the base frame

    @property
    def axes_rate(self) -> float:
        """The rate of these coordinates' axes about their z [rad/s]: W."""
        return self.rate

    @property
    def mean_motion(self) -> float:
        """The base frame's rate n [rad/s]."""
        return self.base.mean_motion

    @property
    def radius(self) -> float:
        """The reference orbit's radius R0 [m]."""
        return self.base.radius

    @property
    def mu(self) -> float:
        return self.base.mu

    def base_from_engine(self, t: np.ndarray) -> np.ndarray:
        """Rotation from these axes to ``base``'s at times t, shape (..., 3, 3)."""
        t = np.asarray(t, dtype=float)
        return _rz(-self.mean_motion * t) @ self.basis @ _rz(self.rate * t)

    def to_base(
        self, t: np.ndarray, q: np.ndarray, qd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """``base`` frame coordinates [m] and velocities relative to it [m/s] from these;
        ``q``, ``qd`` of shape (nt, n, 3) for times (nt,), or (n, 3) for a scalar t."""
        rot = self.base_from_engine(t)
        if np.ndim(t):
            rot = rot[:, None]
        q = np.asarray(q, dtype=float)
        spin = np.cross(np.array([0.0, 0.0, self.rate]), q)
        x = (rot @ q[..., None])[..., 0]
        rate = (rot @ (np.asarray(qd, dtype=float) + spin)[..., None])[..., 0]
        return x, rate - np.cross(np.array([0.0, 0.0, self.mean_motion]), x)

    def from_base(self, t: float, x: np.ndarray, xd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """These coordinates from ``base``'s, at a scalar time ``t`` [s]."""
        rot_t = self.base_from_engine(t).T
        x = np.asarray(x, dtype=float)
        rate = np.asarray(xd, dtype=float) + np.cross(np.array([0.0, 0.0, self.mean_motion]), x)
        q = x @ rot_t.T
        return q, rate @ rot_t.T - np.cross(np.array([0.0, 0.0, self.rate]), q)

    def to_inertial(
        self, t: np.ndarray, q: np.ndarray, qd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Inertial positions [m] and velocities [m/s] from these coordinates."""
        return self.base.to_inertial(t, *self.to_base(t, q, qd))

    def from_inertial(
        self, t: float, r: np.ndarray, v_: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """These coordinates from inertial r [m], v [m/s]."""
        return self.from_base(t, *self.base.from_inertial(t, r, v_))

    def axes_to_inertial(self, t: float) -> np.ndarray:
        """The rotation (3, 3) taking these axes to inertial ones at ``t`` [s]."""
        return self.base.axes_to_inertial(t) @ self.base_from_engine(float(t))

    def earth_position(self, t: float) -> np.ndarray:
        """The Earth's centre [m] in these coordinates at time ``t`` [s]."""
        return self.base_from_engine(t).T @ np.array([-self.radius, 0.0, 0.0])

    def attitude_from_inertial(self, t: float, rotation: np.ndarray, omega: np.ndarray):
        raise InputError(
            "co-rotating coordinates take point masses and robots only, not rigid bodies"
        )
