"""Shared model builders for the validation cases (not a case module itself)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

import webmbs as wm
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.constants import CentralBody
from webmbs.orbits.frames import lvlh_basis
from webmbs.units import km

ALTITUDE = 400 * km


def rigid_dumbbell(
    attitude: wm.Attitude,
    *,
    length: float = 1 * km,
    masses: tuple[float, float] = (500.0, 500.0),
    orbit: wm.Orbit | None = None,
    axial_stiffness: float = 1e7,
    damping_ratio: float = 0.0,
) -> wm.TetherSystem:
    """A two-mass dumbbell on a massless, stiff tether (the rigid-dumbbell limit).

    With E A = 1e7 N, 1 km and 500 kg masses, the hanging tension (about 1 N) stretches the
    tether by 1e-7: the elastic model is rigid to that order.
    """
    tether = wm.Tether(
        length=length,
        axial_stiffness=axial_stiffness,
        mass_per_length=0.0,
        n_segments=1,
        damping_ratio=damping_ratio,
    )
    return wm.TetherSystem(
        orbit=orbit or wm.Orbit.circular(altitude=ALTITUDE),
        tether=tether,
        end_a=wm.PointMass(masses[0], "lower"),
        end_b=wm.PointMass(masses[1], "upper"),
        attitude=attitude,
    )


def rigid_line_of(system: wm.TetherSystem):
    """The analytic rigid line with the same point masses at the same initial offsets."""
    from webmbs.analytic import RigidLineBody

    net = system.network()
    return RigidLineBody.through_points(net.masses, net.positions, net.mu)


def run_text(res: wm.Results) -> str:
    """Frame, integrator and step of a run, for a CaseResult's detail."""
    solver = res.metadata["solver"]
    return f"{res.metadata['frame']} frame, {solver['method']} h = {solver['step']:.4g} s"


def rk44_on_grid(step: float, output_interval: float) -> wm.SolverSettings:
    """RK44 with the largest step <= ``step`` [s] that divides ``output_interval`` [s].

    Runs in different frames then sample at exactly the same times, so they can be compared
    sample by sample (linear interpolation between samples T/200 apart would itself err by
    about 4e-4 of a libration amplitude).
    """
    k = math.ceil(output_interval / step - 1e-9)
    return wm.SolverSettings(
        method="RK44", step=output_interval / k, output_interval=output_interval
    )


@dataclass(frozen=True)
class AxialModeStart:
    """A hanging (psi = 0) two-mass tether started on the eigenvector of its axial mode.

    In the linearised Hill equations of the relative position (xi radial stretch from the
    equilibrium, eta along-track) of a dumbbell with reduced mass m and spring k,

        xi'' - 2 n eta' + (k/m - 3 n^2) xi = 0,     eta'' + 2 n xi' + 3 n^2 eta = 0,

    the mode of frequency omega is ``xi = A cos(omega t)``,
    ``eta = -2 n omega A / (omega^2 - 3 n^2) sin(omega t)``. Starting from the prestretched
    equilibrium of ``system``, the offsets from the centre of mass are scaled by
    ``1 + amplitude`` (xi0 = A = amplitude * span, with the rigid rotation of the frame at
    the new radius) and the along-track relative velocity
    ``eta'0 = -2 n omega^2 A / (omega^2 - 3 n^2)`` is added, so only the mode ``frequency``
    is excited and the tension oscillates at it alone.

    A model in the sense of :class:`webmbs.simulation.Model`: it has an ``orbit`` and a
    ``network()``.
    """

    system: wm.TetherSystem
    amplitude: float
    frequency: float

    @property
    def orbit(self) -> wm.Orbit:
        return self.system.orbit

    def network(self) -> PointMassNetwork:
        net = self.system.network()
        if net.n_nodes != 2:
            raise wm.InputError(f"'system' must be a two-mass dumbbell (got {net.n_nodes} nodes)")
        m = net.masses
        total = m.sum()
        r_c = m @ net.positions / total
        v_c = m @ net.velocities / total
        basis = lvlh_basis(r_c, v_c)
        n = self.system.orbit.mean_motion
        span = float(np.linalg.norm(net.positions[1] - net.positions[0]))
        w2 = self.frequency**2
        eta_rate = -2.0 * n * w2 * self.amplitude * span / (w2 - 3.0 * n * n)
        share = np.array([-m[1] / total, m[0] / total])  # keeps the centre of mass's velocity
        scale = 1.0 + self.amplitude
        return dataclasses.replace(
            net,
            positions=r_c + scale * (net.positions - r_c),
            velocities=v_c
            + scale * (net.velocities - v_c)
            + np.outer(share * eta_rate, basis[:, 1]),
        )


def torque_free_orbit() -> wm.Orbit:
    """A 7000 km circular orbit about a body of 1e-8 of the Earth's mu: its gravity
    gradient, (n / Omega)^2 < 1e-9 of a spinning system's dynamics, is negligible."""
    weak = CentralBody("weak central body", mu=wm.MU_EARTH * 1e-8, radius=1 * km)
    return wm.Orbit(
        semi_major_axis=7000 * km,
        eccentricity=0.0,
        inclination=0.0,
        raan=0.0,
        arg_perigee=0.0,
        true_anomaly=0.0,
        body=weak,
    )
