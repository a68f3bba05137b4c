"""A web spun faster than its threads can carry has no taut equilibrium: an error that
says so and gives the largest spin rate, instead of a "converged" collapse onto the hub
(issue 16, section 2)."""

from __future__ import annotations

import numpy as np
import pytest

from webmbs.web import EquilibriumError, centrifugal_equilibrium, largest_spin_rate, square_web


@pytest.fixture(scope="module")
def web():
    return square_web(100.0, 4, material="kevlar", thread_diameter=1e-3)


def test_collapsed_equilibrium_is_an_error_with_the_largest_rate(web):
    """At 1e3 rad/s the descent once ended with every node on the hub (span 2e-28 m) and
    zero tensions, reported as converged."""
    with pytest.raises(EquilibriumError, match="no taut equilibrium exists") as err:
        centrifugal_equilibrium(web, 1e3)
    assert "largest spin rate its threads can carry is about" in str(err.value)
    assert err.value.partial is not None


def test_largest_spin_rate_brackets_the_threads_strength(web):
    """Below the rate the threads hold with every tension under the breaking force; a
    little above, the most loaded thread passes it (tension ~ omega^2: 10 % more rate is
    21 % more tension, far beyond the bisection's 2^-12 of a decade)."""
    limit = largest_spin_rate(web, 1e3)
    breaking = float(np.min(web.thread_strength * web.thread_area))
    below = centrifugal_equilibrium(web, 0.99 * limit)
    assert below.tensions.max() <= breaking
    above = centrifugal_equilibrium(web, 1.1 * limit)
    assert above.tensions.max() > breaking
