"""What one RK44 step of a web costs in Exudyn, object type by object type (issue 7).

Builds a square grid of point masses (``--side`` cells a side, default 19: 400 nodes, 760
threads) directly in Exudyn, far from the Earth, and times 300 RK44 steps for each set of
objects webmbs uses: the mass points alone, plus linear spring-dampers (one per thread),
plus gravity connectors (one per node), and one ``ObjectGenericODE2`` over all nodes whose
force is a Python function (numba inside, so the cost left is Exudyn's call and
conversion). Then the reference web of the same size through webmbs's builder: orbital
and inertial frame, the symbolic tension-only law and linear springs. Prints microseconds
per step; compare with ``floor_us_per_step`` of ``webmbs bench``.

python tools/exudyn_object_costs.py [--side 19] [--steps 300]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from webmbs.engine._exudyn import exu, items  # Exudyn's fast build, as webmbs runs it

MASS, STIFFNESS, DAMPING, SPACING = 1e-3, 100.0, 0.01, 1.0  # [kg], [N/m], [N s/m], [m]


def grid(side: int) -> tuple[np.ndarray, np.ndarray]:
    """Node positions [m] (n, 3) of a (side + 1)^2 grid at 7000 km, and its threads (m, 2)."""
    n = side + 1
    pos = np.array([[7e6 + c * SPACING, r * SPACING, 0.0] for r in range(n) for c in range(n)])
    threads = [
        (r * n + c, other)
        for r in range(n)
        for c in range(n)
        for other in ([r * n + c + 1] if c < n - 1 else []) + ([r * n + c + n] if r < n - 1 else [])
    ]
    return pos, np.array(threads)


def python_force(pos: np.ndarray, threads: np.ndarray):
    """A whole-net tension-only force function for ``ObjectGenericODE2`` (numba kernel)."""
    import numba

    ref, i_, j_ = pos.ravel(), threads[:, 0].copy(), threads[:, 1].copy()
    n = len(pos)

    @numba.njit(cache=False)
    def kernel(q, qt):
        out = np.zeros(3 * n)
        for s in range(i_.shape[0]):
            i, j = i_[s], j_[s]
            dx = ref[3 * j : 3 * j + 3] + q[3 * j : 3 * j + 3] - ref[3 * i : 3 * i + 3]
            dx = dx - q[3 * i : 3 * i + 3]
            length = np.sqrt(dx @ dx)
            if length <= SPACING:
                continue
            u = dx / length
            f = STIFFNESS * (length - SPACING) + DAMPING * (
                (qt[3 * j : 3 * j + 3] - qt[3 * i : 3 * i + 3]) @ u
            )
            if f > 0.0:
                out[3 * i : 3 * i + 3] += f * u
                out[3 * j : 3 * j + 3] -= f * u
        return out

    def force(mbs, t, item, q, q_t):
        return kernel(np.asarray(q), np.asarray(q_t))

    force(None, 0.0, 0, np.zeros(3 * n), np.zeros(3 * n))  # compile outside the timing
    return force


def sparse(triplets: list[list[float]], size: int) -> exu.MatrixContainer:
    mat = exu.MatrixContainer()
    mat.SetWithSparseMatrix(triplets, size, size, useDenseMatrix=False)
    return mat


def step_cost(side: int, steps: int, parts: set[str]) -> float:
    """Microseconds per RK44 step of the grid with the object sets in ``parts``."""
    pos, threads = grid(side)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(items.ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
    centre = mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=ground, localPosition=[0.0] * 3))
    nodes, markers = [], []
    for p in pos:
        node = mbs.AddNode(
            items.NodePoint(referenceCoordinates=p.tolist(), initialVelocities=[0, 7.5e3, 0])
        )
        mbs.AddObject(items.ObjectMassPoint(nodeNumber=node, mass=MASS))
        nodes.append(node)
        markers.append(mbs.AddMarker(items.MarkerNodePosition(nodeNumber=node)))
    if "springs" in parts:
        for i, j in threads:
            mbs.AddObject(
                items.ObjectConnectorSpringDamper(
                    markerNumbers=[markers[i], markers[j]],
                    referenceLength=SPACING,
                    stiffness=STIFFNESS,
                    damping=DAMPING,
                    visualization=items.VObjectConnectorSpringDamper(show=False),
                )
            )
    if "gravity" in parts:
        for m in markers:
            mbs.AddObject(
                items.ObjectConnectorGravity(
                    markerNumbers=[centre, m],
                    mass0=MASS,
                    mass1=5.972e24,
                    visualization=items.VObjectConnectorGravity(show=False),
                )
            )
    whole = "python" in parts
    if whole:
        mbs.AddObject(
            items.ObjectGenericODE2(
                nodeNumbers=nodes,
                massMatrix=sparse([], 3 * len(nodes)),
                forceVector=[0.0] * (3 * len(nodes)),
                forceUserFunction=python_force(pos, threads),
                visualization=items.VObjectGenericODE2(show=False),
            )
        )
    mbs.Assemble()
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime, ti.numberOfSteps, ti.verboseMode = steps * 1e-4, steps, 0
    ti.explicit.computeEndOfStepAccelerations = False
    # per-body inversion cannot take an ObjectGenericODE2 over many nodes
    ti.explicit.computeMassMatrixInversePerBody = not whole
    ti.reuseConstantMassMatrix = True
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    t0 = time.perf_counter()
    mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.RK44)
    return 1e6 * (time.perf_counter() - t0) / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=19)
    parser.add_argument("--steps", type=int, default=300)
    args = parser.parse_args()
    pos, threads = grid(args.side)
    print(f"{len(pos)} nodes, {len(threads)} threads, RK44, 1 thread, {args.steps} steps")
    for label, parts in [
        ("mass points", set()),
        ("+ linear spring-dampers", {"springs"}),
        ("+ gravity connectors", {"springs", "gravity"}),
        ("gravity connectors only", {"gravity"}),
        ("one Python force object (numba)", {"python"}),
    ]:
        print(f"{label:<34} {step_cost(args.side, args.steps, parts):9.1f} us/step")
    for label, cost in webmbs_costs(args.side, args.steps):
        print(f"{label:<34} {cost:9.1f} us/step")


def webmbs_costs(side: int, steps: int):
    """(label, us per step) of the reference web with ``side`` cells through webmbs."""
    import dataclasses

    import webmbs as wm
    from webmbs import engine
    from webmbs.web.reference import reference_web

    web = reference_web(side)
    for frame in ("orbital", "inertial"):
        for tension_only in (True, False):
            solver = web.solver(frame, explicit=True)
            solver = dataclasses.replace(solver, output_interval=steps * solver.step)
            sim = wm.Simulation(web, frame=frame, solver=solver)
            law = "symbolic tension-only" if tension_only else "linear springs"
            built = engine.build(
                sim.network, sim.frame, tension_only=tension_only, thread_law="symbolic"
            )
            traj = engine.integrate(built, sim.solver, steps * solver.step)
            built.release()
            yield f"webmbs {frame}, {law}", 1e6 * traj.wall_time / traj.steps


if __name__ == "__main__":
    main()
