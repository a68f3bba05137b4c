"""Aiming a payload release: the release time, or the spin rate, that reaches a target.

- :func:`aim_release`: release times in a window where an orbit quantity hits a target, or
  the time that maximises (minimises) it, for any tip-state callable t -> (r, v), e.g.
  :func:`webmbs.throw.release.rigid_tip_state` or
  :func:`webmbs.throw.release.interpolated_tip_state` of sampled simulation output.
- :func:`aim_spin_rate`: the spin rate whose best-phase release reaches a target apogee.

Apogee as an objective. The apogee radius p / (1 - e) is infinite for an escaping payload,
so the searches use the inverse apogee radius 1 / r_a = (1 - e) / p instead: it is finite
and smooth through e = 1 (negative for a hyperbola), decreases as the apogee rises, and has
the same roots and extremes.

Search. :func:`aim_release` scans the quantity on ``samples`` equally spaced times. For a
target, each sign change of quantity - target is refined by :func:`scipy.optimize.brentq`
(time tolerance about 1e-12 relative) and the earliest root is chosen; roots closer together
than the grid spacing may be missed, so sample finely enough (the default resolves a spinning
tether with 50 or more samples per turn when the window spans up to eight turns). For an
extreme, the best grid point is refined by bounded Brent minimisation between its
neighbours. :func:`aim_spin_rate` finds, for a trial spin rate w, the phase psi that
maximises the apogee (a periodic grid on [-pi, pi), then bounded Brent), and solves
best_apogee(w) = target with brentq on the spin-rate bounds.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq, minimize_scalar

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.orbits.constants import MU_EARTH, R_EARTH
from webmbs.orbits.orbit import Orbit, OsculatingElements, elements_from_state
from webmbs.throw.release import (
    QUANTITY_UNITS,
    ReleaseOutcome,
    TipStateFn,
    release_outcome,
    rigid_tip_state,
)

#: The quantities :func:`aim_release` can aim at.
AIM_QUANTITIES: tuple[str, ...] = (
    "apogee_altitude",
    "apogee_radius",
    "perigee_altitude",
    "perigee_radius",
    "inclination",
)

_APOGEE = ("apogee_altitude", "apogee_radius")
_EXTREMES = ("max", "min")


# ---------------------------------------------------------------------------------------------
# Aiming
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class AimResult:
    """The release chosen by :func:`aim_release`.

    Attributes:
        quantity: The aimed quantity (one of :data:`AIM_QUANTITIES`).
        unit: Its unit.
        mode: ``"target"`` (quantity == target), ``"max"`` or ``"min"``.
        target: The target value in ``unit``, or ``None`` for ``max``/``min``.
        outcome: The chosen release: the earliest root for ``"target"``, the extreme
            otherwise.
        solutions: Every root found in the window, in time order (just ``outcome`` for an
            extreme).
        scan_time: The scan grid [s] (read-only).
        scan_value: The quantity on the scan grid, in ``unit`` (``inf`` where the payload
            escapes).
    """

    quantity: str
    unit: str
    mode: str
    target: float | None
    outcome: ReleaseOutcome
    solutions: tuple[ReleaseOutcome, ...]
    scan_time: np.ndarray
    scan_value: np.ndarray

    def __post_init__(self) -> None:
        check.one_of("quantity", self.quantity, AIM_QUANTITIES)
        check.one_of("mode", self.mode, ("target", *_EXTREMES))
        for name in ("scan_time", "scan_value"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def time(self) -> float:
        """Release time of :attr:`outcome` [s]."""
        return self.outcome.time

    @property
    def value(self) -> float:
        """The quantity at :attr:`outcome`, in :attr:`unit`."""
        return self.outcome.value(self.quantity)

    @property
    def residual(self) -> float | None:
        """value - target [unit] for ``"target"``; ``None`` for ``"max"``/``"min"``."""
        return None if self.target is None else self.value - self.target


def _objective(quantity: str) -> Callable[[OsculatingElements], float]:
    """The smooth scalar searched for ``quantity`` (inverse apogee radius for the apogee)."""
    if quantity in _APOGEE:
        return lambda el: (1.0 - el.eccentricity) / el.semi_latus_rectum
    return lambda el: float(getattr(el, quantity))


def _target_objective(quantity: str, target: float, body_radius: float) -> float:
    """The target in the objective's terms (1 / target radius for the apogee)."""
    if quantity not in _APOGEE:
        return target
    radius = target + body_radius if quantity == "apogee_altitude" else target
    if radius <= 0.0:
        raise InputError(
            f"'target' must give an apogee radius > 0 [m] (got {quantity} = {target!r}, "
            f"radius {radius!r})"
        )
    return 1.0 / radius


def _maximise(
    fn: Callable[[float], float], grid: np.ndarray, periodic: bool = False
) -> tuple[float, float]:
    """(x, fn(x)) maximising ``fn`` over the uniform ``grid``: the best grid point, then
    bounded Brent between its neighbours (one spacing either side if ``periodic``, else
    clipped to the grid's ends)."""
    values = np.array([fn(float(x)) for x in grid])
    k = int(np.argmax(values))
    if periodic:
        step = float(grid[1] - grid[0])
        a, b = float(grid[k]) - step, float(grid[k]) + step
    else:
        a = float(grid[max(k - 1, 0)])
        b = float(grid[min(k + 1, grid.size - 1)])
    scale = max(abs(a), abs(b), b - a)
    res = minimize_scalar(
        lambda x: -fn(x), bounds=(a, b), method="bounded", options={"xatol": 1e-13 * scale}
    )
    x_best, f_best = float(res.x), -float(res.fun)
    if f_best < values[k]:  # never worse than the grid
        x_best, f_best = float(grid[k]), float(values[k])
    return x_best, f_best


def _state_of(tip_state: TipStateFn, t: float) -> tuple[np.ndarray, np.ndarray]:
    state = tip_state(t)
    try:
        r, v = state
    except (TypeError, ValueError):
        raise InputError(
            f"'tip_state' must return a pair (r [m], v [m/s]) (got {type(state).__name__})"
        ) from None
    return np.asarray(r, dtype=float), np.asarray(v, dtype=float)


def aim_release(
    tip_state: TipStateFn,
    t_window: tuple[float, float],
    target: float | str | None = None,
    quantity: str = "apogee_altitude",
    *,
    mu: float = MU_EARTH,
    body_radius: float = R_EARTH,
    com_velocity: Callable[[float], ArrayLike] | None = None,
    samples: int = 401,
) -> AimResult:
    """The release time in ``t_window`` that aims ``quantity`` at a target or an extreme.

    The scan and its refinement are described in the module docstring; windows where the
    payload escapes work because apogees are searched as the inverse apogee radius.

    Args:
        tip_state: ``tip_state(t)`` -> the tip's ECI (r [m], v [m/s]) at t [s].
        t_window: (t0, t1) [s], t1 > t0.
        target: Target in the quantity's unit ([m] or [rad]), or None/"max", or "min".
        quantity: One of :data:`AIM_QUANTITIES`.
        mu: Gravitational parameter [m^3/s^2].
        body_radius: Central body radius [m], for altitudes.
        com_velocity: Optional ``com_velocity(t)`` [m/s]: gives the outcomes' delta-v.
        samples: Number of scan points, >= 3.

    Returns:
        The chosen release (the earliest root for a target), every root found and the scan.

    Raises:
        InputError: An invalid argument, or a target outside the range reached on the scan
            (the message gives that range).
    """
    check.one_of("quantity", quantity, AIM_QUANTITIES)
    _check_callables(tip_state, com_velocity)
    t0, t1 = _check_window(t_window)
    samples = check.integer_at_least("samples", samples, 3)
    mu = check.positive("mu", mu, "m^3/s^2")
    body_radius = check.non_negative("body_radius", body_radius, "m")
    mode, target = _aim_mode(target, quantity)
    releases = _Releases(tip_state, quantity, mu, body_radius, com_velocity)
    grid = np.linspace(t0, t1, samples)
    g_grid = np.array([releases.objective(float(t)) for t in grid])
    scan = _scan_values(g_grid, quantity, body_radius)
    if isinstance(target, float):
        xtol = 1e-12 * max(1.0, abs(t0), abs(t1))
        solutions = _target_solutions(releases, grid, g_grid, target, scan, xtol)
    else:
        solutions = (releases.outcome(_extreme_time(releases, mode, grid)),)
    return AimResult(
        quantity=quantity,
        unit=QUANTITY_UNITS[quantity],
        mode=mode,
        target=target if isinstance(target, float) else None,
        outcome=solutions[0],
        solutions=solutions,
        scan_time=grid,
        scan_value=scan,
    )


def _target_solutions(
    releases: _Releases,
    grid: np.ndarray,
    g_grid: np.ndarray,
    target: float,
    scan: np.ndarray,
    xtol: float,
) -> tuple[ReleaseOutcome, ...]:
    """The releases at every root of quantity = ``target`` on the scan, in time order."""
    quantity, body_radius = releases.quantity, releases.body_radius
    g_target = _target_objective(quantity, target, body_radius)
    roots = _roots(lambda t: releases.objective(t) - g_target, grid, g_grid - g_target, xtol)
    if not roots:
        raise _out_of_scan_range(quantity, scan, grid.size, target)
    return tuple(releases.outcome(t) for t in roots)


def _extreme_time(releases: _Releases, mode: str, grid: np.ndarray) -> float:
    """The time [s] on ``grid``, refined, where the quantity is largest (``mode`` "max")
    or smallest ("min")."""
    # For the apogee the objective falls as the apogee rises: maximise its negative.
    sign = 1.0 if (mode == "max") != (releases.quantity in _APOGEE) else -1.0
    t_best, _ = _maximise(lambda t: sign * releases.objective(t), grid)
    return t_best


class _Releases:
    """Releases from ``tip_state``: the searched objective and the outcome at a time."""

    def __init__(
        self,
        tip_state: TipStateFn,
        quantity: str,
        mu: float,
        body_radius: float,
        com_velocity: Callable[[float], ArrayLike] | None,
    ):
        self.tip_state, self.quantity, self.mu = tip_state, quantity, mu
        self.body_radius, self.com_velocity = body_radius, com_velocity
        self._objective = _objective(quantity)

    def objective(self, t: float) -> float:
        """The smooth objective of the release at ``t`` [s] (see :func:`_objective`)."""
        r, v = _state_of(self.tip_state, t)
        return self._objective(elements_from_state(r, v, self.mu, self.body_radius))

    def outcome(self, t: float) -> ReleaseOutcome:
        """The release at ``t`` [s]."""
        r, v = _state_of(self.tip_state, t)
        v_com = None if self.com_velocity is None else self.com_velocity(t)
        return release_outcome(t, r, v, self.mu, self.body_radius, v_com)


def _check_callables(tip_state: object, com_velocity: object) -> None:
    """Refuses a ``tip_state`` that is not callable, or a ``com_velocity`` that is neither
    callable nor None."""
    if not callable(tip_state):
        raise InputError(f"'tip_state' must be a callable t -> (r, v) (got {tip_state!r})")
    if com_velocity is not None and not callable(com_velocity):
        raise InputError(
            f"'com_velocity' must be a callable t -> v_com [m/s] or None (got {com_velocity!r})"
        )


def _check_window(t_window: object) -> tuple[float, float]:
    """(t0, t1) [s] with t1 > t0 from ``t_window``."""
    try:
        t0_raw, t1_raw = t_window  # type: ignore[misc]
    except (TypeError, ValueError):
        raise InputError(f"'t_window' must be a pair (t0, t1) [s] (got {t_window!r})") from None
    t0 = check.real("t_window[0]", t0_raw, "s")
    t1 = check.real("t_window[1]", t1_raw, "s")
    if t1 <= t0:
        raise InputError(f"'t_window' must have t1 > t0 [s] (got ({t0!r}, {t1!r}))")
    return t0, t1


def _aim_mode(target: float | str | None, quantity: str) -> tuple[str, float | str | None]:
    """(mode, target): ``"max"`` for None, ``"max"``/``"min"`` as given, else ``"target"``
    with the target checked as a real number in the quantity's unit."""
    if target is None:
        return "max", target
    if isinstance(target, str):
        return check.one_of("target", target, _EXTREMES), target
    return "target", check.real("target", target, QUANTITY_UNITS[quantity])


def _scan_values(g_grid: np.ndarray, quantity: str, body_radius: float) -> np.ndarray:
    """The quantity on the scan from the objective values ``g_grid`` (the apogee back from
    its inverse radius, ``inf`` where the payload escapes)."""
    if quantity not in _APOGEE:
        return g_grid
    with np.errstate(divide="ignore"):
        radius = np.where(g_grid > 0.0, 1.0 / np.where(g_grid > 0.0, g_grid, 1.0), np.inf)
    return radius - body_radius if quantity == "apogee_altitude" else radius


def _roots(
    fn: Callable[[float], float], grid: np.ndarray, f: np.ndarray, xtol: float
) -> list[float]:
    """Times [s] where ``fn`` (sampled as ``f`` on ``grid``) is zero: grid points where it
    is exactly 0 and a Brent root in each interval where it changes sign."""
    roots: list[float] = []
    for k in range(grid.size - 1):
        if f[k] == 0.0:
            roots.append(float(grid[k]))
        elif f[k] * f[k + 1] < 0.0:
            root = brentq(
                fn,
                float(grid[k]),
                float(grid[k + 1]),
                xtol=xtol,
                rtol=4.0 * np.finfo(float).eps,
            )
            roots.append(float(root))
    if f[-1] == 0.0:
        roots.append(float(grid[-1]))
    return roots


def _out_of_scan_range(quantity: str, scan: np.ndarray, samples: int, target: float) -> InputError:
    """The error for a target the scan never reaches, giving the range it does reach."""
    unit = QUANTITY_UNITS[quantity]
    return InputError(
        f"'target' must lie within the range of {quantity} reached in t_window "
        f"[{float(np.min(scan))!r}, {float(np.max(scan))!r}] [{unit}] on the "
        f"{samples}-point scan (got {target!r})"
    )


@dataclass(frozen=True, eq=False)
class SpinRateAim:
    """The spin rate found by :func:`aim_spin_rate`.

    Attributes:
        spin_rate_rel: Spin rate relative to LVLH [rad/s].
        spin_rate_abs: Absolute (inertial) spin rate thetadot + spin_rate_rel at the release
            [rad/s].
        psi: The best release phase psi at the release time [rad] in [-pi, pi].
        target_apogee_altitude: The target [m].
        outcome: The release at ``psi`` (with ``com_velocity``, so ``outcome.delta_v`` is the
            tip speed relative to the CoM).
    """

    spin_rate_rel: float
    spin_rate_abs: float
    psi: float
    target_apogee_altitude: float
    outcome: ReleaseOutcome

    @property
    def residual(self) -> float:
        """Achieved minus target apogee altitude [m]."""
        return self.outcome.apogee_altitude - self.target_apogee_altitude


def aim_spin_rate(
    com_orbit: Orbit,
    t: float,
    arm: float,
    target_apogee_altitude: float,
    spin_rate_bounds: tuple[float, float] | None = None,
    *,
    alpha: float = 0.0,
    psi_samples: int = 72,
) -> SpinRateAim:
    """The relative spin rate whose best-phase release at ``t`` reaches a target apogee.

    The tether is rigid (:func:`rigid_tip_state`) with its CoM on ``com_orbit``; the
    nested search is described in the module docstring.

    Args:
        com_orbit: The CoM's orbit.
        t: Release time [s].
        arm: Tip distance from the CoM [m], > 0.
        target_apogee_altitude: Target apogee altitude [m].
        spin_rate_bounds: (w_lo, w_hi) [rad/s] relative to LVLH. Default: 0 (the hanging
            tether) and the rate at which the tip, radial above the CoM, reaches the local
            escape speed, (sqrt(2 mu / (r + L)) - |v_com|) / L - thetadot (at least
            10 thetadot).
        alpha: Out-of-plane angle of the tether [rad].
        psi_samples: Phase grid points, >= 8.

    Returns:
        The spin rate (relative and absolute), the best phase and the release there.

    Raises:
        InputError: An invalid argument, or a target outside the apogees reached at the
            bounds (the message gives that range).
    """
    _check_orbit(com_orbit)
    t = check.real("t", t, "s")
    arm = check.positive("arm", arm, "m")
    target = check.real("target_apogee_altitude", target_apogee_altitude, "m")
    psi_samples = check.integer_at_least("psi_samples", psi_samples, 8)
    mu, body_radius = com_orbit.mu, com_orbit.body.radius
    target_radius = _apogee_radius(target, body_radius)
    r_com, v_com = com_orbit.state_at(t)
    r_norm = float(np.linalg.norm(r_com))
    frame_rate = float(np.linalg.norm(np.cross(r_com, v_com))) / r_norm**2
    if spin_rate_bounds is None:
        lo, hi = _escape_bounds(mu, r_norm, float(np.linalg.norm(v_com)), arm, frame_rate)
    else:
        lo, hi = _check_spin_rate_bounds(spin_rate_bounds)
    best = _BestPhase(com_orbit, t, arm, alpha, psi_samples)
    w = _solve_spin_rate(best, 1.0 / target_radius, lo, hi, target)
    psi_best, _ = best(w)
    r, v = rigid_tip_state(com_orbit, t, arm, psi_best - w * t, w, alpha)
    outcome = release_outcome(t, r, v, mu, body_radius, com_velocity=v_com)
    return SpinRateAim(
        spin_rate_rel=w,
        spin_rate_abs=w + frame_rate,
        psi=psi_best,
        target_apogee_altitude=target,
        outcome=outcome,
    )


def _check_orbit(com_orbit: object) -> None:
    """Refuses a ``com_orbit`` that is not an :class:`~webmbs.orbits.orbit.Orbit`."""
    if not isinstance(com_orbit, Orbit):
        raise InputError(
            f"'com_orbit' must be an Orbit (got {type(com_orbit).__name__} {com_orbit!r})"
        )


def _apogee_radius(target: float, body_radius: float) -> float:
    """The target apogee radius [m] of the altitude ``target`` [m], refused unless > 0."""
    target_radius = target + body_radius
    if target_radius <= 0.0:
        raise InputError(
            f"'target_apogee_altitude' must give an apogee radius > 0 [m] (got {target!r})"
        )
    return target_radius


def _escape_bounds(
    mu: float, r_norm: float, v_norm: float, arm: float, frame_rate: float
) -> tuple[float, float]:
    """The default spin-rate bounds [rad/s]: 0 and the rate at which the tip, radial above
    the CoM (at ``r_norm`` [m], speed ``v_norm`` [m/s]), reaches the local escape speed,
    at least 10 ``frame_rate``."""
    v_esc = math.sqrt(2.0 * mu / (r_norm + arm))
    w_hi = (v_esc - v_norm) / arm - frame_rate
    return 0.0, max(w_hi, 10.0 * frame_rate)


def _solve_spin_rate(
    best: _BestPhase, g_target: float, lo: float, hi: float, target: float
) -> float:
    """The spin rate [rad/s] in [lo, hi] whose best-phase inverse apogee radius is
    ``g_target`` [1/m] (``target`` [m] names the apogee altitude in the error)."""

    def h(w: float) -> float:
        return best(w)[1] - g_target

    h_lo, h_hi = h(lo), h(hi)
    if h_lo * h_hi > 0.0:
        body_radius = best.com_orbit.body.radius
        raise _out_of_spin_range(h_lo + g_target, h_hi + g_target, body_radius, lo, hi, target)
    return float(brentq(h, lo, hi, xtol=1e-15, rtol=4.0 * np.finfo(float).eps))


def _check_spin_rate_bounds(spin_rate_bounds: object) -> tuple[float, float]:
    """(w_lo, w_hi) [rad/s] with w_hi > w_lo from ``spin_rate_bounds``."""
    try:
        lo_raw, hi_raw = spin_rate_bounds  # type: ignore[misc]
    except (TypeError, ValueError):
        raise InputError(
            f"'spin_rate_bounds' must be a pair (w_lo, w_hi) [rad/s] (got {spin_rate_bounds!r})"
        ) from None
    lo = check.real("spin_rate_bounds[0]", lo_raw, "rad/s")
    hi = check.real("spin_rate_bounds[1]", hi_raw, "rad/s")
    if hi <= lo:
        raise InputError(f"'spin_rate_bounds' must have w_hi > w_lo [rad/s] (got ({lo!r}, {hi!r}))")
    return lo, hi


class _BestPhase:
    """``best(w)`` -> (psi [rad] in [-pi, pi], inverse apogee radius [1/m]): the release
    phase at time ``t`` that maximises the apogee of a rigid tether spinning at ``w``
    [rad/s] relative to LVLH."""

    def __init__(self, com_orbit: Orbit, t: float, arm: float, alpha: float, samples: int):
        self.com_orbit, self.t, self.arm, self.alpha = com_orbit, t, arm, alpha
        self.grid = np.linspace(-math.pi, math.pi, samples, endpoint=False)

    def inverse_apogee(self, psi: float, w: float) -> float:
        """(1 - e) / p [1/m] of the release at phase ``psi`` [rad] and spin rate ``w``."""
        orbit = self.com_orbit
        r, v = rigid_tip_state(orbit, self.t, self.arm, psi - w * self.t, w, self.alpha)
        el = elements_from_state(r, v, orbit.mu, orbit.body.radius)
        return (1.0 - el.eccentricity) / el.semi_latus_rectum

    def __call__(self, w: float) -> tuple[float, float]:
        # Periodic in psi: refine on the grid, then wrap into [-pi, pi].
        psi_best, neg_g = _maximise(lambda p: -self.inverse_apogee(p, w), self.grid, periodic=True)
        psi_best = (psi_best + math.pi) % (2.0 * math.pi) - math.pi
        return psi_best, -neg_g


def _out_of_spin_range(
    g_lo: float, g_hi: float, body_radius: float, lo: float, hi: float, target: float
) -> InputError:
    """The error for a target apogee outside those reached at the spin-rate bounds."""

    def apogee_alt(gv: float) -> float:
        return 1.0 / gv - body_radius if gv > 0.0 else math.inf

    return InputError(
        f"'target_apogee_altitude' must lie between the best-phase apogee altitudes "
        f"{apogee_alt(g_lo)!r} and {apogee_alt(g_hi)!r} [m] at "
        f"spin_rate_bounds ({lo!r}, {hi!r}) [rad/s] (got {target!r})"
    )


__all__ = ["AIM_QUANTITIES", "AimResult", "SpinRateAim", "aim_release", "aim_spin_rate"]
