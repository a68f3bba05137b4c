"""The web's axes in the LVLH frame, from its normal.

The web's +z is its ``normal``; its +x is the local vertical (LVLH x) projected on the web
plane, or the along-track direction (LVLH y) projected when the normal is radial; and
+y = z x (+x). The default web (normal along the orbit normal) lies in the orbit plane with
its x axis radial.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError


def web_plane_basis(normal: Any) -> np.ndarray:
    """Columns: the web's x, y and z (the unit ``normal``) axes in LVLH components [-].

    x is the LVLH x axis projected on the web plane, or LVLH y projected when ``normal`` is
    within 1e-6 rad of radial; y = z cross x.

    Raises:
        InputError: ``normal`` is not a non-zero 3-vector.
    """
    z = v.vector3("normal", normal)
    if not np.linalg.norm(z) > 0.0:
        raise InputError(f"'normal' must be a non-zero 3-vector [-] (got {z.tolist()})")
    z = z / np.linalg.norm(z)
    for axis in np.eye(3)[:2]:
        x = axis - (axis @ z) * z
        if np.linalg.norm(x) > 1e-6:
            break
    x = x / np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


__all__ = ["web_plane_basis"]
