"""Case functions of the thesis studies, ready for :func:`webmbs.studies.run_study`.

- :func:`web_stability_case`: the reference web (:mod:`webmbs.web.reference`) with a given
  thread mass, corner-satellite mass and spin rate, one robot of a given mass crawling from
  the hub to the middle of an edge; run in Exudyn and judged by
  :func:`webmbs.web.study.stability_sweep` (one value), i.e. by
  :func:`webmbs.web.stability.web_stability`. Reduced to scalars: the verdict, the largest
  centre-of-mass offsets, slack fraction, peak tension and stress, ...
- :func:`release_case`: an MMET payload thrown from the top of the swing of a rigid
  spinning tether (:func:`webmbs.throw.release.rigid_tip_state`,
  :func:`webmbs.throw.release.release_outcome`),
  as in ``models/release_error_analysis.py``: apogee, perigee and inclination of the
  payload's orbit; an optional release-timing jitter is drawn from the per-case ``seed``.

Both are module-level functions, so Dask workers unpickle them by reference.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.studies.metrics import declare_metrics

_WEB_METRICS = {
    "stable": ("", "web_stability verdict: True if stable and the run completed"),
    "completed": (
        "",
        "the run had an equilibrium to start from and reached its end time (or its verdict, "
        "with stop_at_verdict)",
    ),
    "max_com_offset": ("m", "largest in-plane offset of the web's centre of mass from the hub"),
    "max_normal_offset": ("m", "largest offset of the web's centre of mass along its normal"),
    "max_slack_fraction": ("-", "largest fraction of threads slack at once"),
    "longest_slack": ("s", "longest time any thread stayed slack"),
    "peak_tension": ("N", "largest thread tension"),
    "peak_stress": ("Pa", "largest thread stress"),
    "spin_rate_end": ("rad/s", "mean spin rate of the web at the end of the run"),
    "broken_threads": ("-", "threads that broke during the run"),
    "end_time": ("s", "simulated time reached (the verdict's time if the run stopped there)"),
}

SOLVERS = ("explicit", "implicit")


def _loaded_web(
    web_mass: float,
    robot_mass: float,
    spin_rate: float,
    satellite_mass: float,
    divisions: int,
    hub_mass: float,
    robot_speed: float,
    return_trip: bool = False,
) -> tuple[Any, float]:
    """The reference web of :func:`web_stability_case` with its robot (the arguments
    checked here), and the web's spin period [s]."""
    web_mass = v.positive("web_mass", web_mass, "kg")
    robot_mass = v.non_negative("robot_mass", robot_mass, "kg")
    spin_rate = v.positive("spin_rate", spin_rate, "rad/s")
    satellite_mass = v.non_negative("satellite_mass", satellite_mass, "kg")
    divisions = v.integer_at_least("divisions", divisions, 2)
    robot_speed = v.positive("robot_speed", robot_speed, "m/s")
    from webmbs.model.robots import Robot, with_robots
    from webmbs.web.reference import edge_route, reference_mesh, reference_web

    base = reference_mesh(divisions)
    mesh = dataclasses.replace(
        base, thread_density=base.thread_density * web_mass / base.total_mass
    )
    web = reference_web(
        divisions,
        mesh=mesh,
        spin_rate=spin_rate,
        corner_masses=satellite_mass,
        hub_mass=hub_mass,
    )
    model: Any = web
    if robot_mass > 0.0:
        route = edge_route(mesh, divisions)
        if return_trip:  # out to the edge and back over the same nodes
            route = (*route, *route[-2::-1])
        robot = Robot("r0", robot_mass, route, speed=robot_speed, acceleration=robot_speed)
        model = with_robots(web, [robot])
    return model, web.spin_period


def _web_metrics(case: Any) -> dict[str, float | bool]:
    """The metrics of ``_WEB_METRICS`` from one :class:`~webmbs.web.study.StabilityCase`."""
    row = case.row()
    return {
        "stable": case.verdict == "stable",
        "completed": case.verdict in ("stable", "unstable"),
        "max_com_offset": row["offset_max"],
        "max_normal_offset": row["normal_max"],
        "max_slack_fraction": row["slack_max"],
        "longest_slack": row["longest_slack"],
        "peak_tension": row["peak_tension"],
        "peak_stress": row["peak_stress"],
        "spin_rate_end": row["spin_end"],
        "broken_threads": float(case.broken),
        "end_time": _end_time(case),
    }


def _end_time(case: Any) -> float:
    """The simulated time a case reached [s] (NaN: no run)."""
    st = case.stability
    return math.nan if st is None else float(st.time[-1])


@declare_metrics(**_WEB_METRICS)
def web_stability_case(
    web_mass: float,
    robot_mass: float,
    spin_rate: float,
    satellite_mass: float,
    *,
    divisions: int = 4,
    spins: float = 1.0,
    hub_mass: float = 10.0,
    robot_speed: float = 0.5,
    frame: str = "orbital",
    solver: str = "explicit",
    stop_at_verdict: bool = False,
    return_trip: bool = False,
    slack_verdict: bool = True,
) -> dict[str, float | bool]:
    """One spinning-web stability run (thesis ch. 6) reduced to scalar metrics.

    The reference web (20 m square, 0.5 mm Dyneema threads, ``divisions`` cells per edge,
    500 km circular orbit, damping ratio 0.05, pretensioned) with its threads' density
    scaled to total ``web_mass`` (section and E A kept, as the ``web_mass`` sweep of
    ``models/web_stability.py`` does), ``satellite_mass`` on each of its four corners and a
    ``hub_mass`` hub, spinning at ``spin_rate``. One robot of ``robot_mass`` crawls at
    ``robot_speed`` (equal ramps of ``robot_speed`` [m/s^2]) from the hub to the middle of
    one edge (and back, with ``return_trip``); ``robot_mass = 0`` runs the web without it.
    ``spins`` spin periods with ``solver``: RK44 at three times the threads' axial step
    (:func:`webmbs.web.study.explicit_solver`) by default.

    Args:
        web_mass: mass of the threads [kg], > 0.
        robot_mass: mass of the robot [kg], >= 0.
        spin_rate: spin rate about the web's normal relative to LVLH [rad/s], > 0.
        satellite_mass: mass of each corner satellite [kg], >= 0.
        divisions: cells per edge, >= 2 (the cost grows with it: see the studies design
            note).
        spins: simulated time in spin periods, > 0.
        hub_mass: hub mass [kg], >= 0.
        robot_speed: the robot's crawl speed [m/s], > 0.
        frame: ``"orbital"``, ``"hill"`` or ``"inertial"``.
        solver: ``"explicit"`` (RK44 at three times the threads' axial step, the
            reference) or ``"implicit"`` (:meth:`webmbs.web.WebSystem.solver` with
            ``slack=True``: generalised-alpha with the threads' active set, co-rotating in
            the orbital frame; the full-size maps' solver).
        stop_at_verdict: end the run once the centre-of-mass offset breaks the verdict's
            limit (:class:`webmbs.web.OffsetWatch`; the verdict is then "unstable" and the
            other metrics are those up to that time, ``end_time``).
        return_trip: the robot crawls to the edge and back over the same threads, turning
            at once at the edge node (the engine applies the impulse, as at every corner).
        slack_verdict: judge by the longest slack time too (a thread slack for more than a
            quarter spin is unstable); False judges by the centre-of-mass offsets only, as
            the thesis read its verdicts from centre-of-mass plots (``longest_slack`` stays
            a metric).

    Returns:
        The metrics declared in ``web_stability_case.metrics`` (units there); NaN where the
        run gave no samples (no equilibrium, or a stop at t = 0).

    Raises:
        InputError: an argument out of its range.
    """
    v.one_of("solver", solver, SOLVERS)
    stop_at_verdict = v.flag("stop_at_verdict", stop_at_verdict)
    return_trip = v.flag("return_trip", return_trip)
    slack_verdict = v.flag("slack_verdict", slack_verdict)
    spins = v.positive("spins", spins)
    model, period = _loaded_web(
        web_mass,
        robot_mass,
        spin_rate,
        satellite_mass,
        divisions,
        hub_mass,
        robot_speed,
        return_trip,
    )
    settings = None  # stability_sweep's RK44 reference
    if solver == "implicit":
        settings = model.solver(frame, slack=robot_mass > 0.0)
    return _judged(model, spins * period, frame, settings, stop_at_verdict, slack_verdict)


def _judged(
    model: Any,
    duration: float,
    frame: str,
    settings: Any,
    stop_at_verdict: bool,
    slack_verdict: bool,
) -> dict[str, float | bool]:
    """The metrics of one ``stability_sweep`` run of ``model`` for ``duration`` [s]."""
    from webmbs.web.study import stability_sweep

    sweep = stability_sweep(
        "case",
        "",
        [0.0],
        lambda _: model,
        duration=duration,
        frame=frame,
        solver=settings,
        stop_at_verdict=stop_at_verdict,
        # longer than the run: no thread can break the slack-time limit
        max_slack_time=None if slack_verdict else duration + 1.0,
    )
    return _web_metrics(sweep.cases[0])


@declare_metrics(
    apogee_altitude=("m", "apogee altitude of the released payload (inf: escape)"),
    perigee_altitude=("m", "perigee altitude of the released payload"),
    inclination=("rad", "inclination of the released payload's orbit"),
    delta_v=("m/s", "payload speed relative to the centre of mass at release"),
    escaped=("", "the payload is not bound (e >= 1)"),
    release_time=("s", "when the payload was released, with the jitter"),
)
def release_case(
    spin_rate: float,
    tether_length: float,
    payload_mass: float,
    counterweight_mass: float,
    *,
    release_delay: float = 0.0,
    tilt: float = 0.0,
    altitude: float = 400e3,
    orbit_inclination: float = math.radians(28.5),
    timing_jitter: float = 0.0,
    seed: int = 0,
) -> dict[str, float | bool]:
    """An MMET payload release (thesis ch. 4) reduced to its orbit.

    A rigid tether spins at ``spin_rate`` in the orbit plane tilted by ``tilt`` about its
    centre of mass on a circular ``altitude`` orbit; the tip-to-tip ``tether_length`` is split
    at the centre of mass, so the masses set the payload's arm. The payload is let go
    ``release_delay`` after passing the upper vertical, plus a Gaussian timing error of
    standard deviation ``timing_jitter`` drawn with ``numpy.random.default_rng(seed)`` (the
    study runner passes a per-case seed).

    Args:
        spin_rate: the tether's rate relative to LVLH [rad/s].
        tether_length: tip-to-tip length [m], > 0.
        payload_mass: payload mass [kg], > 0.
        counterweight_mass: mass at the other end [kg], > 0.
        release_delay: nominal release time after the upper vertical [s].
        tilt: out-of-plane angle of the swing plane [rad].
        altitude: altitude of the centre of mass's circular orbit [m], > 0.
        orbit_inclination: its inclination [rad].
        timing_jitter: standard deviation of the release-time error [s], >= 0.
        seed: seed of the timing error.
    """
    import webmbs as wm
    from webmbs.throw.release import release_outcome, rigid_tip_state

    spin_rate = v.real("spin_rate", spin_rate, "rad/s")
    tether_length = v.positive("tether_length", tether_length, "m")
    payload_mass = v.positive("payload_mass", payload_mass, "kg")
    counterweight_mass = v.positive("counterweight_mass", counterweight_mass, "kg")
    timing_jitter = v.non_negative("timing_jitter", timing_jitter, "s")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"'seed' must be an integer (got {type(seed).__name__} {seed!r})")
    jitter = timing_jitter * float(np.random.default_rng(int(seed)).standard_normal())
    t = v.real("release_delay", release_delay, "s") + jitter
    orbit = wm.Orbit.circular(altitude=altitude, inclination=orbit_inclination)
    arm = tether_length * counterweight_mass / (counterweight_mass + payload_mass)
    r, vel = rigid_tip_state(orbit, t, arm, 0.0, spin_rate, alpha=v.real("tilt", tilt, "rad"))
    out = release_outcome(t, r, vel, com_velocity=orbit.state_at(t).velocity)
    return {
        "apogee_altitude": out.apogee_altitude,
        "perigee_altitude": out.perigee_altitude,
        "inclination": out.inclination,
        "delta_v": out.delta_v,
        "escaped": out.escaped,
        "release_time": t,
    }


__all__ = ["release_case", "web_stability_case"]
