"""The orbital environment: zonal gravity, drag, electrodynamic tethers, solar pressure.

Each check runs a model through :class:`webmbs.Simulation` with one
:class:`webmbs.environment.Environment` part on, and compares what the run gives with a
closed form of ``../shared/reference/environment.md``:

- J2: the centre of mass's secular RAAN and argument-of-perigee rates (first-order secular
  theory, Vallado ch. 9) over 10 orbits of an inclined, eccentric orbit (inertial frame).
- Drag: the decay of a compact body's circular orbit in the exponential atmosphere against
  da/dt = -rho (C_d A / m) sqrt(mu a) (1 - w_E a / v)^2, integrated by scipy (orbital
  frame); the steady lag angle of a hanging dumbbell against the quasi-static balance of
  the gravity-gradient and drag torques.
- EDT: the force of a constant current along a straight tether against I L x B; the
  semi-major-axis decay of an equatorial orbit under a constant current in an aligned
  dipole against da/dt = 2 a^(3/2) F_t / (m sqrt(mu)); the OML current of a bare tether in
  a uniform plasma under a linear bias against (2/3) e N_e (p / pi) sqrt(2 e E_m / m_e) L^(3/2).
- SRP: the force against P C_r A (1 AU / d)^2, and zero in the Earth's shadow.
- Off: an environment without parts gives the unperturbed run to the last bit.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import constants
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import webmbs as wm
from webmbs.environment import (
    ConstantCurrent,
    DipoleField,
    Drag,
    Electrodynamic,
    Environment,
    ExponentialAtmosphere,
    SolarPressure,
    ZonalGravity,
    fitted_secular_rate,
    secular_rates,
)
from webmbs.environment.earth import earth_angle, fixed_from_inertial, moment_at, sidereal_angle
from webmbs.environment.magnetic import UniformField
from webmbs.environment.model import BareTether
from webmbs.environment.plasma import UniformPlasma
from webmbs.orbits import mean_from_true
from webmbs.orbits.constants import OMEGA_EARTH
from webmbs.orbits.eclipse import JD_J2000, julian_date, sun_direction
from webmbs.units import deg, km
from webmbs.validate.case import CaseResult, Context

SOURCE_J2 = (
    "first-order secular J2 rates (Vallado, Fundamentals of Astrodynamics and Applications, "
    "ch. 9; environment.md): dRAAN/dt = -(3/2) n J2 (R/p)^2 cos i, d(argp)/dt = "
    "(3/4) n J2 (R/p)^2 (5 cos^2 i - 1)"
)
J2_TOLERANCE = 0.01
J2_REASON = (
    "the issue's 1 %: the first-order theory leaves out J2^2 terms (about 1e-3 of the rate) "
    "and the fit of 10 orbits of osculating elements with short-period harmonics leaves "
    "about 1e-3 of the argument of perigee's"
)


def _pair(length: float, mass: float, orbit: wm.Orbit, psi: float = 0.0) -> wm.TetherSystem:
    """Two point masses ``mass`` [kg] ("lower", "upper") on a soft massless tether of
    ``length`` [m] (E A = 1e4 N: its axial step is the orbit's, not below it)."""
    return wm.TetherSystem(
        orbit=orbit,
        tether=wm.Tether(length=length, axial_stiffness=1e4, mass_per_length=0.0),
        end_a=wm.PointMass(mass, "lower"),
        end_b=wm.PointMass(mass, "upper"),
        attitude=wm.Attitude(psi=psi),
    )


def _elements(res: wm.Results) -> list:
    r, v = res["com_position"].values, res["com_velocity"].values
    return [wm.elements_from_state(ri, vi) for ri, vi in zip(r, v, strict=True)]


def j2_cases(ctx: Context) -> list[CaseResult]:
    orbits = 4 if ctx.quick else 10
    orbit = wm.Orbit(
        semi_major_axis=7000 * km,
        eccentricity=0.05,
        inclination=50 * deg,
        raan=30 * deg,
        arg_perigee=40 * deg,
        true_anomaly=0.0,
    )
    env = Environment(gravity=ZonalGravity(j_max=2))
    sim = wm.Simulation(
        _pair(1 * km, 500.0, orbit), frame="inertial", environment=env, samples_per_orbit=100
    )
    res = sim.run(orbits=orbits)
    el = _elements(res)
    t = res.time
    mean_anomaly = np.unwrap([mean_from_true(e.true_anomaly, e.eccentricity) for e in el])
    raan = np.unwrap([e.raan for e in el])
    argp = np.unwrap([e.arg_perigee for e in el])
    ref = secular_rates(
        orbit.semi_major_axis,
        orbit.eccentricity,
        orbit.inclination,
        wm.MU_EARTH,
        wm.R_EARTH,
        env.gravity.coefficients[0],
    )
    detail = f"{orbits} orbits, a = 7000 km, e = 0.05, i = 50 deg, RK44 in the inertial frame"
    return [
        CaseResult(
            name="env_j2_raan_rate",
            quantity="secular RAAN rate [rad/s]",
            measured=fitted_secular_rate(t, raan, mean_anomaly),
            reference=ref[0],
            tolerance=J2_TOLERANCE,
            source=SOURCE_J2,
            tolerance_reason=J2_REASON,
            unit="rad/s",
            detail=detail,
        ),
        CaseResult(
            name="env_j2_argp_rate",
            quantity="secular argument-of-perigee rate [rad/s]",
            measured=fitted_secular_rate(t, argp, mean_anomaly),
            reference=ref[1],
            tolerance=J2_TOLERANCE,
            source=SOURCE_J2,
            tolerance_reason=J2_REASON,
            unit="rad/s",
            detail=detail,
        ),
    ]


SOURCE_DECAY = (
    "circular-orbit decay from dE/dt = F . v, E = -mu m / (2a): da/dt = -rho(a) (C_d A / m) "
    "sqrt(mu a) (1 - w_E a / v)^2 for an equatorial prograde orbit in an atmosphere turning "
    "with the Earth (environment.md), integrated by scipy's solve_ivp"
)


def drag_decay_case(ctx: Context) -> CaseResult:
    orbits = 2 if ctx.quick else 5
    altitude, mass, area, cd = 300 * km, 100.0, 1.0, 2.2
    orbit = wm.Orbit.circular(altitude=altitude)
    atmosphere = ExponentialAtmosphere()
    env = Environment(
        drag=Drag(
            atmosphere=atmosphere,
            areas={"lower": area, "upper": area},
            body_cd=cd,
            tether_diameter=0.0,
        )
    )
    sim = wm.Simulation(_pair(100.0, mass, orbit), environment=env, samples_per_orbit=50)
    res = sim.run(orbits=orbits)
    a_sim = np.array([e.semi_major_axis for e in _elements(res)])
    ballistic = cd * 2 * area / (2 * mass)

    def rate(_t, y):
        a = y[0]
        v = np.sqrt(wm.MU_EARTH / a)
        rho = atmosphere.density_at_altitude(np.array([a - wm.R_EARTH]))[0]
        return [-rho * ballistic * np.sqrt(wm.MU_EARTH * a) * (1 - OMEGA_EARTH * a / v) ** 2]

    ref = solve_ivp(rate, (0.0, res.time[-1]), [a_sim[0]], rtol=1e-10, atol=1e-6)
    drop_sim, drop_ref = a_sim[0] - a_sim[-1], a_sim[0] - ref.y[0, -1]
    return CaseResult(
        name="env_drag_circular_decay",
        quantity=f"semi-major-axis drop over {orbits} orbits [m]",
        measured=drop_sim,
        reference=drop_ref,
        tolerance=0.01,
        source=SOURCE_DECAY,
        tolerance_reason="the issue's 1 %: the osculating a of a 100 m dumbbell differs from "
        "a point's by its gravity-gradient coupling, (L/a)^2 ~ 1e-10, and the held drag "
        "(second order in the step) by about 1e-6 of the drop",
        unit="m",
        detail="two 100 kg masses of 1 m^2, C_d 2.2, 300 km, the orbital frame",
    )


SOURCE_LAG = (
    "the quasi-static in-plane balance of a rigid dumbbell on its circular orbit: the "
    "gravity-gradient torque of the exact field on the two masses and the drag torque "
    "sum rho_i x F_i about the centre of mass (F_i = -rho C_d A |v_rel| v_rel / 2, the "
    "body turning at n, the atmosphere at w_E) cancel (environment.md), solved by brentq "
    "at every sample's radius"
)


def _lag_torque(phi: float, radius: float, lengths: tuple[float, float], drag: tuple) -> float:
    """The orbit-normal torque [N m] on a dumbbell at ``phi`` [rad] from the local vertical
    (upper end ahead), its CoM at ``radius`` [m], ends at ``lengths`` [m] below and above
    it, with ``drag`` = (masses [kg], drag areas C_d A [m^2], atmosphere)."""
    masses, cd_areas, atmosphere = drag
    n = np.sqrt(wm.MU_EARTH / radius**3)
    axis = np.array([np.cos(phi), np.sin(phi), 0.0])  # radial, along-track, normal
    torque = 0.0
    for offset, m, cda in zip((-lengths[0], lengths[1]), masses, cd_areas, strict=True):
        rho_vec = offset * axis
        r = np.array([radius, 0.0, 0.0]) + rho_vec
        dist = np.linalg.norm(r)
        wind = (n - OMEGA_EARTH) * np.array([-r[1], r[0], 0.0])
        density = atmosphere.density_at_altitude(np.array([dist - wm.R_EARTH]))[0]
        force = -0.5 * density * cda * np.linalg.norm(wind) * wind - wm.MU_EARTH * m * r / dist**3
        torque += rho_vec[0] * force[1] - rho_vec[1] * force[0]
    return torque


def drag_lag_case(ctx: Context) -> CaseResult:
    orbits = 1 if ctx.quick else 2
    masses, areas, cd, length = (50.0, 50.0), (10.0, 0.0), 2.2, 2 * km
    atmosphere = ExponentialAtmosphere()
    orbit = wm.Orbit.circular(altitude=300 * km)
    env = Environment(
        drag=Drag(atmosphere=atmosphere, areas={"lower": areas[0]}, body_cd=cd, tether_diameter=0.0)
    )
    drag = (masses, tuple(cd * a for a in areas), atmosphere)
    half = (0.5 * length, 0.5 * length)

    def equilibrium(radius: float) -> float:
        return brentq(_lag_torque, -0.5, 0.5, args=(radius, half, drag))

    phi0 = equilibrium(orbit.semi_major_axis)
    system = _pair(length, masses[0], orbit, psi=phi0)
    if _lead_angle(system.network().positions[None])[0] * phi0 < 0:  # psi's sense
        system = _pair(length, masses[0], orbit, psi=-phi0)
    sim = wm.Simulation(system, environment=env, samples_per_orbit=100)
    res = sim.run(orbits=orbits)
    measured = _lead_angle(res["position"].values)
    radius = np.linalg.norm(res["com_position"].values, axis=1)
    reference = np.array([equilibrium(r) for r in radius])
    return CaseResult(
        name="env_drag_hanging_lag_angle",
        quantity=f"mean in-plane lag angle over {orbits} orbits [rad]",
        measured=float(measured.mean()),
        reference=float(reference.mean()),
        tolerance=5e-3,
        source=SOURCE_LAG,
        tolerance_reason="the run starts at the equilibrium, which then drifts as the orbit "
        "decays (1.5 km an orbit, the density up 3 %): the pitch libration this leaves, "
        "averaged over 1-2 of its periods (T / sqrt 3); measured 3.4e-4",
        unit="rad",
        detail=f"a 2 km dumbbell of two 50 kg masses, 10 m^2 on the lower one, C_d 2.2, 300 km "
        f"equatorial, orbital frame: measured {np.degrees(measured.mean()):.4g} deg "
        f"(from {np.degrees(measured.min()):.4g} to {np.degrees(measured.max()):.4g})",
    )


def _lead_angle(positions: np.ndarray) -> np.ndarray:
    """The angle [rad] of the chord lower -> upper from the local vertical, positive with
    the upper end ahead, for inertial positions (nt, n, 3) (equatorial orbit: the plane is
    the x-y plane)."""
    chord = positions[:, -1] - positions[:, 0]
    centre = 0.5 * (positions[:, -1] + positions[:, 0])
    up = centre / np.linalg.norm(centre, axis=1)[:, None]
    ahead = np.cross(np.array([0.0, 0.0, 1.0]), up)
    return np.arctan2(np.einsum("ij,ij->i", chord, ahead), np.einsum("ij,ij->i", chord, up))


SOURCE_LORENTZ = "the force on a straight conductor in a uniform field, F = I L x B"


def lorentz_force_case(ctx: Context) -> CaseResult:
    current, b_field = 2.0, np.array([1e-5, -2e-5, 3e-5])
    env = Environment(
        electrodynamic=Electrodynamic(current=ConstantCurrent(current), field=UniformField(b_field))
    )
    system = _pair(2 * km, 100.0, wm.Orbit.circular(altitude=700 * km), psi=20 * deg)
    system = dataclasses.replace(
        system, tether=dataclasses.replace(system.tether, n_segments=20, mass_per_length=1e-3)
    )
    sim = wm.Simulation(system, frame="inertial", environment=env, samples_per_orbit=20)
    res = sim.run(duration=0.05 * sim.orbit_period)
    r = res["position"].values
    angles = [earth_angle(sidereal_angle(env.epoch), t) for t in res.time]
    b_inertial = np.array([fixed_from_inertial(a).T @ b_field for a in angles])
    expected = current * np.cross(r[:, -1] - r[:, 0], b_inertial)
    measured = res["lorentz_force_total"].values
    scale = current * np.linalg.norm(r[:, -1] - r[:, 0], axis=1) * np.linalg.norm(b_field)
    err = float(np.max(np.linalg.norm(measured - expected, axis=1) / scale))
    return CaseResult(
        name="env_edt_force_uniform_field",
        quantity="Lorentz force on the tether, worst sample, relative to I L B",
        measured=err,
        reference=0.0,
        rel_error=err,
        tolerance=1e-12,
        source=SOURCE_LORENTZ,
        tolerance_reason="round-off: the sum of 20 segments' I l x B against the chord's, "
        "both from positions of 7e6 m (about 1e-16 x 7e6 / 2e3 per difference)",
        detail="2 A along a 2 km, 20-segment tether at 20 deg from the vertical, "
        f"B = {b_field.tolist()} T (Earth-fixed), over {len(res.time)} samples",
    )


SOURCE_EDT_DECAY = (
    "decay under a tangential force on a circular orbit, da/dt = 2 a^(3/2) F_t / "
    "(m sqrt(mu)), F_t = -I L B0 (R/a)^3 for a radial tether in an aligned dipole "
    "(environment.md), integrated by scipy's solve_ivp"
)


def edt_decay_case(ctx: Context) -> CaseResult:
    orbits = 1 if ctx.quick else 3
    current, length, mass, b0 = 1.0, 5 * km, 100.0, 3.0e-5
    orbit = wm.Orbit.circular(altitude=700 * km)
    env = Environment(
        electrodynamic=Electrodynamic(current=ConstantCurrent(current), field=DipoleField(b0=b0))
    )
    sim = wm.Simulation(_pair(length, mass, orbit), environment=env, samples_per_orbit=50)
    res = sim.run(orbits=orbits)
    a_sim = np.array([e.semi_major_axis for e in _elements(res)])
    total = 2 * mass
    chord = np.linalg.norm(res["position"].values[0, -1] - res["position"].values[0, 0])

    def rate(_t, y):
        force = -current * chord * b0 * (wm.R_EARTH / y[0]) ** 3
        return [2 * y[0] ** 1.5 * force / (total * np.sqrt(wm.MU_EARTH))]

    ref = solve_ivp(rate, (0.0, res.time[-1]), [a_sim[0]], rtol=1e-10, atol=1e-6)
    drop_sim, drop_ref = a_sim[0] - a_sim[-1], a_sim[0] - ref.y[0, -1]
    return CaseResult(
        name="env_edt_constant_current_decay",
        quantity=f"semi-major-axis drop over {orbits} orbits [m]",
        measured=drop_sim,
        reference=drop_ref,
        tolerance=0.01,
        source=SOURCE_EDT_DECAY,
        tolerance_reason="the issue's 1 %: the field's r^-3 along a 5 km tether changes the "
        "force by (L/a)^2 ~ 1e-6 and tilts the tether by about 1e-5 rad",
        unit="m",
        detail="1 A up a 5 km radial tether between two 100 kg masses, 700 km "
        "equatorial orbit, aligned dipole of 3.0e-5 T, the orbital frame",
    )


SOURCE_OML = (
    "orbital-motion-limited collection (Sanmartin, Martinez-Sanchez & Ahedo, J. Propulsion "
    "and Power 9(3), 1993): with the ohmic drop negligible and the bias linear, E_m (L - x) "
    "from the anode, I(x) = (2/3) e N_e (p/pi) sqrt(2 e E_m / m_e) (L^1.5 - (L - x)^1.5)"
)


def oml_case(ctx: Context) -> CaseResult:
    n_e, radius = 1e11, 0.5e-3
    plasma = UniformPlasma(n_e)
    env = Environment(
        electrodynamic=Electrodynamic(
            current=BareTether(plasma=plasma, conductivity=1e15),
            field=UniformField(np.array([0.0, 0.0, 3.0e-5])),
        )
    )
    system = _pair(2 * km, 100.0, wm.Orbit.circular(altitude=700 * km))
    tether = dataclasses.replace(
        system.tether, n_segments=40, mass_per_length=1e-3, area=np.pi * radius**2
    )
    sim = wm.Simulation(
        dataclasses.replace(system, tether=tether),
        frame="inertial",
        environment=env,
        samples_per_orbit=20,
    )
    res = sim.run(duration=0.05 * sim.orbit_period)
    chord = np.linalg.norm(res["position"].values[0, -1] - res["position"].values[0, 0])
    e_m = res["edt_emf"].values[0] / chord
    current = res["edt_current"].values[0]
    x = (np.arange(len(current)) + 0.5) * chord / len(current)  # from the lower end
    anode_down = current[0] < 0  # current flows towards the anode
    from_anode = x if anode_down else chord - x
    perimeter = 2 * np.pi * radius
    k = constants.e * n_e * perimeter / np.pi * np.sqrt(2 * constants.e * abs(e_m) / constants.m_e)
    expected = (2 / 3) * k * (chord**1.5 - (chord - from_anode) ** 1.5)
    err = float(np.max(np.abs(np.abs(current) - expected)) / expected.max())
    return CaseResult(
        name="env_oml_current_uniform_plasma",
        quantity="OML current profile, worst segment, relative to the collected current",
        measured=err,
        reference=0.0,
        rel_error=err,
        tolerance=1e-3,
        source=SOURCE_OML,
        tolerance_reason="the march's discretisation over 40 segments (second order; the "
        "bias's square root at the cathode end is its largest term) and E_m's variation "
        "of 3e-4 along the tether, which the closed form takes as its mean",
        detail=f"a 2 km, 1 mm wire, N_e = 1e11 m^-3, B = 3e-5 T north, E_m = {e_m:.4g} V/m, "
        f"collected {abs(current).max():.4g} A",
    )


SOURCE_SRP = "F = P C_r A (1 AU / d)^2 away from the Sun, zero in the cylindrical shadow"


def srp_cases(ctx: Context) -> list[CaseResult]:
    area, cr = 4.0, 1.5
    env = Environment(
        solar_pressure=SolarPressure(areas={"lower": area, "upper": area}, reflectivity=cr)
    )
    sim = wm.Simulation(
        _pair(1 * km, 200.0, wm.Orbit.circular(altitude=500 * km)),
        frame="inertial",
        environment=env,
        samples_per_orbit=200,
    )
    res = sim.run(orbits=1)
    force = np.linalg.norm(res["srp_force_total"].values, axis=1)
    moments = [moment_at(env.epoch, t) for t in res.time]
    g = np.radians([(357.528 + 0.9856003 * (julian_date(m) - JD_J2000)) % 360 for m in moments])
    distance = 1.00014 - 0.01671 * np.cos(g) - 0.00014 * np.cos(2 * g)  # [AU]
    expected = 1361.0 / constants.c * cr * 2 * area / distance**2
    r = res["position"].values
    sun = np.array([sun_direction(m) for m in moments])
    along = np.einsum("tnk,tk->tn", r, sun)
    off_axis = np.linalg.norm(r - along[..., None] * sun[:, None], axis=2)
    dark = np.all((along < 0) & (off_axis < wm.R_EARTH), axis=1)
    lit = ~np.any((along < 0) & (off_axis < wm.R_EARTH), axis=1)
    err = float(np.max(np.abs(force[lit] - expected[lit]) / expected[lit]))
    detail = (
        f"two 4 m^2 ends, C_r 1.5, 500 km circular, one orbit: {lit.sum()} lit and "
        f"{dark.sum()} shadowed samples of {len(force)}"
    )
    return [
        CaseResult(
            name="env_srp_force_lit",
            quantity="SRP force in sunlight, worst sample, relative",
            measured=err,
            reference=0.0,
            rel_error=err,
            tolerance=1e-12,
            source=SOURCE_SRP,
            tolerance_reason="round-off of the same closed form",
            detail=detail,
        ),
        CaseResult(
            name="env_srp_force_shadow",
            quantity="largest SRP force in the shadow [N]",
            measured=float(force[dark].max(initial=0.0)),
            reference=0.0,
            rel_error=float(force[dark].max(initial=0.0) / expected.max()),
            tolerance=0.0,
            source=SOURCE_SRP,
            tolerance_reason="exactly zero in the shadow",
            unit="N",
            detail=detail,
        ),
    ]


def off_case(ctx: Context) -> CaseResult:
    system = _pair(1 * km, 500.0, wm.Orbit.circular(altitude=400 * km), psi=10 * deg)
    base = wm.Simulation(system).run(orbits=0.2)
    zero = Environment(drag=Drag(areas={}, tether_diameter=0.0))
    runs = [wm.Simulation(system, environment=env).run(orbits=0.2) for env in (Environment(), zero)]
    diff = max(float(np.max(np.abs(r["position"].values - base["position"].values))) for r in runs)
    return CaseResult(
        name="env_off_reproduces_unperturbed",
        quantity="largest position difference [m]",
        measured=diff,
        reference=0.0,
        rel_error=diff,
        tolerance=0.0,
        source="the unperturbed run of the same model",
        tolerance_reason="an empty environment builds nothing; a part whose forces are all "
        "zero adds exact zeros: both give the same bits",
        unit="m",
        detail="a 1 km dumbbell at 10 deg over 0.2 orbits: Environment() and drag with "
        "no areas and no tether diameter against environment=None",
    )


def run(ctx: Context) -> list[CaseResult]:
    return [
        *j2_cases(ctx),
        drag_decay_case(ctx),
        drag_lag_case(ctx),
        lorentz_force_case(ctx),
        edt_decay_case(ctx),
        oml_case(ctx),
        *srp_cases(ctx),
        off_case(ctx),
    ]
