"""i18b: post-Newton active-set policies on the slack web (experiment driver, not shipped).

python exp.py --divisions 19 --robots 4 --spins 10 --policy default --json out.json
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

import webmbs as wm
from webmbs import engine
from webmbs.bench.models import _web
import importlib
integ = importlib.import_module("webmbs.engine.integrate")
tl = importlib.import_module("webmbs.engine.tension_law")
from webmbs.engine._exudyn import exu

P = argparse.ArgumentParser()
P.add_argument("--divisions", type=int, default=19)
P.add_argument("--robots", type=int, default=4)
P.add_argument("--spins", type=float, default=10)
P.add_argument("--resolve", default="full", help="full | lag | threshold")
P.add_argument("--threshold", type=float, default=0.5, help="discontinuous.iterationTolerance")
P.add_argument("--switch-iterations", type=int, default=None)
P.add_argument("--jac", default="signal", help="signal | none")
P.add_argument("--eps-h", type=float, default=0.0, help="hysteresis: release below L0(1-eps)")
P.add_argument("--jacobian-every-step", type=int, default=None)
P.add_argument("--ignore-max", type=int, default=None)
P.add_argument("--recommended", type=int, default=None)
P.add_argument("--explicit", action="store_true")
P.add_argument("--steps-per-spin", type=int, default=None)
P.add_argument("--json", default=None)
A = P.parse_args()

STATS = {"pn_calls": 0, "pn_time": 0.0, "set_time": 0.0, "flipback1": 0, "flipback10": 0,
         "repeat_calls": 0}
LOG = []  # (t, wall, newton, jac, switches)
ENGINE = {}

_orig_factory = exu.MainSolverImplicitSecondOrder


def _factory():
    e = _orig_factory()
    ENGINE["e"] = e
    return e


integ.exu.MainSolverImplicitSecondOrder = _factory


class Policy(tl.ActiveSetThreads):
    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.last_switch_step = np.full(len(self.objects), -10**9)
        self.last_dir = np.zeros(len(self.objects), dtype=np.int8)
        self.step_index = 0
        r = self.rest_lengths * (1.0 - A.eps_h)
        self.release2 = r * r

    def apply(self, release=True):
        built = self.built
        q = np.asarray(built.mbs.systemData.GetODE2Coordinates())
        x = built.reference + q[built.ode2_index]
        chord = x[self.ends[:, 1]] - x[self.ends[:, 0]]
        l2 = np.einsum("ij,ij->i", chord, chord)
        stretched = l2 > self.rest_lengths**2
        want = np.where(self.active, l2 >= self.release2, stretched)
        if not release:
            want |= self.active
        changed = np.flatnonzero(want != self.active)
        t0 = time.perf_counter()
        mbs = built.mbs
        for k in changed:
            taut = bool(want[k])
            obj = self.objects[k]
            mbs.SetObjectParameter(obj, "stiffness", float(self.stiffness[k]) if taut else 0.0)
            mbs.SetObjectParameter(obj, "damping", float(self.damping[k]) if taut else 0.0)
        STATS["set_time"] += time.perf_counter() - t0
        if changed.size:
            d = np.where(want[changed], 1, -1).astype(np.int8)
            age = self.step_index - self.last_switch_step[changed]
            back = self.last_dir[changed] == -d
            STATS["flipback1"] += int(np.sum(back & (age <= 1)))
            STATS["flipback10"] += int(np.sum(back & (age <= 10)))
            self.last_switch_step[changed] = self.step_index
            self.last_dir[changed] = d
        self.active[changed] = want[changed]
        if changed.size and A.jac == "signal":
            mbs.solverSignalJacobianUpdate = True
        self.switches += changed.size
        self.last_on = int(np.sum(want[changed]))
        return int(changed.size)

    def __call__(self, mbs, t):
        w0 = time.perf_counter()
        self.calls += 1
        repeat = t == self._last_time
        if not repeat:
            self.step_index += 1
        else:
            STATS["repeat_calls"] += 1
        self._last_time = t
        n = self.apply(release=not repeat)
        STATS["pn_calls"] += 1
        e = ENGINE.get("e")
        if e is not None and not repeat:
            LOG.append((t, time.perf_counter(), int(e.it.newtonStepsCount),
                        int(e.it.newtonJacobiCount), self.switches))
        STATS["pn_time"] += time.perf_counter() - w0
        if A.resolve == "lag":
            return [0.0, -1.0]
        if A.resolve == "catch":  # re-solve only for threads that caught (switched on)
            return [float(self.last_on), -1.0]
        return [float(n), -1.0]


tl.ActiveSetThreads = Policy  # active_set_of looks the class up at call time

_orig_run_settings = integ._run_settings


def _run_settings(built, solver, end_time, n_steps):
    s = _orig_run_settings(built, solver, end_time, n_steps)
    d = s.timeIntegration.discontinuous
    if built.active_set is not None:
        d.iterationTolerance = A.threshold
    if A.ignore_max is not None:
        d.ignoreMaxIterations = bool(A.ignore_max)
    if A.recommended is not None:
        d.useRecommendedStepSize = bool(A.recommended)
    return s


integ._run_settings = _run_settings

model = _web(A.divisions, A.robots)
solver = model.solver("orbital", A.steps_per_spin, slack=bool(A.robots), explicit=A.explicit)
if A.switch_iterations is not None:
    solver = dataclasses.replace(solver, switch_iterations=A.switch_iterations)
if A.jacobian_every_step is not None:
    solver = dataclasses.replace(solver, jacobian_every_step=bool(A.jacobian_every_step))
sim = wm.Simulation(model, frame="orbital", solver=solver)
T = model.spin_period
t0 = time.perf_counter()
res = sim.run(duration=A.spins * T)
wall = time.perf_counter() - t0

from webmbs.web.stability import web_stability  # noqa: E402

mesh = model.mesh
st = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
tt = np.asarray(res["position"].time)
per_spin_slow = []
nsp = int(round(A.spins))
for k in range(nsp):
    m = (tt >= k * T - 1e-9) & (tt < (k + 1) * T - 1e-9)
    per_spin_slow.append({
        "spin": k,
        "com_offset_mean": float(np.mean(st.com_offset_in_plane[m])),
        "spin_rate_mean": float(np.mean(st.spin_rate[m])),
        "slack_fraction_mean": float(np.mean(st.slack_fraction[m])),
    })

spins = []
if LOG:
    L = np.array(LOG)
    for k in range(nsp):
        m = np.flatnonzero((L[:, 0] > k * T + 1e-9) & (L[:, 0] <= (k + 1) * T + 1e-9))
        if m.size == 0:
            continue
        a, b = m[0] - 1 if m[0] > 0 else m[0], m[-1]
        spins.append({"spin": k, "wall_s": float(L[b, 1] - L[a, 1]),
                      "steps": int(b - a), "newton": int(L[b, 2] - L[a, 2]),
                      "jac": int(L[b, 3] - L[a, 3]), "switches": int(L[b, 4] - L[a, 4])})
for s_, p_ in zip(spins, per_spin_slow):
    pass
out = {"args": vars(A), "nodes": int(sim.network.n_nodes), "wall_s": wall,
       "steps": res.metadata.get("steps"), "status": res.metadata.get("status"),
       "stats": STATS, "spins": spins, "slow": per_spin_slow,
       "com_max": float(st.com_offset_in_plane.max()), "spin_end": float(st.spin_rate[-1])}
if spins and len(spins) > 1:
    w = [s["wall_s"] for s in spins[1:]]
    out["wall_per_spin_2_10"] = float(np.mean(w))
    out["spin1_wall"] = spins[0]["wall_s"]
print(json.dumps({k: v for k, v in out.items() if k not in ("slow",)}, indent=None))
for r in per_spin_slow:
    print(r)
if A.json:
    with open(A.json, "w") as f:
        json.dump(out, f, indent=1)
if A.json:
    np.savez(A.json.replace(".json", ".npz"), t=tt, end=np.asarray(res["position"].values[-1]),
             com=st.com_offset_in_plane, spin=st.spin_rate, slack=st.slack_fraction, log=np.array(LOG))
