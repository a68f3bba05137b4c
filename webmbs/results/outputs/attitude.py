"""Tether attitude: the in-plane and out-of-plane angles, their rates, the length and the
span of every tether chain, in the LVLH frame of the centre of mass."""

from __future__ import annotations

import itertools

import numpy as np

from webmbs.model.attitude import angles_from_direction
from webmbs.model.network import PointMassNetwork
from webmbs.results.outputs.run import Entry, Run


def tether_outputs(
    name: str,
    chain: np.ndarray,
    rel: np.ndarray,
    rel_v: np.ndarray,
    basis: np.ndarray,
    frame_rate: np.ndarray,
    seg_length: np.ndarray,
    chain_segments: np.ndarray,
) -> dict[str, Entry]:
    """Attitude (psi, alpha and their rates), length and span of one tether chain.

    Args:
        name: the chain's name; ``"tether"`` gives unsuffixed series (``psi``), any other
            name suffixes them (``psi_arm``).
        chain: the chain's anchor indices, end A first.
        rel: anchor positions [m] relative to the centre of mass, inertial axes, (nt, a, 3).
        rel_v: anchor velocities [m/s] relative to the centre of mass, inertial axes.
        basis: LVLH basis of the centre of mass, (nt, 3, 3).
        frame_rate: rotation rate [rad/s] of the LVLH frame, (nt,).
        seg_length: length [m] of every segment, (nt, s).
        chain_segments: indices of the chain's segments.

    Returns:
        ``psi``, ``alpha``, ``psi_rate``, ``alpha_rate``, ``length`` and ``span``.
    """
    d = rel[:, chain[-1]] - rel[:, chain[0]]
    dd = rel_v[:, chain[-1]] - rel_v[:, chain[0]]
    psi, alpha, psi_rate, alpha_rate = _angles(d, dd, basis, frame_rate)
    suffix = "" if name == "tether" else f"_{name}"
    scalar = ("time",)
    return {
        f"psi{suffix}": (
            np.unwrap(psi),
            "rad",
            "in-plane angle of the tether (end A to end B) from the local vertical, unwrapped",
            scalar,
        ),
        f"alpha{suffix}": (
            alpha,
            "rad",
            "out-of-plane angle (elevation toward the orbit normal)",
            scalar,
        ),
        f"psi_rate{suffix}": (psi_rate, "rad/s", "d psi/dt relative to the LVLH frame", scalar),
        f"alpha_rate{suffix}": (
            alpha_rate,
            "rad/s",
            "d alpha/dt relative to the LVLH frame",
            scalar,
        ),
        f"length{suffix}": (
            seg_length[:, chain_segments].sum(axis=-1),
            "m",
            "tether length (sum of segment lengths)",
            scalar,
        ),
        f"span{suffix}": (np.linalg.norm(d, axis=-1), "m", "distance from end A to end B", scalar),
    }


def _angles(
    d: np.ndarray, dd: np.ndarray, basis: np.ndarray, frame_rate: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """psi, alpha [rad] and their rates [rad/s] relative to the LVLH frame of the end-to-end
    vector ``d`` [m] and its inertial rate ``dd`` [m/s] (inertial axes, (nt, 3))."""
    d_l = np.einsum("tki,tk->ti", basis, d)  # LVLH components
    dd_l = np.einsum("tki,tk->ti", basis, dd)
    dd_l -= np.cross(np.stack([0 * frame_rate, 0 * frame_rate, frame_rate], -1), d_l)
    psi, alpha = angles_from_direction(d_l / np.linalg.norm(d_l, axis=-1, keepdims=True))
    psi_rate = (d_l[:, 0] * dd_l[:, 1] - d_l[:, 1] * dd_l[:, 0]) / (d_l[:, 0] ** 2 + d_l[:, 1] ** 2)
    norm = np.linalg.norm(d_l, axis=-1)
    u_dot_z = (dd_l[:, 2] - d_l[:, 2] * np.einsum("tk,tk->t", d_l, dd_l) / norm**2) / norm
    alpha_rate = u_dot_z / np.cos(alpha)
    return psi, alpha, psi_rate, alpha_rate


def attitude_outputs(run: Run) -> dict[str, Entry]:
    """:func:`tether_outputs` of every chain of the network."""
    out: dict[str, Entry] = {}
    c = run.centre
    for name, chain in run.network.chains.items():
        seg_of_chain = chain_segments(run.network, chain)
        out.update(
            tether_outputs(
                name,
                chain,
                run.relative,
                run.relative_v,
                c.basis,
                c.frame_rate,
                run.segments.length,
                seg_of_chain,
            )
        )
    return out


def chain_segments(network: PointMassNetwork, chain: np.ndarray) -> np.ndarray:
    """Indices of the segments joining consecutive anchors of a chain (consecutive anchors
    on the same rigid body have no segment between them)."""
    lookup: dict[tuple[int, int], int] = {}
    for k, (i, j) in enumerate(network.segments):
        lookup[(int(i), int(j))] = k
        lookup[(int(j), int(i))] = k
    pairs = [(int(a), int(b)) for a, b in itertools.pairwise(chain)]
    return np.array([lookup[p] for p in pairs if p in lookup], dtype=np.int64)
