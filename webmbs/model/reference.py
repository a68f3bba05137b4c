"""The reference tethers and MMET of the model scripts, benchmarks and tests, built in one place.

The reference dumbbell (:func:`reference_dumbbell`): a 10 km massless tether (E A = 1e6 N)
between two 500 kg end masses on a 400 km circular orbit, started 10 deg off the local
vertical. The reference MMET (:func:`reference_mmet`, the defaults of
:data:`MMET_PARAMETERS`): a 1000 kg facility (a 5 m disc) spins two 500 m Dyneema tethers
(1.5 mm, two segments each, damping ratio 0.1) with 50 kg payloads at five times the mean
motion of a 400 km orbit; a maxon RE 40 motor reacts against a 2000 kg m^2 stator and is
off in Earth's shadow.

A model script (:mod:`webmbs.cli.modelscript`) takes the entries of its ``PARAMETERS``
table from :data:`TETHER_PARAMETERS` or :data:`MMET_PARAMETERS` with its own defaults
(:func:`tether_parameters`, :func:`mmet_parameters`), and builds its model from the values
with :func:`tether_system` or :func:`mmet_system`: one name, unit and description per knob
across the scripts, and no model rebuilt field by field. The public path of these names is
:mod:`webmbs.model`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from webmbs.catalogue.materials import material
from webmbs.catalogue.motors import motor
from webmbs.errors import InputError
from webmbs.model.attitude import Attitude
from webmbs.model.bodies import PointMass, RigidBody
from webmbs.model.mmet import MMET, MotorDrive
from webmbs.model.system import TetherSystem
from webmbs.model.tether import Tether
from webmbs.orbits.eclipse import Eclipse
from webmbs.orbits.orbit import Orbit
from webmbs.units import deg, km

Entry = tuple[Any, str, str]  # (default, unit, description), SI

# The knobs of a material tether between two end masses (name: (default, unit,
# description)); the defaults are 10 km of 1 mm Dyneema in one undamped segment, 400 km up.
TETHER_PARAMETERS: dict[str, Entry] = {
    "altitude": (400 * km, "m", "altitude of the circular orbit"),
    "length": (10 * km, "m", "tether length"),
    "diameter": (1e-3, "m", "tether diameter"),
    "material": ("dyneema", "-", "tether material (webmbs.catalogue.materials)"),
    "n_segments": (1, "-", "tether segments"),
    "damping_ratio": (0.0, "-", "axial damping ratio of the tether"),
}

# The knobs of an MMET; the defaults are the reference MMET's (module notes).
MMET_PARAMETERS: dict[str, Entry] = {
    "altitude": (400 * km, "m", "altitude of the circular orbit"),
    "inclination": (0.0, "rad", "orbit inclination"),
    "raan": (0.0, "rad", "right ascension of the ascending node"),
    "facility_mass": (1000.0, "kg", "facility (rotor disc) mass"),
    "hub_radius": (5.0, "m", "facility radius, where the tethers are tied"),
    "tether_length": (500.0, "m", "length of each tether"),
    "tether_diameter": (1.5e-3, "m", "tether diameter"),
    "material": ("dyneema", "-", "tether material (webmbs.catalogue.materials)"),
    "n_segments": (2, "-", "segments per tether"),
    "damping_ratio": (0.1, "-", "axial damping ratio of the tethers"),
    "payload_mass": (50.0, "kg", "mass of each payload"),
    "motor": ("re40", "-", "motor (webmbs.catalogue.motors)"),
    "counter_inertia": (2000.0, "kg m^2", "stator (counter-inertia) moment of inertia"),
    "spin_orbits": (5.0, "-", "initial spin rate in units of the orbit's mean motion"),
}

# The reference MMET's sun direction (ECI, normalised by Eclipse), for its eclipse switch.
REFERENCE_SUN_DIRECTION = (-1.0, 0.2, 0.1)


def _entries(table: Mapping[str, Entry], defaults: Mapping[str, Any]) -> dict[str, Entry]:
    """The entries of ``table`` named in ``defaults``, in the table's order, each with its
    default replaced (or the whole entry, if a ``(default, unit, description)`` is given)."""
    unknown = sorted(set(defaults) - set(table))
    if unknown:
        raise InputError(f"unknown parameters {unknown}; the table's names: {list(table)}")
    out = {}
    for name, (_, unit, description) in table.items():
        if name in defaults:
            value = defaults[name]
            out[name] = value if isinstance(value, tuple) else (value, unit, description)
    return out


def tether_parameters(**defaults: Any) -> dict[str, Entry]:
    """A model script's entries of :data:`TETHER_PARAMETERS`: the names given, with the
    values given as their defaults (SI), in the table's order.

    Raises:
        InputError: a name that is not in the table.
    """
    return _entries(TETHER_PARAMETERS, defaults)


def mmet_parameters(**defaults: Any) -> dict[str, Entry]:
    """A model script's entries of :data:`MMET_PARAMETERS`: the names given, with the values
    given as their defaults (SI), in the table's order.

    Raises:
        InputError: a name that is not in the table.
    """
    return _entries(MMET_PARAMETERS, defaults)


def material_tether(p: Mapping[str, Any], length: float | None = None) -> Tether:
    """The tether of a script's values ``p`` (:data:`TETHER_PARAMETERS`' names): a solid
    round ``p["diameter"]`` [m] tether of ``p["material"]`` in ``p["n_segments"]``
    segments, damping ratio ``p["damping_ratio"]`` (0 if absent), ``length`` [m] long
    (``p["length"]`` if not given)."""
    return Tether.from_material(
        material(p["material"]),
        p["length"] if length is None else length,
        diameter=p["diameter"],
        n_segments=p["n_segments"],
        damping_ratio=p.get("damping_ratio", 0.0),
    )


def tether_system(
    p: Mapping[str, Any], end_a: PointMass, end_b: PointMass, **changes: Any
) -> TetherSystem:
    """``end_a`` and ``end_b`` joined by :func:`material_tether` of ``p`` on the circular
    orbit at ``p["altitude"]`` [m]; ``changes`` replace any other
    :class:`~webmbs.model.system.TetherSystem` argument (``orbit``, ``tether``,
    ``attitude``, ``reel`` ...)."""
    args = {"end_a": end_a, "end_b": end_b, **changes}
    if "orbit" not in args:
        args["orbit"] = Orbit.circular(altitude=p["altitude"])
    if "tether" not in args:
        args["tether"] = material_tether(p)
    return TetherSystem(**args)


def reference_dumbbell(
    tether: Tether | None = None, end_mass: float = 500.0, psi: float = 10 * deg
) -> TetherSystem:
    """The reference dumbbell (module notes), or its like with another ``tether``, other
    ``end_mass`` [kg] at each end ("lower", "upper") or start angle ``psi`` [rad] from the
    local vertical, on the 400 km circular orbit."""
    return TetherSystem(
        orbit=Orbit.circular(altitude=400 * km),
        tether=tether or Tether(length=10 * km, axial_stiffness=1e6, mass_per_length=0.0),
        end_a=PointMass(end_mass, "lower"),
        end_b=PointMass(end_mass, "upper"),
        attitude=Attitude(psi=psi),
    )


def _mmet_values(p: Mapping[str, Any]) -> dict[str, Any]:
    """``p`` over the defaults of :data:`MMET_PARAMETERS`."""
    return {**{name: entry[0] for name, entry in MMET_PARAMETERS.items()}, **p}


def mmet_orbit(p: Mapping[str, Any]) -> Orbit:
    """The circular orbit of an MMET's values ``p``: ``altitude`` [m], ``inclination`` and
    ``raan`` [rad] (missing ones: :data:`MMET_PARAMETERS`' defaults)."""
    q = _mmet_values(p)
    return Orbit.circular(altitude=q["altitude"], inclination=q["inclination"], raan=q["raan"])


def mmet_tether(p: Mapping[str, Any]) -> Tether:
    """Each arm's tether of an MMET's values ``p``: ``tether_length`` [m] of solid round
    ``tether_diameter`` [m] ``material``, ``n_segments`` segments, ``damping_ratio``."""
    q = _mmet_values(p)
    return Tether.from_material(
        material(q["material"]),
        q["tether_length"],
        diameter=q["tether_diameter"],
        n_segments=q["n_segments"],
        damping_ratio=q["damping_ratio"],
    )


def motor_drive(
    p: Mapping[str, Any], sun_direction: tuple[float, float, float] = REFERENCE_SUN_DIRECTION
) -> MotorDrive:
    """The solar-powered motor of an MMET's values ``p``: ``motor`` (a catalogue name)
    against ``counter_inertia`` [kg m^2], off in Earth's shadow with the sun along
    ``sun_direction`` (ECI)."""
    q = _mmet_values(p)
    return MotorDrive(
        motor(q["motor"]),
        counter_inertia=q["counter_inertia"],
        eclipse=Eclipse(sun_direction=sun_direction),
    )


def mmet_system(
    p: Mapping[str, Any], *, names: tuple[str, str] = ("payload A", "payload B"), **changes: Any
) -> MMET:
    """The free MMET of values ``p`` (:data:`MMET_PARAMETERS`' names; missing ones take the
    reference values): :func:`mmet_orbit`, a disc facility of ``facility_mass`` [kg] and
    radius ``hub_radius`` [m] with the tethers tied at its rim, two :func:`mmet_tether` arms
    and two payloads of ``payload_mass`` [kg] called ``names``, spinning at ``spin_orbits``
    mean motions relative to the orbital frame. ``changes`` replace any
    :class:`~webmbs.model.mmet.MMET` argument (``drive``, ``attitude``, ``releases``,
    ``payload_a=None`` ...); the parts they replace are not built."""
    q = _mmet_values(p)
    makers = {
        "orbit": lambda: mmet_orbit(q),
        "facility": lambda: RigidBody.disc(q["facility_mass"], q["hub_radius"]),
        "tether": lambda: mmet_tether(q),
        "payload_a": lambda: PointMass(q["payload_mass"], names[0]),
        "payload_b": lambda: PointMass(q["payload_mass"], names[1]),
        "hub_radius": lambda: q["hub_radius"],
    }
    args = {name: changes[name] if name in changes else make() for name, make in makers.items()}
    if "attitude" not in changes:
        args["attitude"] = Attitude(psi_rate=q["spin_orbits"] * args["orbit"].mean_motion)
    return MMET(**args, **{k: value for k, value in changes.items() if k not in args})


def reference_mmet(**changes: Any) -> MMET:
    """The reference MMET (module notes) with its motor (:func:`motor_drive`);
    ``changes`` replace any :class:`~webmbs.model.mmet.MMET` argument."""
    p = _mmet_values({})
    if "drive" not in changes:
        changes["drive"] = motor_drive(p)
    return mmet_system(p, **changes)
