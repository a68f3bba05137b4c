"""Prototype: the active set updated inside Newton (pre-Newton-residual user function)."""
import sys, time, json, importlib, argparse
import numpy as np
import webmbs as wm
from webmbs import engine
from webmbs.bench.models import _web
integ = importlib.import_module("webmbs.engine.integrate")
P = argparse.ArgumentParser()
P.add_argument("--divisions", type=int, default=10); P.add_argument("--robots", type=int, default=1)
P.add_argument("--spins", type=float, default=10); P.add_argument("--spp", type=int, default=None)
P.add_argument("--mode", default="ssn"); P.add_argument("--from-it", type=int, default=1)
P.add_argument("--max-it", type=int, default=1000, help="switch only in Newton iterations < this")
P.add_argument("--out", default=None)
A = P.parse_args()
STATS = dict(pre_calls=0, pre_switches=0, pre_time=0.0)
_orig = integ._run_settings
def _rs(built, solver, end_time, n_steps):
    s = _orig(built, solver, end_time, n_steps)
    act = built.active_set
    if A.mode == "ssn" and act is not None:
        def pre(mbs, t, newtonIt, discIt):
            if newtonIt < A.from_it or newtonIt >= A.max_it:
                return
            w = time.perf_counter()
            n = act.apply()
            STATS["pre_calls"] += 1; STATS["pre_switches"] += n
            STATS["pre_time"] += time.perf_counter() - w
        built.mbs.SetPreNewtonResidualUserFunction(pre)
    return s
integ._run_settings = _rs
model = _web(A.divisions, A.robots)
solver = model.solver("orbital", A.spp, slack=bool(A.robots), samples_per_spin=10)
sim = wm.Simulation(model, frame="orbital", solver=solver)
built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
T = model.spin_period
t0 = time.perf_counter()
traj = engine.integrate(built, solver, A.spins * T)
w = time.perf_counter() - t0
per = []
print("status", traj.status, traj.time[-1], flush=True)
for k in range(int(traj.time[-1] / T + 1e-6)):
    a = int(np.searchsorted(traj.time, k*T - 1e-9)); b = min(int(np.searchsorted(traj.time, (k+1)*T - 1e-9)), len(traj.time)-1)
    per.append(round(float(traj.sample_wall_times[b]-traj.sample_wall_times[a]),2))
if A.out:
    np.savez(A.out, t=traj.time, x=np.asarray(traj.positions))
print(json.dumps(dict(vars(A), steps=traj.steps, wall=round(w,2), newton=traj.newton_iterations, jac=traj.jacobians, switches=int(built.active_set.switches) if built.active_set else 0, status=traj.status, per_spin=per, **STATS)))
