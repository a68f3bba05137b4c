"""Spacecraft sizing for a motorised momentum-exchange tether (MMET) throw.

The MMET of McKenzie (2010, ch. 3-4) and Ziegler & Cartmell (J. Spacecraft & Rockets 38(6),
2001): a central motor facility spins two identical untapered tethers, each of arm length L
with a payload of mass m at its tip. Given the material, the payload and the tip speed
V = Omega L relative to the centre of mass (CoM), :func:`size_tether` finds the smallest
cross-section that keeps the peak stress at sigma_u / SF; :func:`lunar_transfer_requirement`
gives the tip speed a throw to the Moon's distance needs.

Tension of a spinning arm (the ``Tension`` section of ``analytic-references.md``; the
centrifugal part only, valid when Omega >> n: gravity gradient and orbital rate add
about 3 n^2 / Omega^2 relative, see :func:`webmbs.analytic.tension.effective_spin_sq`):

    T(s) = Omega^2 [m L + rho A (L^2 - s^2) / 2],   s from the root (0) to the tip (L),

so the root carries T_root = Omega^2 (m L + rho A L^2 / 2) and the tip m Omega^2 L. Setting
the root stress T_root / A = sigma_u / SF and Omega = V / L:

    m V^2 / (L A) + rho V^2 / 2 = sigma_u / SF
    A = m V^2 / L / (sigma_u / SF - rho V^2 / 2),

which has a solution only for V < sqrt(2 sigma_u / (rho SF)) (the material's characteristic
velocity divided by sqrt(SF)): at that speed the tether cannot even carry itself. For
V -> 0, A -> m V^2 SF / (L sigma_u).

SI units throughout: [m], [m^2], [kg], [m/s], [rad/s], [N], [Pa], [J], [N m], [s].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad

from webmbs import validators as check
from webmbs.analytic.tension import massive_tension_profile
from webmbs.catalogue.materials import Material
from webmbs.errors import InputError
from webmbs.orbits.constants import EARTH_MOON_DISTANCE, MU_EARTH

TorqueFn = Callable[[float], float]


def tip_speed_limit(material: Material, safety_factor: float = 1.0) -> float:
    """sqrt(2 sigma_u / (rho SF)) [m/s]: the tip speed at which an untapered tether with
    safety factor ``safety_factor`` (>= 1) can carry no payload at all."""
    _check_material(material)
    sf = check.real("safety_factor", safety_factor)
    if sf < 1.0:
        raise InputError(f"'safety_factor' must be >= 1 (got {sf!r})")
    return material.characteristic_velocity / math.sqrt(sf)


def _check_material(material: Material) -> None:
    if not isinstance(material, Material):
        raise InputError(
            f"'material' must be a Material (e.g. webmbs.material('zylon')) "
            f"(got {type(material).__name__} {material!r})"
        )


@dataclass(frozen=True)
class TetherSizing:
    """A symmetric two-arm MMET: two untapered arms of cross-section ``area``, each with a
    payload at its tip, spinning with tip speed ``tip_speed`` relative to the CoM.

    Build it with :func:`size_tether` (the smallest area for a safety factor), or directly
    to check a chosen area (its :attr:`safety_factor` is then sigma_u / peak stress).

    Attributes:
        material: The tether material.
        payload_mass: m [kg] at each tip, > 0.
        tip_speed: V = Omega L [m/s] relative to the CoM, > 0.
        arm_length: L [m] from the spin axis (the facility's centre) to a tip, > 0.
        area: A [m^2] of each arm, > 0.
        facility_inertia: I_f [kg m^2] of the central facility about the spin axis, spinning with
            the arms (the motor's counter-rotating outrigger is not included), >= 0.
    """

    material: Material
    payload_mass: float
    tip_speed: float
    arm_length: float
    area: float
    facility_inertia: float = 0.0

    def __post_init__(self) -> None:
        _check_material(self.material)
        for name, unit in (
            ("payload_mass", "kg"),
            ("tip_speed", "m/s"),
            ("arm_length", "m"),
            ("area", "m^2"),
        ):
            object.__setattr__(self, name, check.positive(name, getattr(self, name), unit))
        object.__setattr__(
            self,
            "facility_inertia",
            check.non_negative("facility_inertia", self.facility_inertia, "kg m^2"),
        )

    # -- geometry and masses -----------------------------------------------------------------

    @property
    def diameter(self) -> float:
        """sqrt(4 A / pi) [m] of a round tether."""
        return math.sqrt(4.0 * self.area / math.pi)

    @property
    def mass_per_length(self) -> float:
        """rho A [kg/m]."""
        return self.material.density * self.area

    @property
    def tether_mass(self) -> float:
        """rho A L [kg] of one arm."""
        return self.mass_per_length * self.arm_length

    @property
    def total_tether_mass(self) -> float:
        """2 rho A L [kg], both arms."""
        return 2.0 * self.tether_mass

    @property
    def tether_to_payload_ratio(self) -> float:
        """rho A L / m [-] per arm."""
        return self.tether_mass / self.payload_mass

    # -- spin ------------------------------------------------------------------------------

    @property
    def spin_rate(self) -> float:
        """Omega = V / L [rad/s], absolute (relative to inertial axes)."""
        return self.tip_speed / self.arm_length

    @property
    def spin_period(self) -> float:
        """2 pi / Omega [s]."""
        return 2.0 * math.pi / self.spin_rate

    @property
    def tip_acceleration(self) -> float:
        """V^2 / L [m/s^2]: the centripetal acceleration the payload feels."""
        return self.tip_speed**2 / self.arm_length

    # -- loads -----------------------------------------------------------------------------

    def tension(self, s: float | np.ndarray) -> np.ndarray:
        """T(s) = Omega^2 (m L + rho A (L^2 - s^2) / 2) [N] at ``s`` [m] from the root
        (:func:`webmbs.analytic.tension.massive_tension_profile`)."""
        return massive_tension_profile(
            s, self.spin_rate**2, self.payload_mass, self.arm_length, self.mass_per_length
        )

    @property
    def root_tension(self) -> float:
        """Omega^2 (m L + rho A L^2 / 2) [N]: the highest tension, at the facility."""
        w2 = self.spin_rate**2
        L = self.arm_length
        return w2 * (self.payload_mass * L + 0.5 * self.mass_per_length * L * L)

    @property
    def tip_tension(self) -> float:
        """m Omega^2 L = m V^2 / L [N]: the tension holding the payload."""
        return self.payload_mass * self.tip_acceleration

    @property
    def peak_stress(self) -> float:
        """T_root / A [Pa]."""
        return self.root_tension / self.area

    @property
    def safety_factor(self) -> float:
        """sigma_u / peak stress [-]."""
        return self.material.ultimate_strength / self.peak_stress

    # -- inertia and energy ------------------------------------------------------------------

    @property
    def inertia(self) -> float:
        """I = 2 m L^2 + 2 rho A L^3 / 3 + I_f [kg m^2] about the spin axis (payloads as
        points, arms as uniform rods from the axis)."""
        L = self.arm_length
        return (
            2.0 * self.payload_mass * L * L
            + 2.0 * self.mass_per_length * L**3 / 3.0
            + self.facility_inertia
        )

    @property
    def angular_momentum(self) -> float:
        """I Omega [kg m^2/s]."""
        return self.inertia * self.spin_rate

    @property
    def kinetic_energy(self) -> float:
        """1/2 I Omega^2 [J]: the rotational energy the motor must supply from rest."""
        return 0.5 * self.inertia * self.spin_rate**2

    def spin_up_time(self, torque: float | TorqueFn, initial_spin_rate: float = 0.0) -> float:
        """Time [s] for the motor to spin the system from ``initial_spin_rate`` [rad/s] to
        :attr:`spin_rate`: t = integral of I / tau(Omega) dOmega.

        ``torque`` [N m] is a constant (> 0; t = I (Omega - Omega_0) / tau) or a callable
        tau(Omega) of the absolute spin rate, e.g. a DC motor's torque-speed line
        tau_s (1 - Omega / Omega_0); it must stay > 0 over the range (checked on 65 points;
        the integral by :func:`scipy.integrate.quad`). Assumes a constant inertia (arms fully
        deployed), no gravity-gradient torque and the motor always on (an eclipse model
        would lengthen the time).
        """
        w0 = check.non_negative("initial_spin_rate", initial_spin_rate, "rad/s")
        w1 = self.spin_rate
        if w0 >= w1:
            raise InputError(
                f"'initial_spin_rate' must be < the final spin rate {w1!r} [rad/s] (got {w0!r})"
            )
        inertia = self.inertia
        if not callable(torque):
            tau = check.positive("torque", torque, "N m")
            return inertia * (w1 - w0) / tau

        def tau_of(w: float) -> float:
            value = check.real("torque(spin_rate)", torque(w), "N m")
            if value <= 0.0:
                raise InputError(
                    f"'torque' must be > 0 [N m] over the spin-up range [{w0!r}, {w1!r}] "
                    f"[rad/s] (got {value!r} at spin rate {w!r} rad/s): the motor cannot "
                    "reach the spin rate"
                )
            return value

        for w in np.linspace(w0, w1, 65):
            tau_of(float(w))
        t, _ = quad(lambda w: inertia / tau_of(w), w0, w1, epsabs=0.0, epsrel=1e-10, limit=200)
        return float(t)


def size_tether(
    material: Material,
    payload_mass: float,
    tip_speed: float,
    *,
    arm_length: float | None = None,
    spin_rate: float | None = None,
    safety_factor: float = 2.0,
    facility_inertia: float = 0.0,
) -> TetherSizing:
    """The smallest untapered two-arm MMET that throws ``payload_mass`` [kg] at
    ``tip_speed`` V [m/s] relative to the CoM with ``safety_factor`` SF (>= 1) at the root.

    Give exactly one of ``arm_length`` L [m] or ``spin_rate`` Omega [rad/s] (then
    L = V / Omega). The area is A = m V^2 / L / (sigma_u / SF - rho V^2 / 2) (module
    docstring); a tip speed at or above sqrt(2 sigma_u / (rho SF)) raises
    :class:`~webmbs.errors.InputError` naming that limit. ``facility_inertia`` [kg m^2] only
    enters the inertia, energy and spin-up time.
    """
    _check_material(material)
    m = check.positive("payload_mass", payload_mass, "kg")
    speed = check.positive("tip_speed", tip_speed, "m/s")
    sf = check.real("safety_factor", safety_factor)
    if sf < 1.0:
        raise InputError(f"'safety_factor' must be >= 1 (got {sf!r})")
    if (arm_length is None) == (spin_rate is None):
        raise InputError(
            f"give exactly one of 'arm_length' [m] or 'spin_rate' [rad/s] "
            f"(got arm_length={arm_length!r}, spin_rate={spin_rate!r})"
        )
    if arm_length is not None:
        L = check.positive("arm_length", arm_length, "m")
    else:
        L = speed / check.positive("spin_rate", spin_rate, "rad/s")
    limit = tip_speed_limit(material, sf)
    if speed >= limit:
        raise InputError(
            f"'tip_speed' must be < sqrt(2 sigma_u / (rho SF)) = {limit!r} [m/s] for "
            f"{material.name} with safety factor {sf!r}: at that speed an untapered tether "
            f"cannot carry its own mass (got {speed!r})"
        )
    allowable = material.ultimate_strength / sf
    area = m * speed**2 / L / (allowable - 0.5 * material.density * speed**2)
    return TetherSizing(
        material=material,
        payload_mass=m,
        tip_speed=speed,
        arm_length=L,
        area=area,
        facility_inertia=facility_inertia,
    )


# ---------------------------------------------------------------------------------------------
# Lunar transfer
# ---------------------------------------------------------------------------------------------


def perigee_speed_for_apogee(
    perigee_radius: float, apogee_radius: float, mu: float = MU_EARTH
) -> float:
    """Speed [m/s] at ``perigee_radius`` r_p [m] of the ellipse whose apogee is
    ``apogee_radius`` r_a [m] (>= r_p): vis-viva with a = (r_p + r_a) / 2,
    v_p = sqrt(2 mu r_a / (r_p (r_p + r_a)))."""
    rp = check.positive("perigee_radius", perigee_radius, "m")
    ra = check.positive("apogee_radius", apogee_radius, "m")
    mu = check.positive("mu", mu, "m^3/s^2")
    if ra < rp:
        raise InputError(f"'apogee_radius' must be >= 'perigee_radius' {rp!r} [m] (got {ra!r})")
    return math.sqrt(2.0 * mu * ra / (rp * (rp + ra)))


@dataclass(frozen=True)
class TransferRequirement:
    """What a tether throw from the top of the swing needs to reach ``target_apogee_radius``.

    Kinematics. The CoM is at radius R with a horizontal velocity of magnitude
    ``com_speed`` (a circular orbit, n R, or an apse of an ellipse); the LVLH frame turns at
    thetadot = com_speed / R. The tether spins in the orbit plane at the absolute rate
    omega_abs = thetadot + psidot; at the top of the swing (psi = 0) the upper tip is at
    r = R + L and moves at v_tip = com_speed + omega_abs L, horizontal, so the release point
    is the perigee of the payload's orbit. The throw needs v_tip = v_p (vis-viva at r):

        V = omega_abs L = v_p - com_speed,   omega_abs = V / L,   psidot = omega_abs - thetadot.

    Attributes:
        com_radius: R [m].
        arm_length: L [m] from the CoM to the tip.
        target_apogee_radius: r_a [m] (centre-to-centre).
        com_speed: |v_com| [m/s], horizontal.
        mu: [m^3/s^2].
    """

    com_radius: float
    arm_length: float
    target_apogee_radius: float
    com_speed: float
    mu: float = MU_EARTH

    def __post_init__(self) -> None:
        object.__setattr__(self, "com_radius", check.positive("com_radius", self.com_radius, "m"))
        object.__setattr__(self, "arm_length", check.positive("arm_length", self.arm_length, "m"))
        object.__setattr__(
            self,
            "target_apogee_radius",
            check.positive("target_apogee_radius", self.target_apogee_radius, "m"),
        )
        object.__setattr__(self, "com_speed", check.positive("com_speed", self.com_speed, "m/s"))
        object.__setattr__(self, "mu", check.positive("mu", self.mu, "m^3/s^2"))
        if self.target_apogee_radius <= self.release_radius:
            raise InputError(
                f"'target_apogee_radius' must be > the release radius R + L = "
                f"{self.release_radius!r} [m] (got {self.target_apogee_radius!r})"
            )
        if self.tip_speed <= 0.0:
            raise InputError(
                f"'com_speed' must be below the release speed {self.release_speed!r} [m/s] "
                f"needed at R + L: the CoM alone already reaches beyond the target "
                f"(got {self.com_speed!r})"
            )

    @property
    def release_radius(self) -> float:
        """r = R + L [m]: the perigee of the transfer orbit."""
        return self.com_radius + self.arm_length

    @property
    def release_speed(self) -> float:
        """v_p = sqrt(2 mu r_a / (r (r + r_a))) [m/s]: needed at the release radius."""
        return perigee_speed_for_apogee(self.release_radius, self.target_apogee_radius, self.mu)

    @property
    def circular_speed_at_release(self) -> float:
        """sqrt(mu / r) [m/s]."""
        return math.sqrt(self.mu / self.release_radius)

    @property
    def escape_speed_at_release(self) -> float:
        """sqrt(2 mu / r) [m/s]."""
        return math.sqrt(2.0 * self.mu / self.release_radius)

    @property
    def frame_rate(self) -> float:
        """thetadot = com_speed / R [rad/s]: the LVLH frame's rate."""
        return self.com_speed / self.com_radius

    @property
    def tip_speed(self) -> float:
        """V = v_p - com_speed [m/s]: the tip speed relative to the CoM (the tether's delta-v)."""
        return self.release_speed - self.com_speed

    @property
    def spin_rate_abs(self) -> float:
        """omega_abs = V / L [rad/s]."""
        return self.tip_speed / self.arm_length

    @property
    def spin_rate_rel(self) -> float:
        """psidot = omega_abs - thetadot [rad/s], relative to LVLH."""
        return self.spin_rate_abs - self.frame_rate

    @property
    def transfer_time(self) -> float:
        """pi sqrt(a^3 / mu) [s], a = (r + r_a) / 2: release to apogee (two-body)."""
        a = 0.5 * (self.release_radius + self.target_apogee_radius)
        return math.pi * math.sqrt(a**3 / self.mu)


def lunar_transfer_requirement(
    com_radius: float,
    arm_length: float,
    target_apogee_radius: float = EARTH_MOON_DISTANCE,
    *,
    com_speed: float | None = None,
    mu: float = MU_EARTH,
) -> TransferRequirement:
    """The throw from the top of the swing that reaches ``target_apogee_radius`` [m]
    (default the mean Earth-Moon distance, 384 400 km, centre to centre).

    ``com_radius`` R [m] and ``arm_length`` L [m]; ``com_speed`` [m/s] the CoM's horizontal
    speed, default circular sqrt(mu / R) (give the perigee speed for a CoM at the perigee of
    an ellipse). See :class:`TransferRequirement` for the kinematics. Two-body only: the
    Moon's gravity and weak-stability-boundary capture are not modelled.
    """
    R = check.positive("com_radius", com_radius, "m")
    mu = check.positive("mu", mu, "m^3/s^2")
    speed = math.sqrt(mu / R) if com_speed is None else com_speed
    return TransferRequirement(
        com_radius=R,
        arm_length=arm_length,
        target_apogee_radius=target_apogee_radius,
        com_speed=speed,
        mu=mu,
    )


__all__ = [
    "TetherSizing",
    "TransferRequirement",
    "lunar_transfer_requirement",
    "perigee_speed_for_apogee",
    "size_tether",
    "tip_speed_limit",
]
