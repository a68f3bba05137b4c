"""Kepler's equation and the anomalies of an elliptic orbit, vectorised.

Eccentric, mean and true anomaly conversions keep the revolution count (an anomaly past
2 pi maps to one past 2 pi), so time series stay continuous. SI: angles in [rad].
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from webmbs import validators as check
from webmbs.errors import InputError

TWO_PI = 2.0 * math.pi
_KEPLER_MAX_ITERATIONS = 50


def _check_elliptic_eccentricity(eccentricity: Any) -> float:
    e = check.real("eccentricity", eccentricity)
    if e < 0.0 or e >= 1.0:
        raise InputError(f"'eccentricity' must be in [0.0, 1.0) (got {e!r})")
    return e


def _wrap_pi(angle: np.ndarray) -> np.ndarray:
    """Angle reduced to [-pi, pi)."""
    return (angle + math.pi) % TWO_PI - math.pi


def solve_kepler(mean_anomaly: ArrayLike, eccentricity: float) -> np.ndarray | float:
    """Eccentric anomaly E [rad] solving Kepler's equation M = E - e sin E (elliptic, 0 <= e < 1).

    Vectorised over ``mean_anomaly`` [rad]. Newton's method from Danby's starting value
    E0 = M + 0.85 e sign(sin M) on M reduced to [-pi, pi), which converges for every e < 1
    (tested up to e = 0.999). The result keeps the revolutions of M: E - M is periodic, so
    E(M + 2 pi k) = E(M) + 2 pi k. Returns a float for a scalar input.
    """
    e = _check_elliptic_eccentricity(eccentricity)
    M = check.real_array("mean_anomaly", mean_anomaly, "rad")
    scalar = M.ndim == 0
    M = np.atleast_1d(M)
    M_red = _wrap_pi(M)
    turns = M - M_red
    E = M_red + 0.85 * e * np.sign(np.sin(M_red))
    for _ in range(_KEPLER_MAX_ITERATIONS):
        f = E - e * np.sin(E) - M_red
        step = f / (1.0 - e * np.cos(E))
        E = E - step
        if np.all(np.abs(step) <= 4.0 * np.finfo(float).eps * np.maximum(1.0, np.abs(E))):
            break
    E = E + turns
    return float(E[0]) if scalar else E


def eccentric_from_true(true_anomaly: ArrayLike, eccentricity: float) -> np.ndarray | float:
    """Eccentric anomaly E [rad] of the true anomaly nu [rad] (elliptic), keeping revolutions."""
    e = _check_elliptic_eccentricity(eccentricity)
    nu = check.real_array("true_anomaly", true_anomaly, "rad")
    nu_red = _wrap_pi(nu)
    half = nu_red / 2.0
    E = 2.0 * np.arctan2(math.sqrt(1.0 - e) * np.sin(half), math.sqrt(1.0 + e) * np.cos(half))
    E = E + (nu - nu_red)
    return float(E) if E.ndim == 0 else E


def true_from_eccentric(eccentric_anomaly: ArrayLike, eccentricity: float) -> np.ndarray | float:
    """True anomaly nu [rad] of the eccentric anomaly E [rad] (elliptic), keeping revolutions."""
    e = _check_elliptic_eccentricity(eccentricity)
    E = check.real_array("eccentric_anomaly", eccentric_anomaly, "rad")
    E_red = _wrap_pi(E)
    half = E_red / 2.0
    nu = 2.0 * np.arctan2(math.sqrt(1.0 + e) * np.sin(half), math.sqrt(1.0 - e) * np.cos(half))
    nu = nu + (E - E_red)
    return float(nu) if nu.ndim == 0 else nu


def mean_from_true(true_anomaly: ArrayLike, eccentricity: float) -> np.ndarray | float:
    """Mean anomaly M = E - e sin E [rad] of the true anomaly nu [rad] (elliptic)."""
    e = _check_elliptic_eccentricity(eccentricity)
    E = np.asarray(eccentric_from_true(true_anomaly, e))
    M = E - e * np.sin(E)
    return float(M) if M.ndim == 0 else M


def true_from_mean(mean_anomaly: ArrayLike, eccentricity: float) -> np.ndarray | float:
    """True anomaly nu [rad] of the mean anomaly M [rad] (elliptic), keeping revolutions."""
    return true_from_eccentric(solve_kepler(mean_anomaly, eccentricity), eccentricity)


__all__ = [
    "eccentric_from_true",
    "mean_from_true",
    "solve_kepler",
    "true_from_eccentric",
    "true_from_mean",
]
