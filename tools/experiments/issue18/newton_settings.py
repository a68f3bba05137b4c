import sys, time, json, importlib
import numpy as np
import webmbs as wm
from webmbs import engine
from webmbs.bench.models import _web
integ = importlib.import_module("webmbs.engine.integrate")
div, robots, spins, spp, mode = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
_orig = integ._settings
def _s(*a, **k):
    s = _orig(*a, **k)
    n = s.timeIntegration.newton
    for m in mode.split(","):
        if m == "full": n.useModifiedNewton = False
        if m.startswith("maxit"): n.maxIterations = int(m[5:])
        if m.startswith("mmit"): n.maxModifiedNewtonIterations = int(m[4:])
        if m.startswith("contr"): n.modifiedNewtonContractivity = float(m[5:])
        if m == "noadapt": s.timeIntegration.adaptiveStep = False
        if m == "rec": s.timeIntegration.adaptiveStepRecoveryIterations = 1000
        if m.startswith("si"): s.timeIntegration.discontinuous.maxIterations = int(m[2:])
    return s
integ._settings = _s
model = _web(div, robots)
solver = model.solver("orbital", spp, slack=bool(robots), samples_per_spin=10)
sim = wm.Simulation(model, frame="orbital", solver=solver)
built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
T = model.spin_period
t0 = time.perf_counter()
traj = engine.integrate(built, solver, spins * T)
w = time.perf_counter() - t0
per = []
for k in range(int(spins)):
    a = int(np.searchsorted(traj.time, k*T - 1e-9)); b = min(int(np.searchsorted(traj.time, (k+1)*T - 1e-9)), len(traj.time)-1)
    per.append(round(float(traj.sample_wall_times[b]-traj.sample_wall_times[a]),2))
np.savez(f"/tmp/i18c/nw_{div}_{robots}_{spp}_{mode}.npz", t=traj.time, x=np.asarray(traj.positions))
print(json.dumps(dict(div=div, robots=robots, spp=spp, mode=mode, steps=traj.steps, wall=round(w,2), newton=traj.newton_iterations, jac=traj.jacobians, switches=int(built.active_set.switches) if built.active_set else 0, status=traj.status, per_spin=per)))
