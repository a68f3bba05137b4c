"""Reels: tethers whose free length changes during a run (deployment and retrieval).

A :class:`Reel` on a tether's end A (or on an MMET's facility) stores the part of the cable
that is not yet paid out. The free part is discretised into the tether's N segments, which
share the free length equally (rest-length scaling, so the spacing stays uniform whatever
the length ratio); the tether mass moves between the reel and the free nodes as the length
changes, with the momentum it carries (see :mod:`webmbs.engine.drives`).

The free length is either

* prescribed, ``Reel(initial_length, profile=QuinticLength(...))``: any profile of
  :mod:`webmbs.model.profiles` or the user's own (a reel motor that follows a command), or
* a state, ``Reel(initial_length, drum=ReelDrum(inertia, radius, law))``: a drum of inertia
  ``J`` and radius ``r`` obeying ``(J / r^2) l'' = T - F``, with ``T`` the tension where the
  tether leaves the reel and ``F`` the reel law's force: a brake (:class:`ViscousBrake`) for
  free deployment, or a commanded tension (:class:`TensionCommand`) for retrieval.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from webmbs import validators as v
from webmbs.errors import InputError


class ReelForceLaw(Protocol):
    """``force(t, length, rate, tension) -> [N]``: the reel's force on the tether, > 0
    resisting payout; ``length`` [m], ``rate`` [m/s], ``tension`` at the reel [N]."""

    def force(self, t: float, length: float, rate: float, tension: float) -> float: ...


@dataclass(frozen=True)
class ViscousBrake:
    """A brake resisting payout: ``F = coefficient l' + preload tanh(l' / slip_speed)``.

    Args:
        coefficient: viscous coefficient [N s/m], >= 0.
        preload: Coulomb (friction) part [N], >= 0; regularised over ``slip_speed`` so the
            reel does not chatter at rest.
        slip_speed: regularisation speed of the friction part [m/s], > 0.
    """

    coefficient: float
    preload: float = 0.0
    slip_speed: float = 1e-3

    def __post_init__(self) -> None:
        v.non_negative("coefficient", self.coefficient, "N s/m")
        v.non_negative("preload", self.preload, "N")
        v.positive("slip_speed", self.slip_speed, "m/s")

    def force(self, t: float, length: float, rate: float, tension: float) -> float:
        """Braking force [N] at payout rate ``rate`` [m/s]."""
        return self.coefficient * rate + self.preload * math.tanh(rate / self.slip_speed)


@dataclass(frozen=True)
class TensionCommand:
    """A reel motor holding a commanded tension [N] (a number or a function of time [s]):
    the reel winds in while the tether's tension at the reel is below it. With ``damping``
    [N s/m] the motor also resists the length rate (a tension controller's rate term)."""

    tension: float | Callable[[float], float]
    damping: float = 0.0

    def __post_init__(self) -> None:
        if not callable(self.tension):
            v.non_negative("tension", self.tension, "N")
        v.non_negative("damping", self.damping, "N s/m")

    def force(self, t: float, length: float, rate: float, tension: float) -> float:
        """The commanded tension [N] plus the rate term."""
        command = self.tension(t) if callable(self.tension) else self.tension
        return float(command) + self.damping * rate


@dataclass(frozen=True)
class ReelDrum:
    """A reel drum whose payout is a degree of freedom.

    Args:
        inertia: drum inertia about its axle [kg m^2], > 0.
        radius: drum radius [m], > 0.
        law: the reel's force on the tether (a brake or a tension command).
    """

    inertia: float
    radius: float
    law: ReelForceLaw

    def __post_init__(self) -> None:
        v.positive("inertia", self.inertia, "kg m^2")
        v.positive("radius", self.radius, "m")
        if not callable(getattr(self.law, "force", None)):
            raise InputError(
                "'law' must have a force(t, length, rate, tension) method, e.g. "
                f"ViscousBrake or TensionCommand (got {type(self.law).__name__})"
            )

    @property
    def effective_mass(self) -> float:
        """Drum inertia over radius squared [kg]: the reel's inertia against payout."""
        return self.inertia / self.radius**2

    def force(self, t: float, length: float, rate: float, tension: float) -> float:
        """The law's force [N]."""
        return float(self.law.force(t, length, rate, tension))


@dataclass(frozen=True)
class Reel:
    """The reel of a tether: its free length at the start and how the length changes.

    Args:
        initial_length: free length at t = 0 [m], > 0 and at most the tether's length (the
            tether's ``length`` is the whole cable, free plus stored).
        profile: a prescribed length (``length(t)``, ``rate(t)``, ``acceleration(t)``; its
            length at t = 0 must be ``initial_length``), or
        drum: a drum with a reel law (length as a state); exactly one of the two.
        initial_rate: payout rate at t = 0 with a drum [m/s] (e.g. an ejection speed);
            with a profile it is the profile's rate.
        min_length: the run stops with a clear message when the free length would fall
            below it [m]; the time step is chosen for the stiffest state, at this length.
            Default: the profile's ``minimum_length`` if it has one (a deploying profile:
            its start), else a tenth of ``initial_length``.
    """

    initial_length: float
    profile: Any = None
    drum: ReelDrum | None = None
    initial_rate: float = 0.0
    min_length: float | None = None

    def __post_init__(self) -> None:
        v.positive("initial_length", self.initial_length, "m")
        v.real("initial_rate", self.initial_rate, "m/s")
        if (self.profile is None) == (self.drum is None):
            raise InputError(
                "give exactly one of 'profile' (a prescribed length) or 'drum' (a reel with a "
                f"law) (got profile={self.profile!r}, drum={self.drum!r})"
            )
        if self.drum is not None and not isinstance(self.drum, ReelDrum):
            raise InputError(f"'drum' must be a ReelDrum (got {type(self.drum).__name__})")
        if self.profile is not None:
            missing = [
                m
                for m in ("length", "rate", "acceleration")
                if not callable(getattr(self.profile, m, None))
            ]
            if missing:
                raise InputError(
                    "'profile' must have length(t), rate(t) and acceleration(t) methods "
                    f"(got {type(self.profile).__name__} missing {missing})"
                )
            l0 = v.callback_value("the profile's length(0)", self.profile.length, 0.0, unit="m")
            if not math.isclose(l0, self.initial_length, rel_tol=1e-9):
                raise InputError(
                    f"the profile's length at t = 0 must equal 'initial_length' = "
                    f"{self.initial_length!r} [m] (got {l0!r})"
                )
            if self.initial_rate != 0.0:
                raise InputError(
                    "'initial_rate' applies to a drum; a profile sets its own rate "
                    f"(got initial_rate={self.initial_rate!r})"
                )
        if self.min_length is not None:
            v.positive("min_length", self.min_length, "m")
            if self.min_length > self.initial_length:
                raise InputError(
                    f"'min_length' must be <= initial_length = {self.initial_length!r} [m] "
                    f"(got {self.min_length!r})"
                )

    @property
    def start_rate(self) -> float:
        """Free-length rate at t = 0 [m/s]."""
        if self.profile is not None:
            return v.callback_value("the profile's rate(0)", self.profile.rate, 0.0, unit="m/s")
        return self.initial_rate

    @property
    def shortest_length(self) -> float:
        """The length the run may not go below [m] (see ``min_length``)."""
        if self.min_length is not None:
            return self.min_length
        bound = getattr(self.profile, "minimum_length", None)
        if bound is not None:
            return min(float(bound), self.initial_length)
        return 0.1 * self.initial_length

    def check_against(self, stored_length: float) -> None:
        """Raise InputError if the reel starts with more free length than the cable has."""
        if self.initial_length > stored_length:
            raise InputError(
                f"'initial_length' must be <= the tether's length {stored_length!r} [m], "
                f"the whole cable (got {self.initial_length!r})"
            )
