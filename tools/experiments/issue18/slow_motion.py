import sys, time, json
import numpy as np
import webmbs as wm
from webmbs.model.robots import Robot, with_robots
from webmbs.web.reference import reference_web, edge_route
from webmbs.web.stability import web_stability
div, mass, speed, spins, which = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
web = reference_web(div); mesh = web.mesh
route = edge_route(mesh, div); route = (*route, *route[-2::-1])
model = with_robots(web, [Robot("r0", mass, route, speed=speed, acceleration=speed)])
solver = web.solver("orbital", slack=True, explicit=(which == "rk"))
sim = wm.Simulation(model, frame="orbital", solver=solver)
T = web.spin_period
t0 = time.perf_counter(); res = sim.run(duration=spins * T); w = time.perf_counter() - t0
st = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
t = np.asarray(st.time)
rows = []
for k in range(int(round(spins))):
    m = (t >= k * T - 1e-9) & (t < (k + 1) * T - 1e-9)
    rows.append([float(np.mean(st.com_offset_in_plane[m])), float(np.mean(st.spin_rate[m])), float(np.mean(st.slack_fraction[m]))])
json.dump(dict(which=which, wall=w, steps=res.metadata["steps"], rows=rows, status=res.status), open(f"/tmp/i18c/slow_{div}_{mass}_{speed}_{which}.json", "w"))
print(which, round(w, 1), res.metadata["steps"], res.status)
for r in rows: print(np.round(r, 5))
