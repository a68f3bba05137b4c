"""Deorbiting a satellite with a bare aluminium electrodynamic tether (EDT), against drag
alone: how long from 800 km down to 300 km.

A 300 kg satellite (end A, the lower end, 2 m^2 of drag area, the hollow cathode) has
deployed a 5 km aluminium wire (1.5 mm, 10 segments; 5 with --quick) upward to a 20 kg tip
mass (end B), on a circular orbit inclined at 25 deg (EDTs work best at low inclination,
where the velocity is most nearly square to the northward field lines: the EMF goes roughly
as cos i). The wire is bare: it collects electrons from a Chapman ionosphere under
orbital-motion-limited (OML) theory (``BareTether``), the motional EMF (v - w_E x r) x B . L
in an aligned dipole field (``DipoleField``) drives the current up the wire, and the
Lorentz force I L x B opposes the motion. Drag acts on the satellite and, cross-flow, on the
wire (a 5 km, 1.5 mm wire has 7.5 m^2 of frontal area) in the exponential atmosphere turning
with the Earth.

The method, a multi-fidelity estimate. A run of the months a deorbit takes is out of reach
of the full dynamics, so the Exudyn model gives the decay *rates* and a quadrature gives the
*time*. At 8 altitudes from 800 to 300 km (3 with --quick) two short runs of 2 orbits each
(1 with --quick), one with the EDT and drag and one with drag alone (the same satellite and
wire, no current: ``Environment(drag=...)``), fit a line to the centre of mass's osculating
semi-major axis (with harmonics of the argument of latitude removed): da/dt. The time to
descend is then t = integral da / |da/dt(a)| from 800 to 300 km, with log|da/dt|
interpolated against altitude (scipy's PCHIP). The drag-alone rate is checked against the
closed form da/dt = -(sqrt(mu a) / m) (1 - w_E a cos i / v)^2 sum rho C_d A over the
satellite and the wire's segments.

What it leaves out: the day/night, seasonal and latitude variation of the ionosphere (the
Chapman layer has one profile in altitude, and its default peak, 1e12 m^-3 at 300 km, is a
dayside value: the night side collects several times less current, so the EDT time here is
optimistic) and of the atmosphere (the exponential table is static, for moderate solar
activity; the density between 300 and 800 km changes several times over a solar cycle), the
dipole's tilt and the field's non-dipole part (IgrfField), J2, and the EDT's libration over
long times. Every run starts along the local vertical and its Lorentz torque swings the
tether back about a tilted equilibrium (the psi range printed: a degree at 800 km, tens of
degrees below 400 km, where the tilt already lowers the EMF and the rate); over months the
dynamic instability of EDTs (Pelaez, Lorenzini et al. 2000) can pump that libration until
the tether tumbles unless the current is switched. The rates here are those of the first
couple of orbits of that libration.

Formulas (``../shared/reference/environment.md``): OML collection (Sanmartin,
Martinez-Sanchez & Ahedo, J. Propulsion and Power 9(3), 1993), the dipole field, the drag
of compact bodies and of cylinders (cross-flow), and the circular-orbit decay under a
tangential force F_t, da/dt = 2 a^(3/2) F_t / (m sqrt(mu)).

    python models/edt_deorbit.py [--quick] [--out DIR]
    webmbs run models/edt_deorbit.py [--param case=drag --param altitude=500e3 ...]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.interpolate import PchipInterpolator

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.environment import (
    BareTether,
    DipoleField,
    Drag,
    Electrodynamic,
    Environment,
    ExponentialAtmosphere,
)
from webmbs.model import tether_parameters, tether_system
from webmbs.units import deg, km
from webmbs.viz import save_figure

# name: (default, unit, description), SI
PARAMETERS = {
    "case": ("edt", "-", "edt (the bare tether's current and drag) or drag (drag alone)"),
    **tether_parameters(
        altitude=800 * km,
        length=5 * km,
        diameter=1.5e-3,
        material="aluminium",
        n_segments=10,
        damping_ratio=0.2,
    ),
    "altitude_end": (300 * km, "m", "lowest altitude of the sweep (the top is 'altitude')"),
    "n_altitudes": (8, "-", "altitudes of the sweep, from 'altitude' to 'altitude_end'"),
    "inclination": (25 * deg, "rad", "orbit inclination"),
    "satellite_mass": (300.0, "kg", "satellite mass (end A, the lower end, the cathode)"),
    "tip_mass": (20.0, "kg", "tip mass (end B, the upper end)"),
    "satellite_area": (2.0, "m^2", "the satellite's drag area"),
    "drag_cd": (2.2, "-", "drag coefficient of the satellite and the wire"),
    "orbits": (2.0, "-", "run length at each altitude in orbit periods"),
}
CASES = ("edt", "drag")
SAMPLES_PER_ORBIT = 100
DAY = 86400.0
YEAR = 365.25 * DAY


def environment(p: Mapping[str, Any]) -> Environment:
    """Drag on the satellite and the wire; with case ``edt`` the bare tether's current too."""
    drag = Drag(
        areas={"satellite": p["satellite_area"]}, body_cd=p["drag_cd"], tether_cd=p["drag_cd"]
    )
    if p["case"] == "drag":
        return Environment(drag=drag)
    edt = Electrodynamic(
        current=BareTether(material=wm.material(p["material"])), field=DipoleField()
    )
    return Environment(drag=drag, electrodynamic=edt)


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The deorbit system at ``altitude`` in the orbital frame, and its run length [s]."""
    if p["case"] not in CASES:
        raise wm.InputError(f"parameter 'case' must be one of {list(CASES)} (got {p['case']!r})")
    system = tether_system(
        p,
        wm.PointMass(p["satellite_mass"], "satellite"),
        wm.PointMass(p["tip_mass"], "tip"),
        orbit=wm.Orbit.circular(altitude=p["altitude"], inclination=p["inclination"]),
    )
    sim = wm.Simulation(system, environment=environment(p), samples_per_orbit=SAMPLES_PER_ORBIT)
    return sim, p["orbits"] * sim.orbit_period


def secular_slope(t: np.ndarray, y: np.ndarray, phase: np.ndarray, harmonics: int = 2) -> float:
    """The slope of ``y`` over ``t`` fitted with harmonics of ``phase`` removed (the idea of
    validation/environment.py's ``_secular_fit``)."""
    cols = [np.ones_like(t), t - t.mean()]
    for k in range(1, harmonics + 1):
        cols += [np.cos(k * phase), np.sin(k * phase)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), y, rcond=None)
    return float(coef[1])


def closed_form_drag_rate(sim: wm.Simulation, p: Mapping[str, Any]) -> float:
    """da/dt [m/s] of drag alone on the system hanging along the local vertical: the
    satellite's C_d A and the wire's C_d d l at their own altitudes (environment.md)."""
    net, orbit = sim.network, sim.model.orbit
    a = orbit.semi_major_axis
    heights = np.linalg.norm(net.positions, axis=1) - wm.R_EARTH
    mid = 0.5 * (heights[1:] + heights[:-1])
    rho = ExponentialAtmosphere().density_at_altitude
    tether = sim.model.tether
    cd_rho_area = p["drag_cd"] * (
        rho(heights[:1])[0] * p["satellite_area"]
        + np.sum(rho(mid) * p["diameter"] * tether.segment_length)
    )
    speed = np.sqrt(orbit.mu / a)
    wind = (1.0 - orbit.body.rotation_rate * a * np.cos(orbit.inclination) / speed) ** 2
    return float(-cd_rho_area * wind * np.sqrt(orbit.mu * a) / net.total_mass)


def measure(p: Mapping[str, Any]) -> dict[str, float]:
    """One short run: the decay rate [m/s] and, with the EDT, the current [A], EMF [V] and
    the tether's in-plane angle range [rad]."""
    sim, duration = build(p)
    res = sim.run(duration)
    elements = [
        wm.elements_from_state(r, v)
        for r, v in zip(res["com_position"].values, res["com_velocity"].values, strict=True)
    ]
    a = np.array([e.semi_major_axis for e in elements])
    latitude_arg = np.unwrap([e.arg_perigee + e.true_anomaly for e in elements])
    out = {
        "rate": secular_slope(res.time, a, latitude_arg),
        "closed_form": closed_form_drag_rate(sim, p),
        "psi_min": float(res["psi"].values.min()),
        "psi_max": float(res["psi"].values.max()),
    }
    if p["case"] == "edt":
        current = res["edt_current"].values  # (time, segment), positive up the wire
        out["current_peak"] = float(current.max(axis=1).mean())
        out["current_mean"] = float(current.mean())
        out["emf"] = float(res["edt_emf"].values.mean())
    return out


def descent(altitudes: np.ndarray, rates: np.ndarray) -> tuple[np.ndarray, ...]:
    """Altitude [m], time [s] and the interpolated |da/dt| [m/s] from the highest altitude
    to the lowest: t(h) = integral_h^h_top dh' / |da/dt(h')|, log|da/dt| by PCHIP."""
    if np.any(rates >= 0.0):
        raise wm.SimulationError(f"the orbit did not decay at every altitude (da/dt {rates} m/s)")
    order = np.argsort(altitudes)
    log_rate = PchipInterpolator(altitudes[order], np.log(-rates[order]))
    h = np.linspace(altitudes.max(), altitudes.min(), 2001)
    speed = np.exp(log_rate(h))
    return h, cumulative_trapezoid(1.0 / speed, -h, initial=0.0), speed


def plot(path, altitudes, rows, descents) -> Any:
    """|da/dt| against altitude (the runs and the interpolation), and altitude against
    time, for both cases."""
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    for case, color in zip(CASES, ("C0", "C1"), strict=True):
        label = "EDT + drag" if case == "edt" else "drag alone"
        h, t, speed = descents[case]
        rate = np.array([-r["rate"] for r in rows[case]])
        left.semilogx(rate * DAY / km, altitudes / km, "o", color=color, label=f"{label}, runs")
        left.semilogx(speed * DAY / km, h / km, "-", color=color, lw=1.0, label="PCHIP")
        right.semilogx(t[1:] / DAY, h[1:] / km, "-", color=color, label=label)
    closed = np.array([-r["closed_form"] for r in rows["drag"]]) * DAY / km
    left.semilogx(closed, altitudes / km, "k+", ms=9, label="drag alone, closed form")
    left.set_xlabel("|da/dt| [km/day]")
    right.set_xlabel("time from the top [days]")
    for ax in (left, right):
        ax.set_ylabel("altitude [km]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    left.set_title("Decay rate of the centre of mass's semi-major axis")
    right.set_title("Descent: t = integral da / |da/dt|")
    return save_figure(fig, path)


HEADER = "altitude   EDT + drag   drag alone (closed form)   I peak  I mean    EMF   psi (EDT run)"


def row_text(h: float, edt: Mapping[str, float], drag: Mapping[str, float]) -> str:
    """One altitude's line: the rates, the current at the cathode end and along the wire,
    the EMF and the tether's in-plane angle range."""
    return (
        f"{h / km:5.0f} km {edt['rate'] * DAY / km:8.2f} km/d {drag['rate'] * DAY:9.2f} m/d "
        f"({drag['closed_form'] * DAY:9.2f}) {edt['current_peak']:6.2f} A "
        f"{edt['current_mean']:5.2f} A {edt['emf']:5.0f} V "
        f"{edt['psi_min'] / deg:6.1f} .. {edt['psi_max'] / deg:4.1f} deg"
    )


def write_table(path: Any, altitudes: np.ndarray, rows: Mapping[str, list]) -> None:
    """The rates, currents and EMF by altitude as CSV."""
    edt_keys, drag_keys = ("rate", "current_peak", "current_mean", "emf"), ("rate", "closed_form")
    columns = [[r[key] for r in rows["edt"]] for key in edt_keys]
    columns += [[r[key] for r in rows["drag"]] for key in drag_keys]
    np.savetxt(
        path,
        np.column_stack([altitudes, *columns]),
        delimiter=",",
        header="altitude_m,rate_edt_m_s,current_peak_A,current_mean_A,emf_V,rate_drag_m_s,"
        "rate_drag_closed_form_m_s",
    )


def main() -> None:
    args = script_args(__doc__)
    quick = ["n_segments=5", "n_altitudes=3", "orbits=1"] if args.quick else []
    p = resolve_parameters(PARAMETERS, quick)
    altitudes = np.linspace(p["altitude"], p["altitude_end"], p["n_altitudes"])
    rows: dict[str, list[dict[str, float]]] = {case: [] for case in CASES}
    print(f"da/dt of the centre of mass over {p['orbits']:g} orbits at each altitude")
    print(HEADER)
    for h in altitudes:
        for case in CASES:
            values = resolve_parameters(
                PARAMETERS, [*quick, f"altitude={float(h)!r}", f"case={case}"]
            )
            rows[case].append(measure(values))
        print(row_text(h, rows["edt"][-1], rows["drag"][-1]))
    descents = {
        case: descent(altitudes, np.array([r["rate"] for r in rows[case]])) for case in CASES
    }
    t_edt, t_drag = descents["edt"][1][-1], descents["drag"][1][-1]
    span = f"{p['altitude'] / km:.0f} -> {p['altitude_end'] / km:.0f} km"
    print(f"deorbit time {span}: EDT + drag {t_edt / DAY:.1f} days")
    print(f"deorbit time {span}: drag alone {t_drag / YEAR:.1f} years ({t_drag / DAY:.0f} days)")
    print(f"ratio drag alone / EDT + drag: {t_drag / t_edt:.0f}")
    write_table(args.out / "edt_deorbit_rates.csv", altitudes, rows)
    path = plot(args.out / "edt_deorbit.png", altitudes, rows, descents)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
