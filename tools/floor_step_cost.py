"""Cost per RK44 step of webmbs/Exudyn against the compiled floor (webmbs.floor), same step.

python tools/floor_step_cost.py   (about 15 s; numba compiles on first use)
"""
import webmbs as wm
from webmbs import bench, engine
from webmbs.floor import FloorModel, floor_cost_per_step

for name, model, frame_step in (("stiff_tether", bench.stiff_tether(), None), ("web_400", bench.web_400(), "slack")):
    if frame_step:
        s = model.solver("orbital", slack=True, explicit=True)
    else:
        sim0 = wm.Simulation(model, frame="orbital")
        omega = sim0.network.highest_axial_frequency()
        s = wm.SolverSettings(method="RK44", step=0.5 / omega, output_interval=1000 * 0.5 / omega)
    sim = wm.Simulation(model, frame="orbital", solver=s)
    n = 2000
    built = engine.build(sim.network, sim.frame, thread_law="symbolic")
    traj = engine.integrate(built, s, n * s.step)
    us_exu = 1e6 * traj.wall_time / traj.steps
    fm = FloorModel.from_simulation(sim)
    us_floor = floor_cost_per_step(fm, s.step, n)
    print(f"{name}: h={s.step:.3g} s, exudyn {us_exu:.1f} us/step ({traj.steps} steps), floor {us_floor:.2f} us/step, ratio {us_exu/us_floor:.1f}")
