"""Tests of payload release (webmbs.throw.release): outcomes, rigid-tip kinematics, aiming, and the
closed-form hanging and spinning release results."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webmbs.errors import InputError
from webmbs.orbits.constants import MU_EARTH, R_EARTH
from webmbs.orbits.orbit import Orbit
from webmbs.throw.aiming import AimResult, aim_release, aim_spin_rate
from webmbs.throw.release import (
    ReleaseOutcome,
    hanging_release,
    hanging_release_apogee_rise,
    interpolated_tip_state,
    release_outcome,
    rigid_tip_state,
    spinning_tip_speed,
)
from webmbs.throw.sizing import perigee_speed_for_apogee
from webmbs.units import deg, km

LEO = Orbit.circular(400 * km)
R0 = LEO.semi_major_axis
N0 = LEO.mean_motion
TWO_PI = 2.0 * math.pi


def wrap(angle: float) -> float:
    """Angle reduced to [-pi, pi)."""
    return (angle + math.pi) % TWO_PI - math.pi


def apse_apogee_radius(r: float, v: float) -> float:
    """Apogee radius of a horizontal release at radius r with speed v above circular:
    vis-viva with h = r v gives r_a = r k / (2 - k), k = r v^2 / mu."""
    k = r * v * v / MU_EARTH
    return r * k / (2.0 - k)


# ---------------------------------------------------------------------------------------------
# ReleaseOutcome
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("t", [0.0, 1234.5, 5000.0])
def test_release_outcome_round_trips_an_orbit(t: float) -> None:
    """A state from Orbit.state_at(t) gives back the orbit's elements (a, e, i, raan, argp,
    true anomaly) and altitudes. Tolerance 1e-9 relative / 1e-9 rad: the conversion loses a
    few ulps of 7e6 m numbers; Kepler's equation is solved to machine precision."""
    orbit = Orbit(8000 * km, 0.12, 51.6 * deg, 40 * deg, 75 * deg, 10 * deg)
    r, v = orbit.state_at(t)
    out = release_outcome(t, r, v)
    later = orbit.propagate(t)
    assert isinstance(out, ReleaseOutcome)
    assert out.time == t
    assert out.elements.semi_major_axis == pytest.approx(orbit.semi_major_axis, rel=1e-9)
    assert out.eccentricity == pytest.approx(orbit.eccentricity, rel=1e-9)
    assert out.inclination == pytest.approx(orbit.inclination, abs=1e-12)
    assert out.elements.raan == pytest.approx(orbit.raan, abs=1e-12)
    assert abs(wrap(out.elements.arg_perigee - orbit.arg_perigee)) < 1e-9
    assert abs(wrap(out.elements.true_anomaly - later.true_anomaly)) < 1e-9
    assert out.apogee_altitude == pytest.approx(orbit.apogee_altitude, rel=1e-9)
    assert out.perigee_altitude == pytest.approx(orbit.perigee_altitude, rel=1e-9)
    assert not out.escaped and not out.hits_body
    assert out.delta_v is None and out.relative_velocity is None
    q = out.quantities()
    assert set(q) == {
        "apogee_altitude",
        "perigee_altitude",
        "apogee_radius",
        "perigee_radius",
        "inclination",
        "eccentricity",
        "semi_major_axis",
        "specific_energy",
    }
    assert q["apogee_radius"] == out.apogee_radius


def test_release_outcome_escape_and_delta_v() -> None:
    """Above escape speed the payload escapes: apogee inf, e > 1; delta_v is |v - v_com|
    (exact arithmetic on 3 numbers, so 1e-12)."""
    r = np.array([R0, 0.0, 0.0])
    v_com = np.array([0.0, math.sqrt(MU_EARTH / R0), 0.0])
    v = np.array([0.0, 1.05 * math.sqrt(2 * MU_EARTH / R0), 0.0])
    out = release_outcome(10.0, r, v, com_velocity=v_com)
    assert out.escaped and out.eccentricity > 1.0
    assert out.apogee_altitude == math.inf and out.apogee_radius == math.inf
    assert out.perigee_radius == pytest.approx(R0, rel=1e-12)
    assert out.delta_v == pytest.approx(v[1] - v_com[1], rel=1e-12)
    assert out.value("delta_v") == out.delta_v
    assert out.speed == pytest.approx(v[1], rel=1e-15)


def test_release_outcome_is_frozen_and_consistent() -> None:
    """The record is frozen, its vectors read-only, and its elements derived from the state."""
    r, v = LEO.state()
    out = release_outcome(0.0, r, v)
    with pytest.raises(AttributeError):
        out.time = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        out.position[0] = 0.0
    with pytest.raises(TypeError):
        ReleaseOutcome(0.0, r, v, elements=out.elements)  # type: ignore[call-arg]


def test_release_outcome_bad_inputs() -> None:
    """Bad inputs name the argument: a 2-vector, a non-finite time, delta_v without the CoM
    velocity, an unknown quantity."""
    r, v = LEO.state()
    with pytest.raises(InputError, match="'r' must be a 3-vector"):
        release_outcome(0.0, [1.0, 2.0], v)
    with pytest.raises(InputError, match="'t' must be finite"):
        release_outcome(math.nan, r, v)
    out = release_outcome(0.0, r, v)
    with pytest.raises(InputError, match="'delta_v' needs the record's 'com_velocity'"):
        out.value("delta_v")
    with pytest.raises(InputError, match="'quantity' must be one of"):
        out.value("apogee")


# ---------------------------------------------------------------------------------------------
# Rigid tip kinematics
# ---------------------------------------------------------------------------------------------


def test_rigid_tip_velocity_is_the_derivative_of_its_position() -> None:
    """On an eccentric inclined orbit with a tilted spinning tether, the tip velocity equals
    the 5-point central difference of the tip position to 1e-7 relative; the same holds for
    the velocity relative to the CoM (which isolates arm du/dt). With h = 0.5 s the stencil's
    truncation error h^4 |r^(5)| / 30 is below 1e-9 m/s and round-off eps |r| / h about 3e-9
    m/s, so 1e-7 of the 120 m/s relative speed is a 4x margin and catches any missing
    frame-rate term (n L = 22 m/s)."""
    orbit = Orbit(7200 * km, 0.05, 30 * deg, 20 * deg, 50 * deg, 0.4)
    arm, psi0, rate, alpha = 20 * km, 0.3, 5e-3, 0.2
    h = 0.5
    for t in (0.0, 700.0, 2900.0):
        times = t + h * np.array([-2.0, -1.0, 1.0, 2.0])
        r_tip = rigid_tip_state(orbit, times, arm, psi0, rate, alpha).position
        r_com = orbit.state_at(times).position
        weights = np.array([1.0, -8.0, 8.0, -1.0]) / (12.0 * h)
        v_fd = weights @ r_tip
        v_rel_fd = weights @ (r_tip - r_com)
        r_t, v_t = rigid_tip_state(orbit, t, arm, psi0, rate, alpha)
        v_rel = v_t - orbit.state_at(t).velocity
        assert np.linalg.norm(v_fd - v_t) < 1e-7 * np.linalg.norm(v_t)
        assert np.linalg.norm(v_rel_fd - v_rel) < 1e-7 * np.linalg.norm(v_rel)
        assert np.linalg.norm(r_t - orbit.state_at(t).position) == pytest.approx(arm, rel=1e-12)


def test_rigid_tip_geometry_in_lvlh() -> None:
    """At psi = 0 the tip is radially above the CoM; at psi = 90 deg it is ahead along-track;
    alpha lifts it along the orbit normal (1e-9 of the arm: vector arithmetic on 7e6 m)."""
    arm = 10 * km
    r_c, v_c = LEO.state()
    x = r_c / np.linalg.norm(r_c)
    z = np.cross(r_c, v_c) / np.linalg.norm(np.cross(r_c, v_c))
    y = np.cross(z, x)
    for psi, alpha, axis in ((0.0, 0.0, x), (math.pi / 2, 0.0, y), (0.0, 0.5, None)):
        r_tip, _ = rigid_tip_state(LEO, 0.0, arm, psi, 0.0, alpha)
        offset = (r_tip - r_c) / arm
        if axis is not None:
            assert np.linalg.norm(offset - axis) < 1e-9
        else:
            assert offset @ z == pytest.approx(math.sin(alpha), abs=1e-9)
            assert offset @ x == pytest.approx(math.cos(alpha), abs=1e-9)


@pytest.mark.parametrize("side, psi", [("upper", 0.0), ("lower", math.pi)])
def test_spinning_tip_speed_formula(side: str, psi: float) -> None:
    """At the top (bottom) of the swing the rigid tip moves horizontally at n R +- omega L
    with omega = n + psidot the absolute rate (1e-12: the same numbers by two routes)."""
    arm, rate = 20 * km, 9.0 * N0
    r_tip, v_tip = rigid_tip_state(LEO, 0.0, arm, psi, rate)
    expected = spinning_tip_speed(R0, arm, N0 + rate, side=side)
    assert np.linalg.norm(v_tip) == pytest.approx(expected, rel=1e-12)
    assert abs(np.dot(r_tip, v_tip)) < 1e-9 * np.linalg.norm(r_tip) * np.linalg.norm(v_tip)
    assert expected == pytest.approx(N0 * R0 + (1 if side == "upper" else -1) * 10 * N0 * arm)


def test_rigid_tip_state_bad_inputs() -> None:
    """The arm must be positive, alpha inside (-90, 90) deg, the orbit an Orbit."""
    with pytest.raises(InputError, match=r"'arm' must be > 0 \[m\]"):
        rigid_tip_state(LEO, 0.0, -1.0, 0.0, 0.0)
    with pytest.raises(InputError, match="'alpha' must be in"):
        rigid_tip_state(LEO, 0.0, 1e3, 0.0, 0.0, alpha=math.pi / 2)
    with pytest.raises(InputError, match="'com_orbit' must be an Orbit"):
        rigid_tip_state("leo", 0.0, 1e3, 0.0, 0.0)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Hanging tether: the 7 L rule
# ---------------------------------------------------------------------------------------------


def test_hanging_release_rise_converges_to_seven_arms() -> None:
    """Upper tip of a hanging tether, CoM at 400 km altitude, L = 1, 10, 100 km: the exact
    Kepler apogee rise above the CoM radius, computed independently from the rigid tip's
    state through elements_from_state, equals the closed form (1e-8 relative: the elements
    of a near-circular state lose about 1e-10), and rise / L -> 7 with
    (rise / L - 7) / (L / R) -> 30 (the series 7 + 30 lambda + 116 lambda^2 + 446 lambda^3;
    the bound 130 lambda^2 covers the cubic term at L = 100 km, lambda = 0.015): the
    first-order error falls tenfold per decade of L and the second-order one a hundredfold,
    with the coefficient 116 (1 %)."""
    first_errors, second_errors = [], []
    for arm in (1 * km, 10 * km, 100 * km):
        hanging = hanging_release(arm, R0)
        r, v = rigid_tip_state(LEO, 0.0, arm, 0.0, 0.0)
        kepler = release_outcome(0.0, r, v).apogee_radius - R0
        assert kepler == pytest.approx(hanging.rise, rel=1e-8)
        assert hanging_release_apogee_rise(arm, R0) == hanging.rise
        lam = arm / R0
        assert hanging.rise_per_arm == pytest.approx(7.0 + 30.0 * lam, abs=130.0 * lam**2)
        assert hanging.rise_above_release == pytest.approx(hanging.rise - arm, rel=1e-14)
        first_errors.append(hanging.rise_per_arm - 7.0)
        second_errors.append(abs(hanging.rise - hanging.second_order_rise) / arm)
    assert all(e > 0 for e in first_errors)
    assert first_errors[1] / first_errors[0] == pytest.approx(10.0, rel=0.05)
    assert first_errors[2] / first_errors[1] == pytest.approx(10.0, rel=0.10)
    assert second_errors[1] / second_errors[0] == pytest.approx(100.0, rel=0.05)
    assert second_errors[0] == pytest.approx(116.0 * (1 * km / R0) ** 2, rel=0.01)
    assert first_errors[0] < 5e-3  # L = 1 km: 7.0044 L
    assert hanging_release(1 * km, R0).first_order_rise == 7 * km


def test_hanging_release_lower_tip_perigee_drops_seven_arms() -> None:
    """The lower tip's perigee lies about 7 L below the CoM radius (series 7 - 30 lambda),
    and matches the Kepler perigee of the rigid tip at psi = pi (1e-8 relative)."""
    arm = 10 * km
    low = hanging_release(arm, R0, side="lower")
    r, v = rigid_tip_state(LEO, 0.0, arm, math.pi, 0.0)
    assert release_outcome(0.0, r, v).perigee_radius - R0 == pytest.approx(low.rise, rel=1e-8)
    lam = arm / R0
    assert -low.rise / arm == pytest.approx(7.0 - 30.0 * lam, abs=120.0 * lam**2)
    assert low.far_radius < low.release_radius < R0


def test_hanging_release_escape_and_bad_inputs() -> None:
    """An upper arm with (1 + L/R)^3 >= 2 escapes (rise inf); the lower arm must be shorter
    than R; the side must be named."""
    assert hanging_release(0.3 * R0, R0).escaped
    assert hanging_release(0.3 * R0, R0).rise == math.inf
    with pytest.raises(InputError, match="'arm' must be < com_radius"):
        hanging_release(R0, R0, side="lower")
    with pytest.raises(InputError, match="'side' must be one of"):
        hanging_release(1e3, R0, side="top")


# ---------------------------------------------------------------------------------------------
# Aiming
# ---------------------------------------------------------------------------------------------

ARM = 20 * km
RATE = 10.0 * N0  # relative spin rate: 11 turns per orbit
PSI0 = 0.3
TURN = TWO_PI / RATE  # one turn relative to LVLH [s]


def spinning_tip(t: float):
    return rigid_tip_state(LEO, t, ARM, PSI0, RATE)


def test_aim_release_maximum_is_at_the_top_of_the_swing() -> None:
    """On a circular orbit the apogee is symmetric in psi about the local vertical, so with
    prograde spin its maximum over a turn is where psi = 0 (tip at the top, moving
    along-track). The aimed phase is 0 within 1e-6 rad (Brent's bracket on a flat maximum,
    about 1e-7 achieved) and the apogee equals the vis-viva value of a horizontal release
    at R + L with n R + (n + psidot) L (1e-9 relative: the error is second order in the
    phase)."""
    res = aim_release(spinning_tip, (0.0, 1.5 * TURN))
    assert isinstance(res, AimResult) and res.mode == "max" and res.residual is None
    assert abs(wrap(PSI0 + RATE * res.time)) < 1e-6
    v_top = spinning_tip_speed(R0, ARM, N0 + RATE)
    expected = apse_apogee_radius(R0 + ARM, v_top) - R_EARTH
    assert res.value == pytest.approx(expected, rel=1e-9)
    assert res.value >= np.max(res.scan_value)
    assert res.outcome.apogee_altitude == res.value


def test_aim_release_hits_a_target_apogee_within_a_metre() -> None:
    """A target 300 km below the best apogee is reached twice per turn, at phases +-psi1
    symmetric about the vertical; each root's apogee, recomputed from the tip state, is
    within 1 m of the target (brentq's 1e-12 relative time tolerance gives micrometres)."""
    best = aim_release(spinning_tip, (0.0, TURN)).value
    target = best - 300 * km
    res = aim_release(spinning_tip, (0.0, 1.5 * TURN), target=target)
    assert res.mode == "target"
    assert abs(res.residual) < 1.0
    assert len(res.solutions) == 3
    phases = [wrap(PSI0 + RATE * s.time) for s in res.solutions]
    for s in res.solutions:
        again = release_outcome(s.time, *spinning_tip(s.time))
        assert abs(again.apogee_altitude - target) < 1.0
    assert phases[0] == pytest.approx(-phases[1], abs=1e-9)
    assert res.time == res.solutions[0].time


def test_aim_release_on_interpolated_samples() -> None:
    """Aiming on cubic-Hermite-interpolated tip samples every 2 s (as a simulation would give)
    finds the same maximum time as the analytic tip within 1e-3 s, and hits a target apogee
    within 1 m on the true tip: the interpolation error is arm (w dt)^4 / 384, about 1e-5 m
    in position, far below what moves the apogee by a metre."""
    times = np.arange(0.0, 1.2 * TURN, 2.0)
    states = rigid_tip_state(LEO, times, ARM, PSI0, RATE)
    tip = interpolated_tip_state(times, states.position, states.velocity)
    window = (times[0], times[-1])
    exact = aim_release(spinning_tip, window)
    approx = aim_release(tip, window)
    assert approx.time == pytest.approx(exact.time, abs=1e-3)
    target = exact.value - 100 * km
    hit = aim_release(tip, window, target=target)
    true_apogee = release_outcome(hit.time, *spinning_tip(hit.time)).apogee_altitude
    assert abs(true_apogee - target) < 1.0
    with pytest.raises(InputError, match="'t' must be in"):
        tip(times[-1] + 1.0)


def test_aim_release_minimum_perigee_and_inclination() -> None:
    """The lowest perigee comes from the tip at the bottom (psi = pi, 1e-6 rad); on an
    inclined orbit the inclination can be aimed at too (residual 1e-12 rad)."""
    res = aim_release(spinning_tip, (0.0, 1.2 * TURN), "min", quantity="perigee_altitude")
    assert abs(wrap(PSI0 + RATE * res.time - math.pi)) < 1e-6
    inclined = Orbit.circular(400 * km, inclination=28.5 * deg, arg_latitude=0.5)

    def tilted_tip(t: float):
        return rigid_tip_state(inclined, t, ARM, PSI0, RATE, alpha=0.3)

    scan = aim_release(tilted_tip, (0.0, TURN), "max", quantity="inclination")
    target = 0.5 * (scan.value + float(np.min(scan.scan_value)))
    hit = aim_release(tilted_tip, (0.0, TURN), target, quantity="inclination")
    assert abs(hit.residual) < 1e-12


def test_aim_release_handles_escape_in_the_window() -> None:
    """A tip fast enough to escape near the top of the swing: the scan shows inf there, the
    maximum is an escape, and a bound target is still found by its inverse-apogee root."""
    # Absolute rate giving 1.05 x the escape speed at the top: about 0.17 rad/s.
    fast = (1.05 * math.sqrt(2 * MU_EARTH / (R0 + ARM)) - N0 * R0) / ARM - N0

    def tip(t: float):
        return rigid_tip_state(LEO, t, ARM, 1.0, fast)

    turn = TWO_PI / fast
    res = aim_release(tip, (0.0, turn))
    assert np.isinf(res.scan_value).any() and np.isfinite(res.scan_value).any()
    assert res.outcome.escaped and res.value == math.inf
    assert abs(wrap(1.0 + fast * res.time)) < 1e-6  # still the top of the swing
    hit = aim_release(tip, (0.0, turn), target=20000 * km)
    assert abs(hit.residual) < 1.0


def test_aim_release_bad_inputs() -> None:
    """An unreachable target names the range reached; a reversed window, an unknown quantity
    or extreme, and a tip function that returns nonsense are rejected."""
    with pytest.raises(InputError, match=r"'target' must lie within the range of apogee_altitude"):
        aim_release(spinning_tip, (0.0, TURN), target=1e9)
    with pytest.raises(InputError, match="'t_window' must have t1 > t0"):
        aim_release(spinning_tip, (10.0, 0.0))
    with pytest.raises(InputError, match="'quantity' must be one of"):
        aim_release(spinning_tip, (0.0, TURN), quantity="apoapsis")
    with pytest.raises(InputError, match="'target' must be one of"):
        aim_release(spinning_tip, (0.0, TURN), target="best")
    with pytest.raises(InputError, match="'tip_state' must return a pair"):
        aim_release(lambda t: 3.0, (0.0, TURN))


def test_aim_spin_rate_matches_vis_viva() -> None:
    """The spin rate whose best-phase apogee is 2000 km: the best phase is the top of the
    swing (psi = 0, 1e-6 rad), the apogee is within 1 m of the target, and the rate equals
    the closed form psidot = (v_p - n R) / L - n with v_p the vis-viva perigee speed at
    R + L (1e-9 relative; brentq on the rate to 1e-15 rad/s)."""
    target = 2000 * km
    res = aim_spin_rate(LEO, 0.0, ARM, target)
    assert abs(res.psi) < 1e-6
    assert abs(res.residual) < 1.0
    v_p = perigee_speed_for_apogee(R0 + ARM, R_EARTH + target)
    expected = (v_p - N0 * R0) / ARM - N0
    assert res.spin_rate_rel == pytest.approx(expected, rel=1e-9)
    assert res.spin_rate_abs == pytest.approx(expected + N0, rel=1e-12)
    assert res.outcome.delta_v == pytest.approx(res.spin_rate_abs * ARM, rel=1e-9)
    with pytest.raises(InputError, match="'target_apogee_altitude' must lie between"):
        aim_spin_rate(LEO, 0.0, ARM, target, spin_rate_bounds=(0.0, 2.0 * N0))
