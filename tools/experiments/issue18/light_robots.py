import sys, time, json
import numpy as np
import webmbs as wm
from webmbs import engine
from webmbs.web import graph_route
from webmbs.web.reference import reference_web
from webmbs.web.stability import web_stability
div, nrob, mass, spins = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
spp = int(sys.argv[5]) if len(sys.argv) > 5 else None
web = reference_web(div); mesh = web.mesh
routes = [graph_route(mesh, mesh.hub, c) for c in mesh.corners]
model = wm.with_robots(web, [wm.Robot(f"r{k}", mass, routes[k % 4], speed=0.1, acceleration=0.02) for k in range(nrob)]) if nrob else web
solver = model.solver("orbital", spp, slack=bool(nrob), samples_per_spin=10)
sim = wm.Simulation(model, frame="orbital", solver=solver)
T = web.spin_period
t0 = time.perf_counter(); res = sim.run(duration=spins * T); w = time.perf_counter() - t0
st = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
tt = np.asarray(res["position"].time)
ws = np.asarray(res.metadata.get("sample_wall_times", [])) if False else None
rows = []
for k in range(int(spins)):
    m = (tt >= k * T - 1e-9) & (tt < (k + 1) * T - 1e-9)
    rows.append((k, round(float(np.mean(st.com_offset_in_plane[m])), 3), round(float(np.mean(st.slack_fraction[m])), 3)))
print(json.dumps(dict(div=div, robots=nrob, mass=mass, wall=round(w, 2), status=res.metadata.get("status"), steps=res.metadata.get("steps"), stable=bool(st.stable) if hasattr(st, "stable") else None, per_spin=rows)))
