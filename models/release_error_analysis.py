"""Error analysis of an MMET payload release: sensitivity of the payload's apogee and
inclination to release timing, spin rate, tether length, masses and orbit inclination,
as a table and plots, with a seeded Monte Carlo check of the linear propagation.

The release model is the rigid spinning tether with its centre of mass on a Kepler orbit
(webmbs.throw.release.rigid_tip_state), checked against Exudyn in validation/release.py and by
models/mmet_release.py.

    python models/release_error_analysis.py [--quick] [--out DIR]
"""

import webmbs as wm
from webmbs.cli import script_args
from webmbs.results import atomic_write
from webmbs.throw import (
    UncertainInput,
    gaussian_dispersion,
    release_outcome,
    rigid_tip_state,
    sensitivities,
)
from webmbs.units import deg, km

args = script_args(__doc__)

ALTITUDE = 400 * km


def payload_orbit(
    release_delay,
    spin_rate,
    tether_length,
    payload_mass,
    counterweight_mass,
    orbit_inclination,
    tilt,
):
    """Apogee and inclination of the payload thrown from the top of the swing.

    The tip-to-tip length is split at the centre of mass, so the masses set the payload's
    arm; the swing plane is tilted out of the orbit plane by ``tilt`` [rad]. A release
    ``release_delay`` [s] late happens with the tether turned by spin_rate * delay.
    """
    orbit = wm.Orbit.circular(altitude=ALTITUDE, inclination=orbit_inclination)
    arm = tether_length * counterweight_mass / (counterweight_mass + payload_mass)
    r, v = rigid_tip_state(orbit, release_delay, arm, 0.0, spin_rate, alpha=tilt)
    return release_outcome(release_delay, r, v).quantities()


parameters = [
    UncertainInput("release_delay", 0.0, "s", sigma=0.1, step=1e-3),
    UncertainInput("spin_rate", 0.02, "rad/s", sigma=2e-5),
    UncertainInput("tether_length", 40 * km, "m", sigma=10.0),
    UncertainInput("payload_mass", 500.0, "kg", sigma=1.0),
    UncertainInput("counterweight_mass", 500.0, "kg", sigma=1.0),
    UncertainInput("orbit_inclination", 28.5 * deg, "rad", sigma=0.01 * deg),
    UncertainInput("tilt", 1.0 * deg, "rad", sigma=0.1 * deg),
]
table = sensitivities(payload_orbit, parameters)
print(table.to_markdown())
table.plot(args.out / "release_sensitivity.png")
mc = gaussian_dispersion(payload_orbit, parameters, n=200 if args.quick else 4000, seed=2010)
print(mc.to_markdown())
mc.plot(args.out / "release_monte_carlo.png")
text = "# Release error analysis\n\n" + table.to_markdown() + "\n\n" + mc.to_markdown() + "\n"
atomic_write(args.out / "release_error_analysis.md", lambda fh: fh.write(text), mode="w")
print(f"wrote {args.out / 'release_error_analysis.md'}")
