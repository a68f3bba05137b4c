"""A web launched stowed at its hub and opened by spin on braked corner reels.

A square net (10 m, 1 mm Dyneema, 1 kg corner satellites, a 10 kg point hub) starts as a
bundle at a quarter of its open size (corners 1.75 m from the hub, every thread slack),
spinning at 4 rad/s about its normal; its four corner ties are paid out by the centrifugal
pull against viscous-braked drums, stopped and locked at their full length, the open web's
hub-to-corner distance (:class:`webmbs.web.stowed.StowedWeb`, orbital frame, on the
near torque-free orbit of the other web cases).

Sources:

- the tie, thread and reel forces are internal and the ties pull the corners towards the
  hub at the centre of mass: the spin angular momentum is conserved, so the web turns at
  omega(t) = H0 / I(t), I(t) = sum m r_perp^2 about the normal through the centre of mass
  (any text on rigid-body dynamics), checked once the web is open (all ties at full length,
  fewer than 5 % of the threads slack) against the corners' measured rate;
- once open and locked, the net is at the centrifugal equilibrium of the open web spinning
  at the rate it turns at, hub held at the centre (:func:`webmbs.web.centrifugal_equilibrium`
  through :meth:`StowedWeb.open_equilibrium`): the corners' radius and the inward pull of
  their threads, which balances m omega^2 r (the split of that pull between tie and edge
  threads is statically indeterminate at these strains, see :func:`equilibrium_cases`).
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs.validate.case import CaseResult, Context
from webmbs.web import square_web
from webmbs.web.stowed import OPEN_FRACTION, StowedWeb

from ._common import torque_free_orbit

SLACK_OPEN = 0.05  # [-]: the net counts as open below this slack fraction


def reel_web(divisions: int, brake: float) -> StowedWeb:
    """The stowed web of the module notes on braked drums of coefficient ``brake`` [N s/m]."""
    mesh = square_web(
        10.0, divisions, material="dyneema", thread_diameter=1e-3, corner_tethers=True
    )
    drum = wm.ReelDrum(inertia=0.005, radius=0.05, law=wm.ViscousBrake(coefficient=brake))
    return StowedWeb(
        torque_free_orbit(), mesh, 4.0, 1.75, drum,
        corner_masses=1.0, hub_mass=10.0, damping_ratio=0.2, stop_length=0.7,
    )  # fmt: skip


def open_phase(web: StowedWeb, res) -> np.ndarray:
    """Samples from which the web stays open to the end (module notes)."""
    lengths = np.column_stack([res[f"free_length_tie{k}"].values for k in range(4)])
    ok = (lengths >= OPEN_FRACTION * web.full_length).all(axis=1)
    ok &= res["web_slack_fraction"].values < SLACK_OPEN
    bad = np.nonzero(~ok)[0]
    phase = np.zeros(len(ok), dtype=bool)
    phase[(bad[-1] + 1 if len(bad) else 0) :] = True
    return phase


def run(ctx: Context) -> list[CaseResult]:
    # quick: a 2 x 2 net on a lighter brake (open after ~8 s of 12); full: 4 x 4, 40 s
    divisions, brake, t_end = (2, 2.5, 12.0) if ctx.quick else (4, 2.5, 40.0)
    web = reel_web(divisions, brake)
    res = wm.Simulation(web, frame="orbital", solver=web.solver()).run(duration=t_end)
    phase = open_phase(web, res)
    n_open = int(phase.sum())
    rate = res["corner_spin_rate"].values
    rigid = res["momentum_spin_rate"].values
    measured = float(rate[phase].mean()) if n_open else float("nan")
    reference = float(rigid[phase].mean()) if n_open else float("nan")
    # the ties' own share of the angular momentum once open: a one-segment drive carries
    # its streaming material's momentum only to O(1/N^2) of it, N = 1 (webmbs.engine.drives)
    lam = web.mesh.thread_mass[web.ties] / web.full_length
    share = float((lam * web.full_length**3 / 3.0).sum() / web.open_web().spin_inertia())
    when = f"open from t = {res.time[phase][0]:.2f} s" if n_open else "never open"
    out = [
        CaseResult(
            name="stowed_web_spin_vs_momentum",
            quantity="corners' spin rate once open",
            measured=measured,
            reference=reference,
            tolerance=share + 5e-4,
            unit="rad/s",
            source="angular momentum conserved: omega = H0 / I(t), I from the sampled "
            "positions (sum m r_perp^2 about the normal through the centre of mass)",
            tolerance_reason=f"the ties' share of the angular momentum, {share:.1e} (one "
            "segment per tie: the streaming tie material's momentum is exact only to "
            "O(1/N^2) of it), plus 5e-4 for the corners' rate taken by differences of "
            "sampled angles; the orbit's gravity gradient is 1e-8 of the Earth's "
            "(_common.torque_free_orbit), and the drift does not change with the step halved",
            detail=f"{when}; spin {web.inertial_spin_rate:.3f} -> {measured:.4f} rad/s "
            f"(H0 / I_open at the rest shape {web.open_spin_rate:.4f})",
        )
    ]
    out += equilibrium_cases(web, res, phase, when)
    return out


def corner_pull(web: StowedWeb, positions: np.ndarray, tensions: np.ndarray) -> np.ndarray:
    """Mean over the corners of the inward resultant of their threads' tensions [N], shape
    (...), at node ``positions`` [m] (..., n, 3) about the centre and ``tensions`` [N]
    (..., s)."""
    pulls = []
    for corner in web.mesh.corners:
        inward = -positions[..., corner, :]
        inward = inward / np.linalg.norm(inward, axis=-1, keepdims=True)
        total = 0.0
        for k in np.nonzero((web.mesh.threads == corner).any(axis=1))[0]:
            i, j = web.mesh.threads[k]
            other = positions[..., j if i == corner else i, :] - positions[..., corner, :]
            unit = other / np.linalg.norm(other, axis=-1, keepdims=True)
            total = total + tensions[..., k] * np.sum(unit * inward, axis=-1)
        pulls.append(total)
    return np.mean(pulls, axis=0)


def equilibrium_cases(web: StowedWeb, res, phase: np.ndarray, when: str) -> list[CaseResult]:
    """The open web's corners against its centrifugal equilibrium: their radius and the
    inward pull of their threads (tie and edge threads together).

    The split of that pull between the tie and the edge threads is not compared: at strains
    of 1e-6 it turns on micrometres of the threads' lengths (statically indeterminate), and
    the run settles with the edge threads carrying part of what the equilibrium's tie
    carries alone."""
    t = res.time
    late = phase & (t >= t[-1] - 3.0)  # the last 3 s of the open phase
    if not late.any():
        late = np.zeros(len(t), dtype=bool)
        late[-1] = True
    omega = float(res["corner_spin_rate"].values[late].mean())
    eq = web.open_equilibrium(omega)
    rel = res["position"].values[late] - res["com_position"].values[late][:, None, :]
    tension = res["tension"].values[late]
    corners = list(web.mesh.corners)
    radius = float(np.linalg.norm(rel[:, corners], axis=-1).mean())
    eq_radius = float(np.linalg.norm(eq.positions[corners], axis=-1).mean())
    pulls = corner_pull(web, rel, tension)
    pull, spread = float(pulls.mean()), float(pulls.std() / pulls.mean())
    source = (
        "webmbs.web.centrifugal_equilibrium of the open web at the measured spin "
        f"{omega:.4f} rad/s, hub held at the centre (StowedWeb.open_equilibrium)"
    )
    return [
        CaseResult(
            name="stowed_web_corner_radius_vs_equilibrium",
            quantity="corners' distance from the centre of mass, last 3 s",
            measured=radius,
            reference=eq_radius,
            tolerance=1e-5,
            unit="m",
            source=source,
            tolerance_reason="the ties lock at their full length; what is left is their "
            "elastic stretch, a strain of ~2e-6 at these tensions, and its share between tie "
            "and edge threads (see the pull case), so 5x that strain",
            detail=when,
        ),
        CaseResult(
            name="stowed_web_corner_pull_vs_equilibrium",
            quantity="inward resultant of each corner's thread tensions, last 3 s (mean)",
            measured=pull,
            reference=float(corner_pull(web, eq.positions, eq.tensions)),
            tolerance=5e-3,
            unit="N",
            source=source + "; at a corner it balances m omega^2 r",
            tolerance_reason="the net still breathes after the stop (damping ratio 0.2 on "
            f"taut threads only): the pull spreads by {spread:.1e} of its mean over the "
            "last 3 s (the tie tension alone by more, as the split shifts), and the pull "
            "goes with omega^2, the rate measured to ~1e-3 (the momentum case): 5e-3",
            detail=f"{when}; tie tension {tension[:, web.ties].mean():.4f} N against the "
            f"equilibrium's {eq.tensions[web.ties].mean():.4f} N (the split is indeterminate)",
        ),
    ]
