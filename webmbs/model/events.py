"""Events inside a simulation: releasing a payload (its tether segment stops carrying load).

``Release("end_b", time=...)`` detaches end B at a time; ``Release("end_b", angle=...)``
when the tether line passes an in-plane angle; ``Release("end_b", when=f)`` in the first
step at whose start ``f(state)`` is true, ``state`` an :class:`EventState`. The released
body then flies free under gravity inside the same Exudyn run.

Every condition sees the same :class:`EventState` whatever the simulation's frame
(inertial, orbital, Hill, or co-rotating engine coordinates): positions from the Earth's
centre in inertial axes, so one release happens at the same physical instant in every frame.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.attitude import angles_from_direction
from webmbs.orbits.frames import lvlh_basis


@dataclass(frozen=True)
class EventState:
    """The state an event condition sees: the same in every simulation frame.

    Attributes:
        time: the start of the step being decided [s].
        positions: node positions from the Earth's centre, inertial axes [m], shape (n, 3).
        velocities: node velocities, inertial [m/s], shape (n, 3).
        psi: in-plane angle of the event's line (its first node to its last; end A to
            end B of a tether, payload A to payload B of an MMET) from the local vertical
            of the centre of mass, positive toward the direction of motion, in (-pi, pi]
            [rad] (the convention of :mod:`webmbs.model.attitude` and of ``results["psi"]``).
        alpha: that line's elevation above the centre of mass's orbit plane [rad].
        com_position: centre of mass of the point masses and rigid bodies [m] (inertial).
        com_velocity: its velocity [m/s] (inertial).
    """

    time: float
    positions: np.ndarray
    velocities: np.ndarray
    psi: float
    alpha: float
    com_position: np.ndarray
    com_velocity: np.ndarray

    @classmethod
    def of(
        cls,
        time: float,
        positions: np.ndarray,
        velocities: np.ndarray,
        com: tuple[np.ndarray, np.ndarray],
        line: tuple[int, int],
    ) -> EventState:
        """The state at ``time`` [s] from inertial node positions [m] and velocities
        [m/s], the centre of mass's (position, velocity) and the line's two nodes."""
        d = positions[line[1]] - positions[line[0]]
        d_lvlh = d @ lvlh_basis(com[0], com[1])
        psi, alpha = angles_from_direction(d_lvlh / np.linalg.norm(d_lvlh))
        return cls(float(time), positions, velocities, float(psi), float(alpha), *com)


Condition = Callable[[EventState], object]
RELEASE_ENDS = ("end_a", "end_b", "payload_a", "payload_b")


@dataclass(frozen=True)
class Release:
    """Detach an end body (a payload) at a time or when a condition becomes true.

    Args:
        end: which end: ``"end_a"``/``"end_b"`` for a TetherSystem, ``"payload_a"``/
            ``"payload_b"`` for an MMET.
        time: release time [s], or None.
        when: condition ``when(state) -> bool`` on an :class:`EventState` (the same in
            every frame), or None. A condition that raises, or returns NaN or anything but
            a bool or a real number, stops the run with a
            :class:`~webmbs.errors.SimulationError` naming it.
        angle: release when the tether line (end A to end B, or payload A to payload B)
            passes this in-plane angle from the local vertical going forward [rad]
            (``EventState.psi``, the same in every frame), or None.
    """

    end: str
    time: float | None = None
    when: Condition | None = None
    angle: float | None = None

    def __post_init__(self) -> None:
        v.one_of("end", self.end, RELEASE_ENDS)
        given = [x is not None for x in (self.time, self.when, self.angle)]
        if sum(given) != 1:
            raise InputError(
                f"give exactly one of 'time' [s], 'when' or 'angle' [rad] for a release (got "
                f"time={self.time!r}, when={self.when!r}, angle={self.angle!r})"
            )
        if self.angle is not None:
            object.__setattr__(self, "angle", v.real("angle", self.angle, "rad"))
        if self.time is not None:
            object.__setattr__(self, "time", v.non_negative("time", self.time, "s"))
        if self.when is not None and not callable(self.when):
            raise InputError(f"'when' must be callable (got {type(self.when).__name__})")


@dataclass(frozen=True)
class SegmentCut:
    """Segments that stop carrying load during a run: a payload release or a cut.

    The cut happens in the first time step that starts at or after ``time`` [s], in the
    first step at whose start ``condition(state)`` is true (``state`` an
    :class:`EventState`), or in the first step at whose start the line's ``psi`` has
    passed ``angle`` [rad] going forward (from below to at or above it, within 1 rad).
    Checking a condition or an angle costs one Python call per step until it fires.

    Attributes:
        name: the cut's name (``results.metadata["cut_times_s"]`` keys).
        segments: the segments that stop carrying load.
        time, condition, angle: exactly one of them.
        line: the two nodes whose line gives ``EventState.psi`` and ``alpha``; default the
            network's first and last node.
    """

    name: str
    segments: tuple[int, ...]
    time: float | None = None
    condition: Condition | None = None
    angle: float | None = None
    line: tuple[int, int] | None = None

    def __post_init__(self) -> None:
        given = [x is not None for x in (self.time, self.condition, self.angle)]
        if sum(given) != 1:
            raise InputError(
                f"cut {self.name!r}: give exactly one of 'time' [s], 'condition' or 'angle' "
                f"[rad] (got time={self.time!r}, condition={self.condition!r}, "
                f"angle={self.angle!r})"
            )
        if self.time is not None and not (np.isfinite(self.time) and self.time >= 0):
            raise InputError(f"cut {self.name!r}: 'time' must be >= 0 [s] (got {self.time!r})")
        if self.angle is not None:
            object.__setattr__(self, "angle", v.real("angle", self.angle, "rad"))
        if self.condition is not None and not callable(self.condition):
            raise InputError(
                f"cut {self.name!r}: 'condition' must be callable "
                f"(got {type(self.condition).__name__})"
            )
        if not self.segments:
            raise InputError(f"cut {self.name!r}: 'segments' must name at least one segment")


def release_cut(release: Release, segment: int, first_node: int, last_node: int):
    """The engine's SegmentCut for ``release`` of the end joined by ``segment``; its line
    runs from ``first_node`` to ``last_node``."""
    return SegmentCut(
        name=f"release {release.end}",
        segments=(segment,),
        time=release.time,
        condition=release.when,
        angle=release.angle,
        line=(first_node, last_node),
    )
