"""The tension-only law of the threads: a cable neither pushes nor is pushed by its damper.

Two forms, one per kind of solver (:attr:`webmbs.solver.SolverSettings.thread_law`):

* **symbolic** (explicit solvers, and every segment the active set does not take): the
  ``ObjectConnectorSpringDamper`` gets the *symbolic* user function
  ``F = max(k dL + d dL_t, 0)`` if ``dL > 0`` else ``0`` (:func:`tension_only_force`), a
  compiled expression tree evaluated in C++ inside every stage and Newton iteration, so
  slack switching is exact within the step. One function serves every spring: the law
  reads only the spring's own arguments (dL, dL_t, k, d).
* **active set** (generalised-alpha): an implicit solver has to differentiate the law,
  and Exudyn does so numerically across the kink at ``dL = 0``, where Newton stops
  converging on light nets. Every thread between two point masses is instead Exudyn's
  *linear* spring (analytic Jacobian, all in C++), switched on and off by
  :class:`ActiveSetThreads`:

  * after Newton has converged on a step (Exudyn's post-Newton function, one Python call
    per converged solve, vectorised over all threads), every thread is *wanted* taut if it
    is stretched, ``L > L0``;
  * if that differs from the thread's state, the thread is switched and the function
    returns the number of switches as the step's discontinuous error; Exudyn then solves
    the same step again with the new set (``discontinuous.iterationTolerance`` 0.5: any
    switch repeats it), up to ``max_iterations`` times;
  * so at the end of every accepted step the set agrees with the state: a thread carries
    ``k dL + d dL_t`` while stretched and nothing while slack, as in the symbolic law,
    except that its damper may push while it is stretched and closing (the symbolic law
    clips the total at zero).

  A slack thread is switched off by zeroing its stiffness and damping, not by Exudyn's
  ``activeConnector``, so the Jacobian's sparsity pattern stays the same for the whole run
  (Exudyn's sparse LU reuses its analysed pattern); ``activeConnector`` is left to the cuts
  and breaks, which are for good. Threads attached to rigid bodies, and reeled segments,
  keep the symbolic law (their ends are not plain node coordinates). An explicit solver
  cannot repeat a step, so the active set is for generalised-alpha only.

Measurements behind both forms: ``docs/design/engine.md``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs.engine._exudyn import CreateSymbolicUserFunction, esym
from webmbs.model.network import PointMassNetwork

THREAD_LAWS = ("symbolic", "active_set")


def tension_only_force(mbs, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
    """Symbolic spring law (Exudyn's ``springForceUserFunction`` form): tension only, and
    the damper may not push either."""
    pull = esym.max(stiffness * deltaL + damping * deltaL_t, esym.Real(0.0))
    return esym.IfThenElse(deltaL > 0, pull, esym.Real(0.0))


def split_threads(
    network: PointMassNetwork, tension_only: bool, thread_law: str
) -> tuple[list[int], list[int]]:
    """Which segments get the symbolic law and which the active set.

    Args:
        network: the network being built.
        tension_only: False keeps Exudyn's linear law on every segment (neither list).
        thread_law: ``"symbolic"`` or ``"active_set"`` (segments between two point masses).

    Returns:
        The segment indices of the symbolic law and of the active set; a length drive's
        segments are in neither (the drive installs their laws).
    """
    drive_segments = {k for drive in network.drives for k in drive.segments}
    symbolic, switched = [], []
    for k in range(network.n_segments if tension_only else 0):
        if k in drive_segments:
            continue
        if thread_law == "active_set" and max(network.segments[k]) < network.n_nodes:
            switched.append(k)
            continue
        symbolic.append(k)
    return symbolic, switched


def install_symbolic_law(mbs: Any, springs: list[int], segments: list[int]) -> list[Any]:
    """Give the springs ``springs[k]`` of ``segments`` the symbolic tension-only law (after
    the first Assemble); returns what must outlive ``mbs`` (the one shared function)."""
    if not segments:
        return []
    law = CreateSymbolicUserFunction(
        mbs, tension_only_force, "springForceUserFunction", springs[segments[0]]
    )
    for k in segments:
        mbs.SetObjectParameter(springs[k], "springForceUserFunction", law)
    return [law]


class ActiveSetThreads:
    """The post-Newton active set of the threads ``spring_ids`` (indices into
    ``built.springs``) between point-mass nodes ``ends`` (shape (s, 2))."""

    def __init__(
        self,
        built: Any,
        spring_ids: np.ndarray,
        ends: np.ndarray,
        rest_lengths: np.ndarray,
    ) -> None:
        self.built = built
        self.objects = [built.springs[int(k)] for k in spring_ids]
        ids = np.asarray(spring_ids, dtype=np.int64)
        self.stiffness = np.asarray(built.network.stiffness, dtype=float)[ids]
        self.damping = np.asarray(built.network.damping, dtype=float)[ids]
        self.ends = np.asarray(ends, dtype=np.int64).reshape(-1, 2)
        self.rest_lengths = np.asarray(rest_lengths, dtype=float)
        self.active = np.ones(len(self.objects), dtype=bool)
        self.switches = 0  # threads switched over the run
        self.calls = 0  # converged Newton solves checked
        self._last_time: float | None = None

    def wanted(self) -> np.ndarray:
        """Which threads are stretched in the current (Newton) state."""
        built = self.built
        q = np.asarray(built.mbs.systemData.GetODE2Coordinates())
        x = built.reference + q[built.ode2_index]
        chord = x[self.ends[:, 1]] - x[self.ends[:, 0]]
        return np.einsum("ij,ij->i", chord, chord) > self.rest_lengths**2

    def apply(self, release: bool = True) -> int:
        """Switch the threads whose state disagrees with :meth:`wanted` (with
        ``release=False`` only slack threads that became stretched); return how many."""
        want = self.wanted()
        if not release:
            want |= self.active
        changed = np.flatnonzero(want != self.active)
        mbs = self.built.mbs
        for k in changed:
            taut = bool(want[k])
            obj = self.objects[k]
            mbs.SetObjectParameter(obj, "stiffness", float(self.stiffness[k]) if taut else 0.0)
            mbs.SetObjectParameter(obj, "damping", float(self.damping[k]) if taut else 0.0)
        self.active[changed] = want[changed]
        if changed.size:
            # the Jacobian Exudyn holds is the old set's, which modified Newton diverges
            # with (docs/design/engine.md)
            mbs.solverSignalJacobianUpdate = True
        self.switches += changed.size
        return int(changed.size)

    def __call__(self, mbs: Any, t: float) -> list[float]:
        """Exudyn's post-Newton function: [number of switches, no step recommendation]."""
        self.calls += 1
        repeat = t == self._last_time
        self._last_time = t
        return [float(self.apply(release=not repeat)), -1.0]


def active_set_of(built: Any, switched: list[int]) -> ActiveSetThreads | None:
    """The active set of the segments ``switched``, applied once (threads slack at the
    start begin switched off); None if there are none. Needs ``built.ode2_index``."""
    if not switched:
        return None
    network = built.network
    ids = np.asarray(switched, dtype=np.int64)
    active = ActiveSetThreads(
        built, ids, np.asarray(network.segments)[ids], np.asarray(network.rest_lengths)[ids]
    )
    active.apply()
    return active
