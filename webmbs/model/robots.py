"""Crawling robots: point masses that move along a network's segments on a prescribed path.

A :class:`Robot` crawls along ``path``, a list of node indices whose consecutive nodes are
joined by segments (web threads or tether segments), at the commanded ``speed`` between
``start_time`` and ``stop_time``; it also stops at the path's end. Its inertia, its weight and
the reaction of its drive act on the web (the engine's formulation is derived in
:mod:`webmbs.engine.robots`).

Choices made here:

- **Arc length on rest lengths.** The robot's position is the arc length ``s`` along the
  path measured on the segments' *rest* lengths, ``s`` in ``[0, S]`` with ``S`` the sum of the
  path's rest lengths. ``s`` lies on path segment ``p`` (from node ``path[p]`` to
  ``path[p + 1]``) at the fraction ``xi = (s - S_p) / L_p``, and the robot sits at
  ``(1 - xi) r_a + xi r_b`` of the *current* (stretched) nodes. So the commanded speed is a
  speed along the unstretched cable (a wheel rolling on the cable's material: a strained
  segment is crossed in the same time as an unstrained one, slightly faster in metres per
  second); the map ``s -> (segment, xi)`` is fixed and needs no state.
- **Speed >= 0.** A robot moves from ``path[0]`` toward ``path[-1]``; to crawl back, reverse
  the path (a second robot record, or a path that returns over the same nodes).
- **Speed profile.** With ``acceleration = inf`` (the default) the speed jumps from 0 to
  ``speed`` at ``start_time`` and back to 0 at ``stop_time`` or at the path's end, and the
  robot's drive gives the web the matching impulse. With a finite ``acceleration`` [m/s^2]
  the speed ramps up from ``start_time``, and ramps down from ``stop_time`` (so the robot
  comes to rest at ``stop_time + v / acceleration``) or early enough to stop exactly at the
  path's end (a triangular profile on a short path).
- **At t = 0** the robot sits on ``path[0]`` with that node's velocity; the network's
  initial state (e.g. a web's centrifugal equilibrium) does not include the robot's mass, so
  adding a robot starts a small transient.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError


@dataclass(frozen=True)
class Robot:
    """A robot crawling along a path of network nodes.

    Args:
        name: label, the suffix of its result series (``robot_position_<name>``); letters,
            digits and underscores.
        mass: mass [kg], > 0.
        path: node indices, at least two; consecutive nodes must be joined by a segment of
            the network (checked when the robot is added to a network).
        speed: commanded crawl speed along the path's rest length [m/s], >= 0.
        start_time: when the robot starts to crawl [s], >= 0.
        stop_time: when it stops (> start_time, default never) [s]; it also stops at the
            path's end.
        acceleration: speed ramp [m/s^2], > 0; ``inf`` (default) starts and stops at once.
    """

    name: str
    mass: float
    path: tuple[int, ...]
    speed: float
    start_time: float = 0.0
    stop_time: float = math.inf
    acceleration: float = math.inf

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise InputError(
                "robot 'name' must be a non-empty name of letters, digits and underscores "
                f"(got {self.name!r})"
            )
        tag = f"robot {self.name!r}"
        object.__setattr__(self, "mass", _check(tag, v.positive, "mass", self.mass, "kg"))
        try:
            path = v.node_indices("path", self.path)
        except InputError as exc:
            raise InputError(f"{tag}: {exc}") from None
        if len(path) < 2:
            raise InputError(f"{tag}: 'path' needs at least two nodes (got {path!r})")
        for a, b in itertools.pairwise(path):
            if a == b:
                raise InputError(f"{tag}: 'path' repeats node {a} consecutively (got {path!r})")
        object.__setattr__(self, "path", path)
        speed = _check(tag, v.real, "speed", self.speed, "m/s")
        if speed < 0.0:
            raise InputError(
                f"{tag}: 'speed' must be >= 0 [m/s] (got {speed!r}); to crawl the other way, "
                "reverse the path"
            )
        object.__setattr__(self, "speed", speed)
        start = _check(tag, v.non_negative, "start_time", self.start_time, "s")
        object.__setattr__(self, "start_time", start)
        stop = _check(tag, v.real_or_inf, "stop_time", self.stop_time, "s")
        if not stop > start:
            raise InputError(
                f"{tag}: 'stop_time' must be > start_time = {start!r} [s] (got {stop!r})"
            )
        object.__setattr__(self, "stop_time", stop)
        acc = _check(tag, v.real_or_inf, "acceleration", self.acceleration, "m/s^2")
        if not acc > 0.0:
            raise InputError(f"{tag}: 'acceleration' must be > 0 [m/s^2] (got {acc!r})")
        object.__setattr__(self, "acceleration", float(acc))


def _check(tag: str, check: Any, name: str, value: Any, unit: str) -> float:
    """A validator's check, its message prefixed with the robot's name."""
    try:
        return check(name, value, unit)
    except InputError as exc:
        raise InputError(f"{tag}: {exc}") from None


@dataclass(frozen=True)
class CrawlProfile:
    """The commanded arc length ``s(t)`` [m] of a robot on a path of rest length ``total``.

    ``state(t)`` gives ``(s, s', s'')``; the speed's jumps (infinite acceleration) are at
    :attr:`jumps`, ``(time, change of speed)``.
    """

    speed: float
    acceleration: float
    start: float
    stop: float
    total: float

    @property
    def moves(self) -> bool:
        return self.speed > 0.0 and self.total > 0.0

    @property
    def halt_time(self) -> float:
        """When the commanded speed reaches zero for good [s] (inf if never)."""
        if not self.moves:
            return self.start
        if math.isinf(self.acceleration):
            return min(self.stop, self.start + self.total / self.speed)
        brake = self._brake_start()
        _, v_b, _ = self._accelerate_cruise(brake - self.start)
        return brake + v_b / self.acceleration

    @property
    def jumps(self) -> tuple[tuple[float, float], ...]:
        if not self.moves or not math.isinf(self.acceleration):
            return ()
        return ((self.start, self.speed), (self.halt_time, -self.speed))

    def _accelerate_cruise(self, tau: float) -> tuple[float, float, float]:
        """(s, s', s'') of the ramp up and cruise, ``tau`` [s] after the start."""
        a, speed = self.acceleration, self.speed
        t_ramp = speed / a
        if tau <= t_ramp:
            return 0.5 * a * tau * tau, a * tau, a
        return 0.5 * speed * t_ramp + speed * (tau - t_ramp), speed, 0.0

    def _brake_start(self) -> float:
        """When a finite-acceleration robot starts braking [s]: at the stop time, or in
        time to stop exactly at the path's end."""
        a, speed, total = self.acceleration, self.speed, self.total
        if speed * speed / a >= total:  # a triangle: the top speed is sqrt(a S)
            tau = math.sqrt(total / a)
        else:
            tau = speed / a + (total - speed * speed / a) / speed
        return min(self.stop, self.start + tau)

    def state(self, t: float) -> tuple[float, float, float]:
        """Arc length [m], speed [m/s] and acceleration [m/s^2] commanded at ``t`` [s]."""
        if not self.moves or t <= self.start:
            return 0.0, 0.0, 0.0
        if math.isinf(self.acceleration):
            halt = self.halt_time
            if t >= halt:
                return min(self.speed * (halt - self.start), self.total), 0.0, 0.0
            return self.speed * (t - self.start), self.speed, 0.0
        brake = self._brake_start()
        if t <= brake:
            s, sd, sdd = self._accelerate_cruise(t - self.start)
            return min(s, self.total), sd, sdd
        s_b, v_b, _ = self._accelerate_cruise(brake - self.start)
        tau = min(t - brake, v_b / self.acceleration)
        s = s_b + v_b * tau - 0.5 * self.acceleration * tau * tau
        sd = v_b - self.acceleration * tau
        moving = t - brake < v_b / self.acceleration
        return min(s, self.total), (sd if moving else 0.0), (-self.acceleration if moving else 0.0)

    def speed_before(self, t: float) -> float:
        """The speed just before ``t`` (the left limit across a jump) [m/s]."""
        if math.isinf(self.acceleration) and self.moves:
            return self.speed if self.start < t <= self.halt_time else 0.0
        return self.state(t)[1]


@dataclass(frozen=True)
class RobotPath:
    """A robot's path on a network: its segments, rest lengths and arc-length map.

    Attributes:
        robot: the robot.
        nodes: the path's node indices.
        segments: the network segment of every path step, (K,).
        rest_lengths: their rest lengths [m], (K,).
        cumulative: arc length at every path node [m], (K + 1,).
        profile: the commanded arc length.
    """

    robot: Robot
    nodes: tuple[int, ...]
    segments: tuple[int, ...]
    rest_lengths: tuple[float, ...]
    cumulative: tuple[float, ...]
    profile: CrawlProfile

    @classmethod
    def of(cls, robot: Robot, network: Any) -> RobotPath:
        lookup = segment_lookup(network.segments)
        segments = tuple(lookup[(a, b)] for a, b in itertools.pairwise(robot.path))
        rest = tuple(float(network.rest_lengths[k]) for k in segments)
        cumulative = tuple(float(x) for x in np.concatenate([[0.0], np.cumsum(rest)]))
        profile = CrawlProfile(
            robot.speed, robot.acceleration, robot.start_time, robot.stop_time, cumulative[-1]
        )
        return cls(robot, robot.path, segments, rest, cumulative, profile)

    @property
    def total_length(self) -> float:
        """The path's rest length S [m]."""
        return self.cumulative[-1]

    def locate(self, s: float, *, before: bool = False) -> tuple[int, float]:
        """(path step p, fraction xi) of arc length ``s`` [m]. On a path node the robot is
        on the step that leaves it (``before``: the step that arrives at it)."""
        cum = self.cumulative
        p = (bisect.bisect_left if before else bisect.bisect_right)(cum, s) - 1
        p = min(max(p, 0), len(self.segments) - 1)
        xi = (s - cum[p]) / self.rest_lengths[p]
        return p, min(max(xi, 0.0), 1.0)

    def sample(self, time: np.ndarray) -> dict[str, np.ndarray]:
        """At every time [s]: arc length ``s`` [m], speed ``s_rate`` [m/s], path step
        ``step``, network ``segment``, fraction ``xi``, the step's nodes ``node_a``,
        ``node_b`` and ``rest_length`` [m]. Across a jump (of speed, or of segment on a
        path node) these are the values just before it: the engine applies a jump's impulse
        in the step that starts there."""
        time = np.asarray(time, dtype=float).reshape(-1)
        s = np.array([self.profile.state(float(t))[0] for t in time], dtype=float)
        rate = np.array([self.profile.speed_before(float(t)) for t in time], dtype=float)
        loc = [self.locate(x, before=True) for x in s]
        step = np.array([p for p, _ in loc], dtype=np.int64)
        xi = np.array([x for _, x in loc], dtype=float)
        nodes = np.asarray(self.nodes, dtype=np.int64)
        return {
            "s": s,
            "s_rate": rate,
            "step": step,
            "segment": np.asarray(self.segments, dtype=np.int64)[step],
            "xi": xi,
            "node_a": nodes[step],
            "node_b": nodes[step + 1],
            "rest_length": np.asarray(self.rest_lengths)[step],
        }


def segment_lookup(segments: np.ndarray) -> dict[tuple[int, int], int]:
    """Segment index of every joined node pair, both ways round (the first segment if
    two join the same pair)."""
    lookup: dict[tuple[int, int], int] = {}
    for k, (i, j) in enumerate(np.asarray(segments)):
        lookup.setdefault((int(i), int(j)), k)
        lookup.setdefault((int(j), int(i)), k)
    return lookup


def check_robots(network: Any) -> None:
    """Check a network's robots against its nodes, segments and drives (InputError)."""
    names = set()
    lookup = segment_lookup(network.segments)
    driven = {k for d in network.drives for k in d.segments}
    for robot in network.robots:
        if not isinstance(robot, Robot):
            raise InputError(f"'robots' must hold Robot records (got {robot!r})")
        if robot.name in names:
            raise InputError(f"robot names must be unique (got {robot.name!r} twice)")
        names.add(robot.name)
        for i in robot.path:
            if not 0 <= i < network.n_nodes:
                raise InputError(
                    f"robot {robot.name!r}: path node {i} must be a node index "
                    f"0..{network.n_nodes - 1}"
                )
        for a, b in itertools.pairwise(robot.path):
            k = lookup.get((a, b))
            if k is None:
                raise InputError(
                    f"robot {robot.name!r}: path nodes {a} and {b} are not joined by a segment"
                )
            if k in driven:
                raise InputError(
                    f"robot {robot.name!r}: segment {k} (nodes {a}-{b}) belongs to a length "
                    "drive, whose rest lengths change; robots on reeled chains are not modelled"
                )


@dataclass(frozen=True)
class WithRobots:
    """A model with robots added to its network: ``Simulation(with_robots(model, robots))``.

    Everything but :meth:`network` (``orbit``, ``extra_outputs``, other attributes) is the
    wrapped model's."""

    model: Any
    robots: tuple[Robot, ...]

    @property
    def orbit(self) -> Any:
        return self.model.orbit

    def network(self) -> Any:
        net = self.model.network()
        robots = self.robots
        translate = getattr(self.model, "robot_nodes", None)  # mesh to network indices
        if translate is not None:
            robots = tuple(replace(r, path=translate(r.path)) for r in robots)
        return replace(net, robots=(*net.robots, *robots))

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name in ("model", "robots"):
            raise AttributeError(name)
        return getattr(self.model, name)


def with_robots(model: Any, robots: Iterable[Robot]) -> WithRobots:
    """``model`` with ``robots`` crawling on its network (checked when the network is
    built)."""
    robots = v.records("robots", robots, "Robot records")
    for r in robots:
        if not isinstance(r, Robot):
            raise InputError(f"'robots' must hold Robot records (got {r!r})")
    if not hasattr(model, "network") or not hasattr(model, "orbit"):
        raise InputError(
            f"'model' must have an orbit and a network() method (got {type(model).__name__})"
        )
    return WithRobots(model, robots)


__all__ = ["CrawlProfile", "Robot", "RobotPath", "WithRobots", "check_robots", "with_robots"]
