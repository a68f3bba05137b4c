"""Aiming a payload release: the release time, or the spin rate, that reaches a target.

- :func:`aim_release`: release times in a window where an orbit quantity hits a target, or
  the time that maximises (minimises) it, for any tip-state callable t -> (r, v), e.g.
  :func:`webmbs.throw.release.rigid_tip_state` or
  :func:`webmbs.throw.release.interpolated_tip_state`
  of sampled simulation output.
- :func:`aim_spin_rate`: the spin rate whose best-phase release reaches a target apogee.

Apogee as an objective. The apogee radius p / (1 - e) is infinite for an escaping payload,
so the searches use the inverse apogee radius 1 / r_a = (1 - e) / p instead: it is finite
and smooth through e = 1 (negative for a hyperbola), decreases as the apogee rises, and has
the same roots and extremes.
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

    Attributes
    ----------
    quantity:
        The aimed quantity (one of :data:`AIM_QUANTITIES`).
    unit:
        Its unit.
    mode:
        ``"target"`` (quantity == target), ``"max"`` or ``"min"``.
    target:
        The target value in ``unit``, or ``None`` for ``max``/``min``.
    outcome:
        The chosen release: the earliest root for ``"target"``, the extreme otherwise.
    solutions:
        Every root found in the window, in time order (just ``outcome`` for an extreme).
    scan_time:
        The scan grid [s] (read-only).
    scan_value:
        The quantity on the scan grid, in ``unit`` (``inf`` where the payload escapes).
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
    """The release time in ``t_window`` = (t0, t1) [s] that aims ``quantity``.

    ``tip_state(t)`` returns the tip's ECI (r [m], v [m/s]) at t [s] (a pair, e.g. a
    :class:`~webmbs.orbits.orbit.StateVector`). ``quantity`` is one of :data:`AIM_QUANTITIES`.

    - ``target`` a number (in the quantity's unit, [m] or [rad]): the quantity is scanned on
      ``samples`` equally spaced times, each sign change of quantity - target is refined with
      :func:`scipy.optimize.brentq` (time tolerance about 1e-12 relative), and the earliest
      root is returned (all roots in :attr:`AimResult.solutions`). A target outside the range
      reached on the grid raises :class:`~webmbs.errors.InputError` with that range; roots
      closer together than the grid spacing may be missed, so sample finely enough (the
      default resolves a spinning tether with 50 or more samples per turn when the window
      spans up to eight turns).
    - ``target`` ``None`` or ``"max"`` (``"min"``): the time maximising (minimising) the
      quantity: the best grid point, refined by bounded Brent minimisation between its
      neighbours.

    Apogee quantities are searched as the inverse apogee radius (module docstring), so
    windows where the payload escapes are handled. ``com_velocity(t)`` [m/s] (optional)
    gives the delta-v of the chosen outcomes.
    """
    check.one_of("quantity", quantity, AIM_QUANTITIES)
    if not callable(tip_state):
        raise InputError(f"'tip_state' must be a callable t -> (r, v) (got {tip_state!r})")
    if com_velocity is not None and not callable(com_velocity):
        raise InputError(
            f"'com_velocity' must be a callable t -> v_com [m/s] or None (got {com_velocity!r})"
        )
    try:
        t0_raw, t1_raw = t_window
    except (TypeError, ValueError):
        raise InputError(f"'t_window' must be a pair (t0, t1) [s] (got {t_window!r})") from None
    t0 = check.real("t_window[0]", t0_raw, "s")
    t1 = check.real("t_window[1]", t1_raw, "s")
    if t1 <= t0:
        raise InputError(f"'t_window' must have t1 > t0 [s] (got ({t0!r}, {t1!r}))")
    samples = check.integer_at_least("samples", samples, 3)
    mu = check.positive("mu", mu, "m^3/s^2")
    body_radius = check.non_negative("body_radius", body_radius, "m")
    if target is None:
        mode = "max"
    elif isinstance(target, str):
        mode = check.one_of("target", target, _EXTREMES)
    else:
        mode = "target"
        target = check.real("target", target, QUANTITY_UNITS[quantity])

    objective = _objective(quantity)

    def g(t: float) -> float:
        r, v = _state_of(tip_state, t)
        return objective(elements_from_state(r, v, mu, body_radius))

    def outcome_at(t: float) -> ReleaseOutcome:
        r, v = _state_of(tip_state, t)
        v_com = None if com_velocity is None else com_velocity(t)
        return release_outcome(t, r, v, mu, body_radius, v_com)

    grid = np.linspace(t0, t1, samples)
    g_grid = np.array([g(float(t)) for t in grid])
    if quantity in _APOGEE:
        with np.errstate(divide="ignore"):
            radius = np.where(g_grid > 0.0, 1.0 / np.where(g_grid > 0.0, g_grid, 1.0), np.inf)
        scan = radius - body_radius if quantity == "apogee_altitude" else radius
    else:
        scan = g_grid

    if isinstance(target, float):
        g_target = _target_objective(quantity, target, body_radius)
        f = g_grid - g_target
        roots: list[float] = []
        for k in range(samples - 1):
            if f[k] == 0.0:
                roots.append(float(grid[k]))
            elif f[k] * f[k + 1] < 0.0:
                root = brentq(
                    lambda t: g(t) - g_target,
                    float(grid[k]),
                    float(grid[k + 1]),
                    xtol=1e-12 * max(1.0, abs(t0), abs(t1)),
                    rtol=4.0 * np.finfo(float).eps,
                )
                roots.append(float(root))
        if f[-1] == 0.0:
            roots.append(float(grid[-1]))
        if not roots:
            unit = QUANTITY_UNITS[quantity]
            raise InputError(
                f"'target' must lie within the range of {quantity} reached in t_window "
                f"[{float(np.min(scan))!r}, {float(np.max(scan))!r}] [{unit}] on the "
                f"{samples}-point scan (got {target!r})"
            )
        solutions = tuple(outcome_at(t) for t in roots)
        chosen = solutions[0]
    else:
        # For the apogee the objective falls as the apogee rises: maximise its negative.
        sign = 1.0 if (mode == "max") != (quantity in _APOGEE) else -1.0
        t_best, _ = _maximise(lambda t: sign * g(t), grid)
        chosen = outcome_at(t_best)
        solutions = (chosen,)
        target = None

    return AimResult(
        quantity=quantity,
        unit=QUANTITY_UNITS[quantity],
        mode=mode,
        target=target,
        outcome=chosen,
        solutions=solutions,
        scan_time=grid,
        scan_value=scan,
    )


@dataclass(frozen=True, eq=False)
class SpinRateAim:
    """The spin rate found by :func:`aim_spin_rate`.

    Attributes
    ----------
    spin_rate_rel:
        Spin rate relative to LVLH [rad/s].
    spin_rate_abs:
        Absolute (inertial) spin rate thetadot + spin_rate_rel at the release [rad/s].
    psi:
        The best release phase psi at the release time [rad] in [-pi, pi].
    target_apogee_altitude:
        The target [m].
    outcome:
        The release at ``psi`` (with ``com_velocity``, so ``outcome.delta_v`` is the tip
        speed relative to the CoM).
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
    """The relative spin rate [rad/s] whose best-phase release at ``t`` [s] reaches
    ``target_apogee_altitude`` [m].

    A rigid tether (:func:`rigid_tip_state`, arm ``arm`` [m], out-of-plane angle ``alpha``
    [rad]) has its CoM on ``com_orbit``. For a trial spin rate w the inner step finds the
    phase psi at time ``t`` that maximises the apogee (``psi_samples`` grid points on
    [-pi, pi), then bounded Brent); the outer step solves best_apogee(w) = target with
    :func:`scipy.optimize.brentq` on ``spin_rate_bounds`` (w_lo, w_hi) [rad/s]. Both work on
    the inverse apogee radius (module docstring), so escaping trial rates are fine.

    Default bounds: w_lo = 0 (co-rotating with LVLH: the hanging tether) and w_hi the rate
    at which the tip, radial above the CoM, reaches the local escape speed,
    (sqrt(2 mu / (r + L)) - |v_com|) / L - thetadot (widened to at least 10 thetadot). A
    target outside the apogees reached at the bounds raises
    :class:`~webmbs.errors.InputError` with that range.
    """
    if not isinstance(com_orbit, Orbit):
        raise InputError(
            f"'com_orbit' must be an Orbit (got {type(com_orbit).__name__} {com_orbit!r})"
        )
    t = check.real("t", t, "s")
    arm = check.positive("arm", arm, "m")
    target = check.real("target_apogee_altitude", target_apogee_altitude, "m")
    psi_samples = check.integer_at_least("psi_samples", psi_samples, 8)
    mu, body_radius = com_orbit.mu, com_orbit.body.radius
    target_radius = target + body_radius
    if target_radius <= 0.0:
        raise InputError(
            f"'target_apogee_altitude' must give an apogee radius > 0 [m] (got {target!r})"
        )
    r_com, v_com = com_orbit.state_at(t)
    r_norm = float(np.linalg.norm(r_com))
    frame_rate = float(np.linalg.norm(np.cross(r_com, v_com))) / r_norm**2
    if spin_rate_bounds is None:
        v_esc = math.sqrt(2.0 * mu / (r_norm + arm))
        w_hi = (v_esc - float(np.linalg.norm(v_com))) / arm - frame_rate
        lo, hi = 0.0, max(w_hi, 10.0 * frame_rate)
    else:
        try:
            lo_raw, hi_raw = spin_rate_bounds
        except (TypeError, ValueError):
            raise InputError(
                f"'spin_rate_bounds' must be a pair (w_lo, w_hi) [rad/s] (got {spin_rate_bounds!r})"
            ) from None
        lo = check.real("spin_rate_bounds[0]", lo_raw, "rad/s")
        hi = check.real("spin_rate_bounds[1]", hi_raw, "rad/s")
        if hi <= lo:
            raise InputError(
                f"'spin_rate_bounds' must have w_hi > w_lo [rad/s] (got ({lo!r}, {hi!r}))"
            )
    psi_grid = np.linspace(-math.pi, math.pi, psi_samples, endpoint=False)

    def inverse_apogee(psi: float, w: float) -> float:
        r, v = rigid_tip_state(com_orbit, t, arm, psi - w * t, w, alpha)
        el = elements_from_state(r, v, mu, body_radius)
        return (1.0 - el.eccentricity) / el.semi_latus_rectum

    def best_phase(w: float) -> tuple[float, float]:
        # Periodic in psi: refine on the grid, then wrap into [-pi, pi].
        psi_best, neg_g = _maximise(lambda p: -inverse_apogee(p, w), psi_grid, periodic=True)
        psi_best = (psi_best + math.pi) % (2.0 * math.pi) - math.pi
        return psi_best, -neg_g

    g_target = 1.0 / target_radius

    def h(w: float) -> float:
        return best_phase(w)[1] - g_target

    h_lo, h_hi = h(lo), h(hi)
    if h_lo * h_hi > 0.0:

        def apogee_alt(gv: float) -> float:
            return 1.0 / gv - body_radius if gv > 0.0 else math.inf

        raise InputError(
            f"'target_apogee_altitude' must lie between the best-phase apogee altitudes "
            f"{apogee_alt(h_lo + g_target)!r} and {apogee_alt(h_hi + g_target)!r} [m] at "
            f"spin_rate_bounds ({lo!r}, {hi!r}) [rad/s] (got {target!r})"
        )
    w = float(brentq(h, lo, hi, xtol=1e-15, rtol=4.0 * np.finfo(float).eps))
    psi_best, _ = best_phase(w)
    r, v = rigid_tip_state(com_orbit, t, arm, psi_best - w * t, w, alpha)
    outcome = release_outcome(t, r, v, mu, body_radius, com_velocity=v_com)
    return SpinRateAim(
        spin_rate_rel=w,
        spin_rate_abs=w + frame_rate,
        psi=psi_best,
        target_apogee_altitude=target,
        outcome=outcome,
    )


__all__ = ["AIM_QUANTITIES", "AimResult", "SpinRateAim", "aim_release", "aim_spin_rate"]
