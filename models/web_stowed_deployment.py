"""A square web launched stowed at its hub and opened by spin, under two payout laws.

A 10 m Dyneema net (1 mm threads) with four 1 kg corner satellites and a 10 kg point hub
starts as a bundle 1.75 m in radius (every node at a quarter of its open position, every
thread slack), spinning at 4 rad/s about its normal on a 500 km orbit (orbital frame). Its
four corner ties, from the hub to the corner satellites, are paid out to their full length
(the open web's hub-to-corner distance, 7.07 m) by

- ``quintic``: a reel motor following a commanded smooth length (zero rate and
  acceleration at both ends) over ``payout_time``;
- ``reel``: a braked drum (viscous brake) that the centrifugal pull pays out, stopped
  uniformly over the last ``stop_length`` and locked at the full length
  (:class:`webmbs.web.stowed.ReelEndStop`).

For each law the script reports the spin against angular-momentum conservation (the
corners' rate against H0 / I(t), I(t) = sum m r_perp^2 about the normal through the centre
of mass, from the sampled positions), the time to open (every tie at 99.9 % of its full
length and fewer than 5 % of the net's threads slack from then to the end of the run), the
slack fraction of the net's threads over time and the peak tensions of net and ties; it
writes the comparison plot, a JSON summary and both runs' results.

Left out by the point-mass model: threads pass through each other and through the hub (no
self-contact, no folding pattern: the bundle is the open net scaled down), the hub has no
inertia of its own, and each tie is a single segment (its streaming material's momentum is
exact only to the tie's own share of the angular momentum, about 2e-3 here).

python models/web_stowed_deployment.py [--quick] [--out DIR]
webmbs run models/web_stowed_deployment.py [--param law=reel --param brake=6 ...] [--t-end S]
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.results import atomic_write
from webmbs.units import km
from webmbs.web import StowedWeb, square_web

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (500 * km, "m", "altitude of the circular orbit"),
    "side": (10.0, "m", "side of the square web"),
    "divisions": (4, "-", "cells along each side"),
    "material": ("dyneema", "-", "thread material (webmbs.catalogue.materials)"),
    "thread_diameter": (1e-3, "m", "thread (and tie) diameter"),
    "corner_masses": (1.0, "kg", "mass of each corner satellite"),
    "hub_mass": (10.0, "kg", "mass of the point hub"),
    "spin_rate": (4.0, "rad/s", "spin of the stowed bundle relative to the orbital frame"),
    "stow_radius": (1.75, "m", "the corners' distance from the hub at t = 0"),
    "damping_ratio": (0.2, "-", "axial damping ratio of threads and ties"),
    "law": ("quintic", "-", "payout law of a single run (webmbs run): quintic or reel"),
    "payout_time": (30.0, "s", "duration of the commanded quintic payout"),
    "drum_inertia": (0.005, "kg m^2", "moment of inertia of each tie's drum"),
    "drum_radius": (0.05, "m", "drum radius"),
    "brake": (4.0, "N s/m", "viscous coefficient of each drum's brake"),
    "stop_length": (0.7, "m", "the drum's stop zone before the full length"),
    "duration": (60.0, "s", "run length"),
}
QUICK = {"divisions": 2, "payout_time": 5.0, "brake": 2.5, "duration": 12.0}
SLACK_OPEN = 0.05  # [-]: the net counts as open below this slack fraction


def stowed_web(p: Mapping[str, Any], law: str) -> StowedWeb:
    """The stowed web of the parameters ``p`` with payout law ``law``."""
    mesh = square_web(
        p["side"],
        p["divisions"],
        material=p["material"],
        thread_diameter=p["thread_diameter"],
        corner_tethers=True,
    )
    args = {
        "corner_masses": p["corner_masses"],
        "hub_mass": p["hub_mass"],
        "damping_ratio": p["damping_ratio"],
    }
    orbit = wm.Orbit.circular(altitude=p["altitude"])
    if law == "reel":
        drum = wm.ReelDrum(
            inertia=p["drum_inertia"],
            radius=p["drum_radius"],
            law=wm.ViscousBrake(coefficient=p["brake"]),
        )
        return StowedWeb(
            orbit, mesh, p["spin_rate"], p["stow_radius"], drum,
            stop_length=p["stop_length"], **args,
        )  # fmt: skip
    if law != "quintic":
        raise wm.InputError(f"'law' must be 'quintic' or 'reel' (got {law!r})")
    # the commanded length runs from the stow radius to the ties' full length
    profile = wm.QuinticLength(p["stow_radius"], StowedWeb.tie_length(mesh), 0.0, p["payout_time"])
    return StowedWeb(orbit, mesh, p["spin_rate"], p["stow_radius"], profile, **args)


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The deployment of law ``p["law"]`` in the orbital frame, and its run length [s]."""
    web = stowed_web(p, p["law"])
    return wm.Simulation(web, frame="orbital", solver=web.solver()), p["duration"]


def summary(web: StowedWeb, res: Any) -> dict[str, float]:
    """The figures of one run (module notes)."""
    t = res.time
    lengths = np.column_stack([res[f"free_length_tie{k}"].values for k in range(4)])
    slack = res["web_slack_fraction"].values
    full = (lengths >= StowedWeb.OPEN_FRACTION * web.full_length).all(axis=1)
    ok = full & (slack < SLACK_OPEN)
    # the first sample from which the web stays open to the end
    bad = np.nonzero(~ok)[0]
    first = 0 if not len(bad) else bad[-1] + 1
    t_open = float(t[first]) if first < len(t) else float("nan")
    h = res["spin_angular_momentum"].values @ web.open_web().plane_basis()[:, 2]
    rate, rigid = res["corner_spin_rate"].values, res["momentum_spin_rate"].values
    opened = t >= t_open if np.isfinite(t_open) else np.zeros(len(t), bool)
    tension = res["tension"].values
    return {
        "ties_full_s": float(t[np.argmax(full)]) if full.any() else float("nan"),
        "time_to_open_s": t_open,
        "open_spin_rate_predicted": web.open_spin_rate,
        "final_spin_rate": float(rate[-1]),
        "momentum_drift": float(np.abs(h - h[0]).max() / abs(h[0])),
        "spin_vs_momentum_open": float(np.abs(rate[opened] / rigid[opened] - 1).max())
        if opened.any()
        else float("nan"),
        "peak_tie_tension_N": float(tension[:, web.ties].max()),
        "peak_web_tension_N": float(tension[:, web.web_threads].max()),
        "final_slack_fraction": float(slack[-1]),
        "final_tie_length_m": float(lengths[-1].mean()),
        "full_length_m": web.full_length,
        "wall_time_s": float(res.metadata["wall_time_s"]),
    }


def plot(path: Any, runs: dict[str, tuple[StowedWeb, Any]]) -> None:
    """Spin against H0 / I(t), tie length and slack fraction of both laws."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for (law, (web, res)), colour in zip(runs.items(), ("C0", "C1"), strict=False):
        t = res.time
        axes[0].semilogy(t, res["corner_spin_rate"].values, colour, label=f"{law}: corners")
        axes[0].semilogy(t, res["momentum_spin_rate"].values, colour + "--", label=f"{law}: H0/I")
        axes[1].plot(t, res["free_length_tie0"].values, colour, label=law)
        axes[2].plot(t, res["web_slack_fraction"].values, colour, label=law)
        axes[1].axhline(web.full_length, color="k", lw=0.5)
    axes[0].set_ylabel("spin rate [rad/s]")
    axes[1].set_ylabel("tie free length [m]")
    axes[2].set_ylabel("slack threads [-]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle("Stowed web opened by spin: commanded quintic payout vs braked reel")
    fig.tight_layout()
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)


def main() -> None:
    args = script_args(__doc__)
    p = resolve_parameters(PARAMETERS)
    if args.quick:
        p = {**p, **QUICK}
    runs, figures = {}, {}
    for law in ("quintic", "reel"):
        sim, duration = build({**p, "law": law})
        res = sim.run(duration=duration)
        runs[law] = (sim.model, res)
        figures[law] = summary(sim.model, res)
        res.save(args.out / f"web_stowed_deployment_{law}.npz")
        f = figures[law]
        print(
            f"{law}: {res.metadata['steps']} steps in {f['wall_time_s']:.1f} s; ties full at "
            f"{f['ties_full_s']:.2f} s, open at {f['time_to_open_s']:.2f} s; spin "
            f"{sim.model.inertial_spin_rate:.3f} -> "
            f"{f['final_spin_rate']:.4f} rad/s (H0 / I_open {f['open_spin_rate_predicted']:.4f}); "
            f"momentum drift {f['momentum_drift']:.1e}, corners vs H0/I once open "
            f"{f['spin_vs_momentum_open']:.1e}; peak tension ties {f['peak_tie_tension_N']:.2f} N, "
            f"net {f['peak_web_tension_N']:.2f} N; slack at the end {f['final_slack_fraction']:.0%}"
        )
    path = args.out / "web_stowed_deployment.png"
    plot(path, runs)
    text = json.dumps({"parameters": dict(p), "laws": figures}, indent=2, default=str)
    atomic_write(args.out / "web_stowed_deployment.json", lambda fh: fh.write(text), mode="w")
    print(f"wrote {path}, {args.out / 'web_stowed_deployment.json'}")


if __name__ == "__main__":
    main()
