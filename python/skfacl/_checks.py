"""Checks of plain Python arguments, with errors that name the argument."""

from __future__ import annotations

import numbers

import numpy as np

#: Seeds are unsigned 64-bit integers, as on the command line.
SEED_LIMIT = 2**64


def integer(name: str, value, minimum: int = 0, limit: int = SEED_LIMIT) -> int:
    """``value`` as an ``int`` in ``[minimum, limit)``; TypeError or ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__}")
    value = int(value)
    if not minimum <= value < limit:
        raise ValueError(f"{name}: {value} is not in [{minimum}, {limit})")
    return value


def render_mode(value, modes=("rgb_array",)):
    """``value`` if it is ``None`` or one of ``modes``; ValueError naming ``render_mode``."""
    if value is not None and value not in modes:
        raise ValueError(
            f"render_mode: {value!r} is not supported; use None or one of {', '.join(modes)}"
        )
    return value
