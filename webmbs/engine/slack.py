"""Tension-only threads for implicit steps: linear C++ springs switched by an active set.

The symbolic tension-only law of :mod:`webmbs.engine.builder` is exact inside every
Runge-Kutta stage, but an implicit solver has to differentiate it: Exudyn does so
numerically for a spring with a user function, across the kink at ``dL = 0``, and on a
light net whose threads work at strains of 1e-7 its Newton iterations stop converging
(measured on the 20 m, 400-node reference web with four robots: generalised-alpha halved
its step down to h/64 and took 7-12 iterations a step).

Here every thread between two point masses is instead Exudyn's *linear*
``ObjectConnectorSpringDamper`` (analytic Jacobian, all in C++), switched on and off by an
active set:

* after Newton has converged on a step (Exudyn's post-Newton function, one Python call per
  converged solve, vectorised over all threads), every thread is *wanted* taut if it is
  stretched, ``L > L0``;
* if that differs from the thread's state, the thread is switched and the
  function returns the number of switches as the step's discontinuous error; Exudyn then
  solves the same step again with the new set (``discontinuous.iterationTolerance`` 0.5:
  any switch repeats it), up to ``max_iterations`` times;
* so at the end of every accepted step the set agrees with the state: a thread carries
  ``k dL + d dL_t`` while stretched and nothing while slack, as in the symbolic law,
  except that its damper may push while it is stretched and closing (the symbolic law
  clips the total at zero).

A slack thread is switched off by zeroing its stiffness and damping, not by Exudyn's
``activeConnector``: an inactive connector drops its entries from the Jacobian, so every
switch changed the sparsity pattern, and Exudyn's sparse LU could reuse its analysed
pattern (``reuseAnalyzedPattern``) only by comparing the number of nonzeros, which two
threads switching opposite ways leave unchanged. With zeroed coefficients the pattern is
the same for the whole run, the force is the same zero, and ``activeConnector`` is left to
the cuts and breaks, which are for good.

Threads attached to rigid bodies, and reeled segments, keep the symbolic law (their ends
are not plain node coordinates). An explicit solver cannot repeat a step, so the active set
is for generalised-alpha only (:class:`webmbs.solver.SolverSettings`).
"""

from __future__ import annotations

from typing import Any

import numpy as np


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
            # the Jacobian Exudyn holds is the old set's: modified Newton diverged with it
            # (contractivity 1e2-1e4), restarted after three wasted iterations, and its
            # reference residual (adaptInitialResidual) had grown ~100 times, loosening the
            # repeated solve's relative tolerance. Measured on the 401-node web with four
            # robots, one spin: 358 such restarts -> 2 (issue 7)
            mbs.solverSignalJacobianUpdate = True
        self.switches += changed.size
        return int(changed.size)

    def __call__(self, mbs: Any, t: float) -> list[float]:
        """Exudyn's post-Newton function: [number of switches, no step recommendation]."""
        self.calls += 1
        repeat = t == self._last_time
        self._last_time = t
        return [float(self.apply(release=not repeat)), -1.0]
