"""argparse types for the options of ``heli``: bounded finite numbers and counts, so a bad
value is a usage error (one line, exit 2) before any work starts."""
from __future__ import annotations

import argparse
import math


def number(low: float = -math.inf, high: float = math.inf, low_open: bool = False):
    """An argparse type: a finite float in [low, high] ((low, high] with ``low_open``)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'not a number: {text[:40]!r}') from None
        below = value <= low if low_open else value < low
        if not math.isfinite(value) or below or value > high:
            interval = f'{"(" if low_open else "["}{low:g}, {high:g}]'
            raise argparse.ArgumentTypeError(f'{text[:40]} is not a finite number in {interval}')
        return value
    return parse


def count(low: int, high: int):
    """An argparse type: an integer in [low, high]."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'not an integer: {text[:40]!r}') from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f'{value} is not in [{low}, {high}]')
        return value
    return parse

