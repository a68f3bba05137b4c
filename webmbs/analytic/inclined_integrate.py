"""Integration of the 5-DOF inclined-orbit tether (:mod:`webmbs.analytic.inclined`).

Away from the node line the state is integrated in the model's own coordinates, with the
Lagrange equations of :func:`~webmbs.analytic.inclined.inclined_rhs`. Those coordinates are
singular where the centre of mass (CoM) crosses the node line (``sin theta = 0``, twice per
orbit): once the tether has moved the osculating node off the x axis, the plane through the
node line and the CoM swings about the node line within ~(L/R)^2 of an orbit, and an
adaptive integrator steps across that swing with a large error (the measurements are in the
design note ``docs/design/analytic.md``). Within ``|sin theta| < node_window`` the
integrator therefore carries the same mechanics in regular variables: the CoM position and
velocity in ECI and the tether direction as ZY angles in an inertial frame chosen at the
window's start with the tether along its x axis and its instantaneous rotation axis along z
(so the frame is far from singular), with

    M r_c'' = -dV/dr_c,
    psi'' = 2 psi' alpha' tan(alpha) + Q_psi / (I cos^2 alpha),
    alpha'' = -psi'^2 sin(alpha) cos(alpha) + Q_alpha / I

(the Lagrange equations of ``T = 1/2 M |r_c'|^2 + 1/2 I (alpha'^2 + psi'^2 cos^2 alpha)``).
Samples inside a window are converted back to the model's coordinates with
:func:`~webmbs.analytic.inclined.inclined_state_from_vectors` on the branch that keeps
``iota`` near its value at the window's start, and so is the state at the window's end.

The windows' edges are found by events on monotone quantities (theta in the 5-DOF runs, the
angle the CoM has turned through in a window), so a long step cannot skip a window, and the
5-DOF runs approach a window in stages (each stopping halfway, the last with short steps):
a step that overshot the edge deep into the window would evaluate the 5-DOF equations near
their singularity, and the dense output that places the event (and the state handed to the
window) would carry its error into the window. With the stages an in-plane motion stays in
its plane to rounding (iota constant to ~1e-15 rad).

``node_window = 0`` integrates the 5-DOF equations throughout, as the thesis does: exact
for motion in the orbit plane (iota stays constant), but with out-of-plane motion each
node crossing costs accuracy, and the step size can collapse there (solve_ivp then fails
with "required step size is less than spacing between numbers").
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from webmbs import validators
from webmbs.analytic._common import callable_or_none, real_array, state_vector, time_grid
from webmbs.analytic.inclined import (
    INCLINED_STATE_NAMES,
    INCLINED_STATE_UNITS,
    SpinTorque,
    TorqueVector,
    chart_accelerations,
    chart_spin_axis,
    check_body,
    check_form,
    inclined_angular_momentum,
    inclined_com_position,
    inclined_com_velocity,
    inclined_energy,
    inclined_unit_vector,
    orbit_normal,
    total_torque,
)
from webmbs.analytic.inclined_window import (
    WINDOW_TOLERANCE_FACTOR,
    from_window,
    predicted_reference,
    rebase_window,
    to_window,
    torque_rates,
    window_events,
    window_rhs,
)
from webmbs.analytic.libration import SingularityError
from webmbs.analytic.planar import RigidLineBody
from webmbs.errors import InputError, SimulationError
from webmbs.results.series import Results


# Driver ----------------------------------------------------------------------------------------
def integrate_inclined(
    body: RigidLineBody,
    y0: Any,
    t_eval: Any,
    form: str = "local",
    sequence: str = "ZY",
    torque: SpinTorque | None = None,
    torque_vector: TorqueVector | None = None,
    rtol: float = 1e-11,
    atol: float | Sequence[float] | None = None,
    singularity_margin: float = 1e-3,
    node_window: float = 0.05,
) -> Results:
    """Integrate the 5-DOF inclined-orbit tether from ``y0`` over ``t_eval`` [s].

    ``y0``: 10-state (:data:`~webmbs.analytic.inclined.INCLINED_STATE_NAMES`) at
    ``t_eval[0]`` in ``form`` ("local" or "global") and ``sequence`` ("ZY" or "YZ");
    ``torque(t, y)`` [N m] about the osculating orbit normal, ``torque_vector(t, y)`` [N m]
    in ECI (either, both or neither; ``y`` the 10-state). DOP853 at ``rtol``; ``atol``
    defaults to ``rtol`` times ``(R0, 1, 1, 1, 1, n R0, n, n, n, n)``. ``node_window``: the
    node-line crossings with ``|sin theta| < node_window`` are integrated in regular
    variables (module docstring); 0 integrates the 5-DOF equations throughout.

    Returns :class:`~webmbs.results.series.Results` with the ten state series, ``energy`` [J],
    ``angular_momentum`` [kg m^2/s] and ``com_position`` [m] (ECI, axes ``("time",
    "xyz")``), ``u`` (ECI tether direction), ``orbit_inclination`` and ``orbit_raan`` [rad]
    (osculating, of the CoM) and, with a torque, ``work`` [J] and ``torque_impulse`` [N m s]
    (the integral of the torque normal to the line; equal to the change of
    ``angular_momentum``). Raises :class:`~webmbs.analytic.libration.SingularityError`
    (partial results attached) when the cosine of the sequence's singular angle (alpha for
    ZY, psi for YZ) falls to ``singularity_margin``, and
    :class:`~webmbs.errors.SimulationError` if the integrator fails.
    """
    body = check_body(body)
    form, sequence = check_form(form, sequence)
    y0 = state_vector("y0", y0, 10)
    validators.positive("y0[0] (R)", y0[0], "m")
    t = time_grid("t_eval", t_eval)
    torque = callable_or_none("torque", torque)
    torque_vector = callable_or_none("torque_vector", torque_vector)
    rtol = validators.positive("rtol", rtol)
    margin = validators.in_range(
        "singularity_margin", singularity_margin, 0.0, 1.0, low_open=True, high_open=True
    )
    window = validators.in_range("node_window", node_window, 0.0, 0.5)
    singular_index = 3 if sequence == "YZ" else 4
    if math.cos(y0[singular_index]) <= margin:
        name = INCLINED_STATE_NAMES[singular_index]
        raise InputError(
            f"'y0' must keep cos({name}) > {margin!r} in the {form} {sequence} sequence "
            f"(got {name} = {y0[singular_index]!r} rad); convert it with "
            "convert_inclined_state"
        )
    n0 = math.sqrt(body.mu / y0[0] ** 3)
    if atol is None:
        atol_chart = rtol * np.array([y0[0], 1, 1, 1, 1, n0 * y0[0], n0, n0, n0, n0])
    else:
        atol_chart = real_array("atol", atol)
        if np.any(atol_chart <= 0.0) or atol_chart.shape not in ((), (10,)):
            raise InputError(f"'atol' must be > 0, a scalar or 10 values (got {atol!r})")
        atol_chart = np.broadcast_to(atol_chart, (10,)).astype(float)
    torqued = torque is not None or torque_vector is not None
    atol_extra = rtol * body.inertia * n0 * np.array([n0, 1.0, 1.0, 1.0]) if torqued else []
    atol_chart = np.concatenate([atol_chart, atol_extra])
    run = _Run(body, form, sequence, torque, torque_vector, rtol, atol_chart, margin, window)
    return run.solve(np.concatenate([y0, np.zeros(4 * torqued)]), t)


class _Run:
    """One integration: alternating runs of the 5-DOF equations and node windows."""

    def __init__(self, body, form, sequence, torque, torque_vector, rtol, atol, margin, window):
        self.body, self.form, self.sequence = body, form, sequence
        self.torque, self.torque_vector = torque, torque_vector
        self.torqued = torque is not None or torque_vector is not None
        self.rtol, self.atol, self.margin, self.window = rtol, atol, margin, window
        # Window variables: position and velocity at the chart's R and R n scales, and a
        # tolerance WINDOW_TOLERANCE_FACTOR tighter, because at equal tolerance the Cartesian
        # variables keep the orbit's energy and angular momentum less well than (R, theta)
        # (docs/design/analytic.md); the windows are short, so this costs almost nothing.
        factor = WINDOW_TOLERANCE_FACTOR
        self.rtol_window = max(rtol * factor, 1e-14)
        self.atol_window = atol * (self.rtol_window / rtol)
        self.atol_window[[1, 2]] = self.atol_window[0]
        self.atol_window[[6, 7]] = self.atol_window[5]
        self.singular_index = 3 if sequence == "YZ" else 4
        self.times: list[np.ndarray] = []
        self.states: list[np.ndarray] = []
        self.counters = {"nfev": 0, "windows": 0}

    # Results -------------------------------------------------------------------------------
    def finish(self, status: str = "complete") -> Results:
        tt = np.concatenate(self.times) if self.times else np.empty(0)
        empty = np.empty((10 + 4 * self.torqued, 0))
        yy = np.concatenate(self.states, axis=1) if self.states else empty
        metadata = _metadata(self, self.atol)
        metadata.update(self.counters)
        entries = _entries(self.body, yy, self.form, self.sequence, self.torqued)
        return Results.from_arrays(tt, entries, metadata, status)

    def fail(self, sol: Any, what: str) -> None:
        message = f"inclined integration ({what}) stopped at t = {sol.t[-1]:g}: {sol.message}"
        raise SimulationError(message, partial=self.finish(f"integrator stopped: {sol.message}"))

    def singular(self, t_stop: float) -> None:
        name = INCLINED_STATE_NAMES[self.singular_index]
        message = (
            f"{self.form} {self.sequence} sequence reached cos({name}) = {self.margin:g} at "
            f"t = {t_stop:g} s (singular at |{name}| = 90 deg); integrate in the other "
            "sequence (convert_inclined_state)"
        )
        raise SingularityError(message, partial=self.finish(f"stopped: {message}"))

    # Driver --------------------------------------------------------------------------------
    def solve(self, y: np.ndarray, t: np.ndarray) -> Results:
        self.t, self.k = t, 0  # the output grid and the index of its first unsampled time
        t_now = float(t[0])
        in_window = self.window > 0.0 and math.sin(y[1]) ** 2 < self.window**2
        while True:
            step = self.window_run if in_window else self.chart_run
            t_now, y = step(y, t_now)
            if y is None:
                return self.finish()
            in_window = not in_window

    def run(self, rhs, span, y, atol, events, max_step=math.inf, rtol=None):
        """solve_ivp over ``span`` sampling the output times in it; the state at ``span[1]``
        is returned as the last column even when it is not an output time."""
        j = int(np.searchsorted(self.t, span[1], side="right"))
        samples = self.t[self.k : j]
        extra = samples.size == 0 or samples[-1] != span[1]
        t_eval = np.append(samples, span[1]) if extra else samples
        sol = solve_ivp(
            rhs,
            span,
            y,
            method="DOP853",
            t_eval=t_eval,
            rtol=self.rtol if rtol is None else rtol,
            atol=atol,
            events=events,
            max_step=max_step,
        )
        self.counters["nfev"] += int(sol.nfev)
        n_samples = min(sol.t.size, samples.size)
        self.k += n_samples
        return sol, n_samples

    def chart_run(self, y, t_now):
        """5-DOF Lagrange equations until the end, a singularity or the next node window.

        The window is found by an event on theta (monotone, so it cannot be stepped over).
        The approach is made in runs that each stop halfway to the window and, over the last
        two window half-widths, with steps of at most a quarter half-width: an integrator
        step that overshot the event deep into the window would sample the 5-DOF equations
        near their singularity and spoil the dense output that locates the event."""
        t_end = float(self.t[-1])
        half = math.asin(self.window) if self.window > 0.0 else 0.0
        direction = 1.0 if y[6] >= 0.0 else -1.0
        if direction > 0:
            theta_entry = (math.floor((y[1] + half) / math.pi) + 1) * math.pi - half
        else:
            theta_entry = (math.ceil((y[1] - half) / math.pi) - 1) * math.pi + half
        while True:
            bound, max_step = t_end, math.inf
            if half > 0.0:
                distance = direction * (theta_entry - y[1])
                rate = max(abs(y[6]), 1e-300)
                if distance > 2.0 * half:
                    bound = min(t_end, t_now + 0.5 * distance / rate)
                else:
                    max_step = 0.25 * half / rate
            events = self.chart_events(theta_entry, direction)
            sol, n = self.run(self.chart_rhs, (t_now, bound), y, self.atol, events, max_step)
            self.record(sol.t[:n], sol.y[:, :n])
            if sol.status < 0:
                self.fail(sol, "5-DOF equations")
            if sol.status == 1:
                if sol.t_events[0].size:
                    self.singular(float(sol.t_events[0][0]))
                return float(sol.t_events[1][0]), sol.y_events[1][0]
            if bound >= t_end:
                return t_end, None
            t_now, y = bound, sol.y[:, -1]

    def chart_rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        tau = total_torque(t, y[:10], chart_spin_axis(y), self.torque, self.torque_vector)
        qdd, u, du_dq = chart_accelerations(y, self.body, self.form, self.sequence, tau)
        if tau is None:
            return np.concatenate([y[5:10], qdd])
        return np.concatenate([y[5:10], qdd, torque_rates(u, du_dq @ y[5:10], tau)])

    def chart_events(self, theta_entry: float, direction: float) -> list:
        """The sequence's singularity and the entry into the next node window."""
        index, margin = self.singular_index, self.margin

        def singular(_t: float, yy: np.ndarray) -> float:
            return math.cos(yy[index]) - margin

        def enter_window(_t: float, yy: np.ndarray) -> float:
            return yy[1] - theta_entry

        singular.terminal = enter_window.terminal = True  # type: ignore[attr-defined]
        enter_window.direction = direction  # type: ignore[attr-defined]
        return [singular, enter_window] if self.window > 0.0 else [singular]

    def window_run(self, y, t_now):
        """Regular variables until the CoM has crossed the node window (or the end)."""
        self.counters["windows"] += 1
        t_end = float(self.t[-1])
        entry, t_entry = y[:10].copy(), t_now
        w, frame = to_window(y, self.form, self.sequence)
        # The window ends when the CoM has turned, about its orbit normal at entry, through
        # the angle to the far edge |theta - k pi| = asin(node_window) (monotone).
        half = math.asin(self.window)
        direction = 1.0 if y[6] >= 0.0 else -1.0
        node = math.pi * round(y[1] / math.pi)
        sweep = direction * (node + direction * half - y[1])
        start = (w[:3].copy(), orbit_normal(w[:3], w[5:8]))

        def to_chart(tt: float, ww: np.ndarray, fr: np.ndarray, margin: float = 0.0):
            ref = predicted_reference(entry, tt - t_entry)
            return from_window(ww, fr, self.form, self.sequence, ref, margin)

        while True:
            chart_of = functools.partial(to_chart, fr=frame)
            rhs = window_rhs(frame, self.body, self.torque, self.torque_vector, chart_of)
            events = window_events(frame, start, sweep, self.margin, self.form, self.sequence)
            sol, n = self.run(
                rhs, (t_now, t_end), w, self.atol_window, events, rtol=self.rtol_window
            )
            if n:
                chart = np.array([to_chart(sol.t[j], sol.y[:, j], frame) for j in range(n)])
                self.record(sol.t[:n], np.vstack([chart.T, sol.y[10:, :n]]))
            if sol.status < 0:
                self.fail(sol, "node window")
            if sol.status == 0:
                return t_end, None
            if sol.t_events[2].size:
                self.singular(float(sol.t_events[2][0]))
            if sol.t_events[1].size:  # the window frame's own angles near their singularity
                t_now = float(sol.t_events[1][0])
                w, frame = rebase_window(sol.y_events[1][0], frame)
                continue
            t_now = float(sol.t_events[0][0])
            w_end = sol.y_events[0][0]
            try:
                y_end = to_chart(t_now, w_end, frame, self.margin)
            except SingularityError:
                self.singular(t_now)
            return t_now, np.concatenate([y_end, w_end[10:]])

    def record(self, t: np.ndarray, y: np.ndarray) -> None:
        self.times.append(t)
        self.states.append(y)


def _metadata(run: _Run, atol: np.ndarray) -> dict[str, Any]:
    body = run.body
    return {
        "model": "rigid line of point masses on an inclined orbit (5 DOF), exact gravity",
        "form": run.form,
        "sequence": run.sequence,
        "masses": list(body.masses),
        "offsets": list(body.offsets),
        "total_mass": body.total_mass,
        "inertia": body.inertia,
        "mu": body.mu,
        "torque": run.torqued,
        "integrator": "scipy solve_ivp DOP853",
        "rtol": run.rtol,
        "atol": np.asarray(atol).tolist(),
        "singularity_margin": run.margin,
        "node_window": run.window,
    }


_DESCRIPTIONS = {
    "R": "distance of the centre of mass from Earth's centre",
    "theta": "argument of latitude of the centre of mass from the fixed node line (ECI x)",
    "iota": "inclination of the plane through the node line (ECI x) and the centre of mass",
    "psi": "in-plane tether angle",
    "alpha": "out-of-plane tether angle",
}


def _entries(body, y, form, sequence, torqued) -> dict[str, tuple]:
    states = y[:10]
    entries = {}
    for i, (name, unit) in enumerate(zip(INCLINED_STATE_NAMES, INCLINED_STATE_UNITS, strict=True)):
        base = name.removesuffix("dot")
        desc = _DESCRIPTIONS[base]
        if base in ("psi", "alpha"):
            desc = f"{desc} ({form} {sequence})"
        if name.endswith("dot"):
            frame = "relative to the LVLH frame" if form == "local" else "inertial"
            desc = f"rate of {base}" + (f", {frame}" if base in ("psi", "alpha") else "")
        entries[name] = (states[i], unit, desc, ("time",))
    r_c, v_c = inclined_com_position(states), inclined_com_velocity(states)
    h = np.cross(r_c, v_c).reshape(-1, 3)
    xyz = ("time", "xyz")
    energy = inclined_energy(body, states, form, sequence)
    momentum = inclined_angular_momentum(body, states, form, sequence).reshape(-1, 3)
    u = inclined_unit_vector(states, form, sequence).reshape(-1, 3)
    inclination = np.arctan2(np.hypot(h[:, 0], h[:, 1]), h[:, 2])
    raan = np.arctan2(h[:, 0], -h[:, 1])
    entries["energy"] = (energy, "J", "total energy T + V, exact point-mass gravity", ("time",))
    entries["angular_momentum"] = (
        momentum,
        "kg m^2/s",
        "angular momentum about Earth's centre (ECI)",
        xyz,
    )
    entries["com_position"] = (r_c.reshape(-1, 3), "m", "centre of mass position (ECI)", xyz)
    entries["u"] = (u, "1", "tether unit vector (ECI)", xyz)
    entries["orbit_inclination"] = (
        inclination,
        "rad",
        "osculating inclination of the CoM orbit",
        ("time",),
    )
    entries["orbit_raan"] = (
        raan,
        "rad",
        "osculating right ascension of the ascending node of the CoM orbit",
        ("time",),
    )
    if torqued:
        entries["work"] = (y[10], "J", "work done by the torque", ("time",))
        entries["torque_impulse"] = (
            y[11:14].T,
            "N m s",
            "time integral of the torque normal to the line (ECI)",
            xyz,
        )
    return entries
