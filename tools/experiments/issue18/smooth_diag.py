import sys, dataclasses, time, json
import numpy as np
import webmbs as wm
from webmbs import engine
import importlib; I = importlib.import_module("webmbs.engine.integrate")
from webmbs.bench.models import _web
eps = float(sys.argv[1]); jac = sys.argv[2] == "1"; full = sys.argv[3] == "1"; dur = float(sys.argv[4]); relEps = float(sys.argv[5]) if len(sys.argv) > 5 else 1e-7
model = _web(19, 4)
solver = model.solver("orbital", None, slack=True, samples_per_spin=100)
solver = dataclasses.replace(solver, thread_law="smooth", smooth_strain=eps, jacobian_every_step=jac)
orig = I._settings
def patched(*a, **k):
    s = orig(*a, **k)
    s.timeIntegration.newton.useModifiedNewton = not full
    s.timeIntegration.newton.numericalDifferentiation.relativeEpsilon = relEps
    return s
I._settings = patched
sim = wm.Simulation(model, frame="orbital", solver=solver)
built = engine.build(sim.network, sim.engine_frame, thread_law="smooth", smooth_strain=eps)
traj = engine.integrate(built, solver, dur)
print(json.dumps({"eps": eps, "jac_every_step": jac, "full_newton": full, "relEps": relEps, "wall": traj.wall_time, "t_end": float(traj.time[-1]), "steps": traj.steps, "jac": traj.jacobians, "newton": traj.newton_iterations, "status": traj.status[:60]}))
