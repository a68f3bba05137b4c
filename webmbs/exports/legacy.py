"""Compatibility home of the VTK export; the exports now live in :mod:`webmbs.exports`.

``write_vtk_series(results, segments, masses, folder)`` is kept for its callers: it builds a
:class:`~webmbs.exports.Topology` from the segments and node masses and calls
:func:`webmbs.exports.write_pvd`, which writes one ``.vtu`` per sample (meshio) and the
``.pvd`` collection. New code calls ``write_pvd(results, folder)`` directly: it reads the
topology stored in the results.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from webmbs.exports.topology import Topology
from webmbs.exports.vtk import write_pvd
from webmbs.results.series import Results


def write_vtk_series(
    results: Results,
    segments: np.ndarray,
    masses: np.ndarray,
    folder: str | Path,
    *,
    coordinates: str = "relative",
    every: int = 1,
    name: str = "tether",
) -> Path:
    """Write ``name_XXXXX.vtu`` for every ``every``-th sample and ``name.pvd``; return the pvd.

    Args:
        results: a run's results (``position``, ``velocity``, ``com_position``,
            ``com_velocity``, ``tension``).
        segments: node index pairs of the segments, shape (s, 2).
        masses: node masses [kg].
        folder: output folder (created).
        coordinates: ``"relative"`` (from the centre of mass, LVLH axes) or ``"inertial"``.
        every: sample stride.
    """
    masses = np.asarray(masses, dtype=float)
    segments = np.asarray(segments, dtype=int).reshape(-1, 2)
    topology = Topology(
        n_nodes=len(masses),
        segments=segments,
        rest_lengths=np.full(len(segments), np.nan),
        node_masses=masses,
    )
    return write_pvd(
        results, folder, name=name, topology=topology, coordinates=coordinates, every=every
    )
