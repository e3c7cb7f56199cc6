"""Checked values of a campaign spec: each check names the key and says what is wrong."""
from __future__ import annotations

import math
import reprlib

#: How much of a refused value a message shows: a YAML document of nested aliases (a
#: "billion laughs") is small on disk and astronomically large once written out in full.
_SHOWN = reprlib.Repr()     # Python 3.11's takes no keywords: set the limits below
_SHOWN.maxlevel, _SHOWN.maxdict, _SHOWN.maxlist, _SHOWN.maxtuple, _SHOWN.maxset = 3, 4, 4, 4, 4
_SHOWN.maxstring, _SHOWN.maxother, _SHOWN.maxlong = 60, 60, 40


def shown(value) -> str:
    """``value`` written out for a message, bounded in depth and length."""
    return _SHOWN.repr(value)


class SpecError(ValueError):
    """The spec cannot be run; the message says why."""


def number(where: str, value, low: float = -math.inf, high: float = math.inf,
           low_open: bool = False, finite: bool = True) -> float:
    """``value`` as a float within [low, high] (``low`` excluded with ``low_open``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f'{where} must be a number, got {shown(value)}')
    if (finite and not math.isfinite(value)) or math.isnan(value):
        raise SpecError(f'{where} must be finite, got {shown(value)}')
    if value < low or value > high or (low_open and value == low):
        side = '(' if low_open else '['
        raise SpecError(f'{where} must be in {side}{low:g}, {high:g}], got {shown(value)}')
    return float(value)


def mapping(where: str, value, allowed) -> dict:
    """``value`` as a mapping whose keys are all in ``allowed`` (None: an empty one)."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise SpecError(f'{where} must be a mapping, got {type(value).__name__}')
    unknown = unknown_keys(value, allowed)
    if unknown:
        raise SpecError(f'{where}: unknown keys {unknown} (allowed: {", ".join(allowed)})')
    return value


def unknown_keys(value: dict, allowed) -> str:
    """The keys of ``value`` not in ``allowed``, shown and sorted ('' when none)."""
    return ', '.join(sorted(shown(k) if not isinstance(k, str) else k[:60]
                            for k in value if k not in allowed))[:300]


def choice(where: str, value, choices) -> str:
    """``value`` if it is one of ``choices``."""
    if value not in choices:
        raise SpecError(f'{where} must be one of {", ".join(map(str, choices))}, got {shown(value)}')
    return value
