"""The environment's forces on a network, from inertial states, vectorised over anchors.

:class:`EnvironmentForces` is built once per run from an :class:`Environment` and a
:class:`~webmbs.model.network.PointMassNetwork`; called with the anchors' and bodies'
inertial positions and velocities at one time, it returns every part's force on every
anchor (point masses and attachment points) and on every rigid body's centre of mass, in
inertial axes. The engine calls it once per step (:mod:`webmbs.engine.environment`) and
the simulation again at the stored samples for the result series.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.environment.atmosphere import MsisAtmosphere, msis_moment
from webmbs.environment.drag import compact_kernel, segment_kernel, spread_kernel, wind_kernel
from webmbs.environment.earth import earth_angle, fixed_from_inertial, moment_at, sidereal_angle
from webmbs.environment.magnetic import IgrfField, dipole_of, igrf_moment
from webmbs.environment.model import (
    UPDATE_FRACTION,
    BareTether,
    Electrodynamic,
    Environment,
    wire_diameter,
)
from webmbs.environment.oml import cross, lorentz_forces, oml_current
from webmbs.errors import InputError
from webmbs.model.network import PointMassNetwork
from webmbs.model.robots import RobotPath
from webmbs.orbits.constants import AU, EARTH, CentralBody
from webmbs.orbits.eclipse import JD_J2000, _shadow_core, julian_date, sun_direction

#: the parts' names in the result series, in order
PART_NAMES = {
    "gravity": "zonal",
    "drag": "drag",
    "electrodynamic": "lorentz",
    "solar_pressure": "srp",
}


@dataclass
class Forces:
    """Every part's force at one time, inertial axes [N]: ``anchors[part]`` (n_anchors, 3)
    and ``bodies[part]`` (n_bodies, 3); ``current`` the conducting segments' current [A]
    (positive along the chain) and ``emf`` their motional EMF [V], when there is an EDT."""

    anchors: dict[str, np.ndarray] = field(default_factory=dict)
    bodies: dict[str, np.ndarray] = field(default_factory=dict)
    current: np.ndarray | None = None
    emf: float | None = None

    def total(self) -> tuple[np.ndarray, np.ndarray]:
        """The sum of the parts on the anchors and on the bodies [N]."""
        return sum(self.anchors.values()), sum(self.bodies.values())


def _named(network: PointMassNetwork, areas: Any, what: str) -> tuple[np.ndarray, np.ndarray]:
    """Per anchor and per body areas [m^2] from a name -> area mapping."""
    nodes = {name: i for i, name in enumerate(network.node_names)}
    bodies = {b.name: i for i, b in enumerate(network.bodies)}
    on_anchor = np.zeros(network.n_anchors)
    on_body = np.zeros(len(network.bodies))
    for name, area in areas.items():
        if name in bodies:
            on_body[bodies[name]] = area
        elif name in nodes:
            on_anchor[nodes[name]] = area
        else:
            raise InputError(
                f"'{what}' names {name!r}, which is not a point mass or body of this model "
                f"(its point masses and bodies: {_some(list(nodes) + list(bodies))})"
            )
    return on_anchor, on_body


def _check_epoch(environment: Environment) -> None:
    """Refuse an epoch outside the range of the run's NRLMSIS or IGRF model."""
    checks = []
    if environment.drag is not None and isinstance(environment.drag.atmosphere, MsisAtmosphere):
        checks.append(("NRLMSIS", msis_moment))
    edt = environment.electrodynamic
    if edt is not None and isinstance(edt.field, IgrfField):
        checks.append(("IGRF", igrf_moment))
    for name, check_moment in checks:
        try:
            check_moment(environment.epoch)
        except InputError as exc:
            raise InputError(f"'epoch' is outside the {name} model's range: {exc}") from None


def _some(names: list[str], limit: int = 8) -> str:
    """The first ``limit`` names, and how many more."""
    more = f" and {len(names) - limit} more" if len(names) > limit else ""
    return ", ".join(repr(n) for n in names[:limit]) + more


@dataclass
class _Chain:
    """The conducting chain's segments in chain order and their orientation (+1 when the
    segment runs along the chain)."""

    segments: np.ndarray
    sign: np.ndarray
    area: np.ndarray
    perimeter: np.ndarray

    @classmethod
    def of(cls, network: PointMassNetwork, edt: Electrodynamic) -> _Chain:
        chain = network.chains.get(edt.chain)
        if chain is None:
            raise InputError(
                f"'chain' must be one of this model's chains {sorted(network.chains)} for the "
                f"conducting tether (got {edt.chain!r})"
            )
        index = {(int(i), int(j)): k for k, (i, j) in enumerate(network.segments)}
        segs, sign = [], []
        for a, b in itertools.pairwise(chain):
            k = index.get((int(a), int(b)))
            segs.append(index[(int(b), int(a))] if k is None else k)
            sign.append(-1.0 if k is None else 1.0)
        segs = np.array(segs, dtype=np.int64)
        area = np.asarray(network.areas, dtype=float)[segs]
        current = edt.current
        if isinstance(current, BareTether) and not np.all(np.isfinite(area)):
            raise InputError(
                f"a bare tether needs the cross-section of chain {edt.chain!r}: give its "
                "tether a diameter (or an area)"
            )
        if isinstance(current, BareTether) and current.perimeter is not None:
            perimeter = np.full(len(segs), current.perimeter)
        else:
            perimeter = np.pi * np.sqrt(4.0 * area / np.pi)
        return cls(segs, np.array(sign), area, perimeter)


class EnvironmentForces:
    """The forces of ``environment`` on ``network`` (see the module's docstring).

    Args:
        environment: the parts that are on.
        network: the model's network (segments, names, masses).
        body: the central body (its gravitational parameter, radius and rotation rate).
        period: the orbit period [s] (the default update interval is a five-hundredth of it).
    """

    def __init__(
        self,
        environment: Environment,
        network: PointMassNetwork,
        body: CentralBody = EARTH,
        period: float = 5553.6,
    ) -> None:
        self.env = environment
        _check_epoch(environment)
        interval = environment.update_interval
        #: how long the engine holds an evaluation [s] (Environment.update_interval)
        self.interval = UPDATE_FRACTION * period if interval is None else interval
        self.network = network
        self.body = body
        self.epoch_angle = sidereal_angle(environment.epoch)
        self.segments = np.asarray(network.segments, dtype=np.int64)
        self.node_masses = np.concatenate(
            [network.masses, np.zeros(network.n_anchors - network.n_nodes)]
        )
        self.body_masses = np.array([b.mass for b in network.bodies])
        self.robot_paths = [RobotPath.of(robot, network) for robot in network.robots]
        self._drag_setup()
        self._srp_setup()
        self.chain = (
            None
            if environment.electrodynamic is None
            else _Chain.of(network, environment.electrodynamic)
        )
        self._held: tuple[float, Any, np.ndarray] | None = None  # IGRF: t, dipole, rest
        self._oml_start: Any = None  # the last OML profile

    def _drag_setup(self) -> None:
        drag = self.env.drag
        if drag is None:
            return
        self.drag_anchor_cda, self.drag_body_cda = (
            drag.body_cd * a for a in _named(self.network, drag.areas, "areas")
        )
        if drag.tether_diameter is not None:
            self.diameters = np.full(self.network.n_segments, drag.tether_diameter)
            return
        areas = np.asarray(self.network.areas, dtype=float)
        if not np.all(np.isfinite(areas)):
            raise InputError(
                "'tether_diameter' must be given [m] for drag on segments without a "
                "cross-section (got None); 0 leaves the segments without drag"
            )
        self.diameters = np.array([wire_diameter(a) for a in areas])

    def _srp_setup(self) -> None:
        srp = self.env.solar_pressure
        if srp is not None:
            self.srp_anchor_area, self.srp_body_area = _named(self.network, srp.areas, "areas")

    # -- evaluation ------------------------------------------------------------------------
    def __call__(
        self,
        t: float,
        r: np.ndarray,
        v: np.ndarray,
        r_body: np.ndarray,
        v_body: np.ndarray,
        masses: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Forces:
        """The forces at time ``t`` [s] on anchors at inertial ``r`` [m], ``v`` [m/s]
        (n_anchors, 3) and bodies at ``r_body``, ``v_body`` (n_bodies, 3); ``masses`` the
        node and body masses [kg] when length drives change them."""
        env, out = self.env, Forces()
        angle = earth_angle(self.epoch_angle, t)
        fixed = fixed_from_inertial(angle)
        if env.gravity is not None:
            self._zonal(out, r, r_body, masses)
            self._robots_zonal(out, t, r)
        if env.drag is not None:
            self._drag(out, t, r, v, r_body, v_body, fixed)
        if env.electrodynamic is not None:
            self._lorentz(out, t, r, v, fixed)
        if env.solar_pressure is not None:
            self._srp(out, t, r, r_body)
        return out

    def _zonal(self, out: Forces, r, r_body, masses) -> None:
        node_m, body_m = (self.node_masses, self.body_masses) if masses is None else masses
        if len(node_m) < len(r):
            node_m = np.concatenate([node_m, np.zeros(len(r) - len(node_m))])
        grav = self.env.gravity
        mu, radius = self.body.mu, self.body.radius
        out.anchors["gravity"] = node_m[:, None] * grav.acceleration(r, mu, radius)
        out.bodies["gravity"] = (
            body_m[:, None] * grav.acceleration(r_body, mu, radius)
            if len(r_body)
            else np.zeros((0, 3))
        )

    def _robots_zonal(self, out: Forces, t: float, r: np.ndarray) -> None:
        """Every robot's zonal weight at ``t`` [s], shared by its segment's two nodes as
        (1 - xi, xi) (the robots' engine shares their point-mass weight so)."""
        if not self.robot_paths:
            return
        grav, on = self.env.gravity, out.anchors["gravity"]
        for path in self.robot_paths:
            smp = path.sample(np.array([float(t)]))
            a, b, xi = int(smp["node_a"][0]), int(smp["node_b"][0]), float(smp["xi"][0])
            at = ((1.0 - xi) * r[a] + xi * r[b])[None]
            weight = path.robot.mass * grav.acceleration(at, self.body.mu, self.body.radius)[0]
            on[a] += (1.0 - xi) * weight
            on[b] += xi * weight

    def _density(self, r: np.ndarray, t: float, fixed: np.ndarray) -> np.ndarray:
        return self.env.drag.atmosphere.density(
            r @ fixed.T, np.datetime64(moment_at(self.env.epoch, t))
        )

    def _drag(self, out: Forces, t, r, v, r_body, v_body, fixed) -> None:
        w = self.body.rotation_rate
        wind = wind_kernel(r, v, w)
        i, j = self.segments[:, 0], self.segments[:, 1]
        mid = 0.5 * (r[i] + r[j])
        both = np.concatenate([mid, r, r_body]) if len(r_body) else np.concatenate([mid, r])
        rho = self._density(both, t, fixed)
        m, na = len(mid), len(r)
        on_seg = segment_kernel(
            rho[:m],
            0.5 * (wind[i] + wind[j]),
            r[j] - r[i],
            self.diameters,
            self.env.drag.tether_cd,
        )
        anchors = spread_kernel(on_seg, self.segments, na)
        anchors += compact_kernel(rho[m : m + na], wind, self.drag_anchor_cda)
        out.anchors["drag"] = anchors
        out.bodies["drag"] = (
            compact_kernel(rho[m + na :], wind_kernel(r_body, v_body, w), self.drag_body_cda)
            if len(r_body)
            else np.zeros((0, 3))
        )

    def _field(self, points: np.ndarray, t: float, fixed: np.ndarray) -> np.ndarray:
        """B [T] in inertial axes at inertial ``points``; an IGRF field is evaluated every
        ``field_refresh`` seconds and carried between by a dipole of its moment."""
        edt = self.env.electrodynamic
        model = edt.field
        local = points @ fixed.T
        moment = moment_at(self.env.epoch, t)
        if not isinstance(model, IgrfField):  # a dipole or uniform field: exact every step
            return model.field(local) @ fixed
        held = self._held
        if (
            held is None
            or not 0.0 <= t - held[0] < edt.field_refresh
            or (held[2].shape != local.shape)
        ):
            dipole = dipole_of(model, moment)
            self._held = held = (t, dipole, model.field(local, moment) - dipole.field(local))
        return (held[1].field(local) + held[2]) @ fixed

    def _lorentz(self, out: Forces, t, r, v, fixed) -> None:
        edt, chain = self.env.electrodynamic, self.chain
        seg = self.segments[chain.segments]
        a = np.where(chain.sign > 0, seg[:, 0], seg[:, 1])
        b = np.where(chain.sign > 0, seg[:, 1], seg[:, 0])
        chord = r[b] - r[a]
        mid = 0.5 * (r[a] + r[b])
        field_b = self._field(mid, t, fixed)
        wind = wind_kernel(mid, 0.5 * (v[a] + v[b]), self.body.rotation_rate)
        lengths = np.linalg.norm(chord, axis=1)
        unit = chord / np.where(lengths > 0, lengths, 1.0)[:, None]
        e_m = np.einsum("ij,ij->i", cross(wind, field_b), unit)
        current = self._current(edt, t, e_m, lengths, mid)
        on_seg = lorentz_forces(current, chord, field_b)
        forces = np.zeros_like(r)
        np.add.at(forces, a, 0.5 * on_seg)
        np.add.at(forces, b, 0.5 * on_seg)
        out.anchors["electrodynamic"] = forces
        out.bodies["electrodynamic"] = np.zeros((len(self.body_masses), 3))
        out.current = current
        out.emf = float(e_m @ lengths)

    def _current(self, edt: Electrodynamic, t, e_m, lengths, mid) -> np.ndarray:
        spec, ramp = edt.current, edt.ramp(t)
        if not isinstance(spec, BareTether):
            return np.full(len(lengths), ramp * spec.at(t))
        altitude = np.linalg.norm(mid, axis=1) - self.body.radius
        n_e = spec.plasma.electron_density(altitude)
        profile = oml_current(
            e_m,
            lengths,
            n_e,
            self.chain.perimeter.mean(),
            self.chain.area.mean(),
            spec.conductivity,
            spec.cathode_bias,
            start=self._oml_start,
        )
        self._oml_start = profile  # the next evaluation starts from it (30 % fewer steps)
        return ramp * profile.current

    def _srp(self, out: Forces, t, r, r_body) -> None:
        srp = self.env.solar_pressure
        moment = moment_at(self.env.epoch, t)
        sun = np.asarray(sun_direction(moment))
        scale = srp.pressure * srp.reflectivity * (AU / sun_distance(moment)) ** 2
        lit_a = ~_shadow_core(r, sun, self.body.radius)
        out.anchors["solar_pressure"] = -np.outer(scale * self.srp_anchor_area * lit_a, sun)
        if len(r_body):
            lit_b = ~_shadow_core(r_body, sun, self.body.radius)
            out.bodies["solar_pressure"] = -np.outer(scale * self.srp_body_area * lit_b, sun)
        else:
            out.bodies["solar_pressure"] = np.zeros((0, 3))


def sun_distance(moment: Any) -> float:
    """The Earth-Sun distance [m] (Astronomical Almanac, low-precision formulas for the
    Sun: R = 1.00014 - 0.01671 cos g - 0.00014 cos 2g AU)."""
    g = np.radians((357.528 + 0.9856003 * (julian_date(moment) - JD_J2000)) % 360.0)
    return float((1.00014 - 0.01671 * np.cos(g) - 0.00014 * np.cos(2.0 * g)) * AU)


def environment_forces(
    environment: Environment | None, network: PointMassNetwork, model: Any, frame: str
) -> EnvironmentForces | None:
    """The evaluator of ``environment`` for a simulation of ``model`` in ``frame`` (its
    names, chains and frame checked here, before any run), or None for no perturbation.

    Raises:
        InputError: ``environment`` is not an Environment; zonal gravity in the Hill frame.
    """
    if environment is None:
        return None
    if not isinstance(environment, Environment):
        raise InputError(
            f"'environment' must be an Environment or None (got {type(environment).__name__})"
        )
    if not environment.parts:  # nothing held (a uniform field goes to the engine as is)
        return None
    if frame == "hill" and environment.gravity is not None:
        raise InputError(
            "zonal gravity needs the exact field: frame 'hill' linearises gravity about a "
            "circular orbit (got environment.gravity with frame='hill'); use 'orbital'"
        )
    return EnvironmentForces(environment, network, model.orbit.body, model.orbit.period)
