"""Drive motors: the clipped torque-speed line, spin-up closed forms, the table and lookup."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad

from webmbs.catalogue.motors import MOTORS, RPM, Motor, SpinUpEnergy, motor
from webmbs.errors import InputError


def _motor(**changes: float) -> Motor:
    """Ts = 10 N m, w0 = 100 rad/s (line peak 250 W), P = 200 W: clipped on [27.6, 72.4] rad/s."""
    fields = {
        "name": "test",
        "stall_torque": 10.0,
        "no_load_speed": 100.0,
        "rated_power": 200.0,
        "mass": 5.0,
        "source": "test motor",
    }
    fields.update(changes)
    return Motor(**fields)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Torque-speed characteristic
# ---------------------------------------------------------------------------------------------


def test_line_endpoints_and_regions() -> None:
    """Stall torque at w = 0 and when driven backwards, zero at and above w0, unpowered 0."""
    m = _motor()
    assert m.torque(0.0) == 10.0
    assert m.torque(-5.0) == 10.0
    assert m.torque(100.0) == 0.0
    assert m.torque(150.0) == 0.0
    assert m.torque(10.0) == pytest.approx(9.0)  # on the line: 10 (1 - 0.1)
    assert m.torque(50.0) == pytest.approx(4.0)  # power clip: 200 / 50 < 5
    assert m.torque(90.0) == pytest.approx(1.0)  # line again: 200 / 90 > 1
    for w in (-5.0, 0.0, 50.0, 150.0):
        assert m.torque(w, powered=False) == 0.0


def test_power_clip_bounds_and_continuity() -> None:
    """The clip acts between the roots of Ts w (1 - w/w0) = P; the torque is continuous there,
    never exceeds the line nor P / w, and the shaft power never exceeds P."""
    m = _motor()
    lo, hi = m.power_limited_speeds
    disc = math.sqrt(1.0 - 4.0 * 200.0 / (10.0 * 100.0))
    assert (lo, hi) == pytest.approx((50.0 * (1 - disc), 50.0 * (1 + disc)), rel=1e-15)
    for w in (lo, hi):
        assert m.torque(w - 1e-9) == pytest.approx(m.torque(w + 1e-9), abs=1e-8)
        assert m.torque(w) == pytest.approx(200.0 / w, rel=1e-12)
    w = np.linspace(0.0, 100.0, 10001)
    tau = m.torque(w)
    assert np.max(np.abs(np.diff(tau))) < 0.02  # no jumps on a 0.01 rad/s grid
    assert np.all(tau <= 10.0 * (1.0 - w / 100.0) + 1e-12)
    assert np.max(m.mechanical_power(w)) == pytest.approx(200.0, rel=1e-12)
    inside = (w > lo) & (w < hi)
    np.testing.assert_allclose(tau[inside] * w[inside], 200.0, rtol=1e-12)


def test_power_at_the_line_peak_is_allowed_and_not_clipped() -> None:
    """P = Ts w0 / 4 is the line's own peak: no clip interval, torque = line everywhere."""
    m = _motor(rated_power=250.0)
    assert m.power_limited_speeds is None
    w = np.linspace(0.0, 100.0, 101)
    np.testing.assert_allclose(m.torque(w), 10.0 * (1.0 - w / 100.0), rtol=1e-12, atol=1e-12)


def test_torque_is_vectorised_and_powered_may_be_an_array() -> None:
    """Speeds and the power switch broadcast; 0.0/1.0 illumination values are accepted."""
    m = _motor()
    w = np.array([0.0, 10.0, 150.0])
    np.testing.assert_allclose(m.torque(w, powered=[True, False, True]), [10.0, 0.0, 0.0])
    np.testing.assert_allclose(m.torque(w, powered=np.array([1.0, 1.0, 0.0])), [10.0, 9.0, 0.0])
    assert m.torque(w, powered=False).shape == (3,)
    assert isinstance(m.torque(10.0), float)
    with pytest.raises(InputError, match="'powered' must be a bool"):
        m.torque(1.0, powered=0.5)
    with pytest.raises(InputError, match=r"'relative_speed' must be finite \[rad/s\]"):
        m.torque(math.nan)


# ---------------------------------------------------------------------------------------------
# Spin-up
# ---------------------------------------------------------------------------------------------


def test_spin_up_time_matches_the_exponential_when_the_clip_is_inactive() -> None:
    """P = Ts w0 / 4: w(t) = w0 (1 - exp(-Ts t / (I w0))), so t = -(I w0 / Ts) ln(1 - w / w0)
    (1e-9 relative), and speed_after inverts it."""
    m = _motor(rated_power=250.0)
    inertia = 3.0
    for target in (1.0, 50.0, 99.0):
        closed = -(inertia * 100.0 / 10.0) * math.log(1.0 - target / 100.0)
        t = m.spin_up_time(inertia, target)
        assert t == pytest.approx(closed, rel=1e-9)
        assert m.speed_after(inertia, t) == pytest.approx(target, rel=1e-9)
    assert m.spin_up_time(inertia, 0.0) == 0.0


def test_spin_up_time_with_the_clip_matches_quadrature() -> None:
    """With the power clip the piecewise closed form equals the quadrature of I / tau(w) over
    the motor's own torque (scipy quad, breakpoints at the clip speeds; 1e-9 relative), and
    is longer than the unclipped exponential."""
    m = _motor()
    inertia = 3.0
    lo, hi = m.power_limited_speeds
    for target in (20.0, 50.0, 90.0):
        t = m.spin_up_time(inertia, target)
        points = [w for w in (lo, hi) if w < target]
        numeric, _ = quad(
            lambda w: inertia / m.torque(w),
            0.0,
            target,
            points=points or None,
            epsabs=0.0,
            epsrel=1e-13,
            limit=200,
        )
        assert t == pytest.approx(numeric, rel=1e-9)
        unclipped = -(inertia * 100.0 / 10.0) * math.log(1.0 - target / 100.0)
        assert t >= unclipped * (1.0 - 1e-12)
        if target > lo:
            assert t > unclipped


def test_speed_after_inverts_spin_up_time_in_every_region() -> None:
    """speed_after(spin_up_time(w)) = w on the line, on the clip and on the line again, is
    monotonic and tends to w0."""
    m = _motor()
    inertia = 0.7
    targets = np.array([5.0, 27.0, 40.0, 72.0, 80.0, 99.9])
    times = np.array([m.spin_up_time(inertia, w) for w in targets])
    np.testing.assert_allclose(m.speed_after(inertia, times), targets, rtol=1e-10)
    t = np.linspace(0.0, 100.0, 2001)
    w = m.speed_after(inertia, t)
    assert np.all(np.diff(w) > 0.0) and w[-1] == pytest.approx(100.0, rel=1e-6)
    with pytest.raises(InputError, match=r"'t' must be >= 0 \[s\]"):
        m.speed_after(inertia, -1.0)


def test_spin_up_refuses_the_no_load_speed_and_bad_inputs() -> None:
    """w0 is reached only after infinite time; inertia and speeds are checked."""
    m = _motor()
    with pytest.raises(InputError, match=r"'target_speed' must be < the no-load speed 100.0"):
        m.spin_up_time(1.0, 100.0)
    with pytest.raises(InputError, match=r"'inertia' must be > 0 \[kg m\^2\] \(got 0.0\)"):
        m.spin_up_time(0.0, 1.0)
    with pytest.raises(InputError, match=r"'target_speed' must be >= 0 \[rad/s\] \(got -1.0\)"):
        m.spin_up_time(1.0, -1.0)


def test_energy_to_speed() -> None:
    """Kinetic energy I w^2 / 2; electrical energy = kinetic / efficiency."""
    energy = _motor(efficiency=0.8).energy_to_speed(2.0, 30.0)
    assert isinstance(energy, SpinUpEnergy)
    assert energy.kinetic == pytest.approx(900.0)
    assert energy.electrical == pytest.approx(1125.0)
    assert _motor().energy_to_speed(2.0, 30.0).electrical == pytest.approx(900.0)
    with pytest.raises(InputError, match=r"'speed' must be >= 0 \[rad/s\]"):
        _motor().energy_to_speed(2.0, -1.0)


# ---------------------------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "unit"),
    [
        ("stall_torque", "N m"),
        ("no_load_speed", "rad/s"),
        ("rated_power", "W"),
        ("mass", "kg"),
    ],
)
@pytest.mark.parametrize("value", [-1.0, 0.0])
def test_non_positive_fields_are_refused_with_their_name_and_unit(
    field: str, unit: str, value: float
) -> None:
    """e.g. 'stall_torque' must be > 0 [N m] (got -1.0)."""
    with pytest.raises(InputError, match=rf"'{field}' must be > 0 \[{unit}\] \(got {value}\)"):
        _motor(**{field: value})


def test_rated_power_above_the_line_peak_is_refused() -> None:
    """A linear DC motor delivers at most Ts w0 / 4 = 250 W here."""
    with pytest.raises(
        InputError,
        match=r"'rated_power' must be <= stall_torque \* "
        r"no_load_speed / 4 = 250.0 \[W\].*\(got 251.0\)",
    ):
        _motor(rated_power=251.0)


def test_other_fields_are_validated() -> None:
    """Efficiency in (0, 1], non-empty name and source, numbers not strings; frozen record."""
    with pytest.raises(InputError, match=r"'efficiency' must be in \(0.0, 1.0\]"):
        _motor(efficiency=0.0)
    with pytest.raises(InputError, match=r"'efficiency' must be in \(0.0, 1.0\]"):
        _motor(efficiency=1.2)
    with pytest.raises(InputError, match="'name' must be a non-empty string"):
        _motor(name=" ")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="'source' must be a non-empty string"):
        _motor(source="")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="'mass' must be a real number"):
        _motor(mass="5")  # type: ignore[arg-type]
    with pytest.raises(dataclasses.FrozenInstanceError):
        _motor().mass = 1.0  # type: ignore[misc]
    assert dataclasses.replace(_motor(), mass=2.0).mass == 2.0


# ---------------------------------------------------------------------------------------------
# Table and lookup
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(MOTORS))
def test_table_entries_are_valid_and_sourced(name: str) -> None:
    """Each entry is a validated record in SI with a source, and plausible magnitudes."""
    m = MOTORS[name]
    assert m.name == name
    assert dataclasses.replace(m) == m  # re-validates
    assert 1e-3 < m.stall_torque < 1e4
    assert 1.0 < m.no_load_speed < 1e4
    assert m.rated_power <= m.max_line_power
    assert 0.1 < m.mass < 1000.0
    assert len(m.source) > 40


def test_table_holds_a_reaction_wheel_and_a_large_torque_motor() -> None:
    """The required classes are present, with their quoted figures."""
    wheel = motor("hr16")
    assert wheel.stall_torque == 0.2 and wheel.no_load_speed == pytest.approx(6000 * RPM)
    assert wheel.confidence == "unverified"
    big = motor("torque motor")
    assert big.stall_torque >= 100.0 and big.confidence == "illustrative"
    re40 = motor("re40")
    assert re40.no_load_speed == pytest.approx(7580 * 2 * math.pi / 60)


def test_lookup_is_case_and_punctuation_insensitive_and_the_table_read_only() -> None:
    """Canonical names, aliases and spellings with hyphens reach the same record."""
    assert motor("Honeywell HR16-100") is motor("honeywell_hr16_100") is motor("reaction wheel")
    assert motor("FRAMELESS TORQUE MOTOR (illustrative)") is motor("frameless")
    with pytest.raises(TypeError):
        MOTORS["x"] = motor("hr16")  # type: ignore[index]


def test_unknown_names_list_the_motors_and_the_closest_match() -> None:
    """A typo raises InputError listing the motors and suggesting the nearest."""
    with pytest.raises(InputError, match=r"did you mean \['Honeywell HR16-100'\]") as err:
        motor("hr61")
    assert "maxon RE 40 148867" in str(err.value)
    with pytest.raises(InputError, match=r"\(got 'xyzzy'\)$"):
        motor("xyzzy")
    with pytest.raises(InputError, match="'name' must be a motor name string"):
        motor(3)  # type: ignore[arg-type]


def test_motor_confidence_is_a_field_not_prose() -> None:
    """The motors recalled from datasheets are 'unverified' and the placeholder torque motor
    'illustrative', as validated fields (no APPROXIMATE/ILLUSTRATIVE marker in the prose); the
    repr shows a confidence that is not 'cited', and a bad one is refused by name."""
    from webmbs.catalogue.table import CONFIDENCE_LEVELS

    for m in MOTORS.values():
        assert m.confidence in CONFIDENCE_LEVELS
        assert "APPROXIMATE" not in m.source and "ILLUSTRATIVE" not in m.source
        assert ("confidence=" in repr(m)) == (m.confidence != "cited")
    assert motor("maxon RE 40").confidence == "unverified"
    assert motor("Honeywell HR16").confidence == "unverified"
    assert motor("frameless").confidence == "illustrative"
    with pytest.raises(InputError, match="'confidence'"):
        dataclasses.replace(motor("maxon RE 40"), confidence="approximate")
