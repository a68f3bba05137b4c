"""Tension of hanging, spinning and massive tethers, and the axial mode, against closed forms.

Sources: Beletsky & Levin, *Dynamics of Space Tether Systems* (1993), ch. 2; Cosmo &
Lorenzini, *Tethers in Space Handbook* (1997), ch. 1 (``../shared/reference/
analytic-references.md``, "Tension" and "Lumped-mass tethers"), implemented in
:mod:`webmbs.analytic.tension`:

- hanging dumbbell: ``T = 3 n^2 L m1 m2 / (m1 + m2)`` (first order in L/R);
  :func:`~webmbs.analytic.hanging_tension_exact` keeps the exact point-mass gravity;
- spinning or librating dumbbell: tip tension ``T = m L [(psidot + n)^2 + n^2 (3 cos^2 psi - 1)]``
  with tip mass m on an arm L; a symmetric dumbbell of end masses m and span L is two such
  arms of length L/2, i.e. ``T = m_r L [...]`` with the reduced mass m_r = m/2;
- massive tether: ``T(s) = Omega^2 [m L_a + lambda (L_a^2 - s^2) / 2]`` at distance s from
  the centre of mass, L_a the arm (half length), lambda the mass per length; hanging in the
  Hill frame, ``Omega^2 = 3 n^2``;
- axial mode of an elastic hanging dumbbell: the upper root of
  ``omega^4 - (k/m + 4 n^2) omega^2 + 3 n^2 (k/m - 3 n^2) = 0`` (linearised Hill equations).

Why the lumped tether converges at second order. The chain of N segments of length
Delta = 2 L_a / N carries lambda Delta on each interior node and m + lambda Delta / 2 on each
end node. At rest in the linear Hill field the tension of a segment whose midpoint is at s is
``3 n^2`` times the sum of ``m_i s_i`` over the nodes beyond it. Give every interior node
the cell [s_i - Delta/2, s_i + Delta/2] and the end node [L_a - Delta/2, L_a]: the interior
cells tile [s, L_a - Delta/2] exactly, and on each the midpoint rule is exact for the linear
integrand lambda s. Only the end node's half cell is off: it counts
``(lambda Delta / 2) L_a`` where the integral is ``lambda (Delta / 2)(L_a - Delta / 4)``.
So every segment's tension exceeds the continuous profile by exactly
``3 n^2 lambda Delta^2 / 8``: the error is O(Delta^2) = O(N^-2), and the same at every
segment, largest relative to the smallest tension, at the outermost segment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.results.analysis import convergence_order, mean_period
from webmbs.units import deg, km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import AxialModeStart, rigid_dumbbell, run_text

BELETSKY = "Beletsky & Levin 1993, ch. 2; Cosmo & Lorenzini 1997, ch. 1 (analytic-references.md)"


def run(ctx: Context) -> list[CaseResult]:
    orbits = 0.5 if ctx.quick else 1.0
    cases = [_hanging(ctx, orbits), _spinning(ctx, orbits)]
    cases += _massive_profile(ctx, orbits)
    cases.append(_axial_frequency(ctx, orbits))
    return cases


def _orbits_axis(res: wm.Results, n: float) -> np.ndarray:
    return res.time * n / (2 * np.pi)


def _hanging(ctx: Context, orbits: float) -> CaseResult:
    m1, m2 = 1000.0, 250.0
    system = rigid_dumbbell(wm.Attitude(), masses=(m1, m2), damping_ratio=0.05)
    res = wm.Simulation(system, frame="orbital").run(orbits=orbits)
    n = system.orbit.mean_motion
    tension = res["tension"].values[:, 0]
    length = float(np.mean(res["span"].values))
    reference = analytic.hanging_tension(n, length, m1, m2)
    exact = analytic.hanging_tension_exact(
        system.orbit.mu, system.orbit.semi_major_axis, m1, m2, length
    )
    measured = float(np.mean(tension))
    x = _orbits_axis(res, n)
    plot = compare_plot(
        ctx.plot_path("hanging_tension"),
        "Hanging dumbbell (1000 kg below, 250 kg above, 1 km): tension",
        [
            (x, tension, "Exudyn"),
            (x, np.full_like(x, reference), "3 n^2 L m1 m2 / (m1 + m2)"),
            (x, np.full_like(x, exact), "exact point-mass gravity"),
        ],
        "time [orbits]",
        "tension [N]",
        error=(x, tension / reference - 1.0, "T / T_first-order - 1"),
    )
    return CaseResult(
        name="hanging_tension",
        quantity="mean tension of a radial (psi = 0) dumbbell, m1 = 1000 kg, m2 = 250 kg",
        measured=measured,
        reference=reference,
        unit="N",
        tolerance=1e-3,
        source=BELETSKY + "; webmbs.analytic.hanging_tension",
        tolerance_reason="0.1 %: the formula is first order in L/R = 1.5e-4; for unequal "
        "masses the exact point-mass gravity differs by (m2 - m1)/(m1 + m2) L/R = -8.9e-5 "
        "(analytic.hanging_tension_exact); the tether is rigid to 1e-7 (E A = 1e7 N) and "
        "starts prestretched at its equilibrium",
        detail=f"{run_text(res)}, {orbits:g} orbit, damping ratio 0.05; L = span = "
        f"{length:.7f} m; exact-gravity tension {exact:.7g} N (measured / exact - 1 = "
        f"{measured / exact - 1:.2e}, first-order / exact - 1 = {reference / exact - 1:.2e}); "
        f"sample std {np.std(tension):.2e} N",
        plots=(str(plot),),
    )


def _spinning(ctx: Context, orbits: float) -> CaseResult:
    m = 500.0
    orbit = wm.Orbit.circular(altitude=400 * km)
    n = orbit.mean_motion
    system = rigid_dumbbell(wm.Attitude(psi_rate=20 * n), masses=(m, m), orbit=orbit)
    res = wm.Simulation(system, frame="orbital", samples_per_orbit=1000).run(orbits=orbits)
    tension = res["tension"].values[:, 0]
    psi, psi_rate, span = res["psi"].values, res["psi_rate"].values, res["span"].values
    formula = analytic.tip_tension(m, 0.5, psi, psi_rate, n) * span  # arm L/2, tip mass m
    err = np.abs(tension - formula) / formula
    x = _orbits_axis(res, n)
    plot = compare_plot(
        ctx.plot_path("spinning_tension"),
        "Spinning dumbbell (psidot = 20 n): tension vs tip-tension formula",
        [(x, tension, "Exudyn"), (x, formula, "m (L/2) [(psidot+n)^2 + n^2 (3cos^2 psi - 1)]")],
        "time [orbits]",
        "tension [N]",
        error=(x, err, "|relative error|"),
    )
    return CaseResult(
        name="spinning_tension",
        quantity="max over samples |T_exudyn - T_formula| / T_formula, spin 20 n relative to LVLH",
        measured=float(err.max()),
        reference=0.0,
        rel_error=float(err.max()),
        tolerance=2e-5,
        source=BELETSKY + ": tip tension m L [(psidot + n)^2 + n^2 (3 cos^2 psi - 1)], "
        "webmbs.analytic.tip_tension with arm L/2 and tip mass m, evaluated with the measured "
        "psi, psi_rate and span at each sample",
        tolerance_reason="2e-5: the formula is exact for a rigid symmetric dumbbell up to "
        "(L/R)^2 = 2e-8 (the O(L/R) gravity term cancels for equal masses); the dynamic axial "
        "response to the 40 n gravity-gradient load is (40 n / omega_axial)^2 = 5e-5 of a "
        "0.7 % load ripple (4e-7); what remains is generalised-alpha's error on the stiff, "
        "quasi-static spring force (h omega_axial = 3.5): a smooth part that shrinks about "
        "linearly with h (4.3e-6, 1.4e-6, 6e-7 at h = T/5000, T/10000, T/20000) and a "
        "step-to-step oscillation of the damped high-frequency mode, up to 9.5e-6 at "
        "h = T/10000 when every step is sampled; 2e-5 is twice that worst level",
        detail=f"{run_text(res)}, {orbits:g} orbit, symmetric 2 x {m:g} kg, 1 km, E A = 1e7 N; "
        f"mean tension {np.mean(tension):.6g} N, gravity-gradient ripple "
        f"{np.ptp(formula):.3g} N; mean |error| {np.mean(err):.2e}",
        plots=(str(plot),),
    )


@dataclass(frozen=True)
class _MassiveSweep:
    """The hanging massive tether at each number of segments: the settled profiles, the
    errors against the parabola [N] and relative, the derived relative error, the
    sample-to-sample spread, and the run text of the last run."""

    sizes: list[int]
    profiles: list[tuple[np.ndarray, np.ndarray]]
    abs_err: list[float]
    rel_err: list[float]
    predicted: list[float]
    spreads: list[float]
    steps: str


def _massive_sweep(orbit: wm.Orbit, orbits: float, sizes: list[int]) -> _MassiveSweep:
    """Run the hanging tether (L = 2 km, lambda = 0.1 kg/m, 100 kg ends, E A = 1e6 N) in the
    Hill frame at each number of segments in ``sizes``."""
    length, lam, m_end, ea = 2 * km, 0.1, 100.0, 1e6
    n = orbit.mean_motion
    arm = length / 2
    profiles, abs_err, rel_err, predicted, spreads = [], [], [], [], []
    steps = ""
    for N in sizes:
        tether = wm.Tether(
            length=length,
            axial_stiffness=ea,
            mass_per_length=lam,
            n_segments=N,
            damping_ratio=0.3,
        )
        system = wm.TetherSystem(
            orbit=orbit,
            tether=tether,
            end_a=wm.PointMass(m_end, "lower"),
            end_b=wm.PointMass(m_end, "upper"),
            attitude=wm.Attitude(prestretch=False),
        )
        res = wm.Simulation(system, frame="hill", samples_per_orbit=1000).run(orbits=orbits)
        steps = run_text(res)
        settled = res.time >= res.time[-1] / 3  # after the axial transient (e-folds in < 30 s)
        tension = res["tension"].values[settled].mean(axis=0)
        delta = length / N
        s_mid = np.abs(-arm + delta * (np.arange(N) + 0.5))
        ref = analytic.massive_tension_profile(s_mid, 3 * n * n, m_end, arm, lam)
        profiles.append((-arm + delta * (np.arange(N) + 0.5), tension))
        abs_err.append(float(np.max(np.abs(tension - ref))))
        rel_err.append(float(np.max(np.abs(tension - ref) / ref)))
        predicted.append(float(np.max(3 * n * n * lam * delta**2 / 8 / ref)))
        spreads.append(float(np.max(res["tension"].values[settled].std(axis=0) / ref)))
    return _MassiveSweep(sizes, profiles, abs_err, rel_err, predicted, spreads, steps)


def _massive_profile(ctx: Context, orbits: float) -> list[CaseResult]:
    length, lam, m_end = 2 * km, 0.1, 100.0
    orbit = wm.Orbit.circular(altitude=400 * km)
    n = orbit.mean_motion
    arm = length / 2
    sizes = [4, 8, 16, 32]
    sweep = _massive_sweep(orbit, orbits, sizes)
    profiles, abs_err, rel_err, predicted = (
        sweep.profiles,
        sweep.abs_err,
        sweep.rel_err,
        sweep.predicted,
    )
    s_fine = np.linspace(-arm, arm, 201)
    parabola = analytic.massive_tension_profile(np.abs(s_fine), 3 * n * n, m_end, arm, lam)
    curves = [(s_fine, parabola, "3 n^2 [m L_a + lambda (L_a^2 - s^2)/2]")]
    curves += [(s, t, f"Exudyn N = {N}") for N, (s, t) in zip(sizes, profiles, strict=True)]
    plot_profile = compare_plot(
        ctx.plot_path("massive_tension_profile"),
        "Hanging massive tether (Hill frame): segment tension vs parabola",
        curves,
        "s from the centre of mass [m]",
        "tension [N]",
    )
    order = convergence_order(np.array([length / N for N in sizes]), np.array(abs_err))
    log_n = np.log10(sizes)
    plot_order = compare_plot(
        ctx.plot_path("massive_tension_convergence"),
        f"Lumped tether: max tension error vs N (order of the abs. error {order:.3f})",
        [
            (log_n, np.log10(rel_err), "Exudyn: max |T - T(s)| / T(s)"),
            (log_n, np.log10(predicted), "3 n^2 lambda Delta^2 / 8 / T(s) (derived)"),
        ],
        "log10 N",
        "log10 max relative error",
    )
    return _massive_cases(sweep, orbits, order, (str(plot_profile), str(plot_order)))


def _massive_cases(
    sweep: _MassiveSweep, orbits: float, order: float, plots: tuple[str, str]
) -> list[CaseResult]:
    """The finest profile's error and the observed convergence order of the sweep."""
    sizes, abs_err, rel_err, predicted, spreads = (
        sweep.sizes,
        sweep.abs_err,
        sweep.rel_err,
        sweep.predicted,
        sweep.spreads,
    )
    table = ", ".join(
        f"N={N}: {e:.4e} (derived {p:.4e})"
        for N, e, p in zip(sizes, rel_err, predicted, strict=True)
    )
    common = (
        f"{sweep.steps}, {orbits:g} orbit from rest length (prestretch=False), damping ratio "
        f"0.3, tension averaged over the last 2/3 of the run; L = 2 km, lambda = 0.1 kg/m, end "
        f"masses 100 kg, E A = 1e6 N (root strain 6e-7)"
    )
    finest = CaseResult(
        name="massive_tension_profile",
        quantity=f"max over segments |T - T(s)| / T(s) at N = {sizes[-1]}",
        measured=rel_err[-1],
        reference=0.0,
        rel_error=rel_err[-1],
        tolerance=1e-3,
        source=BELETSKY + ": T(s) = Omega^2 [m L + lambda (L^2 - s^2)/2], "
        "webmbs.analytic.massive_tension_profile at each segment's midpoint, Omega^2 = 3 n^2",
        tolerance_reason="1e-3: the lumped-mass discretisation error is 3 n^2 lambda "
        f"Delta^2 / 8 (derived in the module docstring), {predicted[-1]:.2e} of the outermost "
        "tension at N = 32; the Hill field is the linear one the parabola assumes, stretch "
        "changes the geometry by < 1e-6, and the residual sample-to-sample tension spread "
        f"(max std {spreads[-1]:.1e}) is averaged over ~600 samples",
        detail=f"{common}; {table}; max sample std / T at N=32: {spreads[-1]:.2e}",
        plots=(plots[0],),
    )
    order_case = CaseResult(
        name="massive_tension_convergence_order",
        quantity="observed convergence order of the max tension error, N = 4, 8, 16, 32",
        measured=order,
        reference=2.0,
        tolerance=0.02,
        source="lumped-mass discretisation: every segment errs by 3 n^2 lambda Delta^2 / 8 "
        "(module docstring derivation), order 2; webmbs.results.analysis.convergence_order "
        "(least-squares slope of log error vs log Delta)",
        tolerance_reason="2 %: the absolute error is exactly 3 n^2 lambda Delta^2 / 8 at every "
        "segment, so the slope of the max absolute error is 2 up to the averaged tension "
        "spread (< 1 % of the finest error) and the stretch (< 1e-3 of it); a first-order "
        "scheme would give 1, lumping without the half end cells would give 1",
        detail=f"{common}; max absolute errors "
        + ", ".join(f"{e:.4e} N" for e in abs_err)
        + f"; relative: {table}",
        plots=(plots[1],),
    )
    return [finest, order_case]


def _axial_frequency(ctx: Context, orbits: float) -> CaseResult:
    m = 500.0
    reduced = m / 2
    orbit = wm.Orbit.circular(altitude=400 * km)
    n = orbit.mean_motion
    k = 100.0 * n * n * reduced  # k/m = 100 n^2: an axial period of about T/10
    system = rigid_dumbbell(wm.Attitude(), masses=(m, m), axial_stiffness=k * 1 * km, orbit=orbit)
    modes = analytic.elastic_dumbbell_frequencies(k, reduced, n)
    model = AxialModeStart(system, amplitude=1e-4, frequency=modes.high)
    step = orbit.period / 2000
    solver = wm.SolverSettings(method="RK44", step=step, output_interval=2 * step)
    res = wm.Simulation(model, frame="orbital", solver=solver).run(orbits=orbits)
    tension = res["tension"].values[:, 0]
    measured = mean_period(res.time, tension)
    reference = 2 * np.pi / modes.high
    uncoupled = 2 * np.pi / np.sqrt(k / reduced + n * n)
    x = _orbits_axis(res, n)
    plot = compare_plot(
        ctx.plot_path("elastic_dumbbell_axial_frequency"),
        f"Axial mode of a hanging elastic dumbbell: period {measured:.4f} s "
        f"(coupled root {reference:.4f} s)",
        [(x, tension, "Exudyn tension")],
        "time [orbits]",
        "tension [N]",
    )
    return CaseResult(
        name="elastic_dumbbell_axial_frequency",
        quantity="period of the tension oscillation of the axial mode, k/m = 100 n^2",
        measured=measured,
        reference=reference,
        unit="s",
        tolerance=1e-5,
        source=BELETSKY + ": omega^4 - (k/m + 4 n^2) omega^2 + 3 n^2 (k/m - 3 n^2) = 0, upper "
        "root (webmbs.analytic.elastic_dumbbell_frequencies)",
        tolerance_reason="1e-5: the quartic is exact for the linearised Hill equations of an "
        "elastic dumbbell; exact gravity changes the 3 n^2 gradient by (L/R)^2 for equal "
        "masses, the amplitude is 1e-4 of the span, RK44's phase error at h omega = 0.03 is "
        "(h omega)^4 / 120 = 8e-9, and the start on the mode's eigenvector leaves no low "
        "(pitch) mode to bias the zero crossings; 1e-5 sits well below the 6e-4 gap to the "
        "uncoupled estimate sqrt(k/m + n^2) and the 5.6e-3 gap to sqrt(k/m)",
        detail=f"{run_text(res)}, {orbits:g} orbit; symmetric 2 x {m:g} kg, 1 km, "
        f"E A = {k * 1e3:.4g} N (static strain 3 %), started on the axial eigenvector with "
        f"1e-4 extra stretch; uncoupled estimate 2 pi / sqrt(k/m + n^2) = {uncoupled:.6g} s "
        f"({uncoupled / reference - 1:+.2e}), 2 pi / sqrt(k/m) = "
        f"{2 * np.pi / np.sqrt(k / reduced):.6g} s; tension {tension.min():.5g} to "
        f"{tension.max():.5g} N; max |psi| {np.abs(res['psi'].values).max() / deg:.2e} deg",
        plots=(str(plot),),
    )
