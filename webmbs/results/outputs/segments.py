"""Segments: anchors, the tension law, cuts, and the segment series (length, rate, tension,
strain, stress, safety factor).

The tension law is the engine's: ``T = max(k dL + d dL/dt, 0)`` while the segment is longer
than its rest length, else 0; a cut segment carries no tension from its cut on.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from webmbs.model.network import BREAK_PREFIX, PointMassNetwork, segment_damping
from webmbs.results.outputs.run import Entry, Run

#: a sample at most this long before a cut [s] already counts as cut
_CUT_TOLERANCE_S = 1e-9


def cut_segments(
    network: PointMassNetwork, cut_times: Mapping[str, float]
) -> list[tuple[list[int], float]]:
    """The segments and the time [s] of every cut that happened: releases and breaks.

    Args:
        network: the simulated network.
        cut_times: when each cut happened [s], by name (breaks named ``BREAK_PREFIX`` + index).

    Returns:
        ``(segment indices, time)`` per cut.
    """
    out = [(list(c.segments), cut_times[c.name]) for c in network.cuts if c.name in cut_times]
    out += [
        ([int(name[len(BREAK_PREFIX) :])], t)
        for name, t in cut_times.items()
        if name.startswith(BREAK_PREFIX)
    ]
    return out


def anchor_states(
    network: PointMassNetwork, q: np.ndarray, qd: np.ndarray, bodies: Mapping[str, np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Positions [m] and velocities [m/s] of all anchors (nodes, then attachment points).

    Args:
        network: the simulated network.
        q: node positions [m], shape (nt, n, 3).
        qd: node velocities [m/s], shape (nt, n, 3).
        bodies: rigid-body samples in the same coordinates as ``q``.

    Returns:
        Anchor positions and velocities, shape (nt, n_anchors, 3), in the coordinates of ``q``.
    """
    if not len(network.attachment_body):
        return q, qd
    b = network.attachment_body
    rot = bodies["rotation"][:, b]  # (nt, a, 3, 3)
    arm = np.einsum("taij,aj->tai", rot, network.attachments)
    pos = bodies["position"][:, b] + arm
    vel = bodies["velocity"][:, b] + np.cross(bodies["angular_velocity"][:, b], arm)
    return np.concatenate([q, pos], axis=1), np.concatenate([qd, vel], axis=1)


@dataclass(frozen=True)
class SegmentLaw:
    """Rest lengths [m], stiffness [N/m], damping [N s/m] and rest-length rates [m/s] of
    every segment, each broadcastable to (nt, s): constant, or varying with the length
    drives (reels)."""

    rest_lengths: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    rest_rates: np.ndarray | float = 0.0

    @classmethod
    def of(
        cls,
        network: PointMassNetwork,
        drive_lengths: Mapping[str, np.ndarray] | None = None,
        drive_rates: Mapping[str, np.ndarray] | None = None,
        masses: np.ndarray | None = None,
        body_masses: np.ndarray | None = None,
    ) -> SegmentLaw:
        """The network's law; with drives, its chains' segments at the sampled lengths.

        Args:
            network: the simulated network.
            drive_lengths: sampled free length [m] of every drive, by name.
            drive_rates: sampled payout rate [m/s] of every drive, by name.
            masses: node masses [kg], shape (nt, n) (the chains' damping depends on them).
            body_masses: body masses [kg], shape (nt, b).

        Returns:
            The law, constant without drives.
        """
        if not network.drives or drive_lengths is None:
            return cls(network.rest_lengths, network.stiffness, network.damping)
        nt = len(next(iter(drive_lengths.values())))
        shape = (nt, network.n_segments)
        rest = np.broadcast_to(network.rest_lengths, shape).copy()
        stiffness = np.broadcast_to(network.stiffness, shape).copy()
        damping = np.broadcast_to(network.damping, shape).copy()
        rest_rate = np.zeros(shape)
        anchor_m = np.concatenate([masses, body_masses[:, network.attachment_body]], axis=1)
        for drive in network.drives:
            seg = list(drive.segments)
            length = drive_lengths[drive.name]
            rest[:, seg] = drive.rest_lengths(length)
            stiffness[:, seg] = drive.stiffness(length)
            rest_rate[:, seg] = (drive_rates[drive.name] / drive.n_segments)[:, None]
            chain_m = anchor_m[:, list(drive.anchors)]
            damping[:, seg] = segment_damping(
                stiffness[:, seg], chain_m[:, :-1], chain_m[:, 1:], drive.damping_ratio
            )
        return cls(rest, stiffness, damping, rest_rate)


def segment_state(
    network: PointMassNetwork, r: np.ndarray, v: np.ndarray, law: SegmentLaw | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Length, length rate and tension of every segment.

    Args:
        network: the simulated network.
        r: anchor positions [m] (see :func:`anchor_states`), shape (nt, n_anchors, 3).
        v: anchor velocities [m/s], same shape.
        law: the tension law (default: the network's constant law).

    Returns:
        Length [m], length rate [m/s] and tension [N], each shape (nt, s).
    """
    law = law or SegmentLaw.of(network)
    i, j = network.segments[:, 0], network.segments[:, 1]
    d = r[..., j, :] - r[..., i, :]
    dd = v[..., j, :] - v[..., i, :]
    length = np.linalg.norm(d, axis=-1)
    rate = np.einsum("...k,...k->...", d, dd) / length
    stretch = length - law.rest_lengths
    pull = np.maximum(law.stiffness * stretch + law.damping * (rate - law.rest_rates), 0.0)
    tension = np.where(stretch > 0.0, pull, 0.0)
    return length, rate, tension


@dataclass(frozen=True)
class SegmentSamples:
    """The segments of a run: law, length [m], rate [m/s] and tension [N] (zero once cut),
    each (nt, s), and ``active`` (False once a segment is cut)."""

    law: SegmentLaw
    length: np.ndarray
    rate: np.ndarray
    tension: np.ndarray
    active: np.ndarray


def sample_segments(
    network: PointMassNetwork,
    time: np.ndarray,
    anchors: tuple[np.ndarray, np.ndarray],
    drives: Mapping[str, Mapping[str, np.ndarray]],
    masses: tuple[np.ndarray, np.ndarray],
    cut_times: Mapping[str, float],
) -> SegmentSamples:
    """The segments' law and state over a run, cuts applied.

    Args:
        network: the simulated network.
        time: sample times [s], shape (nt,).
        anchors: anchor positions [m] and velocities [m/s], frame coordinates.
        drives: per length drive, its samples (``length`` [m], ``rate`` [m/s]).
        masses: node and body masses [kg], (nt, n) and (nt, b).
        cut_times: when each cut happened [s].

    Returns:
        The segments' samples.
    """
    law = SegmentLaw.of(
        network,
        {k: d["length"] for k, d in drives.items()},
        {k: d["rate"] for k, d in drives.items()},
        *masses,
    )
    length, rate, tension = segment_state(network, *anchors, law)
    active = np.ones_like(tension, dtype=bool)
    for segments, t_cut in cut_segments(network, cut_times):
        active[np.ix_(time >= t_cut - _CUT_TOLERANCE_S, segments)] = False
    tension = np.where(active, tension, 0.0)
    return SegmentSamples(law, length, rate, tension, active)


def segment_outputs(run: Run) -> dict[str, Entry]:
    """Length, length rate, tension and strain of every segment."""
    segs = run.segments
    axes = ("time", "segment")
    return {
        "segment_length": (segs.length, "m", "length of every segment", axes),
        "segment_rate": (segs.rate, "m/s", "rate of change of every segment's length", axes),
        "tension": (segs.tension, "N", "tension of every segment", axes),
        "strain": (segs.length / segs.law.rest_lengths - 1.0, "-", "strain of every segment", axes),
    }


def strength_outputs(run: Run) -> dict[str, Entry]:
    """Stress of every segment when all have a section, and the safety factor when all also
    have a strength."""
    network, tension = run.network, run.segments.tension
    if not np.all(np.isfinite(network.areas)):
        return {}
    out: dict[str, Entry] = {
        "stress": (
            tension / network.areas,
            "Pa",
            "axial stress of every segment",
            ("time", "segment"),
        )
    }
    if np.all(np.isfinite(network.strengths)):
        breaking = network.strengths * network.areas
        with np.errstate(divide="ignore"):
            factor = np.where(tension > 0.0, breaking / np.maximum(tension, 1e-300), np.inf)
        out["safety_factor"] = (
            factor,
            "-",
            "breaking force / tension of every segment (inf while slack)",
            ("time", "segment"),
        )
    return out
