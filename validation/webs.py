"""Spinning space-webs (thesis ch. 6) in Exudyn: radial thread tension, and which meshes
pretension by spinning.

Sources:

- a radial thread of linear density lambda and length L from the hub, with a tip mass m,
  spinning at omega carries T(r) = m omega^2 L + lambda omega^2 (L^2 - r^2) / 2 (the
  centrifugal load of everything beyond r; McKenzie 2010 ch. 6, any text on spinning
  cables). Its lumped form, the sum of omega^2 m_j r_j over the nodes beyond a segment, is
  exact for the discrete model;
- only square meshes pretension cleanly by spinning (McKenzie 2010 ch. 6): a corner load
  spreads as a radial stress, and a triangular lattice (Poisson's ratio 1/3) shortens the
  threads more than 60 deg off that direction, which go slack; the square grid (Poisson's
  ratio 0) stays taut.

Every web starts at its centrifugal equilibrium (``WebSystem(pretension=True)``) and spins
about a central body of 1e-8 of the Earth's mu, so the gravity gradient, (n/omega)^2 ~
1e-14, plays no part.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _common import run_text, torque_free_orbit

import webmbs as wm
from webmbs.plotting import compare_plot
from webmbs.validate.case import CaseResult, Context
from webmbs.web import WebSystem, square_web, triangular_web, web_from_graph

OMEGA = 1.0  # spin rate [rad/s]
SOURCE_T = "T(r) = m omega^2 L + lambda omega^2 (L^2 - r^2)/2 (McKenzie 2010, ch. 6)"


def _spin(system: WebSystem, step: float, periods: float = 1.0) -> wm.Results:
    """One or more spin periods, RK44 at ``step``, 100 samples per period."""
    period = 2 * np.pi / OMEGA
    interval = period / 100
    k = max(1, round(interval / step))
    solver = wm.SolverSettings(method="RK44", step=interval / k, output_interval=interval)
    return wm.Simulation(system, frame="inertial", solver=solver).run(duration=periods * period)


def _star(arms: int, n: int, length: float, tip: float):
    """``arms`` radial threads of ``n`` segments from a hub, tip masses at their ends."""
    angles = 2 * np.pi * np.arange(arms) / arms
    nodes = [np.zeros(3)]
    threads, tips = [], []
    for a in angles:
        prev = 0
        for k in range(1, n + 1):
            nodes.append(length * k / n * np.array([np.cos(a), np.sin(a), 0.0]))
            threads.append((prev, len(nodes) - 1))
            prev = len(nodes) - 1
        tips.append(prev)
    mesh = web_from_graph(
        np.array(nodes),
        threads,
        thread_area=np.pi / 4 * 2e-3**2,
        thread_modulus=1e9,  # a compliant cable: k = E A / l keeps the RK44 step at 0.3 ms
        thread_density=970.0,  # Dyneema
        thread_kind="radial",
        corners=tuple(tips),
        hub=0,
    )
    return mesh, tips


def _radial_tension(ctx: Context) -> list[CaseResult]:
    n, length, tip = 8, 10.0, 0.02
    mesh, _ = _star(4, n, length, tip)
    system = WebSystem(
        torque_free_orbit(),
        mesh,
        spin_rate=OMEGA,
        corner_masses=tip,
        hub_mass=1.0,
        damping_ratio=0.05,
    )
    res = _spin(system, step=3e-4)
    tension = res["tension"].values.mean(axis=0)  # mean over a spin period
    net = system.network()
    omega = system.inertial_spin_rate
    eq = system.equilibrium()
    radius = np.linalg.norm(eq.positions[:, :2], axis=1)  # stretched radii at equilibrium
    lumped = np.empty(mesh.n_threads)
    for k, (i, j) in enumerate(mesh.threads):
        outer = j if radius[j] > radius[i] else i
        arm = [q for q in range(mesh.n_nodes) if q != 0 and _same_arm(q, outer, n)]
        beyond = [q for q in arm if radius[q] >= radius[outer] - 1e-9]
        lumped[k] = omega**2 * float(np.sum(net.masses[beyond] * radius[beyond]))
    lam = float(mesh.thread_density[0] * mesh.thread_area[0])
    mid = 0.5 * (radius[mesh.threads[:, 0]] + radius[mesh.threads[:, 1]])
    big_l = float(radius.max())
    formula = tip * omega**2 * big_l + lam * omega**2 * (big_l**2 - mid**2) / 2.0
    err_lumped = float(np.max(np.abs(tension / lumped - 1.0)))
    err_formula = float(np.max(np.abs(tension / formula - 1.0)))
    # the lumped masses put lambda h/2 at the tip and at the nodes: the formula at a
    # segment's midpoint differs by lambda omega^2 h^2 / 8 (h = L/N) per segment
    h = big_l / n
    bound = lam * omega**2 * h**2 / 8.0 / float(formula.min())
    order = np.argsort(mid)
    plot = compare_plot(
        ctx.plot_path("web_radial_tension"),
        "Radial threads of a spinning star web: tension vs radius",
        [
            (mid[order], tension[order], "Exudyn (mean over a spin period)"),
            (mid[order], formula[order], "m w^2 L + lambda w^2 (L^2 - r^2)/2"),
        ],
        "radius of the segment's midpoint [m]",
        "tension [N]",
    )
    detail = (
        f"{run_text(res)}; 4 arms x {n} segments of {h:.3g} m, lambda = {lam * 1e3:.3f} g/m, "
        f"tip {tip} kg, hub 1 kg, omega = {omega:.6g} rad/s, "
        f"E A = {1e9 * mesh.thread_area[0]:.3g} N"
    )
    return [
        CaseResult(
            name="web_radial_tension_lumped",
            quantity="max |T / (omega^2 sum_beyond m_j r_j) - 1| over the radial segments",
            measured=err_lumped,
            reference=0.0,
            rel_error=err_lumped,
            tolerance=1e-4,
            source="centrifugal load beyond each segment of the lumped web (exact for it)",
            tolerance_reason="1e-4: the run starts at the equilibrium and is averaged over a "
            "spin period, so what is left is the axial breathing of the threads (damping "
            "ratio 0.05) and RK44 at 0.3 ms; the radii are the equilibrium's (stretched)",
            detail=f"{detail}; measured {err_lumped:.2e}",
            plots=(str(plot),),
        ),
        CaseResult(
            name="web_radial_tension_formula",
            quantity="max |T / T(r_mid) - 1| over the radial segments, N = 8",
            measured=err_formula,
            reference=0.0,
            rel_error=err_formula,
            tolerance=2.0 * bound + 1e-4,
            source=SOURCE_T,
            tolerance_reason=f"2 lambda omega^2 h^2 / (8 T_min) + 1e-4 = {2 * bound + 1e-4:.2e}: "
            "the lumping error of the masses (the formula at the midpoint vs the sum of the "
            "nodes beyond it), twice for margin, plus the dynamic part of the lumped check",
            detail=f"{detail}; measured {err_formula:.2e}, the lumping term alone {bound:.2e}",
        ),
    ]


def _same_arm(q: int, outer: int, n: int) -> bool:
    """Nodes 1..n are arm 0, n+1..2n arm 1, ...: is q on the arm of ``outer``?"""
    return (q - 1) // n == (outer - 1) // n


def _square_taut(ctx: Context) -> CaseResult:
    mesh = square_web(20.0, 4, material="dyneema", thread_diameter=0.5e-3)
    system = WebSystem(
        torque_free_orbit(),
        mesh,
        spin_rate=OMEGA,
        corner_masses=1.0,
        hub_mass=2.0,
        damping_ratio=0.05,
    )
    res = _spin(system, step=1e-4)
    slack = float(np.max(np.mean(res["tension"].values <= 0.0, axis=1)))
    low = float(res["tension"].values.min())
    return CaseResult(
        name="square_web_stays_taut",
        quantity="largest fraction of slack threads over a spin period, square web 4 x 4",
        measured=slack,
        reference=0.0,
        rel_error=slack,
        tolerance=0.0,
        source="only square meshes pretension cleanly by spinning (McKenzie 2010, ch. 6)",
        tolerance_reason="0: one-sided: any slack thread fails it",
        detail=f"{run_text(res)}; 20 m Dyneema 0.5 mm web, 1 kg corners, 2 kg hub, "
        f"omega {OMEGA} rad/s; smallest tension {low:.3g} N",
    )


def _triangle_slack(ctx: Context) -> CaseResult:
    mesh = triangular_web(14.0, 6, material="dyneema", thread_diameter=0.5e-3)
    system = WebSystem(
        torque_free_orbit(), mesh, spin_rate=OMEGA, corner_masses=1.0, damping_ratio=0.05
    )
    eq = system.equilibrium()
    res = _spin(system, step=1e-4, periods=0.5)
    slack = float(np.mean(np.mean(res["tension"].values <= 0.0, axis=1)))
    return CaseResult(
        name="triangular_web_has_slack_threads",
        quantity="mean fraction of slack threads over half a spin period, triangle 6 x 6",
        measured=slack,
        reference=0.0,
        rel_error=0.0 if slack > 0.0 else 1.0,
        tolerance=0.0,
        source="only square meshes pretension cleanly by spinning (McKenzie 2010, ch. 6); "
        "the triangular lattice's Poisson ratio 1/3 shortens threads > 60 deg off the radial "
        "stress from each corner",
        tolerance_reason="one-sided: passes if threads are slack, as the known result says",
        detail=f"{run_text(res)}; 14 m Furoshiki-sized triangle, 1 kg corners; the "
        f"equilibrium has {eq.slack_fraction:.1%} of its threads slack, the run {slack:.1%}",
    )


def run(ctx: Context) -> list[CaseResult]:
    return [*_radial_tension(ctx), _square_taut(ctx), _triangle_slack(ctx)]
