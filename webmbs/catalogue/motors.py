"""Drive motors: a DC torque-speed line with a power limit, and a small table with sources.

The MMET's central facility spins its rotor (tethers and payloads) against a counter-inertia
with a solar-powered motor (McKenzie 2010, ch. 4 and appendix E; Ziegler & Cartmell,
J. Spacecraft & Rockets 38(6), 2001). A :class:`Motor` gives the torque for a relative speed
of rotor and stator, is switched off in the Earth's shadow (``powered=False``; see
:mod:`webmbs.orbits.eclipse`), and has closed forms for the spin-up of a pure inertia.

Torque-speed characteristic (``relative_speed`` w [rad/s], positive in the driving sense)::

    w < 0            tau = Ts                      driven backwards: held at the stall torque
    0 <= w <= w0     tau = min(Ts (1 - w / w0),    the linear line of a DC motor at constant
                               P / w)              voltage, clipped by the power limit P
    w > w0           tau = 0                       above no-load speed: no generator braking
    powered=False    tau = 0                       open circuit: no drag, cogging or friction

with Ts the stall torque, w0 the no-load speed and P the rated (mechanical output) power. The
line delivers at most Ts w0 / 4 (at w0 / 2), so a rated power above that is refused. Above
w0 a real motor driven by its load would act as a generator and brake; that is left out
(tau = 0) so that the model never takes energy out of the rotor.

Look a motor up by name, case-insensitively, with :func:`motor` (``motor("hr16")``);
:data:`MOTORS` maps the canonical names to the records and cannot be modified.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from webmbs import validators as check
from webmbs.catalogue.table import check_confidence, lookup, record_repr
from webmbs.errors import InputError

#: One revolution per minute [rad/s].
RPM: float = 2.0 * math.pi / 60.0

#: Relative slack allowed on rated_power <= stall_torque * no_load_speed / 4 (rounding).
POWER_TOLERANCE: float = 1e-9


class SpinUpEnergy(NamedTuple):
    """Energy to bring an inertia from rest to a speed: ``kinetic`` [J] stored in the rotor and
    ``electrical`` [J] drawn, kinetic / efficiency."""

    kinetic: float
    electrical: float


@dataclass(frozen=True)
class Motor:
    """A DC drive motor: linear torque-speed line clipped by a power limit.

    Attributes:
        name: Canonical name, e.g. ``"maxon RE 40 148867"``.
        stall_torque: Torque at zero speed Ts [N m], > 0.
        no_load_speed: Speed at which the line reaches zero torque w0 [rad/s], > 0.
        rated_power: Largest mechanical output power P [W], > 0 and <= Ts w0 / 4, the peak of the
            line.
        mass: Motor mass [kg], > 0 (stator and rotor, without drive electronics unless ``source``
            says otherwise).
        source: Where the numbers come from (datasheet or paper), with any caveat.
        efficiency: Lumped electrical-to-mechanical efficiency of motor and drive [-] in (0, 1]
            (default 1.0): electrical energy = mechanical work / efficiency. A constant, not the
            speed-dependent copper loss of the line itself.
        confidence: How far the numbers can be trusted: ``"cited"`` (default), ``"unverified"``
            (recalled from ``source``, not rechecked) or ``"illustrative"``; see
            :data:`~webmbs.catalogue.table.CONFIDENCE_LEVELS`. The repr shows it when it is not
            ``"cited"``.

    Variants are made with :func:`dataclasses.replace`, which validates again.
    """

    name: str
    stall_torque: float
    no_load_speed: float
    rated_power: float
    mass: float
    source: str
    efficiency: float = 1.0
    confidence: str = field(default="cited", repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(f"'name' must be a non-empty string (got {self.name!r})")
        Ts = check.positive("stall_torque", self.stall_torque, "N m")
        w0 = check.positive("no_load_speed", self.no_load_speed, "rad/s")
        power = check.positive("rated_power", self.rated_power, "W")
        mass = check.positive("mass", self.mass, "kg")
        efficiency = check.in_range("efficiency", self.efficiency, 0.0, 1.0, low_open=True)
        peak = Ts * w0 / 4.0
        allowed = peak * (1.0 + POWER_TOLERANCE)
        if power > allowed:
            raise InputError(
                f"'rated_power' must be <= stall_torque * no_load_speed / 4 = {peak!r} [W], "
                f"the largest mechanical power of the linear torque-speed line (got {power!r})"
            )
        if not isinstance(self.source, str) or not self.source.strip():
            raise InputError(f"'source' must be a non-empty string (got {self.source!r})")
        check_confidence(self.confidence)
        for key, value in (
            ("stall_torque", Ts),
            ("no_load_speed", w0),
            ("rated_power", power),
            ("mass", mass),
            ("efficiency", efficiency),
        ):
            object.__setattr__(self, key, value)

    def __repr__(self) -> str:
        return record_repr(self)

    # -- derived quantities ----------------------------------------------------------------

    @property
    def max_line_power(self) -> float:
        """Ts w0 / 4 [W]: the largest mechanical power of the unclipped line, at w0 / 2."""
        return self.stall_torque * self.no_load_speed / 4.0

    @property
    def power_limited_speeds(self) -> tuple[float, float] | None:
        """Speeds (w_low, w_high) [rad/s] between which the power limit P clips the line.

        The roots of Ts w (1 - w / w0) = P: w0 / 2 (1 -+ sqrt(1 - 4 P / (Ts w0))). ``None``
        when P equals the line's peak (the clip only touches the line at w0 / 2).
        """
        disc = 1.0 - self.rated_power / self.max_line_power
        if disc <= 0.0:
            return None
        root = math.sqrt(disc)
        half = self.no_load_speed / 2.0
        return (half * (1.0 - root), half * (1.0 + root))

    @property
    def specific_power(self) -> float:
        """rated_power / mass [W/kg]."""
        return self.rated_power / self.mass

    # -- characteristic --------------------------------------------------------------------

    def torque(self, relative_speed: ArrayLike, powered: ArrayLike = True) -> np.ndarray | float:
        """Motor torque [N m] at ``relative_speed`` [rad/s] of rotor to stator (vectorised).

        ``powered`` is a bool, or an array of bools (or of 0.0 / 1.0, e.g.
        :meth:`webmbs.orbits.eclipse.Eclipse.illumination`) broadcast against the speeds; unpowered
        gives 0. See the module docstring for the four regions. Returns a float for scalar
        inputs.
        """
        w = check.real_array("relative_speed", relative_speed, "rad/s")
        on = _powered_mask(powered)
        Ts, w0, P = self.stall_torque, self.no_load_speed, self.rated_power
        line = Ts * (1.0 - w / w0)
        power_cap = np.where(w > 0.0, P / np.where(w > 0.0, w, 1.0), np.inf)
        tau = np.where(w < 0.0, Ts, np.where(w > w0, 0.0, np.minimum(line, power_cap)))
        tau = np.where(on, tau, 0.0)
        return float(tau) if tau.ndim == 0 else tau

    def mechanical_power(
        self, relative_speed: ArrayLike, powered: ArrayLike = True
    ) -> np.ndarray | float:
        """Shaft power tau w [W] (negative while driven backwards, w < 0)."""
        w = check.real_array("relative_speed", relative_speed, "rad/s")
        p = np.asarray(self.torque(w, powered)) * w
        return float(p) if p.ndim == 0 else p

    # -- spin-up of a pure inertia ---------------------------------------------------------

    def _check_spin(self, inertia: Any, name: str, speed: Any) -> tuple[float, float]:
        inertia_ = check.positive("inertia", inertia, "kg m^2")
        w = check.non_negative(name, speed, "rad/s")
        return inertia_, w

    def spin_up_time(self, inertia: float, target_speed: float) -> float:
        """Time [s] to bring ``inertia`` [kg m^2] from rest to ``target_speed`` [rad/s].

        Exact for the clipped line, t = integral of I dw / tau(w) from 0 to the target, in
        closed form on each region:

        - on the line, tau = Ts (1 - w / w0): t = (I w0 / Ts) ln((w0 - wa) / (w0 - wb));
          from rest, w(t) = w0 (1 - exp(-Ts t / (I w0)));
        - on the power clip, tau = P / w: t = I (wb^2 - wa^2) / (2 P).

        ``inertia`` is the effective inertia about the motor axis: for a motor between a
        rotor I1 and a counter-inertia I2 with no net angular momentum, I1 I2 / (I1 + I2).
        The motor is powered throughout, with no load torque. ``target_speed`` must be below
        the no-load speed, which is approached only exponentially (infinite time).
        """
        inertia_, target = self._check_spin(inertia, "target_speed", target_speed)
        w0 = self.no_load_speed
        if target >= w0:
            raise InputError(
                f"'target_speed' must be < the no-load speed {w0!r} [rad/s] (got {target!r}): "
                "the linear line reaches it only after infinite time"
            )
        return sum(
            self._segment_time(inertia_, lo, hi, clipped)
            for lo, hi, clipped in self._segments(0.0, target)
        )

    def speed_after(self, inertia: float, t: ArrayLike) -> np.ndarray | float:
        """Relative speed [rad/s] reached from rest after time(s) ``t`` [s] >= 0 (vectorised).

        The inverse of :meth:`spin_up_time`: exponential on the line,
        w = w0 - (w0 - wa) exp(-Ts (t - ta) / (I w0)), and w = sqrt(wa^2 + 2 P (t - ta) / I) on
        the power clip, with (ta, wa) where the region starts.
        """
        inertia_ = check.positive("inertia", inertia, "kg m^2")
        t_arr = check.real_array("t", t, "s")
        if np.any(t_arr < 0.0):
            raise InputError(f"'t' must be >= 0 [s] (got {check.short_repr(t_arr)})")
        Ts, w0, P = self.stall_torque, self.no_load_speed, self.rated_power
        speeds = self.power_limited_speeds
        w = np.empty_like(t_arr)
        # Region 1: line from rest; region 2: power clip; region 3: line again.
        if speeds is None:
            w_low = w_high = math.inf
            t_low = t_high = math.inf
        else:
            w_low, w_high = speeds
            t_low = self.spin_up_time(inertia_, w_low)
            t_high = t_low + inertia_ * (w_high**2 - w_low**2) / (2.0 * P)
        tau_c = inertia_ * w0 / Ts  # time constant of the line
        first = t_arr <= t_low
        second = (t_arr > t_low) & (t_arr <= t_high)
        third = t_arr > t_high
        w[first] = w0 * (1.0 - np.exp(-t_arr[first] / tau_c))
        w[second] = np.sqrt(w_low**2 + 2.0 * P * (t_arr[second] - t_low) / inertia_)
        w[third] = w0 - (w0 - w_high) * np.exp(-(t_arr[third] - t_high) / tau_c)
        return float(w) if w.ndim == 0 else w

    def energy_to_speed(self, inertia: float, speed: float) -> SpinUpEnergy:
        """Energy [J] to bring ``inertia`` [kg m^2] from rest to ``speed`` [rad/s].

        kinetic = I w^2 / 2 (the work done by the motor on a pure inertia, whatever the
        torque history); electrical = kinetic / efficiency.
        """
        inertia_, w = self._check_spin(inertia, "speed", speed)
        kinetic = 0.5 * inertia_ * w * w
        return SpinUpEnergy(kinetic=kinetic, electrical=kinetic / self.efficiency)

    def _segments(self, w_a: float, w_b: float) -> list[tuple[float, float, bool]]:
        """[w_a, w_b] split into (lo, hi, power-clipped?) pieces."""
        speeds = self.power_limited_speeds
        cuts = [w_a, w_b]
        if speeds is not None:
            cuts += [c for c in speeds if w_a < c < w_b]
        cuts.sort()
        pieces = []
        for lo, hi in itertools.pairwise(cuts):
            middle = 0.5 * (lo + hi)
            clipped = speeds is not None and speeds[0] < middle < speeds[1]
            pieces.append((lo, hi, clipped))
        return pieces

    def _segment_time(self, inertia: float, lo: float, hi: float, clipped: bool) -> float:
        if hi <= lo:
            return 0.0
        if clipped:
            return inertia * (hi * hi - lo * lo) / (2.0 * self.rated_power)
        w0 = self.no_load_speed
        return inertia * w0 / self.stall_torque * math.log((w0 - lo) / (w0 - hi))


def _powered_mask(powered: ArrayLike) -> np.ndarray:
    """A bool array from a bool, a bool array or an array of 0.0 / 1.0."""
    if isinstance(powered, (bool, np.bool_)):
        return np.asarray(bool(powered))
    arr = np.asarray(powered)
    if arr.dtype == bool:
        return arr
    if arr.dtype.kind in "iuf" and np.all((arr == 0) | (arr == 1)):
        return arr == 1
    raise InputError(
        f"'powered' must be a bool or an array of bools or of 0.0 / 1.0 (got {powered!r})"
    )


_TABLE: tuple[Motor, ...] = (
    Motor(
        name="maxon RE 40 148867",
        stall_torque=2.28,
        no_load_speed=7580.0 * RPM,
        rated_power=150.0,
        mass=0.480,
        efficiency=0.91,
        confidence="unverified",
        source=(
            "maxon motor catalogue, 'RE 40 Ø40 mm, graphite brushes, 150 W', order no. 148867 "
            "(24 V winding): no-load speed 7580 rpm, stall torque 2280 mN m, assigned power "
            "rating 150 W, maximum efficiency 91 %, mass 480 g, quoted from memory of the "
            "catalogue (recheck against the current datasheet). A brushed DC "
            "motor, so the linear line is its real characteristic at 24 V; the stall torque "
            "is far above the continuous (thermal) torque of about 0.17 N m, which this "
            "model does not limit. The efficiency given is the peak value."
        ),
    ),
    Motor(
        name="Honeywell HR16-100",
        stall_torque=0.2,
        no_load_speed=6000.0 * RPM,
        rated_power=30.0,
        mass=10.0,
        confidence="unverified",
        source=(
            "Honeywell HR16 reaction wheel family (HR16-100: 100 N m s at 6000 rpm). "
            "From memory of the Honeywell datasheet: maximum reaction torque "
            "about 0.2 N m, top speed 6000 rpm, mass about 10 kg, peak electrical input about "
            "100-200 W. A reaction-wheel-class motor, not a datasheet line: the wheel's drive "
            "holds about 0.2 N m up to near top speed, which the linear model cannot; the "
            "line is drawn from (0, 0.2 N m) to (6000 rpm, 0), which is conservative below "
            "top speed, and its peak power, 0.2 * 628.3 / 4 = 31.4 W, bounds the rated "
            "(mechanical) power, taken as 30 W."
        ),
    ),
    Motor(
        name="Frameless torque motor (illustrative)",
        stall_torque=120.0,
        no_load_speed=40.0,
        rated_power=1000.0,
        mass=20.0,
        confidence="illustrative",
        source=(
            "Round figures, not a specific datasheet: typical of the large frames "
            "of frameless brushless DC torque motor families used in spacecraft and gimbal "
            "drives (e.g. Kollmorgen KBM / RBE series): tens to about a hundred N m of peak "
            "torque, a few hundred rpm at rated voltage (40 rad/s = 382 rpm), about 1 kW, "
            "about 20 kg. Use as a placeholder for an MMET central-facility drive until the "
            "thesis's appendix E values or a real datasheet are entered."
        ),
    ),
)

#: Canonical name -> :class:`Motor` (read-only).
MOTORS: Mapping[str, Motor] = MappingProxyType({m.name: m for m in _TABLE})

# Short names accepted by :func:`motor`, in normalised form (see webmbs.catalogue.table.normalise).
_ALIASES: Mapping[str, str] = MappingProxyType(
    {
        "re40": "maxon RE 40 148867",
        "maxonre40": "maxon RE 40 148867",
        "maxon": "maxon RE 40 148867",
        "148867": "maxon RE 40 148867",
        "hr16": "Honeywell HR16-100",
        "hr16100": "Honeywell HR16-100",
        "honeywellhr16": "Honeywell HR16-100",
        "reactionwheel": "Honeywell HR16-100",
        "torquemotor": "Frameless torque motor (illustrative)",
        "framelesstorquemotor": "Frameless torque motor (illustrative)",
        "frameless": "Frameless torque motor (illustrative)",
    }
)


def motor(name: str) -> Motor:
    """The motor called ``name``: a canonical name or an alias, case-insensitive.

    Spaces, hyphens, underscores and brackets are ignored (``"honeywell-hr16-100"`` works).
    Aliases: ``re40``, ``maxon``, ``hr16``, ``reactionwheel``, ``torquemotor``,
    ``frameless``. An unknown name raises :class:`~webmbs.errors.InputError` that lists the
    available names and the closest matches.
    """
    return lookup(name, MOTORS, _ALIASES, "motor")


__all__ = ["MOTORS", "POWER_TOLERANCE", "RPM", "Motor", "SpinUpEnergy", "motor"]
