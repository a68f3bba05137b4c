"""A demonstration lunar mission: an MMET at the perigee of a 400 x 20 000 km orbit throws a
1000 kg payload to the Moon's distance.

Sizes the Zylon tethers for a safety factor of 2, reports the tip speed, spin rate,
tension and stress, tether mass, motor energy and spin-up time, then simulates the throw
in Exudyn (release at the top of the swing) and reports the payload's orbit.

    python models/lunar_mission.py [--quick] [--out DIR]
"""

import numpy as np

import webmbs as wm
from webmbs.cli import script_args
from webmbs.orbits import EARTH_MOON_DISTANCE
from webmbs.throw import lunar_transfer_requirement, release_outcome, size_tether
from webmbs.units import day, deg, hour, km
from webmbs.viz import write_figure_set

args = script_args(__doc__)

orbit = wm.Orbit.from_altitudes(400 * km, 20000 * km)  # the CoM is at perigee at t = 0
zylon = wm.material("zylon")
arm = 50 * km
payload = 1000.0
facility = wm.RigidBody.disc(5000.0, 10.0)

need = lunar_transfer_requirement(
    orbit.perigee_radius, arm, com_speed=float(np.linalg.norm(orbit.state().velocity))
)
design = size_tether(
    zylon,
    payload,
    need.tip_speed,
    arm_length=arm,
    safety_factor=2.0,
    facility_inertia=facility.inertia[2],
)
drive = wm.motor("torque motor")
spin_up = design.spin_up_time(lambda w: float(drive.torque(w)))
print(
    f"tip speed {need.tip_speed:.1f} m/s, spin {design.spin_rate:.5f} rad/s (period "
    f"{design.spin_period:.0f} s); Zylon area {design.area * 1e6:.3f} mm^2, tether mass "
    f"{design.total_tether_mass:.0f} kg; root tension {design.root_tension / 1e3:.2f} kN, "
    f"peak stress {design.peak_stress / 1e9:.3f} GPa (SF {design.safety_factor:.2f}); "
    f"rotational energy {design.kinetic_energy / 1e9:.3f} GJ, spin-up with the "
    f"{drive.name}: {spin_up / day:.1f} days; transfer time {need.transfer_time / day:.2f} days"
)

print(
    f"  a {30:.0f}-day spin-up would need a mean torque of "
    f"{design.angular_momentum / (30 * day) / 1e3:.1f} kN m"
)

tether = wm.Tether.from_material(zylon, arm, area=design.area, n_segments=4, damping_ratio=0.2)


def throw(spin_rate_rel: float, duration: float) -> tuple[wm.Results, float]:
    """Simulate the throw with a spin rate relative to LVLH; return results, apogee [m]."""
    system = wm.MMET(
        orbit=orbit,
        facility=facility,
        tether=tether,
        payload_a=wm.PointMass(payload, "counterweight"),
        payload_b=wm.PointMass(payload, "lunar payload"),
        hub_radius=10.0,
        attitude=wm.Attitude(psi=-3 * deg, psi_rate=spin_rate_rel),
        releases=(wm.Release("payload_b", angle=0.0),),
    )
    # the elliptic orbit's period is 6.6 h: sample every second or so
    res = wm.Simulation(system, frame="inertial", samples_per_orbit=20000).run(duration=duration)
    r, v = res["position"].values[-1, -1], res["velocity"].values[-1, -1]
    return res, release_outcome(res.time[-1], r, v).apogee_radius


# Aiming: the rigid sizing ignores the tether's 1 % stretch, which lengthens the arm and
# raises the tip speed; near escape the apogee is very sensitive to it. Secant iterations
# on the spin rate with the full elastic model in Exudyn.
spins = [design.spin_rate - need.frame_rate, 0.99 * (design.spin_rate - need.frame_rate)]
apogees = [throw(w, 30.0)[1] for w in spins]
for _ in range(3):
    w_next = spins[-1] + (EARTH_MOON_DISTANCE - apogees[-1]) * (spins[-1] - spins[-2]) / (
        apogees[-1] - apogees[-2]
    )
    spins.append(w_next)
    apogees.append(throw(w_next, 30.0)[1])
print(
    "aiming the spin rate with the elastic tether: "
    + ", ".join(f"{w:.6f} rad/s -> {a / km:.0f} km" for w, a in zip(spins, apogees, strict=True))
)
res, apogee = throw(spins[-1], 100.0 if args.quick else 2 * hour)
t_cut = res.metadata["cut_times_s"]["release payload_b"]
r, v = res["position"].values[:, -1], res["velocity"].values[:, -1]
thrown = release_outcome(res.time[-1], r[-1], v[-1])
before = res.time <= t_cut
print(
    f"released at t = {t_cut:.1f} s; payload apogee {thrown.apogee_radius / km:.0f} km "
    f"(target {EARTH_MOON_DISTANCE / km:.0f} km, "
    f"{thrown.apogee_radius / EARTH_MOON_DISTANCE - 1:+.3%}), perigee altitude "
    f"{thrown.perigee_altitude / km:.0f} km; simulated peak stress "
    f"{res['stress'].values[before].max() / 1e9:.3f} GPa, lowest safety factor "
    f"{res['safety_factor'].values[before].min():.2f}"
)
paths = write_figure_set(res, args.out / "lunar_mission", "Lunar throw:")
res.save(args.out / "lunar_mission.npz")
print(f"wrote {len(paths)} figures to {paths[0].parent}")
