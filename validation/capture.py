"""A net capture (:class:`~webmbs.contact.capture.NetCapture`): the corner bullets' free flight
against Clohessy-Wiltshire, and the conservation laws through the capture.

Every run is a ``NetCapture`` of a 5 m net of 4 x 4 cells (25 nodes, dyneema threads of
1 mm, cell l0 = 1.25 m), four 0.25 kg corner bullets shot at 4 m/s, 20 deg off the flight
axis, from a 500 kg chaser (1.2 m cube) at a 200 kg target (1 x 1 x 1.5 m box) 6 m ahead,
tumbling at (0.05, 0.02, 0.1) rad/s (off its principal axes); Hill frame, RK44 at the
threads' default step h = 2.86e-5 s (``NetCapture.solver``):

- Free flight: until the first of its two threads is taut a corner bullet is a free point
  mass in the Hill frame's linear field, so its frame state is the Clohessy-Wiltshire
  transition of its launch state (Clohessy & Wiltshire 1960; Vallado, 4th ed., sec. 6.8;
  ``cw_transition`` of ``validation/contact.py``), on a 500 km orbit. The threads' ends
  (the bullet and its folded neighbour, at rest in the canister) fly on CW too, so the
  time the thread reaches its rest length is the root of |x_c(t) - x_j(t)| = l0 on CW
  (brentq); the sampled thread lengths and tensions confirm it (every sample before it
  slack, tension 0; the thread then snaps taut between two samples: the neighbour, 1.4 g,
  is kicked to 7 m/s within one output interval). The check: the last sample before it.
- Momentum: about a central body of mu = 1e-3 m^3/s^2 at 1e5 m (n = 1e-9 rad/s, orbital
  speed 1e-4 m/s), so that the field is negligible (estimated per case: the field's force
  on the system M mu / R^2 = 7e-11 N is taken out of the momentum by its impulse, the
  trapezoid rule over the samples; its torque about the centre of mass, the tidal
  3 n^2 M rho^2 ~ 1e-16 N m, is not), the total linear momentum of nodes and bodies and
  the angular momentum about the system's centre of mass (nodes' and bodies'
  m (r - r_c) x (v - v_c) plus the bodies' spin momentum), in inertial coordinates, at
  every sample, through a run in which the net opens, touches the target and wraps it
  (the mouth from 13.7 m^2 back to 3.4 m^2, up to 10 nodes touching, the target pushed
  to 0.023 m/s, its spin momentum changed by a third).
- Energy: the visible energy (kinetic of nodes and bodies incl. w.Iw/2, plus the taut
  threads' k (l - l0)^2 / 2: the results' ``kinetic_energy`` + ``elastic_energy``) never
  exceeds its initial value and ends lower: the contact's penalty energy k p^2 / 2 >= 0
  is not in the sum, the threads' and the contact's dampers and friction only take.
- Tumble: until the net first touches it the target is a torque-free rigid body, its
  body-axes angular velocity Euler's I w' + w x I w = 0 (scipy DOP853); after the capture
  there is no closed form (the tumble the net leaves is in the case's detail).

Friction and angular momentum (a limitation of the point-mass net, found here): a node's
sphere takes the friction force F_t at its centre, the face takes -F_t at the contact
point, a radius (0.625 m, half a cell) away along the normal; the pair's couple
r n x F_t would spin the sphere, which a point mass cannot, so the angular momentum is
conserved only without friction. With the default mu = 0.3 the total angular momentum
changes by 8 % of |H(0)| over this run (2 % at the first touch of the same capture 4 m
ahead; the couple's integral estimated over the samples is of that size and sign, while
the frictionless run keeps it to 3e-10); the angular-momentum check runs frictionless,
the linear momentum and energy checks (full mode) with friction as well.

The module takes about 50 s on a loaded 2-core machine (three runs); quick mode runs the
free flight and a shorter frictionless capture (1.6 s, through the first touches), 27 s.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import cumulative_trapezoid, solve_ivp
from scipy.optimize import brentq

import webmbs as wm
from webmbs.contact.capture import NetCapture
from webmbs.contact.metrics import capture_summary
from webmbs.orbits.constants import CentralBody
from webmbs.units import km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

from .contact import SOURCE_CW, cw_transition

EPS = float(np.finfo(float).eps)
#: the capture of every run: a 4 x 4 net, the target 6 m ahead, tumbling off its axes
DIVISIONS, DISTANCE = 4, 6.0
TUMBLE = (0.05, 0.02, 0.1)
EARTH_ORBIT = wm.Orbit.circular(altitude=500 * km)
#: a central body so weak that the field hardly acts: n = sqrt(mu / R^3) = 1e-9 rad/s
WEAK_BODY = CentralBody("weak test body", mu=1e-3, radius=1.0)
WEAK_RADIUS = 1e5
WEAK_ORBIT = wm.Orbit.circular(altitude=WEAK_RADIUS - WEAK_BODY.radius, body=WEAK_BODY)


def capture(orbit: wm.Orbit, **kw) -> NetCapture:
    """The validation's capture on ``orbit`` (keywords override NetCapture's)."""
    return NetCapture(
        orbit, **{"divisions": DIVISIONS, "distance": DISTANCE, "tumble": TUMBLE, **kw}
    )


def _run(cap: NetCapture, duration: float, samples: int) -> tuple[wm.Results, wm.Simulation]:
    sim = wm.Simulation(
        cap, frame="hill", contact=cap.contact(), solver=cap.solver(duration, samples)
    )
    res = sim.run(duration=duration)
    if not res.complete:
        raise RuntimeError(f"the capture run stopped early: {res.status}")
    return res, sim


# -- helpers ---------------------------------------------------------------------------------


def system_momenta(
    m: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    mb: np.ndarray,
    rb: np.ndarray,
    vb: np.ndarray,
    spin: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Total linear momentum (t, 3) [kg m/s], angular momentum about the centre of mass
    (t, 3) [kg m^2/s], the centre of mass (t, 3) [m] and its velocity (t, 3) [m/s] of point
    masses ``m`` (n,) at ``r``, ``v`` (t, n, 3) and rigid bodies ``mb`` (b,) at ``rb``,
    ``vb`` (t, b, 3) with spin momenta ``spin`` (t, b, 3) about their own centres of mass
    (all inertial)."""
    total = m.sum() + mb.sum()
    p = np.einsum("n,tnk->tk", m, v) + np.einsum("b,tbk->tk", mb, vb)
    r_c = (np.einsum("n,tnk->tk", m, r) + np.einsum("b,tbk->tk", mb, rb)) / total
    v_c = p / total
    h = (
        np.einsum("n,tnk->tk", m, np.cross(r - r_c[:, None], v - v_c[:, None]))
        + np.einsum("b,tbk->tk", mb, np.cross(rb - r_c[:, None], vb - v_c[:, None]))
        + spin.sum(axis=1)
    )
    return p, h, r_c, v_c


def momentum_scale(m, v, mb, vb, v_c) -> float:
    """The momentum set in motion [kg m/s]: sum of m |v - v_c| over nodes and bodies at one
    sample (v (n, 3), vb (b, 3), v_c (3,))."""
    return float(m @ np.linalg.norm(v - v_c, axis=-1) + mb @ np.linalg.norm(vb - v_c, axis=-1))


def field_impulse(mu: float, t, m, r, mb, rb) -> np.ndarray:
    """The central body's impulse on the system from t[0] [kg m/s], (t, 3): its force
    -mu sum m r / |r|^3 integrated by the trapezoid rule over the samples."""

    def pull(mass, pos):
        return -mu * np.einsum(
            "n,tnk->tk", mass, pos / np.linalg.norm(pos, axis=-1)[..., None] ** 3
        )

    return cumulative_trapezoid(pull(m, r) + pull(mb, rb), t, axis=0, initial=0.0)


def euler_free(inertia, omega0, times) -> np.ndarray:
    """Torque-free body-axes angular velocity [rad/s] (len(times), 3) of principal
    ``inertia`` (3,) from ``omega0`` at times[0]: I w' = (I w) x w (DOP853, rtol 1e-13)."""
    inertia = np.asarray(inertia, dtype=float)

    def rhs(_t, w):
        return np.cross(inertia * w, w) / inertia

    t = np.asarray(times, dtype=float)
    sol = solve_ivp(rhs, (t[0], t[-1]), omega0, method="DOP853", t_eval=t, rtol=1e-13, atol=1e-16)
    return sol.y.T


def taut_time(n: float, a: np.ndarray, b: np.ndarray, length: float, t_max: float) -> float:
    """The first time [s] two free points with Hill-frame states ``a``, ``b`` (6,) are
    ``length`` apart on CW (math.inf if not before ``t_max``)."""

    def gap(t):
        phi = cw_transition(n, t)
        return float(np.linalg.norm((phi @ a)[:3] - (phi @ b)[:3])) - length

    grid = np.linspace(0.0, t_max, 401)
    values = np.array([gap(t) for t in grid])
    above = np.flatnonzero(values > 0.0)
    if len(above) == 0:
        return math.inf
    k = int(above[0])
    return brentq(gap, grid[k - 1], grid[k], xtol=1e-14)


# -- cases -----------------------------------------------------------------------------------


def free_flight_cases(ctx: Context) -> list[CaseResult]:
    """The corner bullets against CW until their threads go taut, 500 km orbit."""
    cap = capture(EARTH_ORBIT)
    scene = cap.scene()
    n = EARTH_ORBIT.mean_motion
    state0 = np.hstack([scene.positions, scene.velocities])
    segs = scene.segments
    taut = {}
    for c in cap.corners:
        ends = [int(j) for s in segs if c in s for j in s if j != c]
        taut[c] = min(taut_time(n, state0[c], state0[j], cap.cell, 2.0) for j in ends)
    duration = max(taut.values()) + 0.02
    res, _ = _run(cap, duration, 100)
    t = res.time
    x = res["frame_position"].values
    length, tension = res["segment_length"].values, res["tension"].values
    force = np.linalg.norm(res["contact_force"].values, axis=-1)
    worst, line_off, flown, ks = 0.0, math.inf, [], []
    for c in cap.corners:
        k = int(np.flatnonzero(t < taut[c])[-1])
        own = np.flatnonzero((segs == c).any(axis=1))
        if np.any(length[: k + 1, own] >= cap.cell) or np.any(tension[: k + 1, own] != 0.0):
            raise RuntimeError(f"bullet {c}: a thread is taut before the CW taut time {taut[c]}")
        if np.any(force[: k + 1, c] > 0.0):
            raise RuntimeError(f"bullet {c} touches a body before its threads are taut")
        cw = (cw_transition(n, t[k]) @ state0[c])[:3]
        gone = float(np.linalg.norm(cw - state0[c, :3]))
        worst = max(worst, float(np.linalg.norm(x[k, c] - cw)) / gone)
        # how far CW is from a straight line: what the check resolves
        straight = state0[c, :3] + state0[c, 3:] * t[k]
        line_off = min(line_off, float(np.linalg.norm(straight - cw)) / gone)
        flown.append(gone)
        ks.append(k)
    detail = (
        f"4 bullets of {cap.bullet_mass} kg (with half of two threads) at "
        f"{cap.launch_speed} m/s, {math.degrees(cap.launch_angle):.0f} deg off +y; 500 km "
        f"orbit (n = {n:.4g} rad/s), Hill frame, RK44 h = {res.metadata['solver']['step']:.3g} "
        f"s, samples every {t[1]:.3g} s; CW taut times {min(taut.values()):.6g} .. "
        f"{max(taut.values()):.6g} s; compared at the last samples before them, "
        f"t = {t[min(ks)]:.4g} .. {t[max(ks)]:.4g} s, after {min(flown):.4g} .. "
        f"{max(flown):.4g} m; a straight line is off CW by >= {line_off:.2e} of that (n t "
        f"= {n * t[max(ks)]:.1e}), 3e4 times the tolerance"
    )
    return [
        CaseResult(
            name="capture_bullet_free_flight_cw",
            quantity="worst |r - r_CW| / |r_CW - r_0| of 4 corner bullets before taut [-]",
            measured=worst,
            reference=0.0,
            rel_error=worst,
            tolerance=TOL_CW,
            source=SOURCE_CW + "; the taut time: the root of |x_c - x_j| = l0 on CW (brentq)",
            tolerance_reason=REASON_CW,
            detail=detail,
        )
    ]


TOL_CW = 1e-8
REASON_CW = (
    "round-off: the frame positions come back through inertial coordinates of 6.9e6 m "
    "(eps R = 1.5e-9 m, 1.3e-9 of the 1.2 m flown); RK44's own error on the linear field, "
    "(n h)^4 n t, is nil; while slack a thread's symbolic law is exactly 0"
)


def _weak_run(ctx: Context, friction: float) -> dict:
    """A capture about the weak body and everything the cases measure of it."""
    duration = 1.6 if ctx.quick else 2.5
    cap = capture(WEAK_ORBIT, friction=friction)
    res, sim = _run(cap, duration, 250)
    net = sim.network
    t = res.time
    m = np.asarray(net.masses, dtype=float)
    mb = np.array([b.mass for b in net.bodies])
    r, v = res["position"].values, res["velocity"].values
    rb, vb = res["body_position"].values, res["body_velocity"].values
    spin = res["body_spin_momentum"].values
    p, h, _, v_c = system_momenta(m, r, v, mb, rb, vb, spin)
    impulse = field_impulse(net.mu, t, m, r, mb, rb)
    count = res["contact_count"].values
    target_force = np.linalg.norm(res["body_contact_force"].values[:, 0], axis=-1)
    target_dv = float(np.linalg.norm(vb[-1, 0] - vb[0, 0]))
    if count.max() == 0 or target_dv < 1e-3:
        raise RuntimeError(
            f"the net hardly touched the target (contact_count max {count.max()}, target "
            f"velocity change {target_dv:.3g} m/s): the conservation check would be vacuous"
        )
    summary = capture_summary(res)
    mouth = res["mouth_area"].values
    text = (
        f"NetCapture 4 x 4 cells (25 nodes, {m.sum():.4g} kg), chaser {mb[1]:g} kg, target "
        f"{mb[0]:g} kg {DISTANCE} m ahead, friction {friction}, contact k = "
        f"{cap.contact_stiffness} N/m, d = {cap.contact_damping} N s/m, radius "
        f"{cap.radius} m, thread damping ratio {cap.damping_ratio}; about mu = "
        f"{WEAK_BODY.mu:g} m^3/s^2 at {WEAK_RADIUS:g} m (n = {WEAK_ORBIT.mean_motion:.2g} "
        f"rad/s); Hill frame, RK44 h = {res.metadata['solver']['step']:.3g} s, "
        f"{len(t)} samples over {t[-1]:.3g} s; first touch of the target at "
        f"{summary.time_to_contact:.3g} s, up to {count.max()} nodes touching, the mouth "
        f"{mouth.max():.3g} m^2 at most and {mouth[-1]:.3g} m^2 at the end, the target's "
        f"velocity changed by {target_dv:.3g} m/s ({mb[0] * target_dv:.3g} kg m/s)"
    )
    return {
        "cap": cap,
        "res": res,
        "t": t,
        "m": m,
        "mb": mb,
        "p": p,
        "h": h,
        "impulse": impulse,
        "spin": spin,
        "scale_p": momentum_scale(m, v[0], mb, vb[0], v_c[0]),
        "count": count,
        "target_force": target_force,
        "summary": summary,
        "friction": friction,
        "text": text,
        "tag": "frictionless" if friction == 0.0 else "friction",
        "inertia": np.array(net.bodies[0].inertia, dtype=float),
    }


def momentum_cases(ctx: Context, run: dict) -> list[CaseResult]:
    p, h, impulse = run["p"], run["h"], run["impulse"]
    tag = run["tag"]
    dp = np.linalg.norm(p - p[0] - impulse, axis=1)
    raw = float(np.max(np.linalg.norm(p - p[0], axis=1)))
    dh = np.linalg.norm(h - h[0], axis=1)
    h0 = float(np.linalg.norm(h[0]))
    spin_change = float(np.max(np.linalg.norm(run["spin"][:, 0] - run["spin"][0, 0], axis=1)))
    friction_note = (
        ""
        if run["friction"] == 0.0
        else f"; the angular momentum, not conserved with friction (the module's note), "
        f"changed by up to {dh.max() / h0:.2g} of |H(0)| = {h0:.4g} kg m^2/s"
    )
    out = [
        CaseResult(
            name=f"capture_{tag}_linear_momentum",
            quantity="max |P(t) - P(0) - field impulse| / sum m |v - v_c| [-]",
            measured=float(dp.max()) / run["scale_p"],
            reference=0.0,
            rel_error=float(dp.max()) / run["scale_p"],
            tolerance=TOL_P,
            source="Newton's third law: the threads' and the contact's forces come in equal "
            "and opposite pairs; the only external force is the weak body's gravity",
            tolerance_reason=REASON_P,
            detail=(
                f"{run['text']}; scale sum m |v - v_c| = {run['scale_p']:.4g} kg m/s (the "
                f"bullets' and the chaser's recoil); the field's impulse taken out: "
                f"{np.linalg.norm(impulse[-1]):.2g} kg m/s (the raw change {raw:.2g})"
                f"{friction_note}"
            ),
        )
    ]
    if run["friction"] == 0.0:
        out.append(
            CaseResult(
                name=f"capture_{tag}_angular_momentum",
                quantity="max |H(t) - H(0)| / |H(0)| about the centre of mass [-]",
                measured=float(dh.max()) / h0,
                reference=0.0,
                rel_error=float(dh.max()) / h0,
                tolerance=TOL_H,
                source="no external torque: the frictionless contact force acts along the "
                "face normal through the node's centre, a thread's along the thread",
                tolerance_reason=REASON_H,
                detail=(
                    f"{run['text']}; |H(0)| = {h0:.4g} kg m^2/s (the target's spin); the "
                    f"target's spin momentum changed by up to {spin_change:.3g} kg m^2/s "
                    f"({spin_change / h0:.2g} of |H(0)|); drift before the first touch "
                    f"{dh[run['count'].cumsum() == 0].max() / h0:.2g}"
                ),
            )
        )
    return out


TOL_P = 1e-9
REASON_P = (
    "linear momentum is a linear invariant, which RK44 keeps exactly: what is left is "
    "round-off on velocities of 1e-4 + 4 m/s (eps 4 m/s x 0.25 kg = 2e-16 kg m/s a step) and "
    "the trapezoid error of the field's impulse (its force turns at n = 1e-9 rad/s: nil); "
    "the raw change, the field's impulse M mu / R^2 t = 2e-10 kg m/s, would be 2.5e-11 of "
    "the scale; measured 6e-13 frictionless, 1e-12 with friction"
)
TOL_H = 1e-8
REASON_H = (
    "RK44 keeps quadratic invariants only to its truncation error: of the measured drift "
    "(3e-10 of |H(0)|) 1.6e-10 is the tumbling target's own spin momentum before the net "
    "touches it (most in the first 0.1 s; the torque-free case beside), 1.4e-10 comes in "
    "the hardest contact (1.8-2.0 s, ten nodes pressed in); the field's tidal torque, "
    "3 n^2 M rho^2 ~ 1e-16 N m over 2.5 s, is 1e-16 of |H(0)|; margin for round-off"
)


def energy_cases(ctx: Context, run: dict) -> list[CaseResult]:
    res, t, tag, count = run["res"], run["t"], run["tag"], run["count"]
    visible = res["kinetic_energy"].values + res["elastic_energy"].values
    e0 = float(visible[0])
    rise = float(np.max(visible - e0)) / e0
    steps = np.diff(visible)
    free = (count[1:] == 0) & (count[:-1] == 0)
    free_rise = float(max(steps[free].max(), 0.0)) / e0
    end = float(visible[-1]) / e0
    detail = (
        f"{run['text']}; E(0) = {e0:.6g} J, E(end) = {end:.4g} E(0), the elastic energy "
        f"{res['elastic_energy'].values.max():.3g} J at most; the largest rise between two "
        f"samples {steps.max():.3g} J (a node leaving contact: the penalty energy given back)"
    )
    plots: tuple[str, ...] = ()
    if run["friction"] == 0.0:
        plot = compare_plot(
            ctx.plot_path(f"capture_{tag}_energy"),
            "net capture (frictionless): visible energy and angular momentum",
            [
                (t, visible / e0, "(kinetic + elastic) / E(0)"),
                (t, count / 10.0, "nodes touching / 10"),
            ],
            "time [s]",
            "[-]",
            error=(
                t,
                np.linalg.norm(run["h"] - run["h"][0], axis=1) / np.linalg.norm(run["h"][0]),
                "|H - H(0)| / |H(0)|",
            ),
        )
        plots = (str(plot),)
    return [
        CaseResult(
            name=f"capture_{tag}_energy_never_above_initial",
            quantity="max (E(t) - E(0)) / E(0), E = kinetic + threads' elastic [-]",
            measured=rise,
            reference=0.0,
            rel_error=max(rise, 0.0),
            tolerance=TOL_E,
            source="the dampers and friction only dissipate; the penalty energy k p^2 / 2 "
            ">= 0 is left out of E, so E <= E(0)",
            tolerance_reason=REASON_E,
            detail=detail,
            plots=plots,
        ),
        CaseResult(
            name=f"capture_{tag}_energy_no_rise_untouched",
            quantity="max (E(t_k+1) - E(t_k)) / E(0) over sample pairs with no node touching [-]",
            measured=free_rise,
            reference=0.0,
            rel_error=free_rise,
            tolerance=TOL_E,
            source="without contact the threads' dampers only take: E is non-increasing",
            tolerance_reason=REASON_E,
            detail=detail,
        ),
        CaseResult(
            name=f"capture_{tag}_energy_ends_lower",
            quantity="E(end) / E(0) [-] (one-sided: passes if < 1 - 1e-3)",
            measured=end,
            reference=1.0,
            rel_error=0.0 if end < 1.0 - 1e-3 else 1.0,
            tolerance=0.0,
            source="the capture dissipates: the threads' snaps and the contact's damping",
            tolerance_reason="one-sided: any clear loss passes, no loss or a gain fails",
            detail=detail,
        ),
    ]


TOL_E = 1e-9
REASON_E = (
    "the left-out gravity's work, M mu / R^2 times the ~10 m travelled, is 7e-10 J (1e-10 "
    "of E(0)); RK44 damps an oscillator (|R(i h w)| < 1) and the slack threads' law is "
    "exact; round-off on 8 J; measured <= 3e-16 above E(0) and <= 4e-14 of it between "
    "untouched samples"
)


def tumble_cases(ctx: Context, run: dict) -> list[CaseResult]:
    """The target's torque-free tumble until the net first touches it."""
    res, t = run["res"], run["t"]
    rot = res["body_rotation"].values[:, 0]
    omega = res["body_angular_velocity"].values[:, 0]
    body = np.einsum("tji,tj->ti", rot, omega)
    k = int(np.flatnonzero(run["target_force"] > 0.0)[0]) - 1
    ref = euler_free(run["inertia"], body[0], t[: k + 1])
    err = float(np.linalg.norm(body[k] - ref[-1]) / np.linalg.norm(body[0]))
    moved = float(np.linalg.norm(ref[-1] - body[0]) / np.linalg.norm(body[0]))
    s = run["summary"]
    detail = (
        f"target I = {np.round(run['inertia'], 4).tolist()} kg m^2, w(0) = "
        f"{np.round(body[0], 6).tolist()} rad/s body axes; compared at t = {t[k]:.4g} s, the "
        f"last sample before the net touches it; Euler's equations turn w by {moved:.2e} "
        f"of |w| by then (what the check resolves). After the capture (no closed form): "
        f"tumble rate {s.tumble_start:.4g} -> {s.tumble_end:.4g} rad/s relative to the "
        f"frame, friction {run['friction']}; {run['text']}"
    )
    return [
        CaseResult(
            name="capture_target_free_tumble_euler",
            quantity="|w_body - w_Euler| / |w| before the first touch [-]",
            measured=err,
            reference=0.0,
            rel_error=err,
            tolerance=TOL_TUMBLE,
            source="Euler's equations of a torque-free rigid body, I w' + w x I w = 0 (scipy "
            "DOP853 at rtol 1e-13)",
            tolerance_reason=REASON_TUMBLE,
            detail=detail,
        )
    ]


TOL_TUMBLE = 1e-10
REASON_TUMBLE = (
    "RK44 on the rotation at w h = 3e-6 rad: (w h)^4 per step is nil; the field's gravity "
    "gradient torque, 3 n^2 (I_x - I_z) w^-1 / I ~ 1e-18 of w, nil; the reference at rtol "
    "1e-13; round-off of the rotation matrices (orthonormal to 2e-16); measured 1e-13"
)


def run(ctx: Context) -> list[CaseResult]:
    out = free_flight_cases(ctx)
    smooth = _weak_run(ctx, friction=0.0)
    out += momentum_cases(ctx, smooth) + energy_cases(ctx, smooth) + tumble_cases(ctx, smooth)
    if not ctx.quick:
        rough = _weak_run(ctx, friction=NetCapture.friction)
        out += momentum_cases(ctx, rough) + energy_cases(ctx, rough)
    return out
