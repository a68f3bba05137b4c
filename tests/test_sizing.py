"""Tests of MMET spacecraft sizing (webmbs.throw.sizing): tether cross-section, loads, energy,
spin-up, and the lunar-transfer throw."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webmbs.analytic.tension import massive_tension_profile
from webmbs.catalogue.materials import material
from webmbs.errors import InputError
from webmbs.orbits.constants import EARTH_MOON_DISTANCE, MU_EARTH, R_EARTH
from webmbs.orbits.orbit import Orbit
from webmbs.throw.release import release_outcome, rigid_tip_state
from webmbs.throw.sizing import (
    TetherSizing,
    lunar_transfer_requirement,
    perigee_speed_for_apogee,
    size_tether,
    tip_speed_limit,
)
from webmbs.units import km

ZYLON = material("zylon")  # 5.8 GPa, 1560 kg/m^3
DYNEEMA = material("dyneema")  # 3.3 GPa, 970 kg/m^3


def test_area_tends_to_the_massless_tether_value_at_low_speed() -> None:
    """A = m V^2 / L / (sigma_u / SF - rho V^2 / 2): its ratio to the massless-tether area
    m V^2 SF / (L sigma_u) is exactly 1 / (1 - rho V^2 SF / (2 sigma_u)) (1e-12), which
    tends to 1 as V -> 0 like V^2 (2.7e-7 at 1 m/s, 2.7e-3 at 100 m/s for Zylon, SF 2)."""
    m, L, sf = 500.0, 30 * km, 2.0
    sigma, rho = ZYLON.ultimate_strength, ZYLON.density
    for V, bound in ((1.0, 3e-7), (10.0, 3e-5), (100.0, 3e-3)):
        s = size_tether(ZYLON, m, V, arm_length=L, safety_factor=sf)
        massless = m * V * V * sf / (L * sigma)
        ratio = s.area / massless
        assert ratio == pytest.approx(1.0 / (1.0 - rho * V * V * sf / (2.0 * sigma)), rel=1e-12)
        assert 0.0 < ratio - 1.0 < bound


def test_root_stress_equals_allowable_and_loads_match_the_tension_profile() -> None:
    """The sized tether's root stress is sigma_u / SF (safety_factor == SF to 1e-12); root
    and tip tensions equal the parabolic profile Omega^2 [m L + rho A (L^2 - s^2) / 2] of
    webmbs.analytic.tension at s = 0 and s = L; masses, spin and diameter follow (1e-12)."""
    s = size_tether(DYNEEMA, 1000.0, 1200.0, arm_length=40 * km, safety_factor=2.5)
    assert isinstance(s, TetherSizing)
    assert s.safety_factor == pytest.approx(2.5, rel=1e-12)
    assert s.peak_stress == pytest.approx(DYNEEMA.ultimate_strength / 2.5, rel=1e-12)
    w2, rho_a = s.spin_rate**2, DYNEEMA.density * s.area
    profile = massive_tension_profile(np.array([0.0, 40 * km]), w2, 1000.0, 40 * km, rho_a)
    assert s.root_tension == pytest.approx(profile[0], rel=1e-12)
    assert s.tip_tension == pytest.approx(profile[1], rel=1e-12)
    assert s.tip_tension == pytest.approx(1000.0 * 1200.0**2 / (40 * km), rel=1e-12)
    np.testing.assert_allclose(s.tension(np.array([0.0, 40 * km])), profile, rtol=1e-12)
    assert s.spin_rate == pytest.approx(1200.0 / (40 * km), rel=1e-15)
    assert s.spin_period == pytest.approx(2 * math.pi * 40 * km / 1200.0, rel=1e-15)
    assert s.tether_mass == pytest.approx(DYNEEMA.density * s.area * 40 * km, rel=1e-15)
    assert s.total_tether_mass == 2 * s.tether_mass
    assert math.pi * s.diameter**2 / 4 == pytest.approx(s.area, rel=1e-14)


def test_spin_rate_input_is_the_same_design() -> None:
    """Giving the spin rate Omega instead of the arm gives L = V / Omega and the same area."""
    a = size_tether(ZYLON, 200.0, 1500.0, arm_length=25 * km)
    b = size_tether(ZYLON, 200.0, 1500.0, spin_rate=1500.0 / (25 * km))
    assert b.arm_length == pytest.approx(25 * km, rel=1e-15)
    assert b.area == pytest.approx(a.area, rel=1e-14)


def test_tip_speed_limit_raises_with_the_limit() -> None:
    """At or above sqrt(2 sigma_u / (rho SF)) (Dyneema, SF 2: sqrt(3.3e9 / 970) = 1844.5 m/s)
    the sizing is impossible: the error names 'tip_speed' and the limit. Just below it the
    area is finite but grows without bound (A ~ 1 / (V_max - V))."""
    limit = tip_speed_limit(DYNEEMA, 2.0)
    assert limit == pytest.approx(math.sqrt(3.3e9 / 970.0), rel=1e-14)
    assert limit == pytest.approx(DYNEEMA.characteristic_velocity / math.sqrt(2.0), rel=1e-15)
    for V in (limit, 1.01 * limit):
        with pytest.raises(InputError, match=r"'tip_speed' must be < sqrt\(2 sigma_u") as info:
            size_tether(DYNEEMA, 100.0, V, arm_length=10 * km)
        assert f"{limit!r}" in str(info.value) and "Dyneema SK75" in str(info.value)
    near = size_tether(DYNEEMA, 100.0, 0.999 * limit, arm_length=10 * km)
    far = size_tether(DYNEEMA, 100.0, 0.99 * limit, arm_length=10 * km)
    assert near.area > 9.0 * far.area


def test_energy_and_spin_up_time() -> None:
    """KE = 1/2 I Omega^2 with I = 2 m L^2 + 2 rho A L^3 / 3 + I_f (by hand, 1e-12). Constant
    torque: t = I Omega / tau. A DC motor line tau_s (1 - Omega / Omega_0): the integral of
    I / tau gives t = I Omega_0 / tau_s ln(Omega_0 / (Omega_0 - Omega)) (quad to 1e-9). A
    torque that reaches zero before the spin rate raises."""
    s = size_tether(ZYLON, 1000.0, 1500.0, arm_length=50 * km, facility_inertia=2e6)
    inertia = 2 * 1000.0 * (50 * km) ** 2 + 2 * ZYLON.density * s.area * (50 * km) ** 3 / 3 + 2e6
    assert s.inertia == pytest.approx(inertia, rel=1e-12)
    assert s.kinetic_energy == pytest.approx(0.5 * inertia * s.spin_rate**2, rel=1e-12)
    assert s.angular_momentum == pytest.approx(inertia * s.spin_rate, rel=1e-12)
    assert s.spin_up_time(100.0) == pytest.approx(inertia * s.spin_rate / 100.0, rel=1e-12)
    assert s.spin_up_time(100.0, initial_spin_rate=0.5 * s.spin_rate) == pytest.approx(
        0.5 * inertia * s.spin_rate / 100.0, rel=1e-12
    )
    w0, tau_s = 2.0 * s.spin_rate, 200.0
    t = s.spin_up_time(lambda w: tau_s * (1.0 - w / w0))
    expected = inertia * w0 / tau_s * math.log(w0 / (w0 - s.spin_rate))
    assert t == pytest.approx(expected, rel=1e-9)
    with pytest.raises(InputError, match="'torque' must be > 0"):
        s.spin_up_time(lambda w: tau_s * (1.0 - w / (0.5 * s.spin_rate)))
    with pytest.raises(InputError, match="'initial_spin_rate' must be <"):
        s.spin_up_time(100.0, initial_spin_rate=2.0 * s.spin_rate)


def test_perigee_speed_for_the_lunar_distance() -> None:
    """Vis-viva at perigee r_p = 6778 km for apogee r_a = 384 400 km:
    v_p = sqrt(2 mu r_a / (r_p (r_p + r_a))) = sqrt(2 * 3.986004418e14 * 3.844e8 /
    (6.778e6 * 3.91178e8)) = 10 750.72 m/s (0.01 m/s), below the local escape speed
    sqrt(2 mu / r_p) = 10 845.09 m/s. (About 10.75 km/s, not the 10.9 km/s sometimes quoted,
    which is nearer the escape speed.)"""
    v = perigee_speed_for_apogee(6778 * km, 384400 * km)
    assert v == pytest.approx(10750.72, abs=0.01)
    assert v < math.sqrt(2 * MU_EARTH / (6778 * km)) == pytest.approx(10845.09, abs=0.01)
    assert perigee_speed_for_apogee(7e6, 7e6) == pytest.approx(math.sqrt(MU_EARTH / 7e6))


def test_lunar_transfer_from_a_circular_orbit() -> None:
    """From a circular CoM orbit at 400 km with a 50 km arm: V = v_p(R + L) - n R and
    psidot = V / L - n; a rigid tip with that spin, released at the top of the swing, has
    its Kepler apogee at the Moon's distance (1e-9 relative). V is about 3.04 km/s, above
    every fibre's limit at SF 2 (Zylon 1.93 km/s): the circular-orbit throw is not feasible,
    which is why an MMET throws from the perigee of an elliptic orbit."""
    orbit = Orbit.circular(400 * km)
    R = orbit.semi_major_axis
    req = lunar_transfer_requirement(R, 50 * km)
    n = orbit.mean_motion
    assert req.com_speed == pytest.approx(n * R, rel=1e-14)
    v_p = perigee_speed_for_apogee(R + 50 * km, EARTH_MOON_DISTANCE)
    assert req.tip_speed == pytest.approx(v_p - n * R, rel=1e-14)
    assert req.spin_rate_rel == pytest.approx(req.tip_speed / (50 * km) - n, rel=1e-14)
    r, v = rigid_tip_state(orbit, 0.0, 50 * km, 0.0, req.spin_rate_rel)
    out = release_outcome(0.0, r, v)
    assert out.apogee_radius == pytest.approx(EARTH_MOON_DISTANCE, rel=1e-9)
    assert out.perigee_radius == pytest.approx(R + 50 * km, rel=1e-9)
    assert 3000.0 < req.tip_speed < 3100.0
    assert req.tip_speed > tip_speed_limit(ZYLON, 2.0)
    assert 4.9 * 86400 < req.transfer_time < 5.1 * 86400


def test_demonstration_lunar_throw_from_an_elliptic_orbit() -> None:
    """A demonstration mission: the MMET's CoM at the perigee (400 km altitude) of an orbit
    with a 20 000 km apogee; a 50 km Zylon arm (SF 2) throws a 1000 kg payload from the top
    of the swing. The requirement's tip speed (about 1.04 km/s) is sized, and the rigid tip
    on the elliptic orbit with the sized spin rate reaches the Moon's distance (1e-9)."""
    orbit = Orbit.from_altitudes(400 * km, 20000 * km)
    rp = orbit.perigee_radius
    v_perigee = float(np.linalg.norm(orbit.state().velocity))
    req = lunar_transfer_requirement(rp, 50 * km, com_speed=v_perigee)
    assert 1000.0 < req.tip_speed < 1100.0
    design = size_tether(ZYLON, 1000.0, req.tip_speed, arm_length=50 * km, safety_factor=2.0)
    assert design.safety_factor == pytest.approx(2.0, rel=1e-12)
    assert design.spin_rate == pytest.approx(req.spin_rate_abs, rel=1e-14)
    r, v = rigid_tip_state(orbit, 0.0, 50 * km, 0.0, design.spin_rate - req.frame_rate)
    out = release_outcome(0.0, r, v)
    assert out.apogee_radius == pytest.approx(EARTH_MOON_DISTANCE, rel=1e-9)
    assert 100.0 < design.total_tether_mass < 2000.0  # a few hundred kilograms of Zylon


def test_sizing_bad_inputs() -> None:
    """Errors name the argument: both or neither of arm_length and spin_rate, SF < 1, a
    negative payload, a non-material, a target below the release radius, a CoM already
    faster than the throw needs."""
    with pytest.raises(InputError, match="exactly one of 'arm_length'"):
        size_tether(ZYLON, 100.0, 1000.0)
    with pytest.raises(InputError, match="exactly one of 'arm_length'"):
        size_tether(ZYLON, 100.0, 1000.0, arm_length=1e4, spin_rate=0.1)
    with pytest.raises(InputError, match="'safety_factor' must be >= 1"):
        size_tether(ZYLON, 100.0, 1000.0, arm_length=1e4, safety_factor=0.5)
    with pytest.raises(InputError, match=r"'payload_mass' must be > 0 \[kg\]"):
        size_tether(ZYLON, -1.0, 1000.0, arm_length=1e4)
    with pytest.raises(InputError, match="'material' must be a Material"):
        size_tether("zylon", 100.0, 1000.0, arm_length=1e4)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="'target_apogee_radius' must be >"):
        lunar_transfer_requirement(R_EARTH + 400 * km, 50 * km, target_apogee_radius=6e6)
    with pytest.raises(InputError, match="'com_speed' must be below the release speed"):
        lunar_transfer_requirement(R_EARTH + 400 * km, 50 * km, com_speed=11e3)
    with pytest.raises(InputError, match="'apogee_radius' must be >= 'perigee_radius'"):
        perigee_speed_for_apogee(7e6, 6.9e6)
