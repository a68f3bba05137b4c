"""The kind check the model records share: each part of a record is of its expected class."""

from __future__ import annotations

from collections.abc import Sequence

from webmbs.errors import InputError


def check_kinds(record: object, kinds: Sequence[tuple[str, type]]) -> None:
    """Each field ``name`` of ``record`` is an instance of its ``kind``, in the order given.

    Raises:
        InputError: naming the first field of the wrong kind, the kind expected and the
            class received.
    """
    for name, kind in kinds:
        value = getattr(record, name)
        if not isinstance(value, kind):
            raise InputError(f"'{name}' must be a {kind.__name__} (got {type(value).__name__})")
