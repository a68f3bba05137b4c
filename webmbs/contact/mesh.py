"""Triangle meshes of contact bodies: boxes, cylinders, planes and any file trimesh reads.

A :class:`TriangleMesh` is a frozen record of vertices [m] and triangles in a body's axes
(for a rigid body: about its centre of mass, along its principal axes). It turns into a
:class:`~webmbs.model.bodies.RigidBody` of uniform density (:meth:`TriangleMesh.body`) and
back into a :class:`trimesh.Trimesh` for exports.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.bodies import RigidBody

if TYPE_CHECKING:
    import trimesh

#: off-diagonal inertia, relative to the largest moment, below which a mesh is taken to be
#: in its principal axes (trimesh's tensor of a box or cylinder built on its axes is
#: diagonal to ~1e-16; a mesh read from a file is moved to them by :meth:`TriangleMesh.principal`)
PRINCIPAL_TOLERANCE = 1e-9


def _frozen(arr: np.ndarray) -> np.ndarray:
    arr = np.array(arr)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class TriangleMesh:
    """A closed or open triangle surface in body axes.

    Args:
        vertices: vertex positions [m], shape (v, 3), finite.
        faces: vertex indices of every triangle, counter-clockwise seen from outside
            (the outward normal by the right-hand rule), shape (f, 3).
        name: label used in exports.
    """

    vertices: np.ndarray
    faces: np.ndarray
    name: str = "mesh"

    def __post_init__(self) -> None:
        vertices = v.numeric_array("vertices", self.vertices, "vertex positions (v, 3)", "m")
        if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) < 3:
            raise InputError(
                f"'vertices' must have shape (v, 3) with v >= 3 [m] (got {vertices.shape})"
            )
        if not np.all(np.isfinite(vertices)):
            raise InputError("'vertices' must be finite [m] (got NaN or inf)")
        faces = np.asarray(self.faces)
        if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
            raise InputError(f"'faces' must have shape (f, 3) with f >= 1 (got {faces.shape})")
        if not np.issubdtype(faces.dtype, np.integer):
            raise InputError(f"'faces' must hold vertex indices (got dtype {faces.dtype})")
        if faces.min() < 0 or faces.max() >= len(vertices):
            raise InputError(
                f"'faces' must index the {len(vertices)} vertices (got indices "
                f"{int(faces.min())} to {int(faces.max())})"
            )
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"'name' must be a non-empty string (got {self.name!r})")
        object.__setattr__(self, "vertices", _frozen(vertices.astype(float)))
        object.__setattr__(self, "faces", _frozen(faces.astype(np.int64)))

    @classmethod
    def from_trimesh(cls, mesh: trimesh.Trimesh, name: str = "mesh") -> TriangleMesh:
        """The mesh of a :class:`trimesh.Trimesh` (its vertices in [m])."""
        import trimesh  # loaded with the feature (``import webmbs`` stays light)

        if not isinstance(mesh, trimesh.Trimesh):
            raise InputError(f"'mesh' must be a trimesh.Trimesh (got {type(mesh).__name__})")
        return cls(np.asarray(mesh.vertices), np.asarray(mesh.faces), name)

    @classmethod
    def box(cls, extents: Any, name: str = "box") -> TriangleMesh:
        """A box of edge lengths ``extents`` (x, y, z) [m], centred on the origin."""
        size = v.vector3("extents", extents, "m")
        for axis, value in zip("xyz", size, strict=True):
            v.positive(f"extents[{axis}]", float(value), "m")
        from trimesh.creation import box

        return cls.from_trimesh(box(extents=size), name)

    @classmethod
    def cylinder(
        cls, radius: float, height: float, sections: int = 32, name: str = "cylinder"
    ) -> TriangleMesh:
        """A closed cylinder about the z axis [m], centred on the origin, its round side
        cut into ``sections`` >= 6 flat faces (a rocket body, a spent stage)."""
        radius = v.positive("radius", radius, "m")
        height = v.positive("height", height, "m")
        sections = v.integer_at_least("sections", sections, 6)
        from trimesh.creation import cylinder

        mesh = cylinder(radius=radius, height=height, sections=sections)
        return cls.from_trimesh(mesh, name)

    @classmethod
    def plane(cls, size: float, name: str = "plane") -> TriangleMesh:
        """A square of side ``size`` [m] in the x-y plane, centred on the origin, its two
        triangles facing +z (a floor, a wall)."""
        half = 0.5 * v.positive("size", size, "m")
        corners = [[-half, -half, 0.0], [half, -half, 0.0], [half, half, 0.0], [-half, half, 0.0]]
        return cls(np.array(corners), np.array([[0, 1, 2], [0, 2, 3]]), name)

    @classmethod
    def from_file(
        cls, path: str | Path, scale: float = 1.0, name: str | None = None
    ) -> TriangleMesh:
        """The mesh of a file trimesh reads (STL, OBJ, PLY, GLB, OFF ...), its coordinates
        times ``scale`` (e.g. 1e-3 for a file in millimetres) [m]; a scene's meshes are
        merged into one."""
        path = Path(path)
        scale = v.positive("scale", scale)
        if not path.is_file():
            raise InputError(f"'path' must be a mesh file (got {str(path)!r}: no such file)")
        import trimesh

        try:
            loaded = trimesh.load(path, force="mesh")
        except Exception as exc:  # trimesh raises many kinds for unreadable files
            raise InputError(f"'path' {str(path)!r} is not a mesh trimesh can read: {exc}") from exc
        if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
            raise InputError(f"'path' {str(path)!r} holds no triangles")
        return cls(np.asarray(loaded.vertices) * scale, np.asarray(loaded.faces), name or path.stem)

    def to_trimesh(self) -> trimesh.Trimesh:
        """This mesh as a :class:`trimesh.Trimesh` (for exports and mass properties)."""
        import trimesh

        return trimesh.Trimesh(vertices=self.vertices, faces=self.faces, process=False)

    @property
    def closed(self) -> bool:
        """True if the surface is watertight (it bounds a volume)."""
        return bool(self.to_trimesh().is_watertight)

    @property
    def size(self) -> float:
        """The diagonal of the vertices' bounding box [m]."""
        return float(np.linalg.norm(np.ptp(self.vertices, axis=0)))

    def _solid(self) -> trimesh.Trimesh:
        mesh = self.to_trimesh()
        if not mesh.is_watertight:
            raise InputError(
                f"mesh {self.name!r} must be closed (watertight) to have a volume and inertia "
                "(got an open surface)"
            )
        if mesh.volume <= 0.0:
            raise InputError(
                f"mesh {self.name!r} must have outward faces (got volume {mesh.volume:.6g} m^3)"
            )
        return mesh

    def principal(self) -> TriangleMesh:
        """The same solid moved to its centre of volume and turned onto its principal axes
        (uniform density), as a rigid body's mesh must be."""
        mesh = self._solid().copy()
        mesh.apply_transform(mesh.principal_inertia_transform)
        return TriangleMesh.from_trimesh(mesh, self.name)

    def body(self, mass: float, name: str | None = None) -> RigidBody:
        """The rigid body of ``mass`` [kg] spread uniformly through this closed mesh, which
        must already be centred on its centre of volume along its principal axes
        (:meth:`principal`).

        Raises:
            InputError: an open mesh, or one off its centre or principal axes.
        """
        mass = v.positive("mass", mass, "kg")
        mesh = self._solid()
        scale = float(np.max(np.abs(self.vertices)))
        offset = float(np.linalg.norm(mesh.center_mass))
        tensor = mesh.moment_inertia * (mass / mesh.mass)  # trimesh's density is 1
        moments = np.diag(tensor)
        skew = float(np.max(np.abs(tensor - np.diag(moments))))
        if offset > PRINCIPAL_TOLERANCE * scale or skew > PRINCIPAL_TOLERANCE * moments.max():
            raise InputError(
                f"mesh {self.name!r} must be centred on its centre of volume along its "
                f"principal axes (got centre offset {offset:.3g} m, off-diagonal inertia "
                f"{skew:.3g} kg m^2); use mesh.principal()"
            )
        return RigidBody(
            mass=mass, inertia=tuple(float(x) for x in moments), name=name or self.name
        )
