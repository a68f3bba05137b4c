"""Bare-tether OML current: the closed form without ohmic drop (and the discretisation's
convergence), the exact first integral of a uniform tether with ohmic drop, the short-circuit
plateau of a long tether, symmetries, no-current cases, the Lorentz force, input checks, and
the plasma models that feed it."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from webmbs.environment.oml import (
    ELECTRON_MASS,
    ELEMENTARY_CHARGE,
    OmlProfile,
    characteristic_length,
    lorentz_forces,
    oml_closed_form,
    oml_current,
    short_circuit_current,
)
from webmbs.environment.plasma import ChapmanIonosphere, PlasmaFunction, UniformPlasma
from webmbs.errors import InputError

# An aluminium tape 2 cm x 50 um, as in the bare-tether literature.
SIGMA = 3.5e7  # [S/m]
WIDTH, THICKNESS = 0.02, 50e-6  # [m]
AREA = WIDTH * THICKNESS  # [m^2]
PERIMETER = 2.0 * (WIDTH + THICKNESS)  # [m]
E_M = 0.15  # [V/m], v B for 7.5 km/s across 20 microtesla


def _uniform(k: int, length: float, n_e: float, e_m: float = E_M):
    return np.full(k, e_m), np.full(k, length / k), np.full(k, n_e)


def _collection_factor(n_e: float) -> float:
    """c in dI/dx = c sqrt(DeltaV) [A / (m sqrt(V))]."""
    return (
        ELEMENTARY_CHARGE
        * n_e
        * (PERIMETER / math.pi)
        * math.sqrt(2 * ELEMENTARY_CHARGE / ELECTRON_MASS)
    )


# ---------------------------------------------------------------------------------------------
# Closed forms
# ---------------------------------------------------------------------------------------------


def test_negligible_ohmic_drop_gives_the_closed_form_and_converges_as_l_to_1_5():
    """sigma = 1e15 S/m (no ohmic drop), uniform plasma and field, ideal cathode: the current
    at the cathode is (2/3) e N_e (p / pi) sqrt(2 e E_m / m_e) L^1.5 within 1e-3 for k = 100
    (measured 6e-5), and the error falls as l^1.5 (each halving of the segments divides it by
    2^1.5 = 2.8; the square root of the bias near the cathode, where DeltaV -> 0, limits the
    midpoint rule to that order)."""
    length, n_e = 5e3, 1e11
    expected = oml_closed_form(n_e, PERIMETER, E_M, length)
    errors = []
    for k in (25, 50, 100, 200, 400):
        profile = oml_current(*_uniform(k, length, n_e), PERIMETER, AREA, 1e15)
        errors.append(abs(profile.cathode_current / expected - 1.0))
        if k == 100:
            assert errors[-1] < 1e-3
            # the bias is linear: E_m times the distance from the cathode, at the midpoints
            x = (np.arange(k) + 0.5) * length / k
            np.testing.assert_allclose(profile.bias, E_M * x, rtol=1e-6)
            assert profile.anode_bias == pytest.approx(E_M * length, rel=1e-6)
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all(ratios > 2.4) and np.all(ratios < 3.3), ratios


def _first_integral_reference(n_e: float, length: float) -> tuple[float, float]:
    """Anode bias [V] and cathode current [A] of a uniform tether with ohmic drop and an ideal
    cathode, from the first integral of the OML equations (Sanmartin et al. 1993):
    (I - I_sc)^2 / 2 = I_sc^2 / 2 - (2/3) c sigma A (V_A^1.5 - V^1.5) and
    L = int_0^V_A sigma A dV / sqrt(I_sc^2 - (4/3) c sigma A (V_A^1.5 - V^1.5)) (valid while
    the current stays below I_sc, L < 2.5 L*)."""
    c, sa = _collection_factor(n_e), SIGMA * AREA
    i_sc = sa * E_M

    def disc(v_a: float, v: float) -> float:
        return i_sc**2 - (4.0 / 3.0) * c * sa * (v_a**1.5 - v**1.5)

    def length_of(v_a: float) -> float:
        # v = s^2 makes the integrand smooth at v = 0 (it has a v^0.5 term there)
        def integrand(s: float) -> float:
            return 2.0 * s * sa / math.sqrt(disc(v_a, s * s))

        value, _ = quad(integrand, 0.0, math.sqrt(v_a), epsabs=0, epsrel=1e-10)
        return value

    v_max = (0.75 * i_sc**2 / (c * sa)) ** (2.0 / 3.0) * (1.0 - 1e-6)  # disc(v_max, 0) = 0
    v_a = brentq(lambda v: length_of(v) - length, 1e-9, v_max, xtol=1e-14, rtol=1e-15)
    return v_a, i_sc - math.sqrt(disc(v_a, 0.0))


@pytest.mark.parametrize(("n_e", "length"), [(1e11, 5e3), (3e11, 2e3), (1e12, 1e3)])
def test_uniform_tether_with_ohmic_drop_matches_the_first_integral(n_e, length):
    """The cathode current and the anode bias against the semi-analytic first integral,
    L / L* from 0.6 to 1.6: within 3e-4 at k = 100 and 4e-5 at k = 400 (the l^1.5
    discretisation error, the same as without ohmic drop)."""
    v_a, i_c = _first_integral_reference(n_e, length)
    assert length < 2.5 * characteristic_length(SIGMA, E_M, AREA, n_e, PERIMETER)
    for k, tol in ((100, 3e-4), (400, 4e-5)):
        profile = oml_current(*_uniform(k, length, n_e), PERIMETER, AREA, SIGMA)
        assert profile.cathode_current == pytest.approx(i_c, rel=tol)
        assert profile.anode_bias == pytest.approx(v_a, rel=tol)


def test_long_tether_in_a_dense_plasma_carries_the_short_circuit_current():
    """A 20 km tape in 1e12 m^-3 (L* = 655 m, so L = 30 L*): from about 2.5 L* beyond the
    anode the exact solution carries I_sc = sigma E_m A with DeltaV = 0 (the OML equations'
    plateau, where dI/dx = 0 and the ohmic drop balances E_m), and the discrete equations
    have the same plateau. Along the middle 60 % the current is I_sc within 1e-6 (the
    solver's tolerance), the bias within 1e-6 of the EMF, and the cathode passes I_sc."""
    length, n_e = 20e3, 1e12
    assert length > 25 * characteristic_length(SIGMA, E_M, AREA, n_e, PERIMETER)
    i_sc = short_circuit_current(SIGMA, E_M, AREA)
    profile = oml_current(*_uniform(200, length, n_e), PERIMETER, AREA, SIGMA)
    middle = slice(40, 160)
    np.testing.assert_allclose(profile.current[middle], i_sc, rtol=1e-6)
    assert np.all(np.abs(profile.bias[middle]) < 1e-6 * E_M * length)
    assert profile.cathode_current == pytest.approx(i_sc, rel=1e-6)
    # the anode bias: (3/4)^(2/3)... the first integral with I = I_sc at V = 0 gives
    # (4/3) c sigma A V_A^1.5 = I_sc^2
    c = _collection_factor(n_e)
    v_a = (0.75 * i_sc**2 / (c * SIGMA * AREA)) ** (2.0 / 3.0)
    assert profile.anode_bias == pytest.approx(v_a, rel=2e-3)


def test_current_tracks_a_rising_short_circuit_current():
    """A 20 km tape in 1e12 m^-3 with E_m from 0.10 V/m at the anode to 0.20 V/m at the
    cathode: beyond a few L* the current follows the local sigma E_m A (a small positive bias
    collects the electrons it needs). Shooting on the anode bias gets this case wrong by 60 %
    at the cathode (the module's note); here within 1 %."""
    k, length, n_e = 200, 20e3, 1e12
    e_m = np.linspace(0.20, 0.10, k)  # node k is the anode
    profile = oml_current(e_m, np.full(k, length / k), np.full(k, n_e), PERIMETER, AREA, SIGMA)
    assert profile.anode_end == k
    local = SIGMA * e_m * AREA
    middle = slice(20, 160)  # 4 km to 16 km from the cathode
    np.testing.assert_allclose(profile.current[middle], local[middle], rtol=1e-2)
    assert profile.cathode_current == pytest.approx(SIGMA * 0.20 * AREA, rel=2e-2)


def test_magnitudes_for_a_few_km_aluminium_tape():
    """A 5 km tape in LEO: 1e11 to 1e12 m^-3 gives currents of 1 to 6 A and anode biases of
    tens to hundreds of volts (Sanmartin et al. 1993's orders of magnitude)."""
    for n_e in (1e11, 1e12):
        profile = oml_current(*_uniform(100, 5e3, n_e), PERIMETER, AREA, SIGMA)
        assert 1.0 < profile.cathode_current < 6.0
        assert 20.0 < profile.anode_bias < 1000.0
        # node 0 is the cathode: the current falls from the cathode to 0 at the anode tip
        assert np.all(np.diff(profile.current) < 1e-9 * profile.cathode_current)


def test_convergence_for_a_non_uniform_tether():
    """A smooth plasma and field along a 2 km tether (L < L*: the bias stays positive), sampled
    at the segment midpoints: the cathode currents of k = 25 .. 800 converge, the difference
    between k and 2 k falling by 2.4 to 3.3 a halving (order 1.4 to 1.5), about 1e-5 of the
    current at k = 100. (In a long tether, where the bias crosses zero inside the tether, the
    convergence is irregular but the differences stay below 1e-4 at k = 100.)"""

    def run(k: int) -> float:
        x = (np.arange(k) + 0.5) / k
        e_m = 0.12 + 0.05 * x
        n_e = 1e11 * (1.0 + 0.8 * np.sin(3.0 * x))
        return oml_current(e_m, np.full(k, 2e3 / k), n_e, PERIMETER, AREA, SIGMA).cathode_current

    currents = np.array([run(k) for k in (25, 50, 100, 200, 400, 800)])
    differences = np.abs(np.diff(currents))
    ratios = differences[:-1] / differences[1:]
    assert np.all(ratios > 2.4) and np.all(ratios < 3.3), ratios
    assert differences[2] < 2e-5 * currents[-1]


# ---------------------------------------------------------------------------------------------
# Symmetries and no-current cases
# ---------------------------------------------------------------------------------------------


def test_reversing_the_field_reverses_the_current_and_swaps_the_anode():
    k = 80
    e_m, lengths, n_e = _uniform(k, 6e3, 5e11)
    forward = oml_current(e_m, lengths, n_e, PERIMETER, AREA, SIGMA)
    backward = oml_current(-e_m, lengths, n_e, PERIMETER, AREA, SIGMA)
    assert forward.anode_end == k and backward.anode_end == 0
    assert np.all(forward.current > 0) and np.all(backward.current < 0)
    np.testing.assert_allclose(backward.current, -forward.current[::-1], rtol=1e-12)
    np.testing.assert_allclose(backward.bias, forward.bias[::-1], rtol=1e-12)
    assert backward.cathode_current == pytest.approx(-forward.cathode_current, rel=1e-12)


def test_numbering_the_nodes_backwards_describes_the_same_tether():
    """Nodes numbered from the other end (u_j -> -u_j, so e_m -> -e_m, all arrays reversed):
    the same physical current, so the signed current flips and the arrays reverse."""
    rng = np.random.default_rng(4)
    k = 60
    e_m = 0.15 + 0.03 * rng.standard_normal(k)
    lengths = rng.uniform(50.0, 150.0, k)
    n_e = 10 ** rng.uniform(11, 12, k)
    a = oml_current(e_m, lengths, n_e, PERIMETER, AREA, SIGMA, cathode_bias=10.0)
    b = oml_current(-e_m[::-1], lengths[::-1], n_e[::-1], PERIMETER, AREA, SIGMA, 10.0)
    assert (a.anode_end, b.anode_end) == (k, 0)
    np.testing.assert_allclose(b.current, -a.current[::-1], rtol=1e-12)
    np.testing.assert_allclose(b.node_bias, a.node_bias[::-1], rtol=1e-12, atol=1e-12)


def test_cathode_drop_lowers_the_current_and_holds_the_cathode_bias():
    e_m, lengths, n_e = _uniform(100, 5e3, 1e11)
    ideal = oml_current(e_m, lengths, n_e, PERIMETER, AREA, SIGMA)
    real = oml_current(e_m, lengths, n_e, PERIMETER, AREA, SIGMA, cathode_bias=50.0)
    assert ideal.node_bias[0] == 0.0 and real.node_bias[0] == -50.0  # node 0 is the cathode
    assert 0.0 < real.cathode_current < ideal.cathode_current


@pytest.mark.parametrize(
    ("e_m", "n_e", "cathode_bias"),
    [(0.0, 1e11, 0.0), (0.0, 1e11, 20.0), (1e-3, 1e12, 20.0), (-1e-3, 1e12, 5.0)],
)
def test_no_current_without_enough_emf(e_m, n_e, cathode_bias):
    """No EMF, or an EMF below the cathode's drop (here 5 V over 5 km), gives zero current and
    finite biases (the open-circuit profile, the cathode end at -cathode_bias)."""
    profile = oml_current(*_uniform(50, 5e3, n_e, e_m), PERIMETER, AREA, SIGMA, cathode_bias)
    assert np.all(profile.current == 0.0) and profile.cathode_current == 0.0
    assert profile.iterations == 0
    assert np.all(np.isfinite(profile.bias))


def test_no_plasma_no_current():
    profile = oml_current(*_uniform(50, 5e3, 0.0), PERIMETER, AREA, SIGMA)
    np.testing.assert_allclose(profile.current, 0.0, atol=1e-15)
    assert profile.anode_bias == pytest.approx(E_M * 5e3)


def test_a_single_segment_and_a_tiny_emf_give_finite_currents():
    one = oml_current([E_M], [5e3], [1e11], PERIMETER, AREA, SIGMA)
    fine = oml_current(*_uniform(400, 5e3, 1e11), PERIMETER, AREA, SIGMA)
    # one 5 km segment (1.6 L*) is a coarse quadrature: within 25 % of the converged current
    assert one.cathode_current == pytest.approx(fine.cathode_current, rel=0.25)
    tiny = oml_current(*_uniform(20, 5e3, 1e11, 1e-12), PERIMETER, AREA, SIGMA)
    assert np.all(np.isfinite(tiny.current)) and np.all(tiny.current >= 0.0)


def test_a_warm_start_gives_the_same_solution_in_fewer_steps():
    e_m, lengths, n_e = _uniform(100, 8e3, 5e11)
    first = oml_current(e_m, lengths, n_e, PERIMETER, AREA, SIGMA)
    cold = oml_current(1.001 * e_m, lengths, n_e, PERIMETER, AREA, SIGMA)
    warm = oml_current(1.001 * e_m, lengths, n_e, PERIMETER, AREA, SIGMA, start=first)
    np.testing.assert_allclose(warm.current, cold.current, rtol=1e-7)
    assert warm.iterations < cold.iterations
    # a start of another size or anode is ignored
    other = oml_current(*_uniform(30, 8e3, 5e11, -E_M), PERIMETER, AREA, SIGMA, start=first)
    assert other.anode_end == 0


def test_profile_arrays_are_read_only():
    profile = oml_current(*_uniform(10, 2e3, 1e11), PERIMETER, AREA, SIGMA)
    with pytest.raises(ValueError, match="read-only"):
        profile.current[0] = 1.0
    assert isinstance(profile, OmlProfile)


# ---------------------------------------------------------------------------------------------
# Lorentz force
# ---------------------------------------------------------------------------------------------


def test_lorentz_forces_of_a_straight_tether_sum_to_i_l_cross_b():
    """Segments of a straight tether: each I chord x B, summing to I L u x B (round-off
    relative to I L B)."""
    k, length, current = 40, 5e3, 2.5
    u = np.array([0.3, -0.4, np.sqrt(1.0 - 0.25)])
    b = np.array([1e-5, 2e-5, -1.5e-5])
    chords = np.tile(u * length / k, (k, 1))
    forces = lorentz_forces(np.full(k, current), chords, np.tile(b, (k, 1)))
    expected = current * length * np.cross(u, b)
    scale = current * length * np.linalg.norm(b)
    assert np.all(np.abs(forces.sum(axis=0) - expected) <= 64 * np.finfo(float).eps * scale)
    assert np.all(np.abs(forces[0] - expected / k) <= 8 * np.finfo(float).eps * scale / k)


def test_an_upward_tether_in_prograde_orbit_is_dragged():
    """Prograde velocity east, field north, tether up: E_m = (v x B) . u > 0 drives the
    current up, and the force I l u x B points west, against the motion."""
    east, north, up = np.eye(3)
    v, b = 7.5e3 * east, 2e-5 * north
    k = 50
    e_m = np.full(k, np.cross(v, b) @ up)
    profile = oml_current(e_m, np.full(k, 100.0), np.full(k, 5e11), PERIMETER, AREA, SIGMA)
    assert profile.anode_end == k and np.all(profile.current > 0.0)
    force = lorentz_forces(profile.current, np.tile(100.0 * up, (k, 1)), np.tile(b, (k, 1)))
    assert force.sum(axis=0) @ v < 0.0
    np.testing.assert_allclose(force.sum(axis=0) / np.linalg.norm(force.sum(axis=0)), -east)


def test_lorentz_forces_refuse_mismatched_shapes():
    with pytest.raises(InputError, match="'chord'"):
        lorentz_forces(np.ones(3), np.ones((2, 3)), np.ones((3, 3)))
    with pytest.raises(InputError, match="'b'"):
        lorentz_forces(np.ones(3), np.ones((3, 3)), np.ones(3))


# ---------------------------------------------------------------------------------------------
# Input checks
# ---------------------------------------------------------------------------------------------

GOOD = {
    "e_m": np.full(5, E_M),
    "lengths": np.full(5, 100.0),
    "n_e": np.full(5, 1e11),
    "perimeter": PERIMETER,
    "area": AREA,
    "conductivity": SIGMA,
    "cathode_bias": 0.0,
}


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("conductivity", -3.0),
        ("conductivity", 0.0),
        ("area", -1e-6),
        ("perimeter", 0.0),
        ("perimeter", float("nan")),
        ("cathode_bias", -1.0),
        ("e_m", np.full(4, E_M)),
        ("e_m", np.full((5, 1), E_M)),
        ("e_m", np.array([])),
        ("e_m", [E_M, np.nan, E_M, E_M, E_M]),
        ("lengths", np.full(6, 100.0)),
        ("lengths", [100.0, 0.0, 100.0, 100.0, 100.0]),
        ("n_e", np.full(3, 1e11)),
        ("n_e", [1e11, -1.0, 1e11, 1e11, 1e11]),
        ("n_e", "dense"),
    ],
)
def test_oml_current_refuses_bad_inputs(name, value):
    kwargs = dict(GOOD, **{name: value})
    with pytest.raises(InputError, match=f"'{name}'"):
        oml_current(**kwargs)


def test_oml_current_refuses_a_bad_start():
    with pytest.raises(InputError, match="'start'"):
        oml_current(**GOOD, start=np.zeros(6))


def test_closed_forms_refuse_bad_inputs():
    with pytest.raises(InputError, match="'perimeter'"):
        oml_closed_form(1e11, -1.0, E_M, 1e3)
    with pytest.raises(InputError, match="'conductivity'"):
        short_circuit_current(-3.0, E_M, AREA)
    with pytest.raises(InputError, match="'area'"):
        short_circuit_current(SIGMA, E_M, 0.0)
    assert oml_closed_form(1e11, PERIMETER, -E_M, 1e3) == -oml_closed_form(
        1e11, PERIMETER, E_M, 1e3
    )
    assert short_circuit_current(SIGMA, E_M, AREA) == pytest.approx(5.25)


def test_oml_cost(capsys):
    """Print the cost of one call for k = 100 (not asserted)."""
    cases = {
        "5 km, 1e11 m^-3": _uniform(100, 5e3, 1e11),
        "20 km, 1e12 m^-3, 20 V cathode": _uniform(100, 20e3, 1e12),
    }
    with capsys.disabled():
        for label, arrays in cases.items():
            drop = 20.0 if "cathode" in label else 0.0
            profile = oml_current(*arrays, PERIMETER, AREA, SIGMA, drop)
            start = time.perf_counter()
            for _ in range(20):
                oml_current(*arrays, PERIMETER, AREA, SIGMA, drop)
            cost = (time.perf_counter() - start) / 20
            print(
                f"\noml_current, k = 100, {label}: {cost * 1e3:.2f} ms, {profile.iterations} steps"
            )


# ---------------------------------------------------------------------------------------------
# Plasma models
# ---------------------------------------------------------------------------------------------


def test_chapman_layer_shape():
    """N_e = N_m at the peak, N_m exp(-1 / (2 e)) one scale height above, N_m exp(1 - e / 2)
    one below; falls on both sides; no overflow far below the peak."""
    layer = ChapmanIonosphere(peak_density=1e12, peak_altitude=300e3, scale_height=60e3)
    h = np.array([300e3, 360e3, 240e3])
    expected = 1e12 * np.exp([0.0, -0.5 / math.e, 1.0 - 0.5 * math.e])
    np.testing.assert_allclose(layer.electron_density(h), expected, rtol=1e-14)
    profile = layer.electron_density(np.linspace(0.0, 2000e3, 401))
    peak = int(np.argmax(profile))
    assert np.all(np.diff(profile[: peak + 1]) > 0) and np.all(np.diff(profile[peak:]) < 0)
    steep = ChapmanIonosphere(scale_height=1e3)
    with np.errstate(all="raise"):
        assert steep.electron_density(np.array([0.0]))[0] == 0.0
    assert layer.electron_density(np.zeros((2, 3))).shape == (2, 3)


def test_uniform_plasma_and_function():
    assert np.all(UniformPlasma(3e11).electron_density(np.array([0.0, 5e5])) == 3e11)
    fn = PlasmaFunction(lambda h: 1e12 * np.exp(-h / 1e5))
    np.testing.assert_allclose(fn.electron_density(np.array([1e5])), 1e12 / math.e)


@pytest.mark.parametrize(
    "model", [ChapmanIonosphere(), UniformPlasma(1e11), PlasmaFunction(lambda h: h)]
)
def test_plasma_models_refuse_negative_altitudes(model):
    with pytest.raises(InputError, match="'altitude'"):
        model.electron_density(np.array([1e5, -1.0]))


def _two(h):
    return np.ones(2)


def _nan(h):
    return np.full(h.shape, np.nan)


def _negative(h):
    return -np.ones(h.shape)


def _raises(h):
    raise RuntimeError("no data")


@pytest.mark.parametrize(
    ("fn", "match"),
    [
        (_two, "shape"),
        (_nan, "finite"),
        (_negative, ">= 0"),
        (_raises, "RuntimeError: no data"),
        (lambda h: "dense", "array of densities"),
    ],
)
def test_plasma_function_refuses_bad_results(fn, match):
    with pytest.raises(InputError, match=match) as info:
        PlasmaFunction(fn).electron_density(np.array([1e5, 2e5, 3e5]))
    assert getattr(fn, "__name__", "") in str(info.value)


@pytest.mark.parametrize(
    ("make", "name"),
    [
        (lambda: ChapmanIonosphere(peak_density=0.0), "peak_density"),
        (lambda: ChapmanIonosphere(peak_altitude=-1.0), "peak_altitude"),
        (lambda: ChapmanIonosphere(scale_height=-1.0), "scale_height"),
        (lambda: UniformPlasma(-1.0), "density"),
        (lambda: PlasmaFunction(3.0), "fn"),
    ],
)
def test_plasma_records_refuse_bad_parameters(make, name):
    with pytest.raises(InputError, match=f"'{name}'"):
        make()
