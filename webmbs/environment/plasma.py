"""Electron density of the ionosphere, for bare electrodynamic tethers.

- :class:`ChapmanIonosphere` a single Chapman layer, the default: a simple, smooth profile
  with daytime F2-like values (peak 1e12 m^-3 at 300 km). It is not IRI: no bottom-side E and
  F1 layers, no day-night, latitude, season or solar-cycle variation.
- :class:`UniformPlasma` a constant density, for checks against closed forms.
- :class:`PlasmaFunction` a user's function of altitude.

Every model has ``electron_density(altitude)`` [m^-3] for altitudes [m] above the reference
radius (an ndarray of any shape, >= 0), vectorised.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as check
from webmbs.errors import InputError


def _altitudes(altitude: Any) -> np.ndarray:
    """``altitude`` as a float array, finite and >= 0, or InputError naming it."""
    h = check.real_array("altitude", altitude, "m")
    if np.any(h < 0.0):
        raise InputError(
            f"'altitude' must be >= 0 [m] (got {check.short_repr(h[h < 0.0])}, below the surface)"
        )
    return h


@dataclass(frozen=True)
class ChapmanIonosphere:
    """A Chapman layer: N_e(h) = N_m exp(0.5 (1 - z - exp(-z))), z = (h - h_m) / H.

    A simple single-layer model with daytime F2-like default values, not IRI (no E or F1
    layer, no diurnal, latitude, seasonal or solar-cycle change). Below the peak the density
    falls fast (a factor 0.08 at two scale heights), above it as exp(-z / 2).

    Attributes:
        peak_density: N_m, the density at the peak [m^-3], > 0.
        peak_altitude: h_m, the altitude of the peak [m], >= 0.
        scale_height: H, the layer's scale height [m], > 0.
    """

    peak_density: float = 1.0e12
    peak_altitude: float = 300e3
    scale_height: float = 60e3

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "peak_density", check.positive("peak_density", self.peak_density, "m^-3")
        )
        object.__setattr__(
            self, "peak_altitude", check.non_negative("peak_altitude", self.peak_altitude, "m")
        )
        object.__setattr__(
            self, "scale_height", check.positive("scale_height", self.scale_height, "m")
        )

    def electron_density(self, altitude: np.ndarray) -> np.ndarray:
        """N_e [m^-3] at ``altitude`` [m] (any shape, >= 0)."""
        z = (_altitudes(altitude) - self.peak_altitude) / self.scale_height
        # exp(-z) overflows far below the peak (z < -709); the density there is 0.
        with np.errstate(over="ignore", under="ignore"):
            return self.peak_density * np.exp(0.5 * (1.0 - z - np.exp(-z)))


@dataclass(frozen=True)
class UniformPlasma:
    """A uniform electron density, for checks against closed forms.

    Attributes:
        density: N_e [m^-3], > 0.
    """

    density: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "density", check.positive("density", self.density, "m^-3"))

    def electron_density(self, altitude: np.ndarray) -> np.ndarray:
        """N_e [m^-3] at ``altitude`` [m] (any shape, >= 0): the same everywhere."""
        return np.full(_altitudes(altitude).shape, self.density)


@dataclass(frozen=True)
class PlasmaFunction:
    """A user's electron density profile.

    Attributes:
        fn: ``fn(altitude) -> density``: altitudes [m] in an ndarray, electron densities
            [m^-3] out, an array of the same shape, finite and >= 0 (checked every call).
    """

    fn: Callable[[np.ndarray], np.ndarray]

    def __post_init__(self) -> None:
        if not callable(self.fn):
            raise InputError(
                f"'fn' must be a function of altitude [m] returning densities [m^-3] "
                f"(got {check.short_value(self.fn)})"
            )

    @property
    def name(self) -> str:
        """The function's name, for messages."""
        return f"plasma function {getattr(self.fn, '__name__', type(self.fn).__name__)!r}"

    def electron_density(self, altitude: np.ndarray) -> np.ndarray:
        """N_e [m^-3] at ``altitude`` [m]: ``fn(altitude)``, refused (InputError naming the
        function) when it raises, or returns a wrong shape, NaN, inf or negative values."""
        h = _altitudes(altitude)
        try:
            raw = self.fn(h.copy())
        except Exception as exc:
            raise InputError(f"{self.name} raised {type(exc).__name__}: {exc}") from exc
        try:
            n_e = np.asarray(raw, dtype=float)
        except (TypeError, ValueError) as exc:
            raise InputError(
                f"{self.name} must return an array of densities [m^-3] "
                f"(got {check.short_value(raw)})"
            ) from exc
        if n_e.shape != h.shape:
            raise InputError(
                f"{self.name} must return an array of shape {h.shape} [m^-3], the altitudes' "
                f"shape (got shape {n_e.shape})"
            )
        bad = ~(n_e >= 0.0) | ~np.isfinite(n_e)
        if np.any(bad):
            raise InputError(
                f"{self.name} must return finite densities >= 0 [m^-3] "
                f"(got {check.short_repr(n_e[bad])})"
            )
        return n_e


__all__ = ["ChapmanIonosphere", "PlasmaFunction", "UniformPlasma"]
