"""Events mean the same physical instant in every frame (issue 16, section 1).

A 20 km tether spinning at 0.01 rad/s releases end B as its line passes the local vertical
(``Release("end_b", angle=0.0)``). Before the fix the crossing test read the simulation
frame's coordinates as Earth-centred, so the orbital frame released at psi = +111 deg and
the Hill frame at +151 deg; every frame must now release at psi = 0 within one step's turn,
and put the payload on the same orbit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.orbits.elements import elements_from_state
from webmbs.units import deg, km

SPIN = 0.01  # psi rate relative to the LVLH frame [rad/s]
STEP = 0.2  # [s]: every frame at the same RK44 step (omega_max h = 0.88), one "step's turn"


def _system(release: wm.Release) -> wm.TetherSystem:
    return wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=500 * km),
        tether=wm.Tether.from_material(
            wm.material("dyneema"), 20 * km, diameter=3e-3, n_segments=4, damping_ratio=0.05
        ),
        end_a=wm.PointMass(1000.0, "mother"),
        end_b=wm.PointMass(500.0, "payload"),
        attitude=wm.Attitude(psi=-20 * deg, psi_rate=SPIN),
        releases=(release,),
    )


def _solver(frame: str) -> wm.SolverSettings:
    co_rotation = {"co_rotation_rate": 0.0} if frame == "co-rotating" else {}
    return wm.SolverSettings(method="RK44", step=STEP, output_interval=STEP, **co_rotation)


def _run(frame: str, release: wm.Release) -> wm.Results:
    system = _system(release)
    sim_frame = "orbital" if frame == "co-rotating" else frame
    return wm.Simulation(system, frame=sim_frame, solver=_solver(frame)).run(duration=60.0)


FRAMES = ("inertial", "orbital", "hill", "co-rotating")


@pytest.fixture(scope="module")
def released() -> dict[str, wm.Results]:
    return {f: _run(f, wm.Release("end_b", angle=0.0)) for f in FRAMES}


def _release_psi(res: wm.Results) -> float:
    t_cut = res.metadata["cut_times_s"]["release end_b"]
    return float(np.interp(t_cut, res.time, res["psi"].values))


def _apogee(res: wm.Results) -> float:
    r, v = res["position"].values[-1, -1], res["velocity"].values[-1, -1]
    return elements_from_state(r, v).apogee_radius


def test_angle_release_fires_at_the_same_psi_in_every_frame(released):
    """psi = 0 crossing within one step's turn ((spin + n) h) in all four frames."""
    n = wm.Orbit.circular(altitude=500 * km).mean_motion
    one_step = (SPIN + n) * STEP
    for frame, res in released.items():
        assert "release end_b" in res.metadata["cut_times_s"], frame
        psi = _release_psi(res)
        assert abs(psi) <= one_step, f"{frame}: released at psi = {math.degrees(psi):.3f} deg"


def test_angle_release_gives_the_same_payload_orbit_in_every_frame(released):
    """The payload's apogee agrees across frames to 0.1 % of the radius (the issue's bound;
    a release one step apart moves it by about 2 L omega h / v ~ 1e-5 of it)."""
    apogees = {f: _apogee(r) for f, r in released.items()}
    ref = apogees["inertial"]
    for frame, apogee in apogees.items():
        assert abs(apogee - ref) <= 1e-3 * ref, (frame, apogee, ref)


def test_when_condition_sees_the_same_state_in_every_frame():
    """A user's ``when`` gets one EventState: inertial positions from the Earth's centre
    (|r| about 6.9e6 m in every frame) and the line's psi; its release time agrees across
    frames to one step."""
    seen: dict[str, list[float]] = {}
    times = {}
    for frame in FRAMES:
        radii = seen.setdefault(frame, [])

        def when(state: wm.EventState, radii=radii) -> bool:
            radii.append(float(np.linalg.norm(state.positions[0])))
            return state.psi >= -10 * deg

        res = _run(frame, wm.Release("end_b", when=when))
        times[frame] = res.metadata["cut_times_s"]["release end_b"]
    r0 = wm.R_EARTH + 500 * km
    for frame, radii in seen.items():
        assert radii and all(abs(r - r0) < 25 * km for r in radii), frame
    for frame, t in times.items():
        assert abs(t - times["inertial"]) <= STEP * (1 + 1e-9), (frame, t)
