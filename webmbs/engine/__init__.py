"""The one boundary between webmbs and Exudyn.

Nothing outside this package imports Exudyn. Models hand the engine a
:class:`~webmbs.model.network.PointMassNetwork`, a frame and solver settings, and get back a
:class:`Trajectory` of sampled states.
"""

from webmbs.engine.builder import BuiltSystem, build
from webmbs.engine.checks import Stop
from webmbs.engine.drives import current_masses
from webmbs.engine.integrate import Trajectory, integrate

__all__ = ["BuiltSystem", "Stop", "Trajectory", "build", "current_masses", "integrate"]
