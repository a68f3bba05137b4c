"""Contact (``webmbs.contact``) and the free flight of a capture, against closed forms.

Every run is a :class:`~webmbs.contact.scene.Scene` on a 500 km circular orbit, in the Hill
frame unless stated (x radial, y along-track, z orbit normal), RK44, sampled every step:

- Drop: a sphere node falls onto a fixed plane (its normal the orbit normal) in a uniform
  field g and bounces. Inside the contact the penetration p obeys the penalty law's linear
  oscillator ``m p'' + d p' + k p = m g`` (p = 0 and p' = v_in at entry), whose solution
  ``p = p_s + exp(-s t) (A cos w t + B sin w t)`` (p_s = m g / k, s = d / 2m,
  w = sqrt(k/m - s^2), A = -p_s, B = (v_in - s p_s) / w) gives the contact time (its first
  return to 0, found by brentq on this expression), the exit speed and the largest
  penetration (the root of p'). Without the field: ``bounce(k, d, m)``, i.e.
  ``pi / w`` and ``exp(-zeta pi / sqrt(1 - zeta^2))``.
- Face: a node hits one face of a tilted box mesh obliquely (no friction): its normal
  velocity is reversed times the restitution, its tangential velocity kept, its contact
  time that of the closed form.
- Friction: a node resting on the plane under g slides at v0: Coulomb's law decelerates it
  at mu g, it stops after v0 / (mu g) and v0^2 / (2 mu g).
- Free flight: point masses ("corner bullets") launched near the Hill frame's origin
  against the Clohessy-Wiltshire state transition (Clohessy & Wiltshire 1960; Vallado,
  *Fundamentals of Astrodynamics and Applications*, 4th ed., sec. 6.8), in the Hill frame
  (the same linear field) and the orbital frame (exact gravity: CW's neglected terms).
- Energy: a node bounces off a free box 10 times heavier: momentum is conserved, kinetic
  energy too without damping, and with damping it loses ``(1 - e^2)`` of the relative
  motion's energy ``mu v^2 / 2`` (e of the reduced mass mu).

Why the orbit hardly matters over a bounce: along the orbit normal the Hill field is
``-n^2 z`` (n = 1.1e-3 rad/s: 1.2e-7 m/s^2 at z = 0.1 m, 1e-8 of g and 1e-10 of the
contact stiffness per mass k/m = 1e4 s^-2) and Coriolis ``-2 n x v`` is zero for a velocity
along the normal, so the drops and the free box move along it; for the oblique velocity of
the face case Coriolis is 2 n |v| = 1.6e-3 m/s^2, which over a 31 ms contact changes the
velocity by 5e-5 m/s (1e-4 of it): that case takes the field's impulse out.

The whole module takes about 5 s, so quick mode runs it unchanged.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

import webmbs as wm
from webmbs.contact import Contact, TriangleMesh, bounce
from webmbs.contact.scene import PlacedBody, Scene
from webmbs.environment import Environment, UniformAcceleration
from webmbs.units import km
from webmbs.validate.case import CaseResult, Context
from webmbs.viz.plotting import compare_plot

ORBIT = wm.Orbit.circular(altitude=500 * km)
N = ORBIT.mean_motion
#: the contact law of the bounces: k / m = 1e4 s^-2 (omega 100 rad/s, a 31 ms bounce)
K, D, M, RADIUS = 1e4, 20.0, 1.0, 0.1
#: the step of the bounces: h omega = 0.0025, 1257 RK44 steps per contact; every run with
#: contact is sampled at every step
STEP = 2.5e-5
G = 9.81

SOURCE_PENALTY = (
    "the penalty law F = k p + d p' (webmbs.contact.model, Exudyn GeneralContact) as a "
    "linear oscillator m p'' + d p' + k p = m g from p = 0, p' = v_in: closed-form solution, "
    "its roots by scipy brentq"
)
SOURCE_CW = (
    "Clohessy & Wiltshire 1960 (J. Aerospace Sci. 27(9)), the state transition matrix of "
    "x'' = 3 n^2 x + 2 n y', y'' = -2 n x', z'' = -n^2 z (Vallado, Fundamentals of "
    "Astrodynamics and Applications, 4th ed., sec. 6.8)"
)


# -- closed forms ----------------------------------------------------------------------------


def cw_transition(n: float, t: float) -> np.ndarray:
    """The Clohessy-Wiltshire state transition matrix (6, 6): the state (x, y, z, x', y', z')
    [m, m/s] in the Hill frame of a circular orbit of mean motion ``n`` [rad/s] (x radial,
    y along-track, z normal; velocities relative to the rotating frame) after ``t`` [s]."""
    s, c, nt = math.sin(n * t), math.cos(n * t), n * t
    return np.array(
        [
            [4 - 3 * c, 0, 0, s / n, 2 * (1 - c) / n, 0],
            [6 * (s - nt), 1, 0, -2 * (1 - c) / n, (4 * s - 3 * nt) / n, 0],
            [0, 0, c, 0, 0, s / n],
            [3 * n * s, 0, 0, c, 2 * s, 0],
            [-6 * n * (1 - c), 0, 0, -2 * s, 4 * c - 3, 0],
            [0, 0, -n * s, 0, 0, c],
        ]
    )


def hill_acceleration(n: float, r: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The Hill frame's field per mass [m/s^2] at positions ``r`` and velocities ``v``
    (..., 3): (3 n^2 x + 2 n y', -2 n x', -n^2 z)."""
    x, z = r[..., 0], r[..., 2]
    return np.stack([3 * n * n * x + 2 * n * v[..., 1], -2 * n * v[..., 0], -n * n * z], axis=-1)


class PenaltyBounce:
    """One contact of the penalty law ``m p'' + d p' + k p = m g`` from p(0) = 0,
    p'(0) = ``v_in`` > 0 (``g`` [m/s^2] presses the node into the face; 0: no field)."""

    def __init__(self, k: float, d: float, m: float, v_in: float, g: float = 0.0) -> None:
        self.sigma = d / (2 * m)
        self.omega = math.sqrt(k / m - self.sigma**2)
        self.p_s = m * g / k
        self.a = -self.p_s
        self.b = (v_in - self.sigma * self.p_s) / self.omega
        self.v_in = v_in

    def penetration(self, t: float) -> float:
        w = self.omega * t
        return self.p_s + math.exp(-self.sigma * t) * (self.a * math.cos(w) + self.b * math.sin(w))

    def rate(self, t: float) -> float:
        s, w, a, b = self.sigma, self.omega, self.a, self.b
        wt = w * t
        return math.exp(-s * t) * ((w * b - s * a) * math.cos(wt) - (s * b + w * a) * math.sin(wt))

    def _first_root(self, f, t_max: float) -> float:
        grid = np.linspace(1e-9 * t_max, t_max, 2001)
        values = np.array([f(t) for t in grid])
        k = int(np.flatnonzero(np.diff(np.sign(values)) != 0)[0])
        return brentq(f, grid[k], grid[k + 1], xtol=1e-15, rtol=1e-14)

    def duration(self) -> float:
        """The contact time [s]: the first return of the penetration to 0."""
        return self._first_root(self.penetration, 3 * math.pi / self.omega)

    def restitution(self) -> float:
        """The exit speed over the entry speed [-]."""
        return -self.rate(self.duration()) / self.v_in

    def max_penetration(self) -> float:
        """The largest penetration [m] (the root of p')."""
        return self.penetration(self._first_root(self.rate, self.duration()))


# -- helpers ---------------------------------------------------------------------------------


def _run(scene, contact, duration, step=STEP, field=None, frame="hill", interval=None):
    env = None if field is None else Environment(acceleration=UniformAcceleration(field))
    solver = wm.SolverSettings(method="RK44", step=step, output_interval=interval or step)
    sim = wm.Simulation(scene, frame=frame, contact=contact, environment=env, solver=solver)
    res = sim.run(duration=duration)
    if not res.complete:
        raise RuntimeError(f"the run stopped early: {res.status}")
    return res


def _crossing(t: np.ndarray, s: np.ndarray, rising: bool) -> tuple[float, int]:
    """The first time [s] where the sampled ``s`` crosses 0 upwards (``rising``) or
    downwards, linearly interpolated, and the index of the sample after it."""
    above = s > 0.0
    idx = (
        np.flatnonzero(above[1:] & ~above[:-1])
        if rising
        else np.flatnonzero(~above[1:] & above[:-1])
    )
    k = int(idx[0])
    return float(t[k] - s[k] * (t[k + 1] - t[k]) / (s[k + 1] - s[k])), k + 1


def _peak(s: np.ndarray) -> float:
    """The maximum of the sampled ``s``, refined by the parabola through its neighbours."""
    k = int(np.argmax(s))
    y0, y1, y2 = s[k - 1], s[k], s[k + 1]
    return float(y1 - 0.125 * (y2 - y0) ** 2 / (y2 - 2 * y1 + y0))


def _plane() -> Contact:
    return Contact(fixed=(TriangleMesh.plane(2.0),), radius=RADIUS, stiffness=K, damping=D)


# -- cases -----------------------------------------------------------------------------------


def drop_cases(ctx: Context) -> list[CaseResult]:
    """A node dropped onto the plane z = 0, with the field g and without."""
    out = []
    gap, v0 = 0.005, 0.5
    for g in (G, 0.0):
        # off the plane's diagonal (its two triangles' shared edge) by 0.35 m
        scene = Scene(ORBIT, [M], [[0.3, -0.2, RADIUS + gap]], [[0.0, 0.0, -v0]])
        v_in = math.sqrt(v0 * v0 + 2 * g * gap)  # free fall to the face
        ref = PenaltyBounce(K, D, M, v_in, g)
        res = _run(scene, _plane(), 0.06, field=(0.0, 0.0, -g))
        t = res.time
        z = res["frame_position"].values[:, 0, 2]
        vz = res["frame_velocity"].values[:, 0, 2]
        p = RADIUS - z
        t_in, i_in = _crossing(t, p, rising=True)
        t_out, i_out = _crossing(t, p, rising=False)
        # speeds at the crossings from the free-flight samples on their outer side (the
        # field's known acceleration carries them to the crossing; the accel jumps there)
        speed_in = -(vz[i_in - 1] - g * (t_in - t[i_in - 1]))
        speed_out = vz[i_out] + g * (t[i_out] - t_out)
        tag = "gravity" if g else "no_field"
        what = f"g = {g} m/s^2 along -z" if g else "no field"
        detail = (
            f"m = {M} kg, k = {K:g} N/m, d = {D} N s/m (zeta {D / (2 * math.sqrt(K * M)):.3g}), "
            f"r = {RADIUS} m, v_in = {v_in:.6g} m/s, {what}; Hill frame, RK44 h = {STEP:g} s "
            f"(h omega = {STEP * math.sqrt(K / M):g}), sampled every step; measured entry "
            f"speed {speed_in:.6g} m/s"
        )
        plots: tuple[str, ...] = ()
        if g:
            t_c, e, source = ref.duration(), ref.restitution(), SOURCE_PENALTY
            inside = (t >= t_in) & (t <= t_out)
            closed = np.array([ref.penetration(s - t_in) for s in t[inside]])
            ms = 1e3 * (t[inside] - t_in)
            plot = compare_plot(
                ctx.plot_path("contact_drop_penetration"),
                f"node dropped on a plane under g = {g} m/s^2: penetration",
                [(ms, 1e3 * p[inside], "Exudyn (RK44)"), (ms, 1e3 * closed, "closed form")],
                "time since entry [ms]",
                "penetration [mm]",
                error=(ms, 1e6 * (p[inside] - closed), "run - closed form [um]"),
            )
            plots = (str(plot),)
        else:
            t_c, e = bounce(K, D, M)
            source = (
                "bounce(k, d, m): t_c = pi / sqrt(k/m - (d/2m)^2), e = exp(-zeta pi / "
                "sqrt(1 - zeta^2)), zeta = d / (2 sqrt(k m))"
            )
            # the closed form with the field, at g = 0, is the same oscillator's
            if not math.isclose(ref.duration(), t_c, rel_tol=1e-12):
                raise RuntimeError(f"PenaltyBounce.duration {ref.duration()} != bounce's {t_c}")
        out += [
            CaseResult(
                name=f"contact_drop_{tag}_time",
                quantity="contact time [s]",
                measured=t_out - t_in,
                reference=t_c,
                tolerance=TOL_TIME,
                source=source,
                tolerance_reason=REASON_TIME,
                unit="s",
                detail=detail,
                plots=plots,
            ),
            CaseResult(
                name=f"contact_drop_{tag}_restitution",
                quantity="exit speed / entry speed [-]",
                measured=speed_out / speed_in,
                reference=e,
                tolerance=TOL_RESTITUTION,
                source=source,
                tolerance_reason=REASON_RESTITUTION,
                detail=detail,
            ),
        ]
        if g:
            out.append(
                CaseResult(
                    name=f"contact_drop_{tag}_max_penetration",
                    quantity="largest penetration [m]",
                    measured=_peak(p),
                    reference=ref.max_penetration(),
                    tolerance=TOL_PEAK,
                    source=SOURCE_PENALTY,
                    tolerance_reason=REASON_PEAK,
                    unit="m",
                    detail=detail,
                )
            )
    return out


#: the damped law's force jumps by d v at entry and exit (p' is not 0 where p is): RK44
#: integrates a step across a jump to first order, a velocity error of at most d v h / m
#: per crossing, 2 d h / m over a bounce
JUMP = 2 * D * STEP / M
TOL_TIME = 1e-4
REASON_TIME = (
    "the crossings are interpolated linearly between samples h apart (error p'' h^2 / 8 "
    "over p', 1e-9 s); the oscillator's half period does not depend on the entry speed, "
    f"so the damped law's first-order step error at the force jumps ({JUMP:.0e} of the "
    "speed) moves the contact time only through the field's p_s; the Hill field, "
    "-n^2 z = 1e-7 m/s^2 and no Coriolis along the orbit normal, is 1e-8 of g and 1e-10 "
    "of k/m. Measured 8e-9 without the field, 8e-6 with g (the jumps' share through p_s) "
    "and 9e-6 on the tilted face (Coriolis's share along its normal, see there)"
)
TOL_RESTITUTION = JUMP
REASON_RESTITUTION = (
    f"the damped law's force jump at entry and exit: at most 2 d h / m = {JUMP:.0e} of the "
    "speed over a bounce (a first-order error whose sign depends on where in a step the "
    "crossing falls: measured -5e-4, -5e-4, 1.5e-4, -1.6e-5 at h = 2e-4, 1e-4, 5e-5, "
    "2.5e-5, so it converges to the closed form, which has the linear law pulling for an "
    "instant before the exit, as Exudyn's does); the undamped law, continuous, is within "
    "1e-7 at h = 5e-5"
)
TOL_PEAK = JUMP
REASON_PEAK = (
    f"the entry's force jump changes the speed entering the oscillator by at most d h / m "
    f"and the peak with it ({JUMP / 2:.0e}); the samples' parabola adds (h omega)^4 "
    "(4e-11)"
)


def face_cases(ctx: Context) -> list[CaseResult]:
    """A node hits the +x face of a tilted fixed box obliquely, frictionless."""
    rot = Rotation.from_euler("xyz", [25.0, -35.0, 50.0], degrees=True).as_matrix()
    box = TriangleMesh.box((1.0, 0.8, 0.6))
    mesh = TriangleMesh(box.vertices @ rot.T, box.faces, "tilted box")
    normal = rot[:, 0]
    face_point = rot @ np.array([0.5, 0.0, 0.0])
    # the face's triangles share the diagonal y = -z * 0.8 / 0.6 (body axes): aim off it
    aim = rot @ np.array([0.5, 0.15, 0.12])
    v_local = np.array([-0.6, 0.3, -0.25])  # into the face, sliding along it
    velocity = rot @ v_local
    start = aim + RADIUS * normal - 0.01 * velocity  # 10 ms before touching
    scene = Scene(ORBIT, [M], [start], [velocity])
    contact = Contact(fixed=(mesh,), radius=RADIUS, stiffness=K, damping=D)
    res = _run(scene, contact, 0.06)
    t = res.time
    x = res["frame_position"].values[:, 0]
    vel = res["frame_velocity"].values[:, 0]
    p = RADIUS - (x - face_point) @ normal
    t_in, i_in = _crossing(t, p, rising=True)
    t_out, i_out = _crossing(t, p, rising=False)
    window = slice(i_in - 1, i_out + 1)
    # the Hill frame's own field acts through the contact too (Coriolis 2 n |v| = 1.6e-3
    # m/s^2 has a share along the tilted normal: 1e-4 of the speed over a bounce): its
    # impulse per mass, integrated over the sampled states by the trapezoid rule, is
    # taken out so that what is left is the contact's
    field = hill_acceleration(N, x[window], vel[window])
    impulse = np.trapezoid(field, t[window], axis=0)
    v_before, v_after = vel[i_in - 1], vel[i_out] - impulse
    vn_in, vn_out = v_before @ normal, v_after @ normal
    vt_in, vt_out = v_before - vn_in * normal, v_after - vn_out * normal
    t_c, e = bounce(K, D, M)
    detail = (
        f"box 1 x 0.8 x 0.6 m turned by xyz Euler angles (25, -35, 50) deg, fixed; its +x "
        f"face's normal {np.round(normal, 4).tolist()}; node velocity (normal, tangential) "
        f"= ({v_local[0]}, {np.linalg.norm(v_local[1:]):.4g}) m/s; k = {K:g}, d = {D}, "
        f"m = {M}, no friction; the Hill field's impulse taken out of the exit velocity "
        f"{np.round(impulse, 9).tolist()} m/s"
    )
    tangential = float(np.linalg.norm(vt_out - vt_in) / np.linalg.norm(vt_in))
    return [
        CaseResult(
            name="contact_face_normal_restitution",
            quantity="-v_n(after) / v_n(before) [-]",
            measured=-vn_out / vn_in,
            reference=e,
            tolerance=TOL_FACE,
            source="bounce(k, d, m): e = exp(-zeta pi / sqrt(1 - zeta^2)) along the face normal",
            tolerance_reason=REASON_FACE,
            detail=detail,
        ),
        CaseResult(
            name="contact_face_tangential_kept",
            quantity="|v_t(after) - v_t(before)| / |v_t(before)| [-]",
            measured=tangential,
            reference=0.0,
            rel_error=tangential,
            tolerance=TOL_FACE,
            source="a frictionless face: the contact force is along its normal",
            tolerance_reason=REASON_FACE,
            detail=detail,
        ),
        CaseResult(
            name="contact_face_time",
            quantity="contact time [s]",
            measured=t_out - t_in,
            reference=t_c,
            tolerance=TOL_TIME,
            source="bounce(k, d, m): t_c = pi / sqrt(k/m - (d/2m)^2)",
            tolerance_reason=REASON_TIME,
            unit="s",
            detail=detail,
        ),
    ]


TOL_FACE = JUMP
REASON_FACE = (
    f"the damped law's force jumps at entry and exit ({JUMP:.0e} of the normal speed, see "
    "the drop); the Hill field's impulse is taken out of the exit velocity, which leaves "
    "the share of the field's normal component (Coriolis 2 n |v_t| ~ 1e-3 m/s^2, 1e-4 of "
    "g) in the oscillator's response: 3.6e-5 of the normal speed undamped, converged in h "
    "and 20 times smaller on an orbit 20 times slower; tangentially the field is all "
    "there is (measured 3e-12 once taken out)"
)


def friction_cases(ctx: Context) -> list[CaseResult]:
    """A node resting on the plane under g slides along x at v0 and stops."""
    mu, v0, step = 0.3, 1.0, 2e-4
    contact = Contact(
        fixed=(TriangleMesh.plane(2.0),), radius=RADIUS, stiffness=K, damping=D, friction=mu
    )
    z0 = RADIUS - M * G / K  # the static penetration: no bounce to start
    scene = Scene(ORBIT, [M], [[-0.6, 0.1, z0]], [[v0, 0.0, 0.0]])
    t_stop = v0 / (mu * G)
    res = _run(scene, contact, t_stop + 0.1, step=step, field=(0.0, 0.0, -G), interval=1e-3)
    t = res.time
    x = res["frame_position"].values[:, 0]
    vx = res["frame_velocity"].values[:, 0, 0]
    sliding = (t > 0.1 * t_stop) & (t < 0.9 * t_stop)
    decel = -np.polyfit(t[sliding], vx[sliding], 1)[0]
    stopped, _ = _crossing(t, 0.01 * v0 - vx, rising=True)
    distance = float(np.linalg.norm(x[-1, :2] - x[0, :2]))
    detail = (
        f"mu = {mu}, v0 = {v0} m/s, g = {G} m/s^2, m = {M} kg, k = {K:g} N/m, d = {D} N s/m, "
        f"friction zone {contact.friction_zone} m/s; RK44 h = {step:g} s; Hill frame; "
        f"final speed {np.linalg.norm(res['frame_velocity'].values[-1, 0]):.3g} m/s"
    )
    return [
        CaseResult(
            name="contact_friction_deceleration",
            quantity="sliding deceleration [m/s^2]",
            measured=decel,
            reference=mu * G,
            tolerance=TOL_FRICTION,
            source="Coulomb's law: |F_t| = mu F_n, F_n = m g",
            tolerance_reason=REASON_FRICTION,
            unit="m/s^2",
            detail=detail,
        ),
        CaseResult(
            name="contact_friction_stop_time",
            quantity="time to slow to 1 % of v0 [s]",
            measured=stopped,
            reference=0.99 * t_stop,
            tolerance=TOL_FRICTION,
            source="Coulomb's law: v = v0 - mu g t",
            tolerance_reason=REASON_FRICTION,
            unit="s",
            detail=detail,
        ),
        CaseResult(
            name="contact_friction_stop_distance",
            quantity="stopping distance [m]",
            measured=distance,
            reference=v0 * v0 / (2 * mu * G),
            tolerance=TOL_FRICTION,
            source="Coulomb's law: v0^2 / (2 mu g)",
            tolerance_reason=REASON_FRICTION,
            unit="m",
            detail=detail,
        ),
    ]


TOL_FRICTION = 1e-4
REASON_FRICTION = (
    "below the friction zone v_z = 1e-3 m/s (after the 1 % speed) the force is "
    "proportional to the speed, which lengthens the last distance from v_z^2 / (2 mu g) "
    "to v_z^2 / (mu g) (1e-6 of the whole); Coriolis only turns the sliding velocity, by "
    "2 n t = 7.5e-4 rad over the stop (its cosine: 3e-7); the Hill field 3 n^2 x at "
    "x = -0.6 m is 8e-7 of mu g (the measured 3e-7 ... 7e-7); v(t) is linear between the "
    "samples (the fit and the 1 % crossing exact); the node starts at its static "
    "penetration, so F_n = m g throughout"
)

#: the corner bullets: positions [m] and launch velocities [m/s] in the Hill frame
BULLET_POSITIONS = np.array(
    [[0.0, 0.3, 0.3], [0.0, -0.3, 0.3], [0.0, -0.3, -0.3], [0.0, 0.3, -0.3]]
)
BULLET_VELOCITIES = np.array(
    [[0.8, 0.3, 0.3], [0.8, -0.3, 0.3], [-0.5, -0.3, -0.3], [0.2, 0.6, -0.4]]
)


def exact_relative(n: float, radius: float, state: np.ndarray, t: float) -> np.ndarray:
    """The state (6,) after ``t`` [s] of a point mass in the frame of a circular orbit of
    ``radius`` [m] and mean motion ``n`` [rad/s] under exact inverse-square gravity (the
    frame's Coriolis and centrifugal terms, the origin's own gravity n^2 R x taken out),
    integrated by scipy's DOP853 to 1e-13: the reference of the orbital frame's field."""
    mu = n * n * radius**3

    def rhs(_t, y):
        r, v = y[:3], y[3:]
        q = r + np.array([radius, 0.0, 0.0])
        acc = -mu * q / np.linalg.norm(q) ** 3 + np.array([mu / radius**2, 0.0, 0.0])
        acc += np.array([2 * n * v[1] + n * n * r[0], -2 * n * v[0] + n * n * r[1], 0.0])
        return np.concatenate([v, acc])

    sol = solve_ivp(rhs, (0.0, t), state, method="DOP853", rtol=1e-13, atol=1e-12)
    return sol.y[:, -1]


def free_flight_cases(ctx: Context) -> list[CaseResult]:
    """The corner bullets against CW after 30 s and a quarter orbit, in the Hill frame
    and the orbital frame; the orbital frame also against exact gravity."""
    out = []
    scene = Scene(ORBIT, [0.5] * 4, BULLET_POSITIONS, BULLET_VELOCITIES)
    radius = scene.frame().radius
    state0 = np.hstack([BULLET_POSITIONS, BULLET_VELOCITIES])
    for label, duration, step in (("30s", 30.0, 0.1), ("quarter_orbit", ORBIT.period / 4, 0.5)):
        for frame in ("hill", "orbital"):
            res = _run(scene, None, duration, step=step, frame=frame, interval=duration / 10)
            t = float(res.time[-1])
            r = res["frame_position"].values[-1]
            cw = (state0 @ cw_transition(N, t).T)[:, :3]
            reach = float(np.max(np.linalg.norm(cw, axis=1)))
            err = float(np.max(np.linalg.norm(r - cw, axis=1) / np.linalg.norm(cw, axis=1)))
            detail = (
                f"4 bullets of 0.5 kg from the corners of a 0.6 m square at 0.66 to 0.91 m/s, "
                f"t = {t:.6g} s (n t = {N * t:.4g}), RK44 h = {step} s, frame {frame!r}; "
                f"they reach {reach:.4g} m (|r| / R = {reach / radius:.2e})"
            )
            if frame == "hill":
                tolerance, reason = TOL_CW_HILL, REASON_CW_HILL
            else:
                # the neglected acceleration, at most 3 n^2 r^2 / R, displaces a bullet by at
                # most its t^2 / 2: 1.5 (n t)^2 (r / R) of the distance r it has gone
                tolerance = 1.5 * (N * t) ** 2 * reach / radius
                reason = REASON_CW_ORBITAL
            out.append(
                CaseResult(
                    name=f"contact_free_flight_cw_{frame}_{label}",
                    quantity="worst |r - r_CW| / |r_CW| of 4 bullets [-]",
                    measured=err,
                    reference=0.0,
                    rel_error=err,
                    tolerance=tolerance,
                    source=SOURCE_CW,
                    tolerance_reason=reason,
                    detail=detail,
                )
            )
            if frame == "orbital":
                exact = np.array([exact_relative(N, radius, s, t)[:3] for s in state0])
                cw_off = np.max(np.linalg.norm(cw - exact, axis=1) / np.linalg.norm(exact, axis=1))
                err = float(
                    np.max(np.linalg.norm(r - exact, axis=1) / np.linalg.norm(exact, axis=1))
                )
                out.append(
                    CaseResult(
                        name=f"contact_free_flight_exact_orbital_{label}",
                        quantity="worst |r - r_exact| / |r_exact| of 4 bullets [-]",
                        measured=err,
                        reference=0.0,
                        rel_error=err,
                        tolerance=TOL_CW_HILL,
                        source="exact inverse-square gravity in the rotating frame "
                        "(exact_relative: scipy DOP853 at rtol 1e-13)",
                        tolerance_reason=REASON_CW_HILL,
                        detail=f"{detail}; CW differs from the exact motion by {cw_off:.2e}",
                    )
                )
    return out


TOL_CW_HILL = 1e-8
REASON_CW_HILL = (
    "round-off: the frame positions come back through inertial coordinates of 6.9e6 m "
    "(eps R = 1.5e-9 m, 5e-11 of the 30 m gone after 30 s); RK44's own error, about "
    "(n h)^4 n t, is below 1e-13 at n h <= 5.5e-4"
)
REASON_CW_ORBITAL = (
    "the orbital frame's gravity is exact, CW's linear: the second-order terms of the "
    "field, at most 3 n^2 r^2 / R, displace a bullet by at most their t^2 / 2, i.e. "
    "1.5 (n t)^2 (r / R) of its distance r (the tolerance, computed from the run's n t "
    "and reach); the exact-gravity check beside it shows the run itself is exact"
)


#: the free box of the energy checks [kg] (a 1 m cube) and the pair's reduced mass [kg]
BOX_MASS = 10.0
MU_PAIR = M * BOX_MASS / (M + BOX_MASS)


def energy_cases(ctx: Context) -> list[CaseResult]:
    """A node bounces off a free box 10 times heavier, along the orbit normal."""
    out = []
    v0, gap = 0.5, 0.005
    box = TriangleMesh.box((1.0, 1.0, 1.0))
    for d in (0.0, D):
        target = PlacedBody(box.body(BOX_MASS, "target"))
        # on the top face's centre: the force passes through the box's centre, no torque
        scene = Scene(
            ORBIT, [M], [[0.0, 0.0, 0.5 + RADIUS + gap]], [[0.0, 0.0, -v0]], bodies=(target,)
        )
        contact = Contact(shapes={"target": box}, radius=RADIUS, stiffness=K, damping=d)
        res = _run(scene, contact, 0.06)
        t = res.time
        vn = res["frame_velocity"].values[:, 0]
        vb = res["body_frame_velocity"].values[:, 0]
        gap_z = res["frame_position"].values[:, 0, 2] - res["body_frame_position"].values[:, 0, 2]
        p = RADIUS - (gap_z - 0.5)
        t_in, i_in = _crossing(t, p, rising=True)
        t_out, i_out = _crossing(t, p, rising=False)
        kinetic = 0.5 * M * np.sum(vn * vn, axis=1) + 0.5 * BOX_MASS * np.sum(vb * vb, axis=1)
        momentum = M * vn + BOX_MASS * vb
        before, after = i_in - 1, i_out
        v_rel = float(np.linalg.norm(vn[before] - vb[before]))
        t_c, e = bounce(K, d, MU_PAIR)
        reference = kinetic[before] - 0.5 * MU_PAIR * v_rel**2 * (1 - e * e)
        p_err = float(np.linalg.norm(momentum[after] - momentum[before]) / (M * v0))
        tag = "undamped" if d == 0 else "damped"
        detail = (
            f"node {M} kg at {v0} m/s onto a free 1 m box of {BOX_MASS} kg (reduced mass "
            f"{MU_PAIR:.4g} kg), k = {K:g} N/m, d = {d} N s/m: e = {e:.6g}; kinetic energy "
            f"before {kinetic[before]:.6g} J; Hill frame, RK44 h = {STEP:g} s"
        )
        out += [
            CaseResult(
                name=f"contact_energy_{tag}_kinetic_after",
                quantity="kinetic energy after the bounce [J]",
                measured=kinetic[after],
                reference=reference,
                tolerance=TOL_ENERGY[tag],
                source="momentum conservation and the restitution of the reduced mass: "
                "E_after = E_before - (1 - e^2) mu v_rel^2 / 2, e = bounce(k, d, mu) (d = 0: "
                "E_after = E_before)",
                tolerance_reason=REASON_ENERGY[tag],
                unit="J",
                detail=detail,
            ),
            CaseResult(
                name=f"contact_energy_{tag}_momentum",
                quantity="|change of node + box momentum| / (m v0) [-]",
                measured=p_err,
                reference=0.0,
                rel_error=p_err,
                tolerance=TOL_MOMENTUM,
                source="Newton's third law: Exudyn applies equal and opposite contact forces",
                tolerance_reason=REASON_MOMENTUM,
                detail=detail,
            ),
            CaseResult(
                name=f"contact_energy_{tag}_time",
                quantity="contact time against the free box [s]",
                measured=t_out - t_in,
                reference=t_c,
                tolerance=TOL_TIME,
                source="bounce(k, d, mu) of the reduced mass mu = m M / (m + M): the relative "
                "coordinate obeys mu p'' + d p' + k p = 0",
                tolerance_reason=REASON_TIME,
                unit="s",
                detail=detail,
            ),
        ]
    return out


#: the relative speed's error over a bounce (the damped law's jumps, as for the drop)
JUMP_PAIR = 2 * D * STEP / MU_PAIR
TOL_ENERGY = {"undamped": 1e-5, "damped": 2 * JUMP_PAIR}
REASON_ENERGY = {
    "undamped": "undamped, the law's force is continuous (its rate jumps at entry and exit): "
    "RK44's error at the kinks falls as (h omega)^3 (the undamped drop's restitution: "
    "4e-6, 1.4e-6, 6e-8 at h omega = 0.02, 0.01, 0.005), below 1e-7 at this h omega = "
    "0.0026; the tolerance (h omega)^2 = 7e-6 rounded up bounds it; the Hill field's work "
    "over the bounce is 1e-7 of the energy; d = 0 and no friction take none",
    "damped": f"damped, the force jumps at entry and exit: at most 2 d h / mu = "
    f"{JUMP_PAIR:.1e} of the relative speed, {2 * JUMP_PAIR:.1e} of the energy",
}
TOL_MOMENTUM = 1e-6
REASON_MOMENTUM = (
    "the only external force is the Hill field along the normal, -n^2 z on the node at "
    "z = 0.6 m and 0 on the box at the origin: n^2 z t_c / v0 = 5e-8 of the momentum "
    "(measured 4e-8); margin for round-off"
)


def run(ctx: Context) -> list[CaseResult]:
    return [
        *drop_cases(ctx),
        *face_cases(ctx),
        *friction_cases(ctx),
        *free_flight_cases(ctx),
        *energy_cases(ctx),
    ]
