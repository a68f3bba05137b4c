"""Pitch libration of a rigid dumbbell on an eccentric orbit, and Kepler's equation.

With the true anomaly ``nu`` as independent variable (``' = d/dnu``) and eccentricity ``e``,
the in-plane angle ``psi`` from the local vertical obeys (linear gravity gradient, CoM on the
Keplerian ellipse, no torque)

    (1 + e cos nu) psi'' - 2 e sin nu (1 + psi') + 3 sin psi cos psi = 0.

For e = 0, ``nu = nu0 + n t`` and this is the circular pitch equation of
:mod:`webmbs.analytic.libration`. :func:`true_anomaly_at` maps time to true anomaly (Kepler's
equation solved by Newton's method), so a result over ``nu`` can be read at times ``t``.
All angles are unwrapped: the true anomaly keeps increasing past 2 pi.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from webmbs import validators
from webmbs.analytic._common import real_array, results_or_raise, time_grid
from webmbs.errors import InputError
from webmbs.orbits.kepler import eccentric_from_true as eccentric_from_true_anomaly
from webmbs.orbits.kepler import solve_kepler
from webmbs.orbits.kepler import true_from_eccentric as true_from_eccentric_anomaly
from webmbs.results.series import Results

__all__ = [
    "eccentric_from_true_anomaly",
    "eccentric_pitch_rhs",
    "integrate_eccentric_pitch",
    "solve_kepler",
    "time_at_true_anomaly",
    "true_anomaly_at",
    "true_from_eccentric_anomaly",
]


def _eccentricity(e: Any) -> float:
    return validators.in_range("e", e, 0.0, 1.0, high_open=True)


def true_anomaly_at(t: Any, e: float, n: float, nu0: float = 0.0) -> np.ndarray:
    """True anomaly [rad] (unwrapped) at time ``t`` [s] after the orbit was at ``nu0`` [rad].

    ``e`` eccentricity in [0, 1), ``n`` [rad/s] mean motion sqrt(mu/a^3).
    """
    e = _eccentricity(e)
    n = validators.positive("n", n, "rad/s")
    nu0 = validators.real("nu0", nu0, "rad")
    t = real_array("t", t, "s")
    E0 = float(eccentric_from_true_anomaly(nu0, e))
    M = E0 - e * math.sin(E0) + n * t
    return true_from_eccentric_anomaly(solve_kepler(M, e), e)


def time_at_true_anomaly(nu: Any, e: float, n: float, nu0: float = 0.0) -> np.ndarray:
    """Time [s] taken from true anomaly ``nu0`` to ``nu`` [rad] (unwrapped; negative before
    ``nu0``); the inverse of :func:`true_anomaly_at`."""
    e = _eccentricity(e)
    n = validators.positive("n", n, "rad/s")
    nu0 = validators.real("nu0", nu0, "rad")
    E = eccentric_from_true_anomaly(nu, e)
    E0 = float(eccentric_from_true_anomaly(nu0, e))
    return ((E - e * np.sin(E)) - (E0 - e * math.sin(E0))) / n


def eccentric_pitch_rhs(nu: float, y: Any, e: float) -> np.ndarray:
    """``d/dnu (psi, psi')`` for the eccentric pitch equation; ``y = (psi [rad], dpsi/dnu)``,
    shape ``(2,)`` or ``(2, k)``."""
    psi, dpsi = np.asarray(y, dtype=float)
    psi_dd = (2.0 * e * np.sin(nu) * (1.0 + dpsi) - 3.0 * np.sin(psi) * np.cos(psi)) / (
        1.0 + e * np.cos(nu)
    )
    return np.array(np.broadcast_arrays(dpsi, psi_dd))


def integrate_eccentric_pitch(
    e: float,
    psi0: float,
    dpsi_dnu0: float,
    nu0: float,
    nu_eval: Any,
    n: float | None = None,
    rtol: float = 1e-12,
) -> Results:
    """Integrate the eccentric-orbit pitch equation over the true anomaly.

    ``e`` in [0, 1); ``psi0`` [rad] and ``dpsi_dnu0`` [rad/rad] at true anomaly ``nu0``
    [rad]; ``nu_eval`` [rad] strictly increasing, all >= ``nu0``. The Results' time axis
    holds the TRUE ANOMALY [rad] (see ``metadata["independent_variable"]``); series
    ``nu`` [rad], ``psi`` [rad], ``dpsi_dnu`` [rad/rad]. With the mean motion ``n`` [rad/s]
    also ``t`` [s] (time since ``nu0``) and ``psidot`` [rad/s] (``dpsi/dnu * dnu/dt``,
    ``dnu/dt = n (1 + e cos nu)^2 / (1 - e^2)^1.5``). To read psi at times ``t``, use
    ``results["psi"](true_anomaly_at(t, e, n, nu0))``.
    """
    e = _eccentricity(e)
    y0 = np.array(
        [
            validators.real("psi0", psi0, "rad"),
            validators.real("dpsi_dnu0", dpsi_dnu0, "rad/rad"),
        ]
    )
    nu0 = validators.real("nu0", nu0, "rad")
    nu = time_grid("nu_eval", nu_eval, "rad")
    if nu[0] < nu0:
        raise InputError(f"'nu_eval' must start at or after nu0 = {nu0!r} [rad] (got {nu[0]!r})")
    if n is not None:
        n = validators.positive("n", n, "rad/s")
    rtol = validators.positive("rtol", rtol)
    sol = solve_ivp(
        eccentric_pitch_rhs,
        (nu0, nu[-1]),
        y0,
        method="DOP853",
        t_eval=nu,
        rtol=rtol,
        atol=rtol,
        args=(e,),
    )
    entries: dict[str, tuple[np.ndarray, str, str, tuple[str, ...]]] = {
        "nu": (sol.t, "rad", "true anomaly (the independent variable)", ("time",)),
        "psi": (sol.y[0], "rad", "in-plane tether angle from the local vertical", ("time",)),
        "dpsi_dnu": (sol.y[1], "rad/rad", "d psi / d nu", ("time",)),
    }
    if n is not None:
        nu_dot = n * (1.0 + e * np.cos(sol.t)) ** 2 / (1.0 - e * e) ** 1.5
        entries["t"] = (time_at_true_anomaly(sol.t, e, n, nu0), "s", "time since nu0", ("time",))
        entries["psidot"] = (sol.y[1] * nu_dot, "rad/s", "pitch rate relative to LVLH", ("time",))
    metadata = {
        "model": "rigid dumbbell pitch, linear gravity gradient, eccentric Keplerian orbit",
        "independent_variable": "true anomaly nu [rad]",
        "e": e,
        "nu0": nu0,
        "n": n,
        "integrator": "scipy solve_ivp DOP853",
        "rtol": rtol,
    }
    return results_or_raise(sol, entries, metadata, "eccentric pitch")
