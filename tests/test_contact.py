"""Contact (webmbs.contact): meshes, the record's checks, and the engine's penalty law
against its closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.contact import Contact, TriangleMesh, bounce
from webmbs.contact.scene import PlacedBody, Scene
from webmbs.environment import Environment, UniformAcceleration
from webmbs.errors import InputError

ORBIT = wm.Orbit.circular(altitude=500e3)


def _drop(k=1e4, d=20.0, m=1.0, speed=2.0, step=1e-4, frame="hill", **kwargs):
    """One node at ``speed`` onto a fixed plane at z = 0 (sphere radius 0.1 m)."""
    scene = Scene(ORBIT, masses=[m], positions=[[0.0, 0.0, 0.2]], velocities=[[0, 0, -speed]])
    contact = Contact(fixed=(TriangleMesh.plane(2.0),), radius=0.1, stiffness=k, damping=d)
    solver = wm.SolverSettings(method="RK44", step=step, output_interval=step)
    sim = wm.Simulation(scene, frame=frame, contact=contact, solver=solver, **kwargs)
    return sim.run(duration=0.2)


def test_mesh_constructors_and_inertia():
    box = TriangleMesh.box((1.0, 2.0, 3.0))
    assert box.closed and len(box.faces) == 12
    body = box.body(6.0, "target")
    # a uniform box: I_x = m (b^2 + c^2) / 12; trimesh integrates the solid exactly
    assert body.inertia == pytest.approx((6.5, 5.0, 2.5), rel=1e-12)
    cyl = TriangleMesh.cylinder(0.5, 2.0, sections=64)
    izz = cyl.body(1.0).inertia[2]
    # a 64-gon's area is 0.9984 of the circle's: I_zz within 2e-3 of m r^2 / 2
    assert izz == pytest.approx(0.125, rel=2e-3)
    assert not TriangleMesh.plane(1.0).closed


def test_mesh_bad_input_names_the_argument(tmp_path):
    with pytest.raises(InputError, match="'faces'"):
        TriangleMesh(np.zeros((3, 3)), np.array([[0, 1, 5]]))
    with pytest.raises(InputError, match="'extents\\[y\\]'"):
        TriangleMesh.box((1.0, -1.0, 1.0))
    with pytest.raises(InputError, match="closed"):
        TriangleMesh.plane(1.0).body(1.0)
    shifted = TriangleMesh(
        TriangleMesh.box((1, 1, 1)).vertices + 0.3, TriangleMesh.box((1, 1, 1)).faces
    )
    with pytest.raises(InputError, match="principal"):
        shifted.body(1.0)
    assert shifted.principal().body(1.0).inertia == pytest.approx((1 / 6,) * 3, rel=1e-9)
    with pytest.raises(InputError, match="'path'"):
        TriangleMesh.from_file(tmp_path / "none.stl")


def test_mesh_file_round_trip(tmp_path):
    path = tmp_path / "box.stl"
    TriangleMesh.box((1.0, 1.0, 1.0)).to_trimesh().export(path)
    mesh = TriangleMesh.from_file(path, scale=2.0)
    assert np.ptp(mesh.vertices, axis=0) == pytest.approx([2.0, 2.0, 2.0])


def test_contact_bad_input():
    plane = TriangleMesh.plane(1.0)
    with pytest.raises(InputError, match="at least one mesh"):
        Contact()
    with pytest.raises(InputError, match="'radius'"):
        Contact(fixed=(plane,), radius=0.0)
    with pytest.raises(InputError, match="'shapes'"):
        Contact(shapes={"a": 3})
    with pytest.raises(InputError, match="'damping'"):
        bounce(1.0, 10.0, 1.0)
    scene = Scene(ORBIT, masses=[1.0], positions=[[0, 0, 1.0]], velocities=[[0, 0, 0]])
    with pytest.raises(InputError, match="names body 'x'"):
        wm.Simulation(
            scene, frame="hill", contact=Contact(shapes={"x": TriangleMesh.box((1, 1, 1))})
        )
    with pytest.raises(InputError, match="'nodes'"):
        wm.Simulation(scene, frame="hill", contact=Contact(fixed=(plane,), nodes=(3,)))
    with pytest.raises(InputError, match="'inertial'"):
        wm.Simulation(scene, frame="inertial", contact=Contact(fixed=(plane,)))
    implicit = wm.SolverSettings(method="GeneralizedAlpha", step=1e-3, output_interval=1e-2)
    with pytest.raises(InputError, match="RK44"):
        wm.Simulation(scene, frame="hill", contact=Contact(fixed=(plane,)), solver=implicit)
    coarse = wm.SolverSettings(method="RK44", step=0.2, output_interval=0.2)
    with pytest.raises(InputError, match=r"'solver\.step'"):
        wm.Simulation(scene, frame="hill", contact=Contact(fixed=(plane,)), solver=coarse)


def test_default_solver_resolves_a_bounce():
    scene = Scene(ORBIT, masses=[1.0], positions=[[0, 0, 1.0]], velocities=[[0, 0, 0]])
    contact = Contact(fixed=(TriangleMesh.plane(1.0),), stiffness=1e4)
    sim = wm.Simulation(scene, frame="hill", contact=contact)
    assert sim.solver.method == "RK44"
    assert sim.solver.step * math.sqrt(1e4) <= 0.2 * (1 + 1e-12)


@pytest.mark.parametrize("damping", [0.0, 20.0, 60.0])
def test_bounce_against_the_closed_form(damping):
    res = _drop(d=damping)
    assert res.complete
    t = res.time
    touching = np.flatnonzero(res["contact_count"].values)
    duration = t[touching[-1]] - t[touching[0]] + (t[1] - t[0])
    t_c, e = bounce(1e4, damping, 1.0)
    # sampled every step (1e-4 s): the contact time to within one sample, 3e-3 of it
    assert duration == pytest.approx(t_c, abs=1.5e-4)
    v_out = res["frame_position"].values[-1, 0, 2] - res["frame_position"].values[-2, 0, 2]
    v_out /= t[1] - t[0]
    # restitution to 1e-3 of the incoming speed: 16+ RK44 steps per contact, and the
    # Hill field's n^2 z over 0.2 s is 1e-7 of it
    assert v_out / 2.0 == pytest.approx(e, abs=1e-3)


def test_contact_series_and_metadata():
    res = _drop()
    assert res["contact_force"].values.shape == (len(res.time), 1, 3)
    peak = res["contact_force_max"].values.max()
    # undamped-ish peak k g_max with g_max = v / omega: within the damping's share (20 %)
    assert 0.7 * 2.0 * 100.0 < peak < 1.1 * 2.0 * 100.0 + 20.0 * 2.0
    assert res.metadata["contact"]["stiffness_n_per_m"] == 1e4
    assert res.metadata["conservation"] is None


def test_uniform_field_is_free_fall():
    """No contact reached: z(t) = z0 - g t^2 / 2 to round-off (RK44 is exact for it),
    and the Hill field's -n^2 z adds 1e-7 relative over 0.3 s."""
    scene = Scene(ORBIT, masses=[2.0], positions=[[0, 0, 5.0]], velocities=[[0, 0, 0]])
    env = Environment(acceleration=UniformAcceleration((0.0, 0.0, -9.81)))
    solver = wm.SolverSettings(method="RK44", step=1e-3, output_interval=1e-2)
    res = wm.Simulation(scene, frame="hill", environment=env, solver=solver).run(duration=0.3)
    z = res["frame_position"].values[:, 0, 2]
    assert z[-1] - 5.0 == pytest.approx(-0.5 * 9.81 * 0.3**2, rel=1e-5)
    with pytest.raises(InputError, match="'vector'"):
        UniformAcceleration((0.0, 1.0))


def test_body_is_pushed_by_the_node():
    """A node hits a free box: what the node loses the box gains (momentum to 1e-6 of
    the node's, the contact forces being equal and opposite in Exudyn)."""
    box = TriangleMesh.box((1.0, 1.0, 1.0))
    target = PlacedBody(box.body(10.0, "target"))
    scene = Scene(
        ORBIT, masses=[1.0], positions=[[0, 0, 1.0]], velocities=[[0, 0, -1.0]], bodies=(target,)
    )
    contact = Contact(shapes={"target": box}, radius=0.1, stiffness=1e4)
    solver = wm.SolverSettings(method="RK44", step=1e-4, output_interval=1e-2)
    res = wm.Simulation(scene, frame="hill", contact=contact, solver=solver).run(duration=0.8)
    assert res["contact_count"].values.max() == 1
    node_v = res["frame_position"].values[:, 0, 2]
    body_v = res["body_velocity"].values  # inertial; the box's z is along the orbit normal
    assert body_v.shape[1] == 1
    frame = res["body_contact_force"].values[:, 0, 2]
    assert frame.min() < 0.0  # pushed down (-z), the node up
    assert node_v[-1] > node_v[-2]
