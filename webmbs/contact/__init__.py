"""Contact: network nodes as spheres against rigid bodies' triangle meshes, in Exudyn's
``GeneralContact`` (penalty law, Coulomb friction, all in C++).

    target = TriangleMesh.box((1.0, 1.0, 2.0))
    contact = Contact(shapes={"target": target}, radius=0.05, stiffness=500.0)
    sim = webmbs.Simulation(model, contact=contact, solver=...)

- :mod:`~webmbs.contact.mesh`: :class:`TriangleMesh`, a body's surface (boxes, cylinders,
  planes, any file trimesh reads) and its uniform-density :class:`~webmbs.RigidBody`;
- :mod:`~webmbs.contact.model`: :class:`Contact`, the penalty law and its closed form
  (:func:`bounce`), and the step it needs;
- :mod:`~webmbs.contact.scene`: :class:`Scene`, point masses, threads and
  :class:`PlacedBody` rigid bodies placed in an orbit's frame;
- :mod:`~webmbs.contact.capture` and :mod:`~webmbs.contact.metrics`: :class:`NetCapture`,
  a net shot at a tumbling target, and its measures (:func:`capture_summary`).

The engine's side is :mod:`webmbs.engine.contact`; the guide ``docs/guide/contact.md``.
"""

from webmbs.contact.capture import NetCapture
from webmbs.contact.mesh import TriangleMesh
from webmbs.contact.metrics import CaptureSummary, capture_summary, mouth_area
from webmbs.contact.model import Contact, bounce
from webmbs.contact.scene import PlacedBody, Scene

__all__ = [
    "CaptureSummary",
    "Contact",
    "NetCapture",
    "PlacedBody",
    "Scene",
    "TriangleMesh",
    "bounce",
    "capture_summary",
    "mouth_area",
]
