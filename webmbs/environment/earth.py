"""The Earth's rotation: Earth-fixed axes from inertial ones, and the moment of a run's time.

The inertial frame is webmbs's ECI (the J2000 mean equator and equinox, z along the mean
pole). The Earth turns about that z at ``OMEGA_EARTH`` from its angle at the run's epoch,
the Greenwich mean sidereal time (IAU 1982, in the Astronomical Almanac's low-precision
form): GMST = 280.46061837 deg + 360.98564736629 deg x (JD - 2451545.0). Precession,
nutation and polar motion are neglected: they move the Earth-fixed axes by about 0.3 deg
over two decades, far below what the field and density models resolve for a tether.
"""

from __future__ import annotations

import math
from datetime import datetime, timedelta

import numpy as np

from webmbs.orbits.constants import OMEGA_EARTH
from webmbs.orbits.eclipse import JD_J2000, julian_date


def sidereal_angle(epoch: datetime) -> float:
    """Greenwich mean sidereal angle [rad] at ``epoch`` (UTC)."""
    days = julian_date(epoch) - JD_J2000
    return math.radians((280.46061837 + 360.98564736629 * days) % 360.0)


def fixed_from_inertial(angle: float) -> np.ndarray:
    """Rotation taking inertial axes to Earth-fixed ones when the Earth has turned by
    ``angle`` [rad] about z: r_fixed = M @ r_inertial."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def moment_at(epoch: datetime, t: float) -> datetime:
    """The date and time (UTC) ``t`` [s] after ``epoch``."""
    return epoch + timedelta(seconds=float(t))


def earth_angle(epoch_angle: float, t: float) -> float:
    """The Earth's rotation angle [rad] ``t`` [s] after an epoch at which it was
    ``epoch_angle`` [rad]."""
    return epoch_angle + OMEGA_EARTH * float(t)
