"""From sampled node states to named, labelled results, family by family.

:func:`build_outputs` gathers the quantities every family shares into one
:class:`~webmbs.results.outputs.run.Run` (centre of mass, anchors, segments' tension), then
runs each family's provider, which adds its own series: the centre of mass and the nodes
(:mod:`~webmbs.results.outputs.centre`), segments, energy and momentum, segment strength,
rigid bodies, motors, length drives, robots and tether attitude. Everything is computed from
inertial node positions and velocities, so the inertial, orbital and Hill formulations report
identical quantities.
"""

from __future__ import annotations

from webmbs.results.outputs.attitude import tether_outputs
from webmbs.results.outputs.bodies import body_energy_and_momentum, body_spin_momentum
from webmbs.results.outputs.build import PROVIDERS, build_outputs
from webmbs.results.outputs.energy import energy_terms
from webmbs.results.outputs.robots import robot_states
from webmbs.results.outputs.run import Entry, Run, describe_network
from webmbs.results.outputs.segments import (
    SegmentLaw,
    anchor_states,
    cut_segments,
    segment_state,
)

__all__ = [
    "PROVIDERS",
    "Entry",
    "Run",
    "SegmentLaw",
    "anchor_states",
    "body_energy_and_momentum",
    "body_spin_momentum",
    "build_outputs",
    "cut_segments",
    "describe_network",
    "energy_terms",
    "robot_states",
    "segment_state",
    "tether_outputs",
]
