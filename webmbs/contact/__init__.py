"""Contact: network nodes as spheres against rigid bodies' triangle meshes, in Exudyn's
``GeneralContact`` (penalty law, Coulomb friction, all in C++).

    target = TriangleMesh.box((1.0, 1.0, 2.0))
    contact = Contact(shapes={"target": target}, radius=0.05, stiffness=500.0)
    sim = webmbs.Simulation(model, contact=contact, solver=...)

The net capture model (:class:`NetCapture`) is here too. The guide:
``docs/guide/contact.md``.
"""

from webmbs.contact.mesh import TriangleMesh
from webmbs.contact.model import Contact, bounce

__all__ = ["Contact", "TriangleMesh", "bounce"]
