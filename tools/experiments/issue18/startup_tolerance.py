import sys, time, dataclasses, json
import webmbs as wm
from webmbs import engine
from webmbs.bench.models import _web
div, steps, rel, ab = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
spp = int(sys.argv[5]) if len(sys.argv) > 5 else 100
model = _web(div, 0)
solver = model.solver("orbital", spp, slack=False, samples_per_spin=4)
solver = dataclasses.replace(solver, newton_relative_tolerance=rel, newton_absolute_tolerance=ab)
sim = wm.Simulation(model, frame="orbital", solver=solver)
built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
t0 = time.perf_counter()
traj = engine.integrate(built, solver, steps * solver.step)
w = time.perf_counter() - t0
print(json.dumps(dict(div=div, steps=traj.steps, rel=rel, abs=ab, wall=round(w,2), newton=traj.newton_iterations, jac=traj.jacobians, switches=int(built.active_set.switches), status=traj.status)))
