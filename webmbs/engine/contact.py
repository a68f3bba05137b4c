"""Contact in Exudyn: ``GeneralContact`` spheres on the nodes, triangles on the bodies.

Everything runs in Exudyn's C++ core (the search tree, the penalty law, friction); the
time loop has no Python per contact or per node. A sphere sits on every touching node's
position marker; every body with a mesh gets a rigid-body marker and its triangles in body
axes; fixed meshes hang on one ground object (added first: Exudyn takes static triangles
only before any others). Each side gets ``2 k`` and ``d / 2``, so the
pair's series stiffness and parallel damping are the record's (:mod:`webmbs.contact.model`).

At a sample the contact forces are those of the sampled state: the solver's right-hand
side is evaluated there (``ComputeODE2RHS``, one evaluation per sample) and the contact
part read back (``GetSystemODE2RhsContactForces``).
"""

from __future__ import annotations

import contextlib
import io
import math
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs.engine._exudyn import items

#: search-tree cells per sphere (Exudyn bins the spheres in a box grid rebuilt each step;
#: about one cell per sphere measured fastest for nets of 169 and 676 nodes)
CELLS_PER_SPHERE = 1.0
MAX_CELLS_PER_AXIS = 64


@dataclass
class ContactRuntime:
    """The built contact: Exudyn's ``GeneralContact`` and where to read its forces.

    Attributes:
        contact: the GeneralContact object.
        node_index: the ODE2 indices of the touching nodes' coordinates, (c, 3).
        nodes: the touching nodes' indices in the network, (c,).
        body_index: the ODE2 indices of every body's translation, (b, 3).
        solver: Exudyn's solver object once the run initialised it (the sample's
            right-hand side is evaluated with it); None before.
    """

    contact: Any
    node_index: np.ndarray
    nodes: np.ndarray
    body_index: np.ndarray
    solver: Any = None

    def forces(self, mbs: Any, n_nodes: int) -> tuple[np.ndarray, np.ndarray]:
        """The contact forces at the current state, on every node (n, 3) and on every
        body's centre of mass (b, 3), in the engine's axes [N]; zeros before the solver
        is initialised."""
        nodes = np.zeros((n_nodes, 3))
        bodies = np.zeros((len(self.body_index), 3))
        if self.solver is None:
            return nodes, bodies
        self.solver.ComputeODE2RHS(mbs)
        rhs = np.asarray(self.contact.GetSystemODE2RhsContactForces(copy=True))
        nodes[self.nodes] = rhs[self.node_index]
        if len(self.body_index):
            bodies[:] = rhs[self.body_index]
        return nodes, bodies


def add_contact(built: Any, spec: Any) -> ContactRuntime:
    """Add ``spec`` (a :class:`~webmbs.contact.Contact`) to the system of ``built``,
    before it is assembled; the ODE2 indices are filled in by :func:`index_contact`."""
    mbs, network = built.mbs, built.network
    gc = mbs.AddGeneralContact()
    gc.computeContactForces = True
    gc.sphereSphereContact = False  # nodes do not touch each other (a folded net overlaps)
    gc.SetFrictionPairings(np.array([[spec.friction]]))
    gc.SetFrictionProportionalZone(spec.friction_zone)
    nodes = spec.contact_nodes(network)
    k_side, d_side = 2.0 * spec.stiffness, 0.5 * spec.damping
    for i in nodes:
        gc.AddSphereWithMarker(
            built.markers[int(i)],
            radius=spec.radius,
            contactStiffness=k_side,
            contactDamping=d_side,
            frictionMaterialIndex=0,
        )
    if spec.fixed:
        ground = mbs.AddObject(items.ObjectGround(visualization=items.VObjectGround(show=False)))
        marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=ground))
        for mesh in spec.fixed:
            _add_triangles(gc, marker, mesh, k_side, d_side, static=True)
    for b, body in enumerate(network.bodies):
        mesh = spec.shape_of(body.name)
        if mesh is not None:
            marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=built.body_objects[b]))
            _add_triangles(gc, marker, mesh, k_side, d_side, static=False)
    per_axis = min(
        MAX_CELLS_PER_AXIS, max(1, math.ceil((CELLS_PER_SPHERE * len(nodes)) ** (1 / 3)))
    )
    gc.SetSearchTreeCellSize(numberOfCells=[per_axis] * 3)
    return ContactRuntime(
        gc, np.zeros((0, 3), dtype=np.int64), nodes, np.zeros((0, 3), dtype=np.int64)
    )


def _add_triangles(gc: Any, marker: int, mesh: Any, k: float, d: float, static: bool) -> None:
    gc.AddTrianglesRigidBodyBased(
        rigidBodyMarkerIndex=marker,
        contactStiffness=k,
        contactDamping=d,
        frictionMaterialIndex=0,
        pointList=mesh.vertices.tolist(),
        triangleList=mesh.faces.tolist(),
        staticTriangles=static,
    )


#: Exudyn's note when friction meets spheres on position markers: it concerns spheres that
#: should roll; a point mass cannot, and its sliding friction is Coulomb's to 7e-7
#: (``webmbs validate -k contact``), so the note is dropped and every other line kept
FRICTION_NOTE = "friction coefficients are != 0, but some sphere/circle markers"


def assemble(mbs: Any) -> None:
    """``mbs.Assemble()``, printing what Exudyn prints except its friction note."""
    log = io.StringIO()
    with contextlib.redirect_stdout(log):
        mbs.Assemble()
    kept = [
        block
        for block in log.getvalue().split("\n\n")
        if block.strip() and FRICTION_NOTE not in block
    ]
    if kept:
        sys.stdout.write("\n\n".join(kept) + "\n")


def index_contact(built: Any) -> None:
    """Fill in the ODE2 indices of ``built.contact`` once the system is assembled."""
    runtime = built.contact
    if runtime is None:
        return
    runtime.node_index = built.ode2_index[runtime.nodes]
    ltg = built.mbs.systemData.GetNodeLTGODE2
    runtime.body_index = np.array(
        [list(ltg(node))[:3] for node in built.body_nodes], dtype=np.int64
    ).reshape(-1, 3)
