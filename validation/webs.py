"""Spinning space-webs (thesis ch. 6) in Exudyn: radial thread tension, which meshes
pretension by spinning, robots and a motor-driven hub conserving angular momentum, mesh
convergence.

Sources:

- a radial thread of linear density lambda and length L from the hub, with a tip mass m,
  spinning at omega carries T(r) = m omega^2 L + lambda omega^2 (L^2 - r^2) / 2 (the
  centrifugal load of everything beyond r; McKenzie 2010 ch. 6, any text on spinning
  cables). Its lumped form, the sum of omega^2 m_j r_j over the nodes beyond a segment, is
  exact for the discrete model;
- only square meshes pretension cleanly by spinning (McKenzie 2010 ch. 6): a corner load
  spreads as a radial stress, and a triangular lattice (Poisson's ratio 1/3) shortens the
  threads more than 60 deg off that direction, which go slack; the square grid (Poisson's
  ratio 0) stays taut;
- with no external torque the angular momentum about the centre of mass is constant, so
  robots crawling on a spinning web leave H unchanged, and a robot crawling radially slows
  the spin as I(t) omega(t) = const (analytic-references.md, "Spinning webs and crawlers");
- the threads crossing a line through the hub balance the centrifugal load of the part of
  the web beyond it, omega^2 sum m_i x_i (a free body of the equilibrium): the measure of
  the spin tension that converges as the mesh is refined, unlike the corner's stress.

Every web starts at its centrifugal equilibrium (``WebSystem(pretension=True)``) and spins
about a central body of 1e-8 of the Earth's mu, so the gravity gradient, (n/omega)^2 ~
1e-14, plays no part.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.catalogue.materials import Material
from webmbs.model.robots import Robot, RobotPath, with_robots
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot
from webmbs.web import (
    WebSystem,
    centrifugal_equilibrium,
    graph_route,
    square_web,
    triangular_web,
    web_from_graph,
)

from ._common import run_text, torque_free_orbit

OMEGA = 1.0  # spin rate [rad/s]
SOURCE_T = "T(r) = m omega^2 L + lambda omega^2 (L^2 - r^2)/2 (McKenzie 2010, ch. 6)"
SOURCE_H = (
    "no external torque: angular momentum about the centre of mass is constant "
    "(analytic-references.md, 'Spinning webs and crawlers')"
)

# the compliant cable of _star (E = 1e9 Pa, Dyneema's density): k = E A / l keeps the RK44
# step in milliseconds, so webs with robots (a mass matrix rebuilt every step) stay cheap
COMPLIANT = Material(
    "compliant cable (validation)",
    density=970.0,
    youngs_modulus=1e9,
    ultimate_strength=5e8,
    source="made up for the validation cases: E = 1e9 Pa, the density of Dyneema",
)


def _spin(system: WebSystem, step: float, periods: float = 1.0) -> wm.Results:
    """One or more spin periods, RK44 at ``step``, 100 samples per period."""
    period = 2 * np.pi / OMEGA
    interval = period / 100
    k = max(1, round(interval / step))
    solver = wm.SolverSettings(method="RK44", step=interval / k, output_interval=interval)
    return wm.Simulation(system, frame="inertial", solver=solver).run(duration=periods * period)


def _star(arms: int, n: int, length: float, tip: float, *, rim: bool = False):
    """``arms`` radial threads of ``n`` segments from a hub, tip masses at their ends;
    ``rim``: threads joining neighbouring tips too (a wheel)."""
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
    kinds = ["radial"] * len(threads)
    if rim:
        threads += [(tips[k], tips[(k + 1) % arms]) for k in range(arms)]
        kinds += ["mesh"] * arms
    mesh = web_from_graph(
        np.array(nodes),
        threads,
        thread_area=np.pi / 4 * 2e-3**2,
        thread_modulus=COMPLIANT.youngs_modulus,  # k = E A / l keeps the RK44 step at 0.3 ms
        thread_density=COMPLIANT.density,
        thread_kind=kinds,
        corners=tuple(tips),
        hub=0,
    )
    return mesh, tips


def _free_web(mesh, corner_masses: float = 1.0, hub_mass: float = 2.0) -> WebSystem:
    """``mesh`` spinning at OMEGA about a torque-free centre, corner and hub masses [kg]."""
    return WebSystem(
        torque_free_orbit(),
        mesh,
        spin_rate=OMEGA,
        corner_masses=corner_masses,
        hub_mass=hub_mass,
        damping_ratio=0.05,
    )


def _radial_tension(ctx: Context) -> list[CaseResult]:
    n, length, tip = 8, 10.0, 0.02
    mesh, _ = _star(4, n, length, tip)
    system = _free_web(mesh, corner_masses=tip, hub_mass=1.0)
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
    system = _free_web(mesh)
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


# -- robots: angular momentum, I omega = const -----------------------------------------------


def _spin_momentum(res: wm.Results, masses: np.ndarray, robots: list[Robot]) -> np.ndarray:
    """Angular momentum about the centre of mass of the nodes *and* the robots, (nt, 3)
    [kg m^2/s], from the run's states (r - r_cm) x m (v - v_cm); the com series include the
    robots. (WebSystem's ``spin_angular_momentum`` series sums the nodes only.)"""
    c, cv = res["com_position"].values, res["com_velocity"].values
    rel = res["position"].values - c[:, None]
    rel_v = res["velocity"].values - cv[:, None]
    h = np.einsum("n,tnk->tk", masses, np.cross(rel, rel_v))
    for robot in robots:
        rr = res[f"robot_position_{robot.name}"].values - c
        vr = res[f"robot_velocity_{robot.name}"].values - cv
        h = h + robot.mass * np.cross(rr, vr)
    return h


def _ramp_corners(profile) -> list[tuple[float, float]]:
    """(time [s], |jump of s''| [m/s^2]) of a finite-acceleration crawl without a stop
    time: the start, the end of the ramp, the start of braking and the halt (a triangular
    profile turns from +a to -a at its top)."""
    a, start, halt = profile.acceleration, profile.start, profile.halt_time
    if profile.speed**2 / a >= profile.total:
        return [(start, a), (start + np.sqrt(profile.total / a), 2.0 * a), (halt, a)]
    ramp = profile.speed / a
    return [(start, a), (start + ramp, a), (halt - ramp, a), (halt, a)]


def _crawl_event_bound(res: wm.Results, network, robots: list[Robot], step: float):
    """Estimate [kg m^2/s] of the angular momentum the engine's first-order handling of the
    crawl's events can leave, and the number of events.

    The robot engine (webmbs.engine.robots) holds the robot's path segment, fraction and
    crawl rates at the step's midpoint over each step, and spreads the impulse -m du of a
    jump of the crawl velocity (du = s' (e_out - e_in) at a path node) over the step. Where
    the robot passes node k at t_e inside a step [t, t + h], the held segment is the wrong
    one for a time d < h/2, and its transport term ``2 xi' (v_b - v_a)`` takes the velocity
    gradient G = (v_b - v_a) / l of the other segment: the momentum is off by
    m s' d (G_in - G_out) at r_k (the linear-momentum balance of the step to first order in
    h); and the spread impulse acts at r_k(t + h/2) instead of r_k(t_e), h/2 - d away:
    (h/2 - d) v_k x m du. Together at most (h/2) max(m s' |G_in - G_out| r_k, m |v_k| |du|).
    Where s'' jumps by da (the ramps' corners) the held s'' is wrong for up to h/2:
    m da h/2 at the robot's radius. G, v_k and the directions are taken from the samples
    at and just after the crossing (the largest), s' bounded by the cruise speed.
    """
    c, cv = res["com_position"].values, res["com_velocity"].values
    rel = res["position"].values - c[:, None]
    rel_v = res["velocity"].values - cv[:, None]
    total, events = 0.0, 0
    for robot in robots:
        path = RobotPath.of(robot, network)
        steps = path.sample(res.time)["step"]
        for j in np.flatnonzero(np.diff(steps) != 0):
            for p in range(int(steps[j]) + 1, int(steps[j + 1]) + 1):
                a, k, b = path.nodes[p - 1], path.nodes[p], path.nodes[p + 1]
                worst = 0.0
                for i in range(j, min(j + 3, len(res.time))):
                    l_in = np.linalg.norm(rel[i, k] - rel[i, a])
                    l_out = np.linalg.norm(rel[i, b] - rel[i, k])
                    g_jump = (rel_v[i, b] - rel_v[i, k]) / l_out
                    g_jump -= (rel_v[i, k] - rel_v[i, a]) / l_in
                    e_jump = (rel[i, b] - rel[i, k]) / l_out - (rel[i, k] - rel[i, a]) / l_in
                    transport = np.linalg.norm(g_jump) * np.linalg.norm(rel[i, k])
                    impulse = np.linalg.norm(rel_v[i, k]) * np.linalg.norm(e_jump)
                    worst = max(worst, float(transport), float(impulse))
                total += robot.mass * robot.speed * 0.5 * step * worst
                events += 1
        where = res[f"robot_position_{robot.name}"].values - c
        for t_event, da in _ramp_corners(path.profile):
            if t_event > res.time[-1]:
                continue
            i = int(np.clip(np.searchsorted(res.time, t_event), 1, len(res.time) - 1))
            radius = float(np.linalg.norm(where[i - 1 : i + 1], axis=1).max())
            total += robot.mass * da * 0.5 * step * radius
            events += 1
    return total, events


def _robots_momentum(ctx: Context) -> list[CaseResult]:
    """Four robots crawl from the hub of a spinning square web toward its corners, on the
    four symmetric routes or all on one (staggered starts); H about the centre of mass."""
    mesh = square_web(20.0, 4, material=COMPLIANT, thread_diameter=2e-3)
    system = _free_web(mesh)
    routes = [graph_route(mesh, mesh.hub, corner) for corner in mesh.corners]
    # 2 m/s ramped at 1 m/s^2: each route (20 m, a turn at its second node) takes 12 s. The
    # start at 0.13 s keeps the node crossings off the output samples (2 pi / 100 s apart).
    mass, speed, acc, start = 0.25, 2.0, 1.0, 0.13
    cases = {
        "symmetric": [
            Robot(f"r{k}", mass, routes[k], speed, start_time=start, acceleration=acc)
            for k in range(4)
        ],
        "asymmetric": [
            Robot(f"r{k}", mass, routes[0], speed, start_time=start + 1.5 * k, acceleration=acc)
            for k in range(4)
        ],
    }
    periods = 2.0 if ctx.quick else 3.0  # quick: the symmetric robots just reach the corners
    out, curves = [], []
    for name, robots in cases.items():
        model = with_robots(system, robots)
        network = model.network()
        res = _spin(model, step=2e-3, periods=periods)
        step = res.metadata["solver"]["step"]
        h = _spin_momentum(res, network.masses, robots)
        h0 = float(np.linalg.norm(h[0]))
        drift = np.linalg.norm(h - h[0], axis=1) / h0
        worst = float(drift.max())
        bound, events = _crawl_event_bound(res, network, robots, step)
        # single events measured at up to 1.6 x their estimate (G from samples 31 ms
        # apart misses the vibration a crossing itself excites), their sum at < 0.3 x
        tol = 3.0 * bound / h0 + 1e-7
        web_share = np.einsum(
            "n,tnk->tk",
            network.masses,
            np.cross(
                res["position"].values - res["com_position"].values[:, None],
                res["velocity"].values - res["com_velocity"].values[:, None],
            ),
        )[:, 2] / float(h[0, 2])
        slack = float(np.max(np.mean(res["tension"].values <= 0.0, axis=1)))
        arcs = ", ".join(f"{res[f'robot_arc_length_{r.name}'].values[-1]:.1f}" for r in robots)
        curves.append((res.time, drift, f"{name}: |H(t) - H(0)| / |H(0)|"))
        out.append(
            CaseResult(
                name=f"robots_conserve_angular_momentum_{name}",
                quantity=f"max |H(t) - H(0)| / |H(0)|, H about the centre of mass, 4 robots "
                f"on {name} paths over {periods:g} spin periods",
                measured=worst,
                reference=0.0,
                rel_error=worst,
                tolerance=tol,
                source=SOURCE_H,
                tolerance_reason=f"3 x the estimate of the engine's first-order event error "
                f"({events} node crossings and ramp corners: (h/2) max(m s' |G_out - G_in| "
                f"r_k, m |v_k| |du|) per crossing, m da (h/2) r per corner; {bound / h0:.2e} "
                f"of |H(0)| at h = {step * 1e3:.2f} ms; single events measured at up to "
                "1.6 x their estimate, as G is sampled 31 ms apart) + 1e-7 for RK44 between "
                "the events (< 1e-8 measured before the first crossing) and round-off; the "
                "crawl itself is internal (consistent mass, drive reaction), nothing else",
                detail=f"{run_text(res)}; 20 m square web 4 x 4 of the compliant 2 mm cable, "
                f"1 kg corners, 2 kg hub, omega {OMEGA} rad/s; robots {mass} kg, "
                f"{speed} m/s, {acc} m/s^2; final arc lengths [{arcs}] m of 20; the web's "
                f"own share of H went {web_share.min():.3f}..{web_share.max():.3f} of H(0) "
                f"(the robots carry the rest); up to {slack:.0%} of the threads slack; "
                f"measured {worst:.2e}, tolerance {tol:.2e}",
            )
        )
    plot = compare_plot(
        ctx.plot_path("web_robots_angular_momentum"),
        "Robots crawling on a spinning web: angular momentum about the centre of mass",
        curves,
        "time [s]",
        "|H(t) - H(0)| / |H(0)|",
    )
    return [replace(r, plots=(str(plot),)) for r in out]


def _line_rate(res: wm.Results, a: int, b: int) -> np.ndarray:
    """Inertial rate [rad/s] of the direction of the line from node a to node b about z
    (translation-free: any line of a rigid body turns at its angular velocity)."""
    d = res["position"].values[:, b] - res["position"].values[:, a]
    dd = res["velocity"].values[:, b] - res["velocity"].values[:, a]
    return (d[:, 0] * dd[:, 1] - d[:, 1] * dd[:, 0]) / (d[:, 0] ** 2 + d[:, 1] ** 2)


def _radial_crawl(ctx: Context) -> CaseResult:
    """A robot crawls along a spoke of a spinning wheel (hub, four single-thread spokes and
    a rim joining the tips) from the hub to the tip: its spin rate follows H / I(t)."""
    length, tip, robot_mass = 10.0, 0.2, 0.2
    # single-thread spokes and a rim make a taut triangulated wheel: a rigid body but for
    # the threads' strains. A star of 5-node spokes without a rim swings freely at its hub
    # and along its spokes (undamped lateral modes): its tips' rates scattered by 1e-2; with
    # a rim, the robot's own spoke still bends under its Coriolis load: 2.6e-3.
    mesh, tips = _star(4, 1, length, tip, rim=True)
    system = _free_web(mesh, corner_masses=tip, hub_mass=1.0)
    robot = Robot("r", robot_mass, (mesh.hub, tips[0]), speed=0.5, start_time=1.0, acceleration=0.1)
    model = with_robots(system, [robot])
    network = model.network()
    halt = RobotPath.of(robot, network).profile.halt_time  # 26 s: at the tip
    res = _spin(model, step=5e-3, periods=(halt + 5.0) * OMEGA / (2 * np.pi))
    c = res["com_position"].values
    rel = res["position"].values - c[:, None]
    rr = res["robot_position_r"].values - c
    inertia = np.einsum("n,tn->t", network.masses, np.sum(rel[..., :2] ** 2, axis=-1))
    inertia += robot_mass * np.sum(rr[:, :2] ** 2, axis=-1)  # about z, measured radii
    rates = np.stack([_line_rate(res, tips[0], tips[2]), _line_rate(res, tips[1], tips[3])])
    predicted = rates[:, :1] * inertia[0] / inertia  # omega0 I0 / I(t), per line
    err = np.abs(rates / predicted - 1.0)
    worst = float(err.max())
    drop = 1.0 - float(rates[:, -1].mean() / rates[:, 0].mean())
    h = _spin_momentum(res, network.masses, [robot])
    h_drift = float(np.max(np.abs(h[:, 2] / h[0, 2] - 1.0)))
    strain_rate = np.abs(np.gradient(res["strain"].values, res.time, axis=0)).max()
    nonrigid = float(strain_rate / rates.min())
    plot = compare_plot(
        ctx.plot_path("web_radial_crawl_spin"),
        "A robot crawls out along a spoke: spin rate vs omega0 I0 / I(t)",
        [
            (res.time, rates.mean(axis=0), "spin rate of the wheel's diagonals (Exudyn)"),
            (res.time, predicted.mean(axis=0), "omega0 I0 / I(t), I from the measured radii"),
        ],
        "time [s]",
        "spin rate [rad/s]",
        error=(res.time, err.max(axis=0), "|omega / (omega0 I0/I) - 1|"),
    )
    return CaseResult(
        name="radial_crawl_spin_rate",
        quantity="max |omega(t) / (omega0 I0 / I(t)) - 1| over both diagonals of the wheel, "
        "a robot crawling out along a spoke",
        measured=worst,
        reference=0.0,
        rel_error=worst,
        tolerance=1e-4,
        source="I(t) omega(t) = const, no external torque (analytic-references.md, "
        "'Spinning webs and crawlers')",
        tolerance_reason="1e-4: I omega = H holds for a rigid body, and the wheel is rigid "
        "but for its threads' strains; a line of it turns against the body at a rate of "
        f"the order of the strain rate, max |d eps/dt| / omega = {nonrigid:.1e} (the breathing "
        "as the robot moves the load); the integrator's part is far below (H kept to "
        f"{h_drift:.0e}; measured 8.4e-6, 8.0e-6, 8.0e-6 and 8.0e-6 at h = 10, 5, 2 and 1 ms)",
        detail=f"{run_text(res)}; wheel of radius {length} m, {tip} kg tips, 1 kg hub, "
        f"compliant 2 mm cable; robot {robot_mass} kg at 0.5 m/s (ramps 0.1 m/s^2) from the "
        f"hub at 1 s to the tip at {halt:.0f} s; the spin rate drops by {drop:.1%} "
        f"({rates[:, 0].mean():.4f} -> {rates[:, -1].mean():.4f} rad/s); measured "
        f"{worst:.2e}",
        plots=(str(plot),),
    )


# -- mesh convergence of the spin tension ----------------------------------------------------


def _node_at(mesh, x: float, y: float) -> int:
    return int(np.argmin(np.linalg.norm(mesh.positions[:, :2] - [x, y], axis=1)))


def _thread_between(mesh, a: int, b: int) -> int:
    pair = {a, b}
    return next(k for k, t in enumerate(mesh.threads.tolist()) if set(t) == pair)


def _midline_convergence(ctx: Context) -> list[CaseResult]:
    """Static spin equilibria of one square net meshed with 4, 8, 16, ... divisions: the
    resultant pull across its midline and the tension per width at its centre converge."""
    side, corner, hub, thickness = 20.0, 1.0, 2.0, 2.5e-6
    divisions = (4, 8, 16, 32) if ctx.quick else (4, 8, 16, 32, 64)
    rows = []
    for n in divisions:
        row, mesh = _midline_row(n, side, corner, hub, thickness)
        rows.append(row)
    rho = float(mesh.thread_density[0])
    modulus = float(mesh.thread_modulus[0])
    sigma = 2.0 * rho * thickness  # areal density of the net [kg/m^2]
    pull_inf = OMEGA**2 * (corner * side + sigma * side**3 / 8.0)  # half: 2 corners at L/2
    width_inf = sigma * OMEGA**2 * side**2 / 8.0  # zero-shear net: each row its own strip
    pulls = np.array([r["pull"] for r in rows])
    widths = np.array([r["width"] for r in rows])
    d = -np.diff(pulls)
    ratios = d[1:] / d[:-1]
    order = float(np.log2(d[-2] / d[-1]))
    converging = bool(np.all(d > 0.0) and np.all(ratios < 1.0))
    rich = 2.0 * pulls[-1] - pulls[-2]  # Richardson with the derived order 1
    rich_width = 2.0 * widths[-1] - widths[-2]
    n_f = divisions[-1]
    # edge threads carry the corner loads m omega^2 L/2 on the shrinking area t L/n: their
    # strain m omega^2 n / (2 E t) moves the corners out, adding ~ m omega^2 L eps_edge to R
    eps_edge = corner * OMEGA**2 * n_f / (2.0 * modulus * thickness)
    stretch = corner * OMEGA**2 * side * eps_edge / pull_inf
    seq = ", ".join(f"{r['n']}: {r['pull']:.6f}" for r in rows)
    common = (
        f"20 m square net, t = {thickness * 1e6:g} um of Dyneema per strip (A = t h, "
        f"{sigma * side**2:.3f} kg of thread), {corner:g} kg corners, {hub:g} kg hub, "
        f"omega {OMEGA} rad/s; centrifugal_equilibrium at divisions {divisions}"
    )
    plot = compare_plot(
        ctx.plot_path("web_midline_convergence"),
        "Square net, midline resultant vs mesh spacing",
        [
            (1.0 / np.array(divisions), pulls, "sum of thread pulls across x = 0 (equilibrium)"),
            (
                np.array([0.0, 1.0 / divisions[0]]),
                [pull_inf, pull_inf],
                "continuum omega^2 (m L + sigma L^3/8)",
            ),
        ],
        "1 / divisions",
        "midline resultant [N]",
    )
    stress = ", ".join(f"{r['corner_stress'] / 1e6:.3g}" for r in rows)
    fit = {
        "pull_inf": pull_inf,
        "width_inf": width_inf,
        "pulls": pulls,
        "d": d,
        "ratios": ratios,
        "order": order,
        "converging": converging,
        "rich": rich,
        "rich_width": rich_width,
        "n_f": n_f,
        "eps_edge": eps_edge,
        "stretch": stretch,
    }
    return [
        *_midline_balance_cases(rows, fit, divisions, (common, seq, stress), plot),
        *_midline_limit_cases(rows, fit, common),
    ]


def _midline_row(
    n: int, side: float, corner: float, hub: float, thickness: float
) -> tuple[dict, Any]:
    """The spin equilibrium of the square net at ``n`` divisions: the midline's pull and
    load [N], their balance, the tension per width at the centre [N/m], the corner and
    mid-edge threads' tensions [N] and the largest strain; and the mesh."""
    spacing = side / n
    # the same net at every division count: a thread stands for a strip of the web of
    # its spacing, A = t h (t = 2.5 um of Dyneema), so the areal density 2 rho t and the
    # stiffness per width E t stay fixed; with one thread diameter for all, refining
    # would add thread (mass ~ n) and nothing would converge
    mesh = square_web(
        side,
        n,
        material="dyneema",
        thread_diameter=float(np.sqrt(4.0 * thickness * spacing / np.pi)),
    )
    eq = centrifugal_equilibrium(
        mesh, OMEGA, node_masses={**{c: corner for c in mesh.corners}, mesh.hub: hub}
    )
    x = eq.positions[:, :2]
    right = mesh.positions[:, 0] > 1e-9 * side  # the free body: the half x > 0
    i, j = mesh.threads[:, 0], mesh.threads[:, 1]
    cut = np.flatnonzero(right[i] != right[j])
    inner = np.where(right[j[cut]], i[cut], j[cut])  # the cut threads' ends at x = 0
    outer = np.where(right[j[cut]], j[cut], i[cut])
    e = x[inner] - x[outer]
    e /= np.linalg.norm(e, axis=1)[:, None]
    pull = -float(eq.tensions[cut] @ e[:, 0])  # the threads pull the half inward
    load = OMEGA**2 * float(eq.masses[right] @ x[right, 0])
    centre = _thread_between(mesh, mesh.hub, _node_at(mesh, spacing, 0.0))
    c1 = mesh.corners[1]  # (L/2, -L/2)
    corner_k = _thread_between(mesh, c1, _node_at(mesh, side / 2 - spacing, -side / 2))
    mid_edge = _thread_between(
        mesh, _node_at(mesh, 0.0, -side / 2), _node_at(mesh, spacing, -side / 2)
    )
    row = {
        "n": n,
        "pull": pull,
        "load": load,
        "balance": abs(pull / load - 1.0),
        "balance_tol": int(right.sum()) * eq.residual / load + 1e-12,
        "width": float(eq.tensions[centre]) / spacing,
        "corner": float(eq.tensions[corner_k]),
        "corner_stress": float(eq.tensions[corner_k] / mesh.thread_area[corner_k]),
        "mid_edge": float(eq.tensions[mid_edge]),
        "strain": float(eq.strain.max()),
    }
    return row, mesh


def _midline_balance_cases(
    rows: list[dict], fit: dict, divisions: tuple[int, ...], texts: tuple[str, str, str], plot: Any
) -> list[CaseResult]:
    """The half net's free-body balance and the observed order of the midline resultant."""
    common, seq, stress = texts
    d, ratios, order, converging = fit["d"], fit["ratios"], fit["order"], fit["converging"]
    n_f, eps_edge, stretch = fit["n_f"], fit["eps_edge"], fit["stretch"]
    return [
        CaseResult(
            name="spin_tension_midline_free_body",
            quantity="max over the meshes of |sum of cut thread pulls / (omega^2 sum_{x>0} "
            "m_i x_i) - 1|, the half x > 0 of the spinning net as a free body",
            measured=max(r["balance"] for r in rows),
            reference=0.0,
            rel_error=max(r["balance"] for r in rows),
            tolerance=max(r["balance_tol"] for r in rows),
            source="Newton's third law summed over the half web: the threads cut by x = 0 "
            "carry exactly its centrifugal load (exact for the lumped equilibrium)",
            tolerance_reason="the half's balance is the sum of its nodes' balances, each off "
            "by at most the solver's residual: N_half x residual / load (+1e-12 round-off), "
            "the largest over the meshes",
            detail=f"{common}; per mesh (load [N], |ratio - 1|): "
            + ", ".join(f"{r['n']}: {r['load']:.6f}, {r['balance']:.1e}" for r in rows),
            plots=(str(plot),),
        ),
        CaseResult(
            name="spin_tension_mesh_convergence",
            quantity="observed order of convergence of the midline resultant, "
            f"log2(d_{{n/2}} / d_n) from divisions {divisions[-3:]}",
            measured=order,
            reference=1.0,
            rel_error=abs(order - 1.0) if converging else float("inf"),
            tolerance=0.1,
            source="lumped masses keep each thread's first moment exactly; only the edge "
            "threads (a whole thread for half a strip) exceed the membrane, so at the rest "
            "shape R_n = R_inf + 3 rho t L^3 omega^2 / (8 n): order 1",
            tolerance_reason=f"0.1: the equilibrium's stretch adds ~ m omega^2 L eps_edge to "
            f"R_n, eps_edge = m omega^2 n / (2 E t) = {eps_edge:.1e} at n = {n_f} (edge "
            f"threads carrying the corner loads), {stretch:.1e} of R: it shifts the "
            f"successive differences ({d[-1]:.3g} N at the finest) by < 2 % and the order by "
            "< 0.06; fails outright unless every difference shrinks",
            detail=f"{common}; resultant [N] {seq}; differences "
            + ", ".join(f"{x:.4g}" for x in d)
            + "; ratios "
            + ", ".join(f"{x:.4f}" for x in ratios)
            + "; mid-edge thread [N] "
            + ", ".join(f"{r['mid_edge']:.4f}" for r in rows)
            + "; corner thread [N] "
            + ", ".join(f"{r['corner']:.4f}" for r in rows)
            + f" (its stress [MPa] {stress} does not converge: the corner load stays on the "
            "edge threads, whose area shrinks as 1/n)",
        ),
    ]


def _midline_limit_cases(rows: list[dict], fit: dict, common: str) -> list[CaseResult]:
    """The Richardson estimates of the midline resultant and of the tension per width at
    the hub against the continuum net."""
    pull_inf, width_inf, pulls = fit["pull_inf"], fit["width_inf"], fit["pulls"]
    rich, rich_width, n_f = fit["rich"], fit["rich_width"], fit["n_f"]
    eps_edge, stretch = fit["eps_edge"], fit["stretch"]
    return [
        CaseResult(
            name="spin_tension_mesh_richardson",
            quantity=f"Richardson estimate 2 R_{n_f} - R_{n_f // 2} of the midline resultant "
            "vs the continuum net",
            measured=rich,
            reference=pull_inf,
            tolerance=3.0 * stretch,
            source="continuum: the half's load omega^2 (m L + sigma L^3 / 8), two corner "
            "masses at x = L/2 and the net's areal density sigma = 2 rho t",
            tolerance_reason=f"3 x {stretch:.1e}: the rest-shape parts extrapolate to the "
            "continuum exactly (order 1, no higher terms); the stretch part m omega^2 L "
            "eps_edge grows as n, so 2 R_f - R_c carries 1.5 x it (x 2 for margin); the "
            "continuum is at the rest shape",
            detail=f"{common}; R_inf = {pull_inf:.6f} N, extrapolated {rich:.6f} N, the "
            f"finest mesh {pulls[-1]:.6f} N",
        ),
        CaseResult(
            name="spin_tension_centre_convergence",
            quantity=f"Richardson estimate of the tension per width at the hub, 2 N_{n_f} - "
            f"N_{n_f // 2}, vs sigma omega^2 L^2 / 8",
            measured=rich_width,
            reference=width_inf,
            tolerance=2.0 * eps_edge,
            source="a net without shear stiffness carries each row's own centrifugal load: "
            "N(0) = sigma omega^2 (L/2)^2 / 2; its lumped value is exactly N_inf (1 + 1/n)",
            tolerance_reason=f"2 eps_edge = {2 * eps_edge:.1e}: the lumped rest shape gives "
            "N_inf (1 + 1/n) exactly (the hub row stays straight by symmetry, so the "
            "columns' tensions add nothing along it), which extrapolates to N_inf exactly; "
            "what is left is the equilibrium's deformation, of the order of the net's "
            "largest strain (the edge threads')",
            detail=f"{common}; N [N/m] "
            + ", ".join(f"{r['n']}: {r['width']:.6f}" for r in rows)
            + "; N_inf (1 + 1/n) would be "
            + ", ".join(f"{width_inf * (1 + 1 / r['n']):.6f}" for r in rows),
        ),
    ]


def _hub_spin_up(ctx: Context) -> CaseResult:
    """The rigid hub's motor spins a slowly turning web up through its rim threads; the hub,
    the net and the motor's counter-inertia form a free system."""
    from webmbs.model.bodies import RigidBody
    from webmbs.model.mmet import ConstantTorque, MotorDrive

    stator, torque = 50.0, 0.5  # [kg m^2], [N m]
    drive = MotorDrive(ConstantTorque(torque), counter_inertia=stator, update_interval=0.0)
    mesh = square_web(10.0, 2, material="dyneema", thread_diameter=1e-3, radials=True)
    web = WebSystem(
        torque_free_orbit(),
        mesh,
        spin_rate=0.3,
        corner_masses=1.0,
        hub=RigidBody.disc(20.0, 0.5),
        hub_radius=0.5,
        damping_ratio=0.2,
        motor=drive,
    )
    solver = wm.SolverSettings(method="RK44", step=2e-4, output_interval=1.0)
    res = wm.Simulation(web, frame="inertial", solver=solver).run(
        duration=10.0 if ctx.quick else 30.0
    )
    h, transferred = web.motor_momentum(res)
    net_h = res["spin_angular_momentum"].values[:, 2] - res["body_spin_momentum"].values[:, 0, 2]
    err = float(np.abs(h - h[0]).max() / transferred)
    share = (net_h[-1] - net_h[0]) / transferred
    return CaseResult(
        name="rigid_hub_spin_up_conserves_angular_momentum",
        quantity="max |H_spin + I_s w_s - H0| / (I_s w_s at the end), motor spin-up",
        measured=float(h[-1]),
        reference=float(h[0]),
        rel_error=err,
        tolerance=1e-6,
        source="the motor's torque is internal (rotor against its counter-inertia): the "
        "angular momentum of hub + web + stator about the centre of mass is conserved",
        tolerance_reason="RK44 at 2e-4 s and round-off: measured 2.2e-10 (10 s) and 1.2e-10 "
        "(30 s) of the transferred momentum; 1e-6 bounds RK44's O(h^4) error on the tangential "
        "thread forces, the only place the transfer can leak",
        detail=f"{run_text(res)}; 10 m square web with radials, 20 kg hub disc r = 0.5 m, "
        f"0.5 N m against a 50 kg m^2 stator; the net took {share:.0%} of the transferred "
        "momentum",
    )


def run(ctx: Context) -> list[CaseResult]:
    return [
        _hub_spin_up(ctx),
        *_radial_tension(ctx),
        _square_taut(ctx),
        _triangle_slack(ctx),
        *_robots_momentum(ctx),
        _radial_crawl(ctx),
        *_midline_convergence(ctx),
    ]
