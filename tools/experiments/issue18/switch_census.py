import time, json, importlib
import numpy as np
import webmbs as wm
from webmbs import engine
from webmbs.bench.models import _web
tl = importlib.import_module("webmbs.engine.tension_law")
REC = []
class Rec(tl.ActiveSetThreads):
    def apply(self, release=True):
        built = self.built
        q = np.asarray(built.mbs.systemData.GetODE2Coordinates())
        x = built.reference + q[built.ode2_index]
        chord = x[self.ends[:, 1]] - x[self.ends[:, 0]]
        L = np.sqrt(np.einsum("ij,ij->i", chord, chord))
        strain = L / self.rest_lengths - 1
        want = strain > 0
        if not release:
            want |= self.active
        ch = np.flatnonzero(want != self.active)
        t = self._last_time if self._last_time is not None else 0.0
        for k in ch:
            REC.append((t, k, strain[k], want[k]))
        self._strain = strain
        return super().apply(release)
tl.ActiveSetThreads = Rec
model = _web(10, 1)
solver = model.solver("orbital", None, slack=True, samples_per_spin=10)
sim = wm.Simulation(model, frame="orbital", solver=solver)
built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
T = model.spin_period
traj = engine.integrate(built, solver, 7.5 * T)
act = built.active_set
R = np.array(REC)
np.savez("/tmp/i18c/who.npz", rec=R, ends=act.ends, L0=act.rest_lengths, x=np.asarray(traj.positions), t=traj.time, strain=act._strain, active=act.active, k=act.stiffness)
print(traj.status, len(R))
