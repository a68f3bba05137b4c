"""The frame terms of the Exudyn system: centrifugal, Coriolis and (Hill) linear gravity
as constant sparse matrices of per-node ``ObjectGenericODE2`` objects. Inverse-square
gravity is in :mod:`webmbs.engine.gravity`."""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu, items
from webmbs.orbits.frames import OrbitalFrame


def sparse_matrix(triplets: list[list[float]], size: int) -> Any:
    """A ``size`` x ``size`` Exudyn sparse matrix from (row, column, value) triplets."""
    mat = exu.MatrixContainer()
    mat.SetWithSparseMatrix(triplets, size, size, useDenseMatrix=False)
    return mat


def frame_triplets(masses: np.ndarray, ref: np.ndarray, frame: OrbitalFrame) -> tuple:
    """Stiffness and damping triplets (row, column, value) and the load of the frame terms
    (see :func:`frame_matrices`)."""
    n = frame.axes_rate
    m = np.asarray(masses, dtype=float)
    size = 3 * len(m)
    base = 3 * np.arange(len(m))
    if frame.linear:  # Hill: 3n^2 x, 0, -n^2 z
        axes, coef = (0, 2), (-3.0 * n * n, n * n)
    else:  # centrifugal n^2 (X, Y, 0)
        axes, coef = (0, 1), (-n * n, -n * n)
    rows = np.concatenate([base + a for a in axes])
    values = np.concatenate([c * m for c in coef])
    k_trip = np.column_stack([rows, rows, values])
    f = np.zeros(size)
    f[rows] = -values * np.concatenate([ref[:, a] for a in axes])
    if isinstance(frame, OrbitalFrame) and not frame.linear:
        f[base] += m * n * n * frame.radius  # the centrifugal load of the offset origin
    d_trip = np.column_stack(  # Coriolis
        [
            np.concatenate([base, base + 1]),
            np.concatenate([base + 1, base]),
            np.concatenate([-2.0 * m * n, 2.0 * m * n]),
        ]
    )
    return k_trip, d_trip, f.tolist()


def frame_matrices(masses: np.ndarray, ref: np.ndarray, frame: OrbitalFrame) -> tuple:
    """Stiffness, damping and load of the frame terms for node ``masses`` [kg].

    The object's law is M q'' + D q' + K q = f with q the nodes' *displacements* from their
    reference coordinates ``ref``, so the part of the load that depends on the reference
    coordinates goes into f. (Vectorised: the length drives rebuild it every step.)
    """
    k_trip, d_trip, load = frame_triplets(masses, ref, frame)
    size = 3 * len(masses)
    return sparse_matrix(k_trip, size), sparse_matrix(d_trip, size), load


def body_frame_matrices(mass: float, ref: np.ndarray, frame: OrbitalFrame) -> tuple:
    """:func:`frame_matrices` of one rigid body's translation: 6 x 6 over its node's
    coordinates (3 displacements, 3 rotation parameters; the rotation rows are zero)."""
    k_trip, d_trip, load = frame_triplets(np.array([mass]), np.reshape(ref, (1, 3)), frame)
    return sparse_matrix(k_trip, 6), sparse_matrix(d_trip, 6), [*load, 0.0, 0.0, 0.0]


def add_frame_terms(
    mbs: Any, nodes: list[int], masses: np.ndarray, ref: np.ndarray, frame: OrbitalFrame
) -> list[int]:
    """Centrifugal + Coriolis (and, for Hill, the linear gravity field): one 3-coordinate
    ObjectGenericODE2 per node, for the nodes at reference coordinates ``ref`` [m] of
    ``masses`` [kg]; returns the objects. (One object over all nodes would make the implicit
    solver's Jacobian a dense (3n)^2 block.)"""
    objects = []
    for i, node in enumerate(nodes):
        stiffness, damping, load = frame_matrices(masses[i : i + 1], ref[i : i + 1], frame)
        objects.append(
            mbs.AddObject(
                items.ObjectGenericODE2(
                    nodeNumbers=[node],
                    massMatrix=sparse_matrix([], 3),  # the mass is in the ObjectMassPoint
                    stiffnessMatrix=stiffness,
                    dampingMatrix=damping,
                    forceVector=load,
                    visualization=items.VObjectGenericODE2(show=False),
                )
            )
        )
    return objects
