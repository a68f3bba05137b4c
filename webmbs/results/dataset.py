"""Results as an :class:`xarray.Dataset`: the labelled-array convention of scientific Python,
so that a run can be saved as netCDF or HDF5 and sliced, plotted and merged with xarray.

Imported by :meth:`webmbs.results.series.Results.to_xarray` on first use, so that
``import webmbs`` does not import xarray.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from webmbs.errors import InputError
from webmbs.results.files import _json_default

if TYPE_CHECKING:
    from webmbs.results.series import Results

#: the attribute listing (as a JSON list) the metadata entries stored as JSON text
JSON_ATTRIBUTES = "webmbs_json_attributes"
#: the attribute holding :attr:`Results.status`
STATUS_ATTRIBUTE = "webmbs_status"
#: labels of the ``xyz`` dimension (the components of a vector)
XYZ = ("x", "y", "z")
# netCDF3 stores integer attributes as 32-bit integers
_INT32 = (-(2**31), 2**31 - 1)


def to_dataset(results: Results) -> xr.Dataset:
    """The dataset of :meth:`webmbs.results.series.Results.to_xarray` (documented there).

    Args:
        results: the run's results.

    Returns:
        One data variable per series, the coordinates and the metadata as attributes.

    Raises:
        InputError: two series give one dimension different sizes, a series names one
            dimension twice, or a series is named like a dimension.
    """
    sizes = _dimension_sizes(results)
    data = {
        name: xr.Variable(s.axes, s.values, {"units": s.unit, "description": s.description})
        for name, s in results.series.items()
    }
    attrs = metadata_attributes(results.metadata)
    attrs[STATUS_ATTRIBUTE] = results.status
    return xr.Dataset(data, _coordinates(results, sizes), attrs)


def metadata_attributes(metadata: Mapping[str, Any]) -> dict[str, Any]:
    """netCDF attributes of a run's metadata: strings and numbers as they are, the rest as JSON.

    netCDF attributes must be strings, numbers or 1-D arrays, so ``None``, booleans, lists,
    nested records and integers beyond 32 bits are JSON-encoded text; the attribute
    :data:`JSON_ATTRIBUTES` lists their names (as a JSON list) for
    :func:`metadata_from_attributes`.

    Args:
        metadata: the run's metadata (JSON-able, as the ``.npz`` header stores it).

    Returns:
        The attributes.
    """
    attrs: dict[str, Any] = {}
    encoded = []
    for key, value in metadata.items():
        attrs[key] = _attribute(value)
        if isinstance(attrs[key], str) and not isinstance(value, str):
            encoded.append(key)
    attrs[JSON_ATTRIBUTES] = json.dumps(encoded)
    return attrs


def _attribute(value: Any) -> str | int | float:
    """A string or a number as it is (an integer if it fits 32 bits), else JSON text."""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return json.dumps(bool(value))
    if isinstance(value, (int, np.integer)) and _INT32[0] <= value <= _INT32[1]:
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return json.dumps(value, default=_json_default)


def metadata_from_attributes(attrs: Mapping[str, Any]) -> dict[str, Any]:
    """The metadata back from a dataset's attributes (the inverse of
    :func:`metadata_attributes`; the status attribute left out).

    Args:
        attrs: the attributes of a dataset made by :meth:`Results.to_xarray`, as read back.

    Returns:
        The metadata: JSON-encoded entries decoded, numpy scalars as Python numbers.
    """
    encoded = set(json.loads(attrs.get(JSON_ATTRIBUTES, "[]")))
    out: dict[str, Any] = {}
    for key, value in attrs.items():
        if key in (JSON_ATTRIBUTES, STATUS_ATTRIBUTE):
            continue
        if key in encoded:
            out[key] = json.loads(value)
        else:
            out[key] = value.item() if isinstance(value, np.generic) else value
    return out


def _dimension_sizes(results: Results) -> dict[str, int]:
    """Every dimension's size, checked to agree across the series."""
    sizes: dict[str, int] = {"time": len(results.time)}
    first: dict[str, str] = {}
    for name, s in results.series.items():
        if len(set(s.axes)) != len(s.axes):
            raise InputError(f"series {name!r} names a dimension twice (got axes {s.axes!r})")
        for axis, size in zip(s.axes, s.values.shape, strict=True):
            if sizes.setdefault(axis, size) != size:
                raise InputError(
                    f"series {name!r} gives dimension {axis!r} {size} entries, but series "
                    f"{first.get(axis, 'time')!r} gave it {sizes[axis]}"
                )
            first.setdefault(axis, name)
    clash = sorted(set(sizes) & set(results.series))
    if clash:
        raise InputError(f"series must not be named like a dimension (got {clash})")
    return sizes


def _coordinates(results: Results, sizes: Mapping[str, int]) -> dict[str, xr.Variable]:
    """``time`` [s], the ``xyz`` labels, every other dimension's indices, and the node and
    body names the metadata holds."""
    coords = {"time": xr.Variable("time", results.time, {"units": "s", "description": "time"})}
    for dim, size in sizes.items():
        if dim == "time":
            continue
        if dim == "xyz" and size == len(XYZ):
            coords[dim] = xr.Variable(dim, list(XYZ), {"description": "vector component"})
        else:
            coords[dim] = xr.Variable(dim, np.arange(size), {"description": f"{dim} index"})
    for dim in ("node", "body"):
        names = _names(results.metadata, f"{dim}_names")
        if dim in sizes and names is not None and len(names) == sizes[dim]:
            coords[f"{dim}_name"] = xr.Variable(dim, names, {"description": f"{dim} name"})
    return coords


def _names(metadata: Mapping[str, Any], key: str) -> list[str] | None:
    """The names stored under ``key`` in the metadata's network or topology record."""
    for record in ("network", "topology"):
        value = metadata.get(record)
        if isinstance(value, Mapping) and isinstance(value.get(key), list):
            return [str(n) for n in value[key]]
    return None
