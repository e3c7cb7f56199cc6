"""Checked values of a campaign spec: each check names the key and says what is wrong."""
from __future__ import annotations

import math


class SpecError(ValueError):
    """The spec cannot be run; the message says why."""


def number(where: str, value, low: float = -math.inf, high: float = math.inf,
           low_open: bool = False, finite: bool = True) -> float:
    """``value`` as a float within [low, high] (``low`` excluded with ``low_open``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f'{where} must be a number, got {value!r}'[:200])
    if (finite and not math.isfinite(value)) or math.isnan(value):
        raise SpecError(f'{where} must be finite, got {value!r}')
    if value < low or value > high or (low_open and value == low):
        side = '(' if low_open else '['
        raise SpecError(f'{where} must be in {side}{low:g}, {high:g}], got {value!r}')
    return float(value)


def mapping(where: str, value, allowed) -> dict:
    """``value`` as a mapping whose keys are all in ``allowed`` (None: an empty one)."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise SpecError(f'{where} must be a mapping, got {type(value).__name__}')
    unknown = sorted(set(map(str, value)) - set(allowed))
    if unknown:
        raise SpecError(f'{where}: unknown keys {", ".join(unknown)}'[:300]
                        + f' (allowed: {", ".join(allowed)})')
    return value


def choice(where: str, value, choices) -> str:
    """``value`` if it is one of ``choices``."""
    if value not in choices:
        raise SpecError(f'{where} must be one of {", ".join(map(str, choices))}, got {value!r}'[:300])
    return value
