"""One librating dumbbell in the inertial, orbital and Hill formulations.

Source of the expectations: the three formulations of :mod:`webmbs.engine` (Earth-centred
inertial with exact gravity; a frame rotating at n with exact gravity plus centrifugal and
Coriolis terms; the linearised Hill/Clohessy-Wiltshire field 3 n^2 x, -n^2 z) describe the
same physics up to the Hill linearisation. The size of that linearisation comes from the
planar Lagrangian with exact point-mass gravity (:mod:`webmbs.analytic.planar`) against the
linear-gradient pitch equation (:func:`webmbs.analytic.integrate_pitch`), Beletsky & Levin
(1993) ch. 2 (``../shared/reference/analytic-references.md``):

    V = -mu sum_i m_i / |R + s_i u|
      = -mu M / R - mu I (3 cos^2 psi - 1) / (2 R^3) + O(sum_i m_i s_i^3 / R^4) + ...

The Hill field keeps only the quadrupole (the first two terms). The octupole is proportional
to sum m_i s_i^3, i.e. to (m1 - m2) L^3: it vanishes for a symmetric dumbbell, which then
differs from Hill by (L/R)^2 only, while an unequal one differs at O(L/R).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.units import deg
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from ._common import rigid_dumbbell, rigid_line_of, rk44_on_grid, run_text

PSI0 = 10 * deg
ENGINE = "webmbs.engine: the inertial, orbital and hill formulations of the same network"


def _three_frames(system: wm.TetherSystem, orbits: float) -> dict[str, wm.Results]:
    """Runs in the three frames with common sample times (RK44 step made to divide the
    implicit runs' output interval)."""
    out = {f: wm.Simulation(system, frame=f).run(orbits=orbits) for f in ("orbital", "hill")}
    interval = out["orbital"].metadata["solver"]["output_interval"]
    default = wm.Simulation(system, frame="inertial").solver
    solver = rk44_on_grid(default.step, interval)
    out["inertial"] = wm.Simulation(system, frame="inertial", solver=solver).run(orbits=orbits)
    return out


def _planar_minus_linear(system: wm.TetherSystem, t: np.ndarray) -> np.ndarray:
    """psi of the exact-gravity planar Lagrangian minus psi of the linear pitch equation."""
    body = rigid_line_of(system)
    y0 = analytic.circular_orbit_state(body, system.orbit.semi_major_axis, psi0=PSI0)
    exact = analytic.integrate_planar(body, y0, t)["psi"].values
    linear = analytic.integrate_pitch(system.orbit.mean_motion, PSI0, 0.0, t)["psi"].values
    return exact - linear


def run(ctx: Context) -> list[CaseResult]:
    orbits = 1.0 if ctx.quick else 3.0
    system = rigid_dumbbell(wm.Attitude(psi=PSI0))
    res = _three_frames(system, orbits)
    t = res["orbital"].time
    if not all(np.allclose(r.time, t, rtol=0, atol=1e-6) for r in res.values()):
        raise wm.SimulationError("the three runs do not share their sample times")
    psi = {f: r["psi"].values for f, r in res.items()}
    amplitude = float(np.max(np.abs(psi["orbital"])))
    x = t / system.orbit.period
    common = f"symmetric 2 x 500 kg, 1 km, E A = 1e7 N, undamped, psi0 = 10 deg, {orbits:g} orbits"
    predicted_sym = _planar_minus_linear(system, t)

    cases = []
    d_io = np.abs(psi["inertial"] - psi["orbital"])
    cases.append(
        CaseResult(
            name="frames_psi_inertial_vs_orbital",
            quantity="max |psi_inertial - psi_orbital| / amplitude",
            measured=float(d_io.max() / amplitude),
            reference=0.0,
            rel_error=float(d_io.max() / amplitude),
            tolerance=1e-4,
            source=ENGINE + " (both exact point-mass gravity)",
            tolerance_reason="1e-4: the two runs solve the same equations; generalised-alpha at "
            "h = T/10000 errs by O(h^2) in the libration phase (1.6e-5 of the amplitude "
            "against the exact planar Lagrangian over 3 orbits), RK44 at 0.079 s by 2e-6",
            detail=f"{run_text(res['inertial'])} vs {run_text(res['orbital'])}; {common}",
            plots=(
                str(
                    compare_plot(
                        ctx.plot_path("frames_psi_inertial_vs_orbital"),
                        "psi(t) in the inertial and orbital frames",
                        [
                            (x, psi["inertial"] / deg, "inertial (RK44)"),
                            (x, psi["orbital"] / deg, "orbital (generalised-alpha)"),
                        ],
                        "time [orbits]",
                        "psi [deg]",
                        error=(x, d_io / deg, "|difference| [deg]"),
                    )
                ),
            ),
        )
    )

    cases.append(_hill_vs_orbital(ctx, res, amplitude, x, predicted_sym, common))
    cases.append(_asymmetric_hill(ctx, orbits))
    cases.append(_tension_case(ctx, system, res, orbits, common))
    return cases


def _hill_vs_orbital(
    ctx: Context,
    res: dict[str, wm.Results],
    amplitude: float,
    x: np.ndarray,
    predicted_sym: np.ndarray,
    common: str,
) -> CaseResult:
    """psi in the Hill frame against the orbital frame: the linearised gravity's effect."""
    psi = {f: r["psi"].values for f, r in res.items()}
    d_ho = np.abs(psi["hill"] - psi["orbital"])
    return CaseResult(
        name="frames_psi_hill_vs_orbital",
        quantity="max |psi_hill - psi_orbital| / amplitude, symmetric dumbbell",
        measured=float(d_ho.max() / amplitude),
        reference=0.0,
        rel_error=float(d_ho.max() / amplitude),
        tolerance=1e-5,
        source=ENGINE + "; size of the linearisation from webmbs.analytic.integrate_planar "
        "(exact gravity) minus integrate_pitch (linear gradient)",
        tolerance_reason="1e-5: Hill drops the gravity beyond the quadrupole; for equal "
        "masses the O(L/R) octupole vanishes and the difference is O((L/R)^2), "
        f"{np.max(np.abs(predicted_sym)) / amplitude:.2e} of the amplitude by the analytic "
        "pair; both runs take the same generalised-alpha steps, so their integrator errors "
        "nearly cancel",
        detail=f"{run_text(res['hill'])} and {run_text(res['orbital'])}; {common}; "
        f"analytic exact - linear: {np.max(np.abs(predicted_sym)) / amplitude:.3e}",
        plots=(
            str(
                compare_plot(
                    ctx.plot_path("frames_psi_hill_vs_orbital"),
                    "psi_hill - psi_orbital, symmetric dumbbell",
                    [
                        (x, (psi["hill"] - psi["orbital"]) / deg, "Exudyn: hill - orbital"),
                        (x, -predicted_sym / deg, "analytic: linear - exact gravity"),
                    ],
                    "time [orbits]",
                    "difference [deg]",
                )
            ),
        ),
    )


def _asymmetric_hill(ctx: Context, orbits: float) -> CaseResult:
    """The O(L/R) octupole effect of unequal masses, Hill vs orbital, against its prediction."""
    system = rigid_dumbbell(wm.Attitude(psi=PSI0), masses=(1000.0, 250.0))
    runs = {f: wm.Simulation(system, frame=f).run(orbits=orbits) for f in ("orbital", "hill")}
    t = runs["orbital"].time
    diff = runs["hill"]["psi"].values - runs["orbital"]["psi"].values
    amplitude = float(np.max(np.abs(runs["orbital"]["psi"].values)))
    predicted = -_planar_minus_linear(system, t)
    measured = float(np.max(np.abs(diff)) / amplitude)
    reference = float(np.max(np.abs(predicted)) / amplitude)
    x = t / system.orbit.period
    plot = compare_plot(
        ctx.plot_path("frames_hill_vs_orbital_unequal_masses"),
        "psi_hill - psi_orbital, 1000 kg / 250 kg dumbbell (O(L/R) octupole)",
        [
            (x, diff / deg, "Exudyn: hill - orbital"),
            (x, predicted / deg, "analytic: linear - exact"),
        ],
        "time [orbits]",
        "difference [deg]",
        error=(x, np.abs(diff - predicted) / deg, "|Exudyn - analytic| [deg]"),
    )
    return CaseResult(
        name="frames_hill_vs_orbital_unequal_masses",
        quantity="max |psi_hill - psi_orbital| / amplitude, m1 = 1000 kg, m2 = 250 kg",
        measured=measured,
        reference=reference,
        tolerance=1e-3,
        source="octupole of the exact point-mass gravity, O(L/R) for unequal masses: "
        "webmbs.analytic.integrate_pitch (linear gradient) minus integrate_planar (exact)",
        tolerance_reason="0.1 % of the effect: the Hill-minus-orbital difference is the "
        "linearisation alone, which the analytic pair reproduces; the integrator errors of the "
        "two same-step generalised-alpha runs nearly cancel: 7e-6 of the difference itself "
        "(measured; where each run's modified Newton stops within its tolerance, 5e-8 when "
        "both took a fresh Jacobian at every output sample)",
        detail=f"{run_text(runs['hill'])} and {run_text(runs['orbital'])}; 1 km, E A = 1e7 N, "
        f"psi0 = 10 deg, {orbits:g} orbits; max |Exudyn - analytic difference| "
        f"{np.max(np.abs(diff - predicted)) / amplitude:.2e} of the amplitude",
        plots=(str(plot),),
    )


def _tip_formula(res: wm.Results, n: float) -> np.ndarray:
    """m (L/2) [(psidot + n)^2 + n^2 (3 cos^2 psi - 1)] with the measured span L."""
    return (
        analytic.tip_tension(500.0, 0.5, res["psi"].values, res["psi_rate"].values, n)
        * res["span"].values
    )


def _tension_case(
    ctx: Context, system: wm.TetherSystem, res: dict[str, wm.Results], orbits: float, common: str
) -> CaseResult:
    """Tension agreement of the two exact formulations, on a tether with axial damping.

    The undamped dumbbell of the psi checks is not used for the tension: in ECI the rounding
    of the 7e6 m coordinates (ulp 9.3e-10 m against a 9.6e-5 m stretch) kicks its undamped
    axial mode every step, and the mode's amplitude grows as a random walk (measured at h/4:
    1.6e-2, 2.2e-2, 2.7e-2 of the tension after 1, 2, 3 orbits, ratios sqrt(1:2:3)), while
    the orbital frame (coordinates of 1e3 m) stays at 8e-5. That is a property of the
    inertial formulation, reported in the detail; any real tether damps the mode.
    """
    n = system.orbit.mean_motion
    undamped = {f: r["tension"].values[:, 0] for f, r in res.items()}
    undamped_rel = np.abs(undamped["inertial"] - undamped["orbital"]) / undamped["orbital"]
    damped = rigid_dumbbell(wm.Attitude(psi=PSI0), damping_ratio=0.05)
    orbital = wm.Simulation(damped, frame="orbital")
    solver = rk44_on_grid(
        wm.Simulation(damped, frame="inertial").solver.step, orbital.solver.output_interval
    )
    runs = {
        "inertial": wm.Simulation(damped, frame="inertial", solver=solver).run(orbits=orbits),
        "orbital": orbital.run(orbits=orbits),
    }
    tension = {f: r["tension"].values[:, 0] for f, r in runs.items()}
    rel = np.abs(tension["inertial"] - tension["orbital"]) / tension["orbital"]
    own = {f: float(np.max(np.abs(tension[f] / _tip_formula(r, n) - 1))) for f, r in runs.items()}
    x = runs["orbital"].time / system.orbit.period
    plot = compare_plot(
        ctx.plot_path("frames_tension_inertial_vs_orbital"),
        "Tension of the librating dumbbell (damping ratio 0.05): inertial vs orbital frame",
        [
            (x, tension["inertial"], "inertial (RK44)"),
            (x, tension["orbital"], "orbital (gen.-alpha)"),
        ],
        "time [orbits]",
        "tension [N]",
        error=(x, rel, "|T_inertial / T_orbital - 1|"),
    )
    return CaseResult(
        name="frames_tension_inertial_vs_orbital",
        quantity="max |T_inertial - T_orbital| / T_orbital, axial damping ratio 0.05",
        measured=float(rel.max()),
        reference=0.0,
        rel_error=float(rel.max()),
        tolerance=1e-3,
        source=ENGINE
        + "; tensions from webmbs.results.outputs, and each frame against the tip-tension "
        "formula m (L/2) [(psidot + n)^2 + n^2 (3 cos^2 psi - 1)] (detail)",
        tolerance_reason="1e-3: RK44's tension error at the default h omega_axial = 0.5 in "
        "ECI is up to 1e-3 (tools/integrator_study.py); generalised-alpha's is 2e-5 "
        "(spinning_tension)",
        detail=f"{run_text(runs['inertial'])} vs {run_text(runs['orbital'])}; {common}; "
        f"against the tip-tension formula: inertial {own['inertial']:.2e}, orbital "
        f"{own['orbital']:.2e}. Undamped (the psi runs above): {undamped_rel.max():.2e}, the "
        "ECI round-off random walk of the undamped axial mode (see the module source)",
        plots=(str(plot),),
    )
