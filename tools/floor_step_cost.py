"""Cost per RK44 step of webmbs/Exudyn against the compiled floor (webmbs.bench.numba_floor),
same step.

python tools/floor_step_cost.py   (about 15 s; numba compiles on first use)
"""

import webmbs as wm
from webmbs import engine
from webmbs.bench.models import stiff_tether, web_400
from webmbs.bench.numba_floor import FloorModel, floor_cost_per_step

N_STEPS = 2000


def rk44_settings(name: str, model) -> wm.SolverSettings:
    """The web's slack RK44 step, or the tether's axial step 0.5 / omega_max."""
    if name == "web_400":
        return model.solver("orbital", slack=True, explicit=True)
    omega = wm.Simulation(model, frame="orbital").network.highest_axial_frequency()
    return wm.SolverSettings(method="RK44", step=0.5 / omega, output_interval=1000 * 0.5 / omega)


for name, model in (("stiff_tether", stiff_tether()), ("web_400", web_400())):
    settings = rk44_settings(name, model)
    sim = wm.Simulation(model, frame="orbital", solver=settings)
    built = engine.build(sim.network, sim.frame, thread_law="symbolic")
    traj = engine.integrate(built, settings, N_STEPS * settings.step)
    built.release()
    us_exudyn = 1e6 * traj.wall_time / traj.steps
    us_floor = floor_cost_per_step(FloorModel.from_simulation(sim), settings.step, N_STEPS)
    print(
        f"{name}: h = {settings.step:.3g} s, webmbs/Exudyn {us_exudyn:.1f} us/step "
        f"({traj.steps} steps), floor {us_floor:.2f} us/step, "
        f"step_ratio_vs_floor {us_exudyn / us_floor:.1f}"
    )
