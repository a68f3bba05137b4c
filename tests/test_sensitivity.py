"""Tests of the error analysis (webmbs.throw.error_analysis): finite-difference sensitivities
against analytic derivatives, Monte Carlo against linear propagation, records and errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webmbs.errors import InputError, UnknownResultError
from webmbs.orbits.constants import MU_EARTH
from webmbs.orbits.orbit import Orbit
from webmbs.throw.error_analysis import SensitivityTable, UncertainInput, sensitivities
from webmbs.throw.montecarlo import DispersionResult, gaussian_dispersion
from webmbs.throw.release import release_outcome, rigid_tip_state
from webmbs.units import deg, km

LEO = Orbit.circular(400 * km)
R0 = LEO.semi_major_axis
N0 = LEO.mean_motion
ARM = 20 * km
RATE = 10.0 * N0


def top_release(spin: float, arm: float = ARM, psi: float = 0.0) -> dict[str, float]:
    """Release from a rigid tether on LEO at t = 0, phase psi (0: top of the swing)."""
    return release_outcome(0.0, *rigid_tip_state(LEO, 0.0, arm, psi, spin)).quantities()


def test_apogee_sensitivity_matches_vis_viva_derivative() -> None:
    """At the top of the swing the tip is at r = R + L moving horizontally at
    v = n R + (n + w) L, so r_a = r k / (2 - k) with k = r v^2 / mu, and
    d r_a / d w = 2 r / (2 - k)^2 * 2 r v / mu * L,
    d r_a / d L = k / (2 - k) + 2 r / (2 - k)^2 * v^2 / mu + d r_a / d v * (n + w).
    Central differences with the default 1e-6 relative step agree within 1e-6 relative
    (truncation about 1e-12; round-off about 1e-8 of a 1 m change of a 7.8e6 m apogee).
    The phase derivative vanishes by the psi -> -psi symmetry of a circular orbit."""
    params = [
        UncertainInput("spin", RATE, "rad/s", sigma=1e-3 * RATE),
        UncertainInput("arm", ARM, "m", sigma=10.0),
        UncertainInput("psi", 0.0, "rad", sigma=1e-3),
    ]
    table = sensitivities(top_release, params, outputs=("apogee_altitude",))
    r = R0 + ARM
    v = N0 * R0 + (N0 + RATE) * ARM
    k = r * v * v / MU_EARTH
    dra_dv = 2.0 * r / (2.0 - k) ** 2 * 2.0 * r * v / MU_EARTH
    dra_dw = dra_dv * ARM
    dra_dr = k / (2.0 - k) + 2.0 * r / (2.0 - k) ** 2 * v * v / MU_EARTH
    dra_dL = dra_dr + dra_dv * (N0 + RATE)
    assert table.derivative("spin", "apogee_altitude") == pytest.approx(dra_dw, rel=1e-6)
    assert table.derivative("arm", "apogee_altitude") == pytest.approx(dra_dL, rel=1e-6)
    # psi: 1e-6 of the spin sensitivity scaled to a phase step (|dra/dw| w ~ 1e6 m).
    assert abs(table.derivative("psi", "apogee_altitude")) < 1e-6 * abs(dra_dw) * RATE
    assert table.row("spin", "apogee_altitude").unit == "m/(rad/s)"
    assert table.row("arm", "apogee_altitude").unit == "m/m"


def test_table_rss_markdown_and_plot(tmp_path) -> None:
    """The RSS is sqrt(sum (|d| sigma)^2) (1e-12), the markdown has one row per parameter
    with its units and the total, and the bar chart is written as a PNG."""
    params = [
        UncertainInput("spin", RATE, "rad/s", sigma=1e-3 * RATE),
        UncertainInput("arm", ARM, "m", sigma=10.0),
    ]
    table = sensitivities(top_release, params)
    assert isinstance(table, SensitivityTable)
    assert table.outputs == ("apogee_altitude", "inclination")
    assert table.output_units["apogee_altitude"] == "m"
    assert table.output_units["inclination"] == "rad"
    contribs = [table.row(p.name, "apogee_altitude").contribution for p in params]
    assert table.rss("apogee_altitude") == pytest.approx(math.hypot(*contribs), rel=1e-12)
    assert table.linear_std["apogee_altitude"] == table.rss("apogee_altitude")
    assert table.row("spin", "apogee_altitude").contribution == pytest.approx(
        abs(table.derivative("spin", "apogee_altitude")) * 1e-3 * RATE, rel=1e-15
    )
    text = table.to_markdown()
    assert "| spin |" in text and "| arm |" in text and "RSS total" in text
    assert "m/(rad/s)" in text and "**inclination**" in text
    path = table.plot(tmp_path / "sens.png")
    assert path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(InputError, match="'parameter' must be one of"):
        table.row("mass", "apogee_altitude")


def test_central_differences_are_exact_for_a_quadratic() -> None:
    """For f = 3 x^2 + 2 x y (and g = y) the central difference is exact up to round-off:
    df/dx = 6 x + 2 y, df/dy = 2 x, with given absolute steps (1e-9 relative)."""

    def fn(x: float, y: float) -> dict[str, float]:
        return {"f": 3 * x * x + 2 * x * y, "g": y}

    params = [UncertainInput("x", 1.5, "m", step=1e-3), UncertainInput("y", -2.0, "s", sigma=0.1)]
    table = sensitivities(fn, params, outputs=("f", "g"), output_units={"f": "J"})
    assert table.derivative("x", "f") == pytest.approx(6 * 1.5 + 2 * -2.0, rel=1e-9)
    assert table.derivative("y", "f") == pytest.approx(2 * 1.5, rel=1e-9)
    assert table.derivative("y", "g") == pytest.approx(1.0, rel=1e-9)
    assert table.derivative("x", "g") == 0.0
    assert table.row("y", "f").step == pytest.approx(2e-6)
    assert table.row("x", "f").unit == "J/m" and table.row("x", "g").unit == "1/m"
    assert table.nominal_outputs["f"] == pytest.approx(3 * 2.25 - 6.0)


def inclined_release(spin: float, arm: float, psi: float, alpha: float) -> dict[str, float]:
    """Release from a tilted rigid tether on a 28.5 deg orbit (inclination depends on alpha)."""
    orbit = Orbit.circular(400 * km, inclination=28.5 * deg, arg_latitude=0.7)
    return release_outcome(0.0, *rigid_tip_state(orbit, 0.0, arm, psi, spin, alpha)).quantities()


MC_PARAMS = (
    UncertainInput("spin", RATE, "rad/s", sigma=1e-3 * RATE),
    UncertainInput("arm", ARM, "m", sigma=20.0),
    UncertainInput("psi", 0.2, "rad", sigma=1e-3),
    UncertainInput("alpha", 0.0, "rad", sigma=1e-3),
)


def test_monte_carlo_std_matches_linear_propagation() -> None:
    """With 0.1 % errors the outputs are linear in the parameters, so the Monte Carlo std of
    the apogee and inclination (n = 4000, seed 7) matches the RSS of the sensitivity table
    within 5 % (the sample std's own error is 1 / sqrt(2 n) = 1.1 %, so 5 % is a 4.5-sigma
    bound), and the mean is within 5 standard errors of the nominal value."""
    table = sensitivities(inclined_release, MC_PARAMS)
    mc = gaussian_dispersion(inclined_release, MC_PARAMS, n=4000, seed=7)
    assert isinstance(mc, DispersionResult) and mc.n == 4000
    for out in ("apogee_altitude", "inclination"):
        assert mc.std(out) == pytest.approx(table.rss(out), rel=0.05)
        standard_error = mc.std(out) / math.sqrt(mc.n)
        assert abs(mc.mean(out) - table.nominal_outputs[out]) < 5 * standard_error
    for p in MC_PARAMS:
        assert mc.std(p.name) == pytest.approx(p.sigma, rel=0.05)
        assert mc[p.name].role == "input" and mc[p.name].unit == p.unit
    assert mc["apogee_altitude"].unit == "m" and mc["inclination"].role == "output"


def test_monte_carlo_is_reproducible(tmp_path) -> None:
    """The same seed gives bit-identical samples; another seed different ones. Percentiles,
    summary, markdown and the histogram/scatter figure are produced; columns are read-only
    and an unknown name lists the closest ones."""
    a = gaussian_dispersion(inclined_release, MC_PARAMS, n=50, seed=3)
    b = gaussian_dispersion(inclined_release, MC_PARAMS, n=50, seed=3)
    c = gaussian_dispersion(inclined_release, MC_PARAMS, n=50, seed=4)
    for name in a:
        np.testing.assert_array_equal(a[name].values, b[name].values)
    assert not np.array_equal(a["spin"].values, c["spin"].values)
    assert list(a) == ["spin", "arm", "psi", "alpha", "apogee_altitude", "inclination"]
    p = a.percentiles("apogee_altitude")
    assert p[5.0] < p[50.0] < p[95.0]
    assert p[50.0] == pytest.approx(np.median(a["apogee_altitude"].values), rel=1e-15)
    summary = {s.name: s for s in a.summary()}
    assert summary["apogee_altitude"].n_finite == 50
    assert "| apogee_altitude | output | m |" in a.to_markdown()
    path = a.plot(tmp_path / "mc.png")
    assert path.exists() and path.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(ValueError):
        a["spin"].values[0] = 0.0
    with pytest.raises(UnknownResultError, match="closest: \\['apogee_altitude'\\]"):
        a["apogee_altitud"]


def test_sensitivity_bad_inputs() -> None:
    """Bad inputs name the argument: a non-identifier or duplicate name, a zero nominal
    without step, a missing output, an infinite output (an escaping payload), a Monte Carlo
    with n < 2 or no spread."""
    with pytest.raises(InputError, match="'name' must be a Python identifier"):
        UncertainInput("spin rate", 1.0)
    with pytest.raises(InputError, match="'step' must be given"):
        UncertainInput("alpha", 0.0, "rad")
    with pytest.raises(InputError, match="'sigma' must be >= 0"):
        UncertainInput("spin", 1.0, sigma=-1.0)
    with pytest.raises(InputError, match="unique names"):
        sensitivities(top_release, [UncertainInput("spin", RATE), UncertainInput("spin", RATE)])
    with pytest.raises(InputError, match=r"'outputs' \['apogee'\] are not among"):
        sensitivities(top_release, [UncertainInput("spin", RATE)], outputs=("apogee",))
    escape_rate = (1.05 * math.sqrt(2 * MU_EARTH / (R0 + ARM)) - N0 * R0) / ARM - N0
    with pytest.raises(InputError, match="output 'apogee_altitude' must be finite"):
        sensitivities(
            top_release, [UncertainInput("spin", escape_rate), UncertainInput("arm", ARM)]
        )
    with pytest.raises(InputError, match="'n' must be an integer >= 2"):
        gaussian_dispersion(top_release, [UncertainInput("spin", RATE, sigma=1e-6)], n=1, seed=0)
    with pytest.raises(InputError, match="sigma > 0"):
        gaussian_dispersion(top_release, [UncertainInput("spin", RATE)], n=10, seed=0)
    with pytest.raises(InputError, match="'seed' must be an integer"):
        gaussian_dispersion(top_release, [UncertainInput("spin", RATE, sigma=1e-6)], n=10, seed=1.5)


def test_uncertain_inputs_are_records_of_their_own_name() -> None:
    """The release error analysis has its own names, distinct from the parameter studies'
    (webmbs.studies.Parameter spans a range; webmbs.studies.monte_carlo draws study cases);
    the old names are gone, so that each name has one meaning."""
    import webmbs.studies
    import webmbs.throw
    from webmbs.throw import error_analysis, montecarlo

    assert webmbs.throw.UncertainInput is not webmbs.studies.Parameter
    assert webmbs.throw.gaussian_dispersion is not webmbs.studies.monte_carlo
    for old in ("Parameter", "monte_carlo", "MonteCarloResult"):
        assert not hasattr(webmbs.throw, old)
        assert not hasattr(error_analysis, old) and not hasattr(montecarlo, old)
    with pytest.raises(InputError, match="must hold UncertainInput records"):
        sensitivities(top_release, [webmbs.studies.Parameter("spin", "rad/s", 0.0, 1.0)])
