"""Integrator settings that suit a spinning web: its steps and samples sized by its spin.

:func:`web_solver` is :meth:`webmbs.web.WebSystem.solver`: generalised-alpha for a taut or a
slack web in the orbital or Hill frame (co-rotating with the web when it can), RK44 in the
inertial frame or on request. Why each choice, with the measurements behind it: the design
note "Webs" (``docs/design/webs.md``, "Integrator settings").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.solver import AXIAL_STEP_FACTOR, SolverSettings
from webmbs.web.plane import web_plane_basis

if TYPE_CHECKING:
    from webmbs.web.system import WebSystem

FRAMES = ("orbital", "hill", "inertial")


def web_solver(
    system: WebSystem,
    frame: str = "orbital",
    steps_per_spin: int | None = None,
    *,
    slack: bool = False,
    explicit: bool = False,
    step_factor: float = 3.0,
    samples_per_spin: int = 100,
    spin_rate: float | None = None,
    co_rotating: bool | None = None,
) -> SolverSettings:
    """Integrator settings for ``system`` (the arguments of :meth:`WebSystem.solver`)."""
    v.one_of("frame", frame, FRAMES)
    if steps_per_spin is None:
        steps_per_spin = 800 if slack else 400
    steps = v.integer_at_least("steps_per_spin", steps_per_spin, 20)
    samples = v.integer_at_least("samples_per_spin", samples_per_spin, 4)
    factor = v.in_range("step_factor", step_factor, 0.0, 2.8 / AXIAL_STEP_FACTOR, low_open=True)
    for name, flag in (("slack", slack), ("explicit", explicit)):
        if not isinstance(flag, bool):
            raise InputError(f"'{name}' must be True or False (got {flag!r})")
    period = sizing_period(system, spin_rate)
    interval = period / samples
    if frame == "inertial" or explicit:
        return explicit_settings(system, interval, factor if slack else 1.0)
    co_rotating = _co_rotation(system, frame, spin_rate, co_rotating)
    return implicit_settings(system, period / steps, interval, slack, co_rotating)


def sizing_period(system: WebSystem, spin_rate: float | None) -> float:
    """The spin period the steps and samples are sized by [s]: the web's own, or that of
    ``spin_rate`` [rad/s] (the rate a web at rest is spun up to)."""
    if spin_rate is None:
        if system.spin_rate == 0.0:
            raise InputError(
                "a web that starts at rest (spin_rate=0) has no spin period to size the "
                "steps by: give 'spin_rate', the rate [rad/s] it is spun up to"
            )
        return system.spin_period
    return 2.0 * np.pi / v.positive("spin_rate", abs(spin_rate), "rad/s")


def explicit_settings(system: WebSystem, interval: float, factor: float) -> SolverSettings:
    """RK44 at ``factor`` times the threads' axial step ``0.5 / omega_max``, shortened to a
    whole number of steps per sample ``interval`` [s]."""
    omega_max = system.network().highest_axial_frequency()
    # the axial step 0.5 / omega_max of default_solver, times step_factor if slack
    scale = factor * AXIAL_STEP_FACTOR
    step = scale / omega_max if omega_max > 0 else interval
    step = interval / max(1, math.ceil(interval / min(step, interval) - 1e-9))
    return SolverSettings(method="RK44", step=step, output_interval=interval)


def _co_rotation(
    system: WebSystem, frame: str, spin_rate: float | None, co_rotating: bool | None
) -> bool:
    """Whether to integrate co-rotating: by default when it can (orbital frame, no rigid
    hub, the web's own spin rate); refused when asked for where it cannot."""
    eligible = frame == "orbital" and system.hub is None and spin_rate is None
    if co_rotating is None:
        return eligible
    if not isinstance(co_rotating, bool):
        raise InputError(f"'co_rotating' must be True, False or None (got {co_rotating!r})")
    if co_rotating and not eligible:
        raise InputError(
            "'co_rotating' needs frame 'orbital', no rigid hub and the web's own spin "
            f"rate (got frame={frame!r}, hub={getattr(system.hub, 'name', None)!r}, "
            f"spin_rate={spin_rate!r})"
        )
    return co_rotating


def implicit_settings(
    system: WebSystem, step: float, interval: float, slack: bool, co_rotating: bool
) -> SolverSettings:
    """Generalised-alpha with the threads' active set at ``step`` [s], sampled every
    ``interval`` [s] (at least every step): spectral radius 0 for a slack web, 0.8 for a
    taut one."""
    return SolverSettings(
        method="GeneralizedAlpha",
        step=step,
        output_interval=max(step, interval),
        spectral_radius=0.0 if slack else 0.8,
        thread_law="active_set",
        # turning under its stiff threads in the orbital frame, the web needs a fresh
        # Jacobian every step (SolverSettings.jacobian_every_step); co-rotating, it stands still
        jacobian_every_step=not co_rotating,
        co_rotation_rate=system.inertial_spin_rate if co_rotating else None,
        co_rotation_axis=tuple(float(c) for c in web_plane_basis(system.normal)[:, 2]),
    )


__all__ = ["explicit_settings", "implicit_settings", "sizing_period", "web_solver"]
