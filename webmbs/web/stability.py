"""Stability metrics of a spinning web, and a single stable/unstable verdict.

From a run's inertial node positions and velocities (and thread tensions) at every sample:

- ``com_offset_in_plane``, ``com_offset_normal`` [m]: the web's centre of mass (every node
  but the hub) relative to the hub, split along the web's plane and its normal;
- ``flatness`` [m]: RMS distance of the nodes from their best-fit plane (through the centre
  of mass; the normal is the smallest principal direction of the mass-weighted spread);
- ``slack_fraction`` [-]: the fraction of threads carrying no tension;
- ``spin_rate`` [rad/s]: the nodes' angular momentum about the centre of mass along the
  normal, over their moment of inertia about it (the mean rate of the web);
- ``peak_tension`` [N] and, with thread areas, ``peak_stress`` [Pa].

**Verdict.** Stable if, over the whole run, the centre-of-mass offset (in plane and along
the normal, each) stays below ``offset_fraction`` of the web's size (its largest node
distance from the hub at t = 0), and no thread stays slack longer than ``max_slack_time``
without a break. The rule, with its numbers, is stated in the report (``rule``), and the
first violation in ``reason``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.results.series import Results


@dataclass(frozen=True)
class WebStability:
    """Stability metrics of a run (every array has the run's ``time`` axis)."""

    time: np.ndarray
    com_offset_in_plane: np.ndarray
    com_offset_normal: np.ndarray
    flatness: np.ndarray
    slack_fraction: np.ndarray
    spin_rate: np.ndarray
    peak_tension: np.ndarray
    peak_stress: np.ndarray | None
    longest_slack: float
    size: float
    stable: bool
    rule: str
    reason: str

    def as_results(self) -> Results:
        """The metrics as labelled series."""
        entries = {
            "com_offset_in_plane": (
                self.com_offset_in_plane,
                "m",
                "web centre of mass minus hub, in the web's plane",
                ("time",),
            ),
            "com_offset_normal": (
                self.com_offset_normal,
                "m",
                "web centre of mass minus hub, along the web's normal",
                ("time",),
            ),
            "flatness": (self.flatness, "m", "RMS distance from the best-fit plane", ("time",)),
            "slack_fraction": (
                self.slack_fraction,
                "-",
                "fraction of threads with zero tension",
                ("time",),
            ),
            "spin_rate": (self.spin_rate, "rad/s", "mean spin rate about the normal", ("time",)),
            "peak_tension": (self.peak_tension, "N", "largest thread tension", ("time",)),
        }
        if self.peak_stress is not None:
            entries["peak_stress"] = (self.peak_stress, "Pa", "largest thread stress", ("time",))
        meta = {"stable": self.stable, "rule": self.rule, "reason": self.reason}
        return Results.from_arrays(self.time, entries, meta)


def web_stability(
    results: Results,
    masses: np.ndarray,
    hub: int | str,
    *,
    areas: np.ndarray | None = None,
    offset_fraction: float = 0.1,
    max_slack_time: float | None = None,
    taut_at_start_only: bool = False,
) -> WebStability:
    """Stability metrics and verdict of a web run.

    Args:
        results: a run's results (``position``, ``velocity``, ``tension``).
        masses: node masses [kg], shape (n,) (the network's ``masses``).
        hub: index of the hub node (left out of the web's centre of mass), or the name of
            the rigid body that is the hub (``WebSystem(hub=..., hub_radius > 0)``).
        areas: thread cross-section areas [m^2] for the peak stress, or None.
        offset_fraction: largest centre-of-mass offset, as a fraction of the web's size.
        max_slack_time: longest time a thread may stay slack [s]; default a quarter of the
            initial spin period (the web's rate at t = 0).
        taut_at_start_only: judge only the threads taut at t = 0 by ``max_slack_time`` (a
            mesh whose equilibrium leaves threads slack, as a triangular one does); the
            ``slack_fraction`` series still counts every thread.

    Returns:
        The metrics at every sample, the verdict, its rule and its reason.

    Raises:
        InputError: a bad argument, named.
    """
    r = np.asarray(results["position"].values, dtype=float)
    vel = np.asarray(results["velocity"].values, dtype=float)
    tension = np.asarray(results["tension"].values, dtype=float)
    masses = np.asarray(masses, dtype=float)
    if masses.shape != (r.shape[1],):
        raise InputError(
            f"'masses' must have one entry per node, shape ({r.shape[1]},) (got {masses.shape})"
        )
    hub_r, web = _hub_track(results, r, hub)
    offset_fraction = v.positive("offset_fraction", offset_fraction)
    shape = _shape(r - hub_r, vel, masses, web)
    slack = tension <= 0.0
    if max_slack_time is None:
        max_slack_time = 0.25 * 2.0 * np.pi / max(abs(float(shape.spin[0])), 1e-300)
    max_slack_time = v.positive("max_slack_time", max_slack_time, "s")
    longest = _longest_judged(results.time, slack, taut_at_start_only)
    limits = _Limits(offset_fraction, shape.size, max_slack_time, taut_at_start_only)
    reasons = limits.violations(shape, longest)
    peak_stress = None if areas is None else np.max(tension / np.asarray(areas), axis=1)
    return WebStability(
        time=np.asarray(results.time),
        com_offset_in_plane=shape.in_plane,
        com_offset_normal=shape.along,
        flatness=shape.flatness,
        slack_fraction=slack.mean(axis=1),
        spin_rate=shape.spin,
        peak_tension=tension.max(axis=1),
        peak_stress=peak_stress,
        longest_slack=longest,
        size=shape.size,
        stable=not reasons,
        rule=limits.rule(),
        reason="; ".join(reasons) or "all criteria met",
    )


class OffsetWatch:
    """A ``stop_when`` for :meth:`webmbs.Simulation.run` that ends a web run at the first
    state whose centre-of-mass offset breaks :func:`web_stability`'s limit.

    The offsets are those of :func:`web_stability` (in the web's best-fit plane and along
    its normal, relative to the hub node), of the positions the run is checked at; the
    web's size is taken from the first call (t = 0). Once an offset is past the limit the
    verdict is "unstable" whatever follows, so a study can stop there: the state that broke
    the limit is stored, and :func:`web_stability` of the shortened run gives the same
    verdict (its other metrics are those up to the stop).

    Args:
        masses: node masses [kg], shape (n,) (the network's ``masses``).
        hub: index of the hub node (a rigid hub has no node: not supported).
        offset_fraction: the limit, as a fraction of the web's size.

    Attributes:
        reason: None while the run is within the limit, then why it was stopped.
    """

    def __init__(self, masses: np.ndarray, hub: int, offset_fraction: float = 0.1) -> None:
        self.masses = np.asarray(masses, dtype=float)
        self.hub = v.integer_at_least("hub", hub, 0)
        if self.hub >= self.masses.size:
            raise InputError(f"'hub' must index the {self.masses.size} nodes (got {hub})")
        self.fraction = v.positive("offset_fraction", offset_fraction)
        self.web = np.arange(self.masses.size) != self.hub
        self.size: float | None = None
        self.reason: str | None = None

    def __call__(self, t: float, positions: np.ndarray) -> str | None:
        """None while within the limit at ``t`` [s], else the reason (a sentence)."""
        q = np.asarray(positions, dtype=float)
        rel = (q - q[self.hub])[None]
        if self.size is None:
            self.size = float(np.max(np.linalg.norm(rel[0], axis=1)))
        shape = _shape(rel, np.zeros_like(rel), self.masses, self.web)
        # web_stability's own rule, its slack-time part left out (no thread history here)
        limits = _Limits(self.fraction, self.size, math.inf, False)
        offsets = limits.violations(shape, 0.0)
        if not offsets:
            return None
        self.reason = (
            f"{'; '.join(offsets)}, past {self.fraction:g} x the web's size "
            f"({self.fraction * self.size:.4g} m): unstable"
        )
        return self.reason


def _hub_track(results: Results, r: np.ndarray, hub: int | str) -> tuple[np.ndarray, np.ndarray]:
    """The hub's position at every sample [m], (t, 1, 3), and the mask of the web's nodes
    (all but a hub node; all with a rigid hub named ``hub``)."""
    if isinstance(hub, str):
        names = results.metadata.get("network", {}).get("body_names", [])
        if hub not in names:
            raise InputError(f"'hub' must name one of the run's rigid bodies {names} (got {hub!r})")
        b = names.index(hub)
        hub_r = np.asarray(results["body_position"].values, dtype=float)[:, b : b + 1]
        return hub_r, np.ones(r.shape[1], dtype=bool)
    hub = v.integer_at_least("hub", hub, 0)
    if hub >= r.shape[1]:
        raise InputError(f"'hub' must index the {r.shape[1]} nodes (got {hub})")
    return r[:, hub : hub + 1], np.arange(r.shape[1]) != hub


@dataclass(frozen=True)
class _Shape:
    """The web's centre-of-mass offsets, flatness and mean spin at every sample."""

    in_plane: np.ndarray  # [m]
    along: np.ndarray  # [m]
    flatness: np.ndarray  # [m]
    spin: np.ndarray  # [rad/s]
    size: float  # [m], the largest node distance from the hub at t = 0


def _shape(rel: np.ndarray, vel: np.ndarray, masses: np.ndarray, web: np.ndarray) -> _Shape:
    """Metrics of the ``web`` nodes from their positions relative to the hub ``rel`` [m] and
    inertial velocities ``vel`` [m/s], each (t, n, 3), and node ``masses`` [kg]."""
    m = masses[web]
    com = np.einsum("n,tnk->tk", m, rel[:, web]) / m.sum()
    com_v = np.einsum("n,tnk->tk", m, vel[:, web]) / m.sum()
    d = rel[:, web] - com[:, None]
    dv = vel[:, web] - com_v[:, None]
    normal = _plane_normals(d, m, dv)
    height = np.einsum("tnk,tk->tn", d, normal)
    flatness = np.sqrt(np.einsum("n,tn->t", m, height**2) / m.sum())
    along = np.einsum("tk,tk->t", com, normal)
    in_plane = np.linalg.norm(com - along[:, None] * normal, axis=1)
    h = np.einsum("n,tnk->tk", m, np.cross(d, dv))
    flat_d = d - height[..., None] * normal[:, None]
    inertia = np.einsum("n,tn->t", m, np.sum(flat_d**2, axis=-1))
    spin = np.einsum("tk,tk->t", h, normal) / inertia
    size = float(np.max(np.linalg.norm(rel[0], axis=1)))
    return _Shape(in_plane, along, flatness, spin, size)


@dataclass(frozen=True)
class _Limits:
    """The verdict's rule: offsets within ``fraction`` of the web's ``size`` [m], no thread
    slack longer than ``slack_time`` [s] (only those taut at t = 0 if ``taut_only``)."""

    fraction: float
    size: float
    slack_time: float
    taut_only: bool

    def rule(self) -> str:
        limit = self.fraction * self.size
        return (
            f"stable if |CoM - hub| in plane and along the normal each stay <= {self.fraction:g} "
            f"x web size ({limit:.4g} m) and no thread"
            f"{' taut at t = 0' if self.taut_only else ''} stays slack longer than "
            f"{self.slack_time:.4g} s"
        )

    def violations(self, shape: _Shape, longest: float) -> list[str]:
        limit = self.fraction * self.size
        reasons = []
        if shape.in_plane.max() > limit:
            reasons.append(f"in-plane CoM offset reached {shape.in_plane.max():.4g} m")
        if np.abs(shape.along).max() > limit:
            reasons.append(f"normal CoM offset reached {np.abs(shape.along).max():.4g} m")
        if longest > self.slack_time:
            reasons.append(f"a thread stayed slack for {longest:.4g} s")
        return reasons


def _plane_normals(d: np.ndarray, m: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """Best-fit plane normal per sample (smallest principal axis of the mass-weighted
    spread), oriented along the nodes' angular momentum."""
    spread = np.einsum("n,tni,tnj->tij", m, d, d)
    _, vecs = np.linalg.eigh(spread)
    normal = vecs[:, :, 0]
    h = np.einsum("n,tnk->tk", m, np.cross(d, dv))
    sign = np.where(np.einsum("tk,tk->t", normal, h) < 0.0, -1.0, 1.0)
    return normal * sign[:, None]


def _longest_judged(time: np.ndarray, slack: np.ndarray, taut_at_start_only: bool) -> float:
    """Longest slack run [s] of the threads judged: all, or those taut at t = 0."""
    if not isinstance(taut_at_start_only, bool):
        raise InputError(f"'taut_at_start_only' must be True or False (got {taut_at_start_only!r})")
    judged = ~slack[0] if taut_at_start_only else np.ones(slack.shape[1], dtype=bool)
    return _longest_run(time, slack[:, judged]) if judged.any() else 0.0


def _longest_run(time: np.ndarray, slack: np.ndarray) -> float:
    """Longest time [s] any thread stays slack over consecutive samples (from the first
    slack sample of a run to the sample where it is taut again, or to the last sample)."""
    flags = np.vstack([np.zeros((1, slack.shape[1]), bool), slack]).astype(np.int8)
    change = np.diff(flags, axis=0, append=np.zeros((1, slack.shape[1]), np.int8))
    starts = np.argwhere(change == 1)  # (sample, thread): slack from this sample
    ends = np.argwhere(change == -1)  # (sample, thread): taut again at this sample
    if not len(starts):
        return 0.0
    # pair runs thread by thread (both lists are in thread-major order after a sort)
    starts = starts[np.lexsort((starts[:, 0], starts[:, 1]))]
    ends = ends[np.lexsort((ends[:, 0], ends[:, 1]))]
    last = len(time) - 1
    stop = np.minimum(ends[:, 0], last)
    return float(np.max(time[stop] - time[starts[:, 0]]))
