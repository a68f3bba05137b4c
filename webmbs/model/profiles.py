"""Tether length as a function of time: the profiles a reel can follow.

Every profile has ``length(t)`` [m], ``rate(t)`` [m/s] and ``acceleration(t)`` [m/s^2],
each accepting a float or an array of times [s]. The reel of a deploying tether
(:mod:`webmbs.model.deployment`) follows one exactly; the analytic reference
(:func:`webmbs.analytic.integrate_deployment`) takes the same records, so a simulation and
its reference are driven by one object.

* :class:`QuinticLength`: a smooth move between two lengths (zero rate and acceleration at
  both ends), the recovery profile of choice;
* :class:`ExponentialLength`: ``l' = c n l``, the classic deployment/retrieval law with a
  steady in-plane angle;
* :class:`ConstantRate`: retrieval or deployment at a commanded rate;
* :class:`LengthFunction`: any function of time the user passes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from webmbs import validators
from webmbs.errors import InputError
from webmbs.validators import real_array


class LengthProfile(Protocol):
    """A prescribed tether length: ``length(t)`` [m], ``rate(t)`` [m/s] and
    ``acceleration(t)`` [m/s^2], each accepting a float or an array of times [s]."""

    def length(self, t: Any) -> Any: ...

    def rate(self, t: Any) -> Any: ...

    def acceleration(self, t: Any) -> Any: ...


@dataclass(frozen=True)
class QuinticLength:
    """Length moving from ``length_start`` to ``length_end`` [m] between ``t_start`` and
    ``t_end`` [s] along ``l_a + (l_b - l_a)(10 s^3 - 15 s^4 + 6 s^5)``, ``s`` the normalised
    time: zero rate and acceleration at both ends, constant outside the interval. Monotone,
    so it stays positive when both end lengths are."""

    length_start: float
    length_end: float
    t_start: float
    t_end: float

    def __post_init__(self) -> None:
        validators.positive("length_start", self.length_start, "m")
        validators.positive("length_end", self.length_end, "m")
        validators.real("t_start", self.t_start, "s")
        validators.real("t_end", self.t_end, "s")
        if self.t_end <= self.t_start:
            raise InputError(
                f"'t_end' must be > t_start = {self.t_start!r} [s] (got {self.t_end!r})"
            )

    @property
    def minimum_length(self) -> float:
        """The shortest length the profile reaches [m]."""
        return min(self.length_start, self.length_end)

    def _s(self, t: Any) -> tuple[np.ndarray, float]:
        duration = self.t_end - self.t_start
        s = np.clip((real_array("t", t, "s") - self.t_start) / duration, 0.0, 1.0)
        return s, duration

    def length(self, t: Any) -> Any:
        """Length [m] at ``t`` [s]."""
        s, _ = self._s(t)
        shape = s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
        return _plain(self.length_start + (self.length_end - self.length_start) * shape)

    def rate(self, t: Any) -> Any:
        """Length rate [m/s] at ``t`` [s]."""
        s, duration = self._s(t)
        shape = 30.0 * s**2 * (1.0 - s) ** 2
        return _plain((self.length_end - self.length_start) * shape / duration)

    def acceleration(self, t: Any) -> Any:
        """Length acceleration [m/s^2] at ``t`` [s]."""
        s, duration = self._s(t)
        shape = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
        return _plain((self.length_end - self.length_start) * shape / duration**2)


@dataclass(frozen=True)
class ExponentialLength:
    """``l = length0 exp(c n (t - t0))``: ``length0`` [m] at ``t0`` [s], dimensionless rate
    ``c`` (``l' = c n l``; c > 0 deploys, c < 0 retrieves) at mean motion ``n`` [rad/s]."""

    length0: float
    c: float
    n: float
    t0: float = 0.0

    def __post_init__(self) -> None:
        validators.positive("length0", self.length0, "m")
        validators.real("c", self.c)
        validators.positive("n", self.n, "rad/s")
        validators.real("t0", self.t0, "s")

    @property
    def minimum_length(self) -> float | None:
        """The shortest length after t0 [m]: ``length0`` when deploying, None (no bound)
        when retrieving."""
        return self.length0 if self.c >= 0.0 else None

    def length(self, t: Any) -> Any:
        """Length [m] at ``t`` [s]."""
        tau = real_array("t", t, "s") - self.t0
        return _plain(self.length0 * np.exp(self.c * self.n * tau))

    def rate(self, t: Any) -> Any:
        """Length rate ``c n l`` [m/s] at ``t`` [s]."""
        return _plain(self.c * self.n * np.asarray(self.length(t)))

    def acceleration(self, t: Any) -> Any:
        """Length acceleration ``(c n)^2 l`` [m/s^2] at ``t`` [s]."""
        return _plain((self.c * self.n) ** 2 * np.asarray(self.length(t)))


def _plain(value: np.ndarray) -> float | np.ndarray:
    """A Python float for a 0-d result, the array otherwise."""
    return float(value) if np.ndim(value) == 0 else value


@dataclass(frozen=True)
class ConstantRate:
    """``l = length0 + rate (t - t0)``: paying out (``rate`` > 0) or reeling in at a
    commanded rate [m/s] from ``length0`` [m] at ``t0`` [s]. The length crosses zero at
    ``t0 - length0 / rate`` for a negative rate; a run stops with a clear error before
    that (see :class:`~webmbs.model.deployment.Reel`)."""

    length0: float
    length_rate: float
    t0: float = 0.0

    def __post_init__(self) -> None:
        validators.positive("length0", self.length0, "m")
        validators.real("length_rate", self.length_rate, "m/s")
        validators.real("t0", self.t0, "s")

    @property
    def minimum_length(self) -> float | None:
        """The shortest length after t0 [m]: ``length0`` when paying out, None (it reaches
        zero) when reeling in."""
        return self.length0 if self.length_rate >= 0.0 else None

    def length(self, t: Any) -> Any:
        """Length [m] at ``t`` [s]."""
        tau = real_array("t", t, "s") - self.t0
        return _plain(self.length0 + self.length_rate * tau)

    def rate(self, t: Any) -> Any:
        """The commanded rate [m/s] at ``t`` [s]."""
        return _plain(np.full(np.shape(real_array("t", t, "s")), self.length_rate))

    def acceleration(self, t: Any) -> Any:
        """Zero [m/s^2]."""
        return _plain(np.zeros(np.shape(real_array("t", t, "s"))))


@dataclass(frozen=True)
class LengthFunction:
    """A user's length profile ``length(t)`` [m], with optional ``rate(t)`` [m/s] and
    ``acceleration(t)`` [m/s^2]; missing derivatives are taken by central differences of
    step ``dt`` [s] (error O(dt^2) times the next derivative)."""

    length_function: Callable[[Any], Any]
    rate_function: Callable[[Any], Any] | None = None
    acceleration_function: Callable[[Any], Any] | None = None
    dt: float = 1e-3

    def __post_init__(self) -> None:
        for name in ("length_function", "rate_function", "acceleration_function"):
            value = getattr(self, name)
            if value is not None and not callable(value):
                raise InputError(
                    f"'{name}' must be a function of time [s] (got {type(value).__name__})"
                )
        if not callable(self.length_function):
            raise InputError("'length_function' must be a function of time [s] (got None)")
        validators.positive("dt", self.dt, "s")

    def length(self, t: Any) -> Any:
        """Length [m] at ``t`` [s] (as the user's function returns it, checked finite)."""
        return _plain(real_array("length", self.length_function(t), "m"))

    def rate(self, t: Any) -> Any:
        """Length rate [m/s] at ``t`` [s]."""
        if self.rate_function is not None:
            return _plain(real_array("rate", self.rate_function(t), "m/s"))
        tt = real_array("t", t, "s")
        return _plain(
            (np.asarray(self.length(tt + self.dt)) - self.length(tt - self.dt)) / (2.0 * self.dt)
        )

    def acceleration(self, t: Any) -> Any:
        """Length acceleration [m/s^2] at ``t`` [s]."""
        if self.acceleration_function is not None:
            return _plain(real_array("acceleration", self.acceleration_function(t), "m/s^2"))
        tt = real_array("t", t, "s")
        return _plain(
            (np.asarray(self.rate(tt + self.dt)) - self.rate(tt - self.dt)) / (2.0 * self.dt)
        )
