"""Slow motion of the 121-node reference web with 4 robots: implicit laws vs RK44.

python tools/experiments/issue18/smooth_accuracy.py --divisions 9 --spins 4 --json out.json
"""
import argparse, dataclasses, json, time
import numpy as np
import webmbs as wm
from webmbs.bench.models import _web
from webmbs.web.stability import web_stability

p = argparse.ArgumentParser()
p.add_argument("--divisions", type=int, default=9)
p.add_argument("--spins", type=float, default=4)
p.add_argument("--runs", default="rk44,active_set,smooth:1e-8,smooth:1e-7,smooth:1e-6")
p.add_argument("--json", default=None)
a = p.parse_args()
model = _web(a.divisions, 4)
web = model
T = model.spin_period
out = {}
for run in a.runs.split(","):
    if run == "rk44":
        solver = model.solver("orbital", slack=True, explicit=True)
    else:
        solver = model.solver("orbital", slack=True)
        if run.startswith("smooth"):
            solver = dataclasses.replace(solver, thread_law="smooth",
                                         smooth_strain=float(run.split(":")[1]))
    sim = wm.Simulation(model, frame="orbital", solver=solver)
    t0 = time.perf_counter()
    res = sim.run(duration=a.spins * T)
    wall = time.perf_counter() - t0
    st = web_stability(res, sim.network.masses, model.mesh.hub, areas=model.mesh.thread_area)
    tt = np.asarray(st.time)
    k = np.floor(tt / T + 1e-9).astype(int)
    per = {}
    for name in ("com_offset_in_plane", "spin_rate", "slack_fraction"):
        y = np.asarray(getattr(st, name))
        per[name] = [float(y[k == j].mean()) for j in range(int(np.ceil(a.spins))) if np.any(k == j)]
    out[run] = {"wall_s": wall, "steps": res.metadata["steps"],
                "status": res.metadata.get("status"),
                "com_max": float(np.max(st.com_offset_in_plane)),
                "spin_end": float(st.spin_rate[-1]), "per_spin": per}
    print(run, json.dumps(out[run]), flush=True)
ref = out.get("rk44")
if ref:
    for run, r in out.items():
        if run == "rk44":
            continue
        e = {"com_max_rel": abs(r["com_max"] - ref["com_max"]) / ref["com_max"],
             "spin_end_rel": abs(r["spin_end"] - ref["spin_end"]) / ref["spin_end"]}
        for name in ("com_offset_in_plane", "spin_rate", "slack_fraction"):
            x, y = np.array(r["per_spin"][name]), np.array(ref["per_spin"][name])
            n = min(len(x), len(y))
            e[name + "_per_spin_maxdiff"] = float(np.max(np.abs(x[:n] - y[:n])))
            e[name + "_per_spin_maxrel"] = float(np.max(np.abs(x[:n] - y[:n]) / np.maximum(np.abs(y[:n]), 1e-30)))
        r["vs_rk44"] = e
        print(run, "vs rk44", json.dumps(e), flush=True)
if a.json:
    json.dump(out, open(a.json, "w"), indent=1)
