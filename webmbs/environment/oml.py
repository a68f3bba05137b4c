"""Current in a bare electrodynamic tether: orbital-motion-limited (OML) collection.

Sanmartin, Martinez-Sanchez & Ahedo, "Bare electrodynamic tethers", J. Propulsion and Power
9(3), 1993 (environment.md, "Electrodynamic tethers").

Geometry. A tether of k segments from node 0 to node k; segment j has length l_j and unit
vector u_j (node j -> node j + 1). The caller gives the motional field along each segment,
e_m[j] = ((v - omega_E x r) x B) . u_j [V/m] (the plasma turns with the Earth), the electron
density at its midpoint and the conductor's section.

Physics. The end the motional field points to (node k when sum e_m l > 0, node 0 otherwise)
is the bare anode: it collects electrons and carries no current at its tip. The other end has
a hollow cathode that emits all the current. Along x measured from the anode, with the bias
DeltaV of the tether against the plasma and the current I flowing towards the anode,

    dI/dx = e N_e (p / pi) sqrt(2 e DeltaV / m_e)       where DeltaV > 0 (electrons),
    dI/dx = -e N_e (p / pi) sqrt(2 e |DeltaV| / m_i)    where DeltaV < 0 (O+ ions),
    dDeltaV/dx = I / (sigma A) - E_t,

E_t the motional field's component towards the anode, sigma the conductivity, A the section,
p its perimeter. Boundary conditions: I = 0 at the anode tip, DeltaV = -cathode_bias at the
cathode (the cathode's voltage drop; 0 for an ideal hollow cathode).

Discretisation (second order in the segment length; the error of the collected current falls
as l^1.5 because of the square root where DeltaV -> 0): the bias V_i at the nodes (i = 0 at
the anode), the current J_i at the segment midpoints, each segment's E_t and N_e constant:

    J_i = sigma A (V_{i+1} - V_i + E_i l_i) / l_i             (ohmic drop, midpoint rule),
    J_i - J_{i-1} = (c_{i-1} l_{i-1} + c_i l_i) / 2 S(V_i)    (collection, midpoint rule),
    J_0 = c_0 (l_0 / 2) S(V_0 - E_0 l_0 / 4),  V_k = -cathode_bias,

with S(V) = sqrt(V) for V > 0, -sqrt(m_e / m_i) sqrt(-V) for V < 0 and c the collection
factor e N_e (p / pi) sqrt(2 e / m_e). These are the same equations a leapfrog march from the
anode would step through.

Solver. The equations are the stationarity conditions of a strictly convex energy,
sum sigma A / (2 l_i) (V_{i+1} - V_i + E_i l_i)^2 + sum w_i Phi(V_i) with Phi' = S, so the
solution is unique. It is found by majorise-minimise (Kacanov) steps: each a symmetric
positive-definite tridiagonal solve (LAPACK ``dptsv``) with the secant slope S(V) / V in
place of S'(V) (infinite at V = 0), so the energy decreases every step (the curvature is
raised where a node's bias turns from negative to positive, to stay a majoriser). About 25
steps reach a relative change of the current below 1e-9 (0.6 ms for k = 100).

Why not shooting on the anode bias: beyond about 2.5 L* from the anode (L* the length whose
collected current equals the short-circuit current sigma E_t A, :func:`characteristic_length`)
the current of a long tether sits at sigma E_t A and the march from the anode is
ill-conditioned (a perturbation of the bias grows to order one within a few L*). For a 20 km
tape in a 1e12 m^-3 plasma (L* = 650 m) with E_t from 0.10 V/m at the anode to 0.20 V/m at the
cathode, a 64-trial shooting gave 11.1 A at the cathode instead of 7.0 A; the global solve is
exact to the discretisation.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import constants
from scipy.linalg.lapack import dptsv

from webmbs import validators as check
from webmbs.errors import AccuracyWarning, InputError

#: Elementary charge e [C], electron mass m_e and atomic mass constant m_u [kg] (CODATA, scipy).
ELEMENTARY_CHARGE: float = constants.e
ELECTRON_MASS: float = constants.m_e
ATOMIC_MASS: float = constants.m_u

#: Mass of the O+ ion, the dominant ion of the F region: 15.999 u [kg].
ION_MASS: float = 15.999 * ATOMIC_MASS

#: sqrt(2 e / m_e), the OML electron-collection factor [sqrt(C/kg)].
_ELECTRON_FACTOR = math.sqrt(2.0 * ELEMENTARY_CHARGE / ELECTRON_MASS)

#: sqrt(m_e / m_i) = 1/171: ion collection against electron collection at equal |bias|.
_ION_RATIO = math.sqrt(ELECTRON_MASS / ION_MASS)

#: -m_e / m_i: the ion branch collects sqrt(m_e / m_i) of the electron current at equal |bias|.
_NEG_ION_RATIO_SQ = -ELECTRON_MASS / ION_MASS

#: The solver stops when a step changes the midpoint currents by less than this fraction of
#: their size (root-sum-squares). The steps converge linearly, each dividing the error by
#: about 2.5 (by as little as 1.1 for a tether whose current plateaus at sigma E_t A ahead of
#: a cathode drop), so the error left is 1 to 10 times this.
TOLERANCE: float = 1e-9

#: The most solver steps (20 to 30 are usual at TOLERANCE, up to 170 in the plateau case).
MAX_ITERATIONS: int = 400

#: A majoriser's curvature for a node whose step crosses DeltaV = 0: the largest
#: (4/3) V^{3/2} / (V + |x|)^2 over V > 0, times 1 / sqrt(|x|), is 3^{3/2} / 12 / sqrt(|x|).
_CROSSING_CURVATURE = 3.0**1.5 / 12.0

#: The curvature, times 1 / sqrt(|x|), that majorises the ion branch's energy at x < 0 and
#: the electron branch's (0 there) together, for a step to any positive bias.
_RISING_CURVATURE = (_ION_RATIO + _CROSSING_CURVATURE) / (1.0 + _CROSSING_CURVATURE * _ION_RATIO)

#: Voltage regularising the secant slope near DeltaV = 0, relative to the EMF.
_SECANT_FLOOR = 1e-15


@dataclass(frozen=True)
class OmlProfile:
    """The current and bias along a bare tether (:func:`oml_current`).

    Attributes:
        current: The conventional current at each segment's midpoint (k,) [A], positive when
            it flows along +u_j (from node 0 towards node k).
        bias: The tether-to-plasma bias DeltaV at each segment's midpoint (k,) [V].
        anode_end: The node at the anode: k when the EMF sum e_m l >= 0, else 0.
        iterations: Solver steps; 0 when no current flows.
        cathode_current: The current through the cathode [A], signed like ``current`` (the
            current collected along the whole tether).
        anode_bias: DeltaV at the anode tip [V].
        node_bias: DeltaV at the nodes (k + 1,) [V], node 0 first (what ``start`` of
            :func:`oml_current` reads).
    """

    current: np.ndarray
    bias: np.ndarray
    anode_end: int
    iterations: int
    cathode_current: float = 0.0
    anode_bias: float = 0.0
    node_bias: np.ndarray | None = None

    def __post_init__(self) -> None:
        for name in ("current", "bias", "node_bias"):
            if getattr(self, name) is None:
                continue
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)


# ---------------------------------------------------------------------------------------------
# Closed forms
# ---------------------------------------------------------------------------------------------


def oml_closed_form(n_e: float, perimeter: float, e_m: float, length: float) -> float:
    """The OML current collected by a bare tether with negligible ohmic drop [A].

    I = (2/3) e N_e (p / pi) sqrt(2 e E_m / m_e) L^(3/2): an ideal cathode, a uniform plasma
    and field, the bias growing linearly from 0 at the cathode to E_m L at the anode.
    Signed like ``e_m`` (the current flows along the motional field).
    """
    n_e = check.non_negative("n_e", n_e, "m^-3")
    perimeter = check.positive("perimeter", perimeter, "m")
    e_m = check.real("e_m", e_m, "V/m")
    length = check.non_negative("length", length, "m")
    magnitude = (
        (2.0 / 3.0)
        * ELEMENTARY_CHARGE
        * n_e
        * (perimeter / math.pi)
        * _ELECTRON_FACTOR
        * math.sqrt(abs(e_m))
        * length**1.5
    )
    return math.copysign(magnitude, e_m)


def short_circuit_current(conductivity: float, e_m: float, area: float) -> float:
    """The short-circuit current sigma E_m A [A], the limit of a long tether (signed like
    ``e_m``)."""
    conductivity = check.positive("conductivity", conductivity, "S/m")
    e_m = check.real("e_m", e_m, "V/m")
    area = check.positive("area", area, "m^2")
    return conductivity * e_m * area


def characteristic_length(
    conductivity: float, e_m: float, area: float, n_e: float, perimeter: float
) -> float:
    """L* [m]: the length whose OML current with a linear bias equals the short-circuit
    current, (3 pi sigma A sqrt(E_m m_e / (2 e)) / (2 e N_e p))^(2/3) (inf for N_e = 0).

    Ohmic drop is negligible for a tether much shorter than L*; much longer, the current
    reaches sigma E_m A about 2.5 L* from the anode."""
    conductivity = check.positive("conductivity", conductivity, "S/m")
    e_m = abs(check.real("e_m", e_m, "V/m"))
    area = check.positive("area", area, "m^2")
    n_e = check.non_negative("n_e", n_e, "m^-3")
    perimeter = check.positive("perimeter", perimeter, "m")
    if n_e == 0.0 or e_m == 0.0:
        return math.inf if n_e == 0.0 else 0.0
    collected = ELEMENTARY_CHARGE * n_e * (perimeter / math.pi) * _ELECTRON_FACTOR
    return (1.5 * conductivity * area * math.sqrt(e_m) / collected) ** (2.0 / 3.0)


def lorentz_forces(current: np.ndarray, chord: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The Lorentz force on each segment, I l u x B = I chord x B, (k, 3) [N].

    Args:
        current: The current along each segment's chord (k,) [A].
        chord: Each segment's vector from its first node to its second (k, 3) [m].
        b: The magnetic field at each segment's midpoint (k, 3) [T].
    """
    i = np.asarray(current, dtype=float)
    c = np.asarray(chord, dtype=float)
    field = np.asarray(b, dtype=float)
    k = i.shape[0] if i.ndim == 1 else -1
    if i.ndim != 1 or c.shape != (k, 3) or field.shape != (k, 3):
        raise InputError(
            "'current', 'chord' and 'b' must have shapes (k,), (k, 3) and (k, 3) "
            f"(got {i.shape}, {c.shape} and {field.shape})"
        )
    return i[:, None] * cross(c, field)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of float (n, 3) arrays (np.cross costs about 15 us a call)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


# ---------------------------------------------------------------------------------------------
# The OML solver
# ---------------------------------------------------------------------------------------------


def oml_current(
    e_m: np.ndarray,
    lengths: np.ndarray,
    n_e: np.ndarray,
    perimeter: float,
    area: float,
    conductivity: float,
    cathode_bias: float = 0.0,
    start: OmlProfile | None = None,
) -> OmlProfile:
    """The OML current and bias along a bare tether of k segments (see the module's notes).

    Args:
        e_m: The motional field along each segment's u_j (k,) [V/m].
        lengths: The segments' lengths (k,) [m], > 0.
        n_e: The electron density at each segment's midpoint (k,) [m^-3], >= 0.
        perimeter: The conductor section's perimeter [m], > 0 (2 pi r for a wire, 2 (w + t)
            for a tape).
        area: The conductor section's area [m^2], > 0.
        conductivity: The conductor's conductivity [S/m], > 0.
        cathode_bias: The cathode's voltage drop [V], >= 0: the tether sits ``cathode_bias``
            below the plasma at the cathode end (0 for an ideal hollow cathode). No current
            flows unless the EMF |sum e_m l| exceeds it.
        start: A previous solution for the same k segments to start from (its node biases),
            or None to start from the open-circuit bias. Any start gives the same solution; a
            close one takes fewer steps (about 15 instead of 25 after a 0.1 % change of the
            field: the steps converge linearly). A start for another number of segments or
            the other anode end is ignored.

    Returns:
        An :class:`OmlProfile`. Cost for k = 100: about 0.6 ms from the open-circuit start
        (25 tridiagonal solves), up to about 3 ms for a long tether in a dense plasma with a
        cathode drop (a plateau at the short-circuit current; 100-170 steps).
    """
    e_m, lengths, n_e = _segment_arrays(e_m, lengths, n_e)
    perimeter = check.positive("perimeter", perimeter, "m")
    area = check.positive("area", area, "m^2")
    conductivity = check.positive("conductivity", conductivity, "S/m")
    cathode_bias = check.non_negative("cathode_bias", cathode_bias, "V")
    if start is not None and not isinstance(start, OmlProfile):
        raise InputError(f"'start' must be an OmlProfile or None (got {check.short_value(start)})")
    k = e_m.size
    emf = float(e_m @ lengths)
    sign = 1.0 if emf >= 0.0 else -1.0
    anode_end = k if sign > 0.0 else 0
    order = slice(None, None, -1) if sign > 0.0 else slice(None)  # anode first
    if not abs(emf) > cathode_bias:
        return _no_current(sign * e_m[order], lengths[order], order, anode_end, cathode_bias)
    collection = ELEMENTARY_CHARGE * (perimeter / math.pi) * _ELECTRON_FACTOR * n_e[order]
    tether = _Discretised(
        sign * e_m[order], lengths[order], collection, conductivity * area, -cathode_bias
    )
    guess = np.zeros(k)
    if start is not None and _fits(start, k, anode_end):
        nodes = start.node_bias[::-1] if sign > 0.0 else start.node_bias
        guess = nodes[:-1] - tether.open
    bias, current, steps = tether.solve(_SECANT_FLOOR * (abs(emf) + cathode_bias), guess)
    return OmlProfile(
        current=sign * current[order],
        bias=(0.5 * (bias[:-1] + bias[1:]))[order],
        anode_end=anode_end,
        iterations=steps,
        cathode_current=sign * tether.cathode_current(bias, current) + 0.0,
        anode_bias=float(bias[0]),
        node_bias=bias[::-1] if sign > 0.0 else bias,
    )


def _fits(start: OmlProfile, k: int, anode_end: int) -> bool:
    """Whether ``start`` has finite node biases for k segments and the same anode."""
    nodes = start.node_bias
    return (
        nodes is not None
        and nodes.shape == (k + 1,)
        and start.anode_end == anode_end
        and bool(np.all(np.isfinite(nodes)))
    )


def _segment_arrays(e_m: Any, lengths: Any, n_e: Any) -> tuple[np.ndarray, ...]:
    """The three per-segment arrays, checked: 1-D, the same length >= 1, finite, lengths > 0
    and densities >= 0."""
    arrays = {}
    for name, value, unit in (("e_m", e_m, "V/m"), ("lengths", lengths, "m"), ("n_e", n_e, "m^-3")):
        arr = check.real_array(name, value, unit)
        if arr.ndim != 1 or arr.size == 0:
            raise InputError(
                f"'{name}' must be a 1-D array with one value per segment{check.unit_suffix(unit)}"
                f" (got shape {arr.shape})"
            )
        arrays[name] = arr
    k = arrays["e_m"].size
    for name in ("lengths", "n_e"):
        if arrays[name].size != k:
            raise InputError(
                f"'{name}' must have one value per segment, as many as 'e_m' ({k}) "
                f"(got {arrays[name].size})"
            )
    if np.any(arrays["lengths"] <= 0.0):
        bad = arrays["lengths"][arrays["lengths"] <= 0.0]
        raise InputError(f"'lengths' must be > 0 [m] (got {check.short_repr(bad)})")
    if np.any(arrays["n_e"] < 0.0):
        bad = arrays["n_e"][arrays["n_e"] < 0.0]
        raise InputError(f"'n_e' must be >= 0 [m^-3] (got {check.short_repr(bad)})")
    return arrays["e_m"], arrays["lengths"], arrays["n_e"]


def _no_current(
    field: np.ndarray, lengths: np.ndarray, order: slice, anode_end: int, cathode_bias: float
) -> OmlProfile:
    """Zero current (the EMF does not exceed the cathode's drop): the open-circuit bias, the
    cathode end held at -cathode_bias (the small current of a floating tether is neglected)."""
    drop = field * lengths  # anode first
    nodes = -cathode_bias + np.append(np.cumsum(drop[::-1])[::-1], 0.0)
    return OmlProfile(
        current=np.zeros(lengths.size),
        bias=(0.5 * (nodes[:-1] + nodes[1:]))[order],
        anode_end=anode_end,
        iterations=0,
        anode_bias=float(nodes[0]),
        node_bias=nodes[order],
    )


def _collected(v: np.ndarray) -> np.ndarray:
    """S(V): sqrt(V) for V > 0, -sqrt(m_e / m_i) sqrt(-V) for V < 0 [sqrt(V)]."""
    return np.copysign(np.sqrt(np.maximum(v, _NEG_ION_RATIO_SQ * v)), v)


class _Discretised:
    """The discrete equations of the module's notes, anode first, and their solver.

    The unknowns are u = V - V_open at nodes 0..k-1 (V_open the open-circuit bias, u_k = 0):
    the currents are differences of u, which keeps their precision when sigma A is large.
    """

    def __init__(
        self,
        field: np.ndarray,
        lengths: np.ndarray,
        collection: np.ndarray,
        sigma_area: float,
        cathode: float,
    ) -> None:
        drop = field * lengths
        weight = collection * lengths
        self.cathode = cathode
        self.open = cathode + np.cumsum(drop[::-1])[::-1]  # V_open at nodes 0..k-1
        self.anode_shift = 0.25 * drop[0]  # node 0 collects at the bias a quarter along
        self.conductance = sigma_area / lengths
        self.nodal = np.empty(lengths.size)  # w_i, each node's share of the collection
        self.nodal[0] = 0.5 * weight[0]
        self.nodal[1:] = 0.5 * (weight[:-1] + weight[1:])
        self.last = 0.5 * weight[-1]
        self.collecting = (1.0 + _CROSSING_CURVATURE * _ION_RATIO) * self.nodal
        self.laplacian = self.conductance.copy()
        self.laplacian[1:] += self.conductance[:-1]

    def currents(self, u: np.ndarray) -> np.ndarray:
        """J_i at the midpoints (k,) [A] for u at nodes 0..k-1."""
        j = -u * self.conductance
        j[:-1] += u[1:] * self.conductance[:-1]
        return j

    def solve(self, floor: float, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
        """Node biases (k + 1,) [V], midpoint currents (k,) [A] and the number of steps, from
        the first guess ``u`` (changed in place). Stops when a step changes the currents by
        less than :data:`TOLERANCE` of their size (root-sum-square)."""
        off_diagonal = -self.conductance[:-1]
        j = self.currents(u)
        squared = TOLERANCE * TOLERANCE
        for steps in range(1, MAX_ITERATIONS + 1):  # noqa: B007  (steps is returned)
            step = self._step(u, j, off_diagonal, floor)
            u += step
            dj = self.currents(step)
            j += dj
            if dj @ dj <= squared * (j @ j):
                break
        else:
            warnings.warn(
                f"the OML solver stopped after {MAX_ITERATIONS} steps, the current still "
                f"changing by {math.sqrt(dj @ dj):.3g} A a step",
                AccuracyWarning,
                stacklevel=3,
            )
        return np.append(self.open + u, self.cathode), j, steps

    def _step(
        self, u: np.ndarray, j: np.ndarray, off_diagonal: np.ndarray, floor: float
    ) -> np.ndarray:
        """One majorise-minimise step from ``u`` (currents ``j``): the energy's gradient solved
        with the secant curvature S(x) / x (times 1 + 0.43 sqrt(m_e / m_i), which keeps it a
        majoriser where a node's bias turns negative), and again with a larger curvature at
        the nodes whose bias turns from negative to positive (the electron branch is 171
        times steeper)."""
        x = self.open + u
        x[0] -= self.anode_shift
        magnitude = np.maximum(x, _NEG_ION_RATIO_SQ * x)
        residual = j - self.nodal * np.copysign(np.sqrt(magnitude), x)
        residual[1:] -= j[:-1]
        size = np.abs(x) + floor
        curvature = np.sqrt(magnitude + floor) / size  # S(x) / x, capped near 0
        step = _tridiagonal(self.laplacian + self.collecting * curvature, off_diagonal, residual)
        if np.maximum.reduce(np.minimum(-x, x + step)) > 0.0:  # some x < 0 < x + step
            rising = (x < 0.0) & (x + step > 0.0)
            curvature[rising] = _RISING_CURVATURE / np.sqrt(size[rising])
            step = _tridiagonal(
                self.laplacian + self.collecting * curvature, off_diagonal, residual
            )
        return step

    def cathode_current(self, bias: np.ndarray, current: np.ndarray) -> float:
        """The current at the cathode: the last midpoint's plus the last half segment's
        collection (at the bias three quarters along it)."""
        quarter = 0.25 * bias[-2] + 0.75 * bias[-1]
        return float(current[-1] + self.last * _collected(np.array(quarter)))


def _tridiagonal(diagonal: np.ndarray, off: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """The solution of a symmetric positive-definite tridiagonal system (LAPACK dptsv)."""
    if diagonal.size == 1:
        return rhs / diagonal
    _, _, solution, info = dptsv(diagonal, off, rhs)
    if info != 0:  # cannot happen for a positive diagonal dominating the off-diagonal
        raise ArithmeticError(f"the OML system is not positive definite (dptsv info {info})")
    return solution


__all__ = [
    "ION_MASS",
    "MAX_ITERATIONS",
    "TOLERANCE",
    "OmlProfile",
    "characteristic_length",
    "lorentz_forces",
    "oml_closed_form",
    "oml_current",
    "short_circuit_current",
]
