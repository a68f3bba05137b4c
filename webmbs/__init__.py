"""webmbs: dynamics of orbital tethers and space-webs on the Exudyn multibody engine.

Build a model from records, simulate it in Exudyn, compare it with the analytic Lagrangian
references in :mod:`webmbs.analytic`::

    import webmbs as wm
    from webmbs.units import km, deg

    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether.from_material(wm.material("dyneema"), 10 * km, diameter=1e-3),
        end_a=wm.PointMass(500.0, "lower"),
        end_b=wm.PointMass(500.0, "upper"),
        attitude=wm.Attitude(psi=10 * deg),
    )
    results = wm.Simulation(system, frame="orbital").run(orbits=3)
    results["psi"].values          # [rad]

SI units throughout; :mod:`webmbs.units` holds scale constants for readable scripts.
"""

from webmbs.catalogue.materials import MATERIALS, Material, material
from webmbs.catalogue.motors import MOTORS, Motor, motor
from webmbs.errors import (
    AccuracyWarning,
    DivergenceError,
    InputError,
    SimulationError,
    UnknownResultError,
    WebmbsError,
    WebmbsWarning,
)
from webmbs.model.attitude import Attitude
from webmbs.model.bodies import PointMass, RigidBody
from webmbs.model.deployment import Reel, ReelDrum, TensionCommand, ViscousBrake
from webmbs.model.events import EventState, Release
from webmbs.model.mmet import MMET, ConstantTorque, MotorDrive
from webmbs.model.network import PointMassNetwork
from webmbs.model.profiles import ConstantRate, ExponentialLength, LengthFunction, QuinticLength
from webmbs.model.robots import Robot, with_robots
from webmbs.model.system import TetherSystem
from webmbs.model.tether import Tether
from webmbs.orbits.constants import EARTH, J2_EARTH, MU_EARTH, R_EARTH, CentralBody
from webmbs.orbits.eclipse import Eclipse
from webmbs.orbits.orbit import Orbit, OsculatingElements, elements_from_state
from webmbs.results.series import Results, Series
from webmbs.simulation import Simulation
from webmbs.solver import SolverSettings, default_solver

__version__ = "0.1.0"

# Loaded on first use, so that ``import webmbs`` does not load trimesh (webmbs.web's exports).
_LAZY = {"WebSystem": "webmbs.web.system"}


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'webmbs' has no attribute {name!r}")


__all__ = [
    "EARTH",
    "J2_EARTH",
    "MATERIALS",
    "MMET",
    "MOTORS",
    "MU_EARTH",
    "R_EARTH",
    "AccuracyWarning",
    "Attitude",
    "CentralBody",
    "ConstantRate",
    "ConstantTorque",
    "DivergenceError",
    "Eclipse",
    "EventState",
    "ExponentialLength",
    "InputError",
    "LengthFunction",
    "Material",
    "Motor",
    "MotorDrive",
    "Orbit",
    "OsculatingElements",
    "PointMass",
    "PointMassNetwork",
    "QuinticLength",
    "Reel",
    "ReelDrum",
    "Release",
    "Results",
    "RigidBody",
    "Robot",
    "Series",
    "Simulation",
    "SimulationError",
    "SolverSettings",
    "TensionCommand",
    "Tether",
    "TetherSystem",
    "UnknownResultError",
    "ViscousBrake",
    "WebSystem",
    "WebmbsError",
    "WebmbsWarning",
    "default_solver",
    "elements_from_state",
    "material",
    "motor",
    "with_robots",
]
